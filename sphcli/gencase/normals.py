"""mDBC boundary normals (English et al. 2022): per boundary particle a unit ``normal`` pointing INTO the fluid and
``bdist``, the distance from the particle to the boundary interface along that normal.

Conventions (what we store, and how it maps to DualSPHysics):

* The boundary interface lies half a dp beyond the outermost boundary layer, on the fluid side (DualSPHysics, and
  Altomare et al. 2023 sec. 2: "dp/2 for simple geometries"). With geometry, the interface is the drawn surface
  offset by dp/2 towards the fluid: F = {points whose signed distance to the drawn surface, positive on the fluid
  side, is >= dp/2} is the fluid region, its boundary is the interface.
* ``normal`` = unit vector from the particle to its nearest point of F, ``bdist`` = that distance. For a flat wall
  this is the wall normal and bdist = dp/2 + (layer number) dp; for a particle in a (fluid-side concave) corner it is
  the direction to the interface's corner -- the rule DualSPHysics applies to corner particles.
* The ghost node (where mDBC interpolates the fluid) is the mirror of the particle across the interface:
  ``ghost = pos + 2 * bdist * normal``. DualSPHysics stores exactly that vector, ``2 * bdist * normal``, as the
  particle's "normal" (BoundNormal, the vector from the particle to its ghost node); :func:`ghost_vectors` gives it.
  We keep the two factors apart (unit ``normal`` and ``bdist``) because they are checked separately.

Sources of normals:

* :func:`box_normals` -- a drawbox tank (fluid inside) or a solid box (fluid outside): exact.
* :func:`polygon_normals` -- 2D: a solid region (shapely polygon, e.g. the bed under a profile, a closed section) or
  the fluid region; exact distance to F by shapely (F's corners are sharp: mitre offset).
* :func:`mesh_normals` -- 3D mesh: nearest point on the mesh; exact on faces, an approximation near concave edges
  (see its docstring).
* :func:`particle_normals` -- no geometry: from the particles themselves (fluid centroid, or boundary centroid for
  dry walls).

:func:`validate_normals` checks them (finite, unit, towards the fluid) and writes the offenders to a VTK file.
"""
from __future__ import annotations


import numpy as np

from sphcli.errors import UserError
from sphcli.io.vtk import write_particles_vtk


def ghost_vectors(normal: np.ndarray, bdist: np.ndarray) -> np.ndarray:
    """DualSPHysics's stored mDBC vector: particle -> ghost node = 2 * bdist * normal."""
    return 2.0 * np.asarray(bdist)[:, None] * np.asarray(normal)


def _unit(v: np.ndarray):
    ln = np.linalg.norm(v, axis=1)
    return np.divide(v, ln[:, None], out=np.zeros_like(v), where=ln[:, None] > 0), ln


# ----------------------------------------------------------------------------------------------------------- boxes

def box_normals(pos, box_lo, box_hi, dp, *, fluid_inside: bool = True, twod: bool | None = None):
    """Normals of boundary particles of a box drawn at [box_lo, box_hi] (the drawn faces; layers around them).

    ``fluid_inside`` (a tank): F = the box shrunk by dp/2; the nearest point of F is a clip, so wall particles get
    the wall normal and corner particles point to F's corner. ``fluid_inside=False`` (a solid block in the fluid):
    F = outside the box grown by dp/2; the nearest face wins, ties (particles on an edge's or corner's bisector)
    average the tied faces' normals and take the distance to that edge/corner of F. ``twod`` (default: when all
    particles share one y) ignores y. Returns (normal (n, 3), bdist (n,)).
    """
    pos = np.asarray(pos, dtype=float)
    lo, hi = np.asarray(box_lo, float), np.asarray(box_hi, float)
    if twod is None:
        twod = len(pos) > 0 and np.ptp(pos[:, 1]) == 0
    axes = [0, 2] if twod else [0, 1, 2]
    h = 0.5 * dp
    vec = np.zeros_like(pos)
    if fluid_inside:
        flo, fhi = lo + h, hi - h
        c = pos.copy()
        for a in axes:
            c[:, a] = np.clip(pos[:, a], flo[a], fhi[a])
        vec = c - pos
        n, d = _unit(vec)
        return n, d
    glo, ghi = lo - h, hi + h
    dist = np.full((len(pos), 3), np.inf)
    sgn = np.zeros((len(pos), 3))
    for a in axes:
        dl, dh = pos[:, a] - glo[a], ghi[a] - pos[:, a]
        dist[:, a] = np.minimum(dl, dh)
        sgn[:, a] = np.where(dl < dh, -1.0, 1.0)
    dmin = dist.min(axis=1)
    tied = dist <= dmin[:, None] + 1e-9 * dp
    vec = np.where(tied, sgn * np.where(np.isfinite(dist), dist, 0.0), 0.0)
    n, d = _unit(vec)
    return n, d


# -------------------------------------------------------------------------------------------------------------- 2D

def _xz(pos):
    pos = np.asarray(pos, dtype=float)
    return pos[:, [0, 2]] if pos.shape[1] == 3 else pos


def polygon_normals(pos, dp, *, solid=None, fluid=None):
    """2D normals from a shapely region: ``solid`` (the boundary's solid side, e.g. the region under a bed profile,
    a closed mesh section) or ``fluid`` (e.g. a tank's inside). F = complement of solid grown by dp/2, or fluid
    shrunk by dp/2 (mitre joins: sharp corners). Positions (n, 3) use x and z. Returns (normal (n, 3), bdist)."""
    import shapely
    from shapely.geometry import JOIN_STYLE
    if (solid is None) == (fluid is None):
        raise ValueError("give exactly one of solid= and fluid=")
    if solid is not None:
        region = solid.buffer(0.5 * dp, join_style=JOIN_STYLE.mitre, mitre_limit=20.0)
    else:
        region = fluid.buffer(-0.5 * dp, join_style=JOIN_STYLE.mitre, mitre_limit=20.0)
    xz = _xz(pos)
    pts = shapely.points(xz)
    lines = shapely.shortest_line(pts, region.boundary)
    coords = shapely.get_coordinates(lines).reshape(-1, 2, 2)
    v2 = coords[:, 1] - coords[:, 0]
    vec = np.zeros((len(xz), 3))
    vec[:, 0], vec[:, 2] = v2[:, 0], v2[:, 1]
    n, d = _unit(vec)
    # a particle already inside F (on the fluid side of the interface) is reported by validate_normals: flip it so
    # the normal still points away from the solid and give it a negative distance
    inF = shapely.contains(region, pts) if fluid is not None else ~shapely.covers(region, pts)
    n[inF] *= -1.0
    d[inF] *= -1.0
    return n, d


def profile_solid(points, zbottom: float):
    """Shapely polygon of the region under a bed profile (points (x, z) or (x, y, z), x increasing)."""
    from shapely.geometry import Polygon
    p = np.asarray(points, dtype=float)
    xz = p[:, [0, 2]] if p.shape[1] == 3 else p
    ring = np.vstack([xz, [[xz[-1, 0], zbottom], [xz[0, 0], zbottom]]])
    return Polygon(ring)


def polyline_solid(poly, zbottom: float | None = None):
    """Shapely solid region of a :class:`sphcli.gencase.lattice.Polyline2D`: a closed section -> its polygon(s);
    an open bed polyline (x increasing) -> the region under it down to ``zbottom``."""
    from shapely.geometry import LineString, MultiLineString
    from shapely.ops import polygonize, unary_union
    segs = poly.segs
    if poly.closed:
        # node the section's segments first: a mesh cut gives endpoints that match only to round-off, and
        # polygonize needs exactly shared vertices
        import shapely
        lines = shapely.set_precision(MultiLineString([LineString(s) for s in segs]), 1e-9)
        return unary_union(list(polygonize(unary_union(lines))))
    merged = unary_union(MultiLineString([LineString(s) for s in segs]))
    from shapely.ops import linemerge
    line = linemerge(merged)
    if line.geom_type != "LineString":
        raise UserError("the 2D profile is not one connected polyline: cannot build its solid region for normals",
                        file=poly.path)
    xz = np.asarray(line.coords)
    if xz[0, 0] > xz[-1, 0]:
        xz = xz[::-1]
    zb = (xz[:, 1].min() - 1e3 * (np.ptp(xz[:, 0]) + 1.0)) if zbottom is None else zbottom
    return profile_solid(xz, zb)


# -------------------------------------------------------------------------------------------------------------- 3D

def mesh_normals(pos, geom, dp, *, fluid_side: str = "outside"):
    """3D normals from a triangle mesh (:class:`sphcli.gencase.mesh.Geometry`).

    ``fluid_side``: ``outside`` (the mesh is a solid body in the fluid: its outward normal points to the fluid) or
    ``inside`` (a tank: the fluid is inside). With c the nearest mesh point and s the signed distance (positive on
    the fluid side): normal = unit(p - c) if s > 0 else unit(c - p) (the face normal when p is on the surface), and
    bdist = dp/2 - s. Exact for particles whose nearest point is on a face; at edges and corners it points to the
    nearest point of the drawn surface rather than of the dp/2-offset interface (the same for convex edges seen from
    the fluid; for concave ones, e.g. a tank's floor-wall edge, the deeper layers' directions deviate by up to
    ~atan(1/2) and the corner particle gets the mean of the face normals). For boxes use :func:`box_normals`.
    """
    import trimesh
    pos = np.asarray(pos, dtype=float)
    tm = trimesh.Trimesh(geom.vertices, geom.faces, process=False)
    c, d, tri = trimesh.proximity.closest_point(tm, pos)
    fn = geom.face_normals()[tri]
    if fluid_side == "inside":
        fn = -fn
    elif fluid_side != "outside":
        raise ValueError("fluid_side must be 'outside' or 'inside'")
    dv = pos - c
    s = np.einsum("ij,ij->i", dv, fn)
    u, ln = _unit(dv)
    on = ln <= 1e-6 * dp
    n = np.where((s > 0)[:, None], u, -u)
    n[on] = fn[on]
    sd = np.where(s >= 0, d, -d)
    sd[on] = 0.0
    # average the face normals around an edge/vertex for particles on the surface there (concave tank corners)
    if on.any():
        idx = np.flatnonzero(on)
        for i in idx:
            dd = np.abs(_tri_dist(pos[i], geom))
            near = dd <= 1e-6 * dp
            fni = geom.face_normals()[near] * (-1.0 if fluid_side == "inside" else 1.0)
            m = np.unique(np.round(fni, 9), axis=0).mean(axis=0)   # each distinct face plane once
            if np.linalg.norm(m) > 1e-9:
                n[i] = m / np.linalg.norm(m)
    return n, 0.5 * dp - sd


def _tri_dist(p, geom):
    import trimesh
    t = geom.triangles
    cp = trimesh.triangles.closest_point(t, np.repeat(p[None], len(t), axis=0))
    return np.linalg.norm(cp - p, axis=1)


# ------------------------------------------------------------------------------------------------------- particles

def particle_normals(pos_bound, pos_fluid, dp, *, radius: float | None = None):
    """Normals without geometry, from the particles. ``radius`` default 3 dp (about 2h to 2.5h for coefh 0.866...).

    * A boundary particle with fluid within ``radius``: normal = unit(centroid of those fluid particles - p);
      bdist = min over them of (q - p).normal - dp/2 (the first fluid layer is a dp beyond the interface's dp/2).
    * Otherwise (deeper layers, walls above the water): the mean normal of the wet boundary particles within 1.5 dp,
      bdist = their mean bdist + (q - p).normal, propagated layer by layer (10 passes at most).
    * Still nothing (a wall with no fluid anywhere near): unit(p - centroid of the boundary neighbours), bdist dp/2:
      a weak guess, right only for the outer layer; :func:`validate_normals` flags what it gets wrong.
    """
    from scipy.spatial import cKDTree
    pb = np.asarray(pos_bound, dtype=float)
    pf = np.asarray(pos_fluid, dtype=float).reshape(-1, 3)
    r = 3.0 * dp if radius is None else radius
    n = np.zeros_like(pb)
    bd = np.full(len(pb), np.nan)
    wet = np.zeros(len(pb), bool)
    if len(pf):
        tf = cKDTree(pf)
        nb = tf.query_ball_point(pb, r)
        for i, lst in enumerate(nb):
            if lst:
                q = pf[lst]
                v = q.mean(axis=0) - pb[i]
                ln = np.linalg.norm(v)
                if ln > 0:
                    n[i] = v / ln
                    bd[i] = np.min((q - pb[i]) @ n[i]) - 0.5 * dp
                    wet[i] = True
    # dry particles (deeper layers, walls above the water): take the normal of the wet boundary particles near them,
    # and their interface distance shifted by the offset along that normal; repeated so it propagates inwards
    from scipy.spatial import cKDTree as _T
    for _ in range(10):
        dry = np.flatnonzero(~wet)
        if len(dry) == 0 or not wet.any():
            break
        iw = np.flatnonzero(wet)
        tw = _T(pb[iw])
        lst = tw.query_ball_point(pb[dry], 1.5 * dp)
        newly = []
        for i, l in zip(dry, lst):
            if l:
                w = iw[l]
                m = n[w].mean(axis=0)
                ln = np.linalg.norm(m)
                if ln > 0:
                    n[i] = m / ln
                    bd[i] = np.mean(bd[w] + (pb[w] - pb[i]) @ n[i])
                    newly.append(i)
        if not newly:
            break
        wet[newly] = True
    dry = np.flatnonzero(~wet)
    if len(dry):
        # no wet particle anywhere near (a fully dry wall): away from the centroid of the boundary neighbours; only
        # right for the layer facing the (future) fluid, so validate_normals should be run on such cases
        tb = cKDTree(pb)
        nb = tb.query_ball_point(pb[dry], r)
        for i, lst in zip(dry, nb):
            v = pb[i] - pb[lst].mean(axis=0)
            ln = np.linalg.norm(v)
            if ln > 1e-9 * dp:
                n[i] = v / ln
                bd[i] = 0.5 * dp
    return n, bd


# ------------------------------------------------------------------------------------------------------ validation

REASONS = {1: "not finite", 2: "not unit length", 3: "points away from the fluid", 4: "bdist not positive"}


def check_normals(pos_bound, normal, bdist, pos_fluid, *, radius: float | None = None, tol_unit: float = 1e-6,
                  depth: float | None = None):
    """Reason code per boundary particle (0 = fine; see REASONS; the first failing check is reported).

    The fluid-side check: dot(normal, direction to the nearest fluid particle) > 0, for particles that have a fluid
    particle within ``radius`` (default: all) and, with ``depth``, lie within ``depth`` of the wall's surface as
    that fluid particle sees it (|q - p| <= the distance from q to its nearest boundary particle + depth). A
    particle deeper than that is behind the wall's front layers: on the dry face of a body thinner than the kernel
    support (the CIEM wedge at coefh 1.8, dp 0.14, 0.56 m thick against 2h = 0.71 m) its normal rightly points
    away from the water seen through the body, as DualSPHysics's would."""
    from scipy.spatial import cKDTree
    pb = np.asarray(pos_bound, float)
    nrm = np.asarray(normal, float)
    bd = np.asarray(bdist, float)
    code = np.zeros(len(pb), np.int32)
    fin = np.all(np.isfinite(nrm), axis=1) & np.isfinite(bd)
    code[~fin] = 1
    ln = np.linalg.norm(np.where(fin[:, None], nrm, 0.0), axis=1)
    code[(code == 0) & (np.abs(ln - 1.0) > tol_unit)] = 2
    pf = np.asarray(pos_fluid, float).reshape(-1, 3)
    if len(pf):
        d, j = cKDTree(pf).query(pb, distance_upper_bound=np.inf if radius is None else radius)
        has = np.isfinite(d)
        dirv = np.zeros_like(pb)
        dirv[has] = pf[j[has]] - pb[has]
        dot = np.einsum("ij,ij->i", dirv, np.where(fin[:, None], nrm, 0.0))
        if depth is not None and has.any():
            dq, _ = cKDTree(pb).query(pf[j[has]])             # from that fluid particle to the nearest wall
            front = np.zeros(len(pb), bool)
            front[has] = d[has] <= dq + depth
            has &= front
        code[(code == 0) & has & (dot <= 0)] = 3
    code[(code == 0) & (bd <= 0)] = 4
    return code


def validate_normals(pos_bound, normal, bdist, pos_fluid, *, vtk_path=None, radius=None, idp=None,
                     depth=None) -> None:
    """Raise :class:`UserError` naming the count (and the VTK file with the offenders, if ``vtk_path``) unless every
    normal is finite, unit, points to the fluid side and has bdist > 0."""
    code = check_normals(pos_bound, normal, bdist, pos_fluid, radius=radius, depth=depth)
    bad = np.flatnonzero(code)
    if len(bad) == 0:
        return
    counts = ", ".join(f"{int((code == c).sum())} {REASONS[c]}" for c in REASONS if (code == c).any())
    where = ""
    if vtk_path is not None:
        data = {"normal": np.asarray(normal, float)[bad], "bdist": np.asarray(bdist, float)[bad],
                "reason": code[bad]}
        if idp is not None:
            data["idp"] = np.asarray(idp)[bad].astype(np.uint32)
        write_particles_vtk(vtk_path, np.asarray(pos_bound, float)[bad], data, "sphcli mDBC normals to check")
        where = f"; they are written to {vtk_path} (point data: normal, bdist, reason 1-4)"
    p = np.asarray(pos_bound, float)[bad[0]]
    raise UserError(f"mDBC normals: {len(bad)} of {len(code)} boundary particles have bad normals ({counts}); "
                    f"the first at ({p[0]:.6g}, {p[1]:.6g}, {p[2]:.6g}){where}")
