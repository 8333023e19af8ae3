"""mDBC normals at gencase: per boundary particle a unit ``normal`` (into the fluid) and ``bdist`` (distance to the
boundary interface), stored as extra datasets of the initial particle file when the case asks for mDBC
(``Boundary = 2``). The geometry and the distance rules are :mod:`sphcli.gencase.normals`'s; this module picks, for each
boundary particle, the shape it belongs to and the interface of that shape.

Sources, in order:

* ``<casedef><normals>`` with a geometry file (DualSPHysics's ``<norgeometry><geometryfile file="..."/>``; a bare
  ``<geometryfile>`` works too; ``[CaseName]`` is replaced; relative to the case XML): as in DualSPHysics that
  geometry IS the boundary interface (drawn dp/2 on the fluid side of the outer layer), and every boundary particle
  gets the direction to it and its distance. 3D: a triangle mesh (the fluid on its outward side unless
  ``fluidside="inside"``); 2D: its y-section or its polylines, the solid below an open polyline.
* otherwise (``<normals/>`` empty or absent) automatically from the shape that owns the particle at the end of the
  mainlist (the last command that drew it):

  - ``drawbox`` with fluid inside it (a tank): the box's faces as drawn (innermost layer) are the wall; the interface
    is dp/2 inside; faces not in ``boxfill`` are open (no wall there).
  - ``drawbox`` with no fluid inside (a block in the fluid, e.g. the dam-break obstacle): the outermost layer + dp/2;
    faces that rest on other boundary (a block standing on the floor) are not walls of the block.
  - meshes (``drawfile*``): 3D nearest point on the mesh, 2D the shapely region of its section / polyline (a bed
    polyline: the solid below it); the interface is dp/2 beyond the outermost drawn layer (a filled mesh: its
    surface, the filled nodes reaching dp/2 inside it).
  - anything else (e.g. nodes painted by ``fillbox`` with a boundary mk), and particles a shape's rule leaves with
    no positive distance (a layer node beyond the end of an open polyline): :func:`sphcli.gencase.normals.particle_normals`.

:func:`validate` runs :func:`sphcli.gencase.normals.validate_normals` with the fluid-side check limited to particles that
have fluid within the kernel support (2h): a wall far from the water may point anywhere but into the solid.
"""
from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np

from sphcli.errors import NotSupportedError, UserError
from sphcli.gencase import normals as N
from sphcli.gencase.draw import FACES
from sphcli.gencase.shapes import owners


def wants_mdbc(case) -> bool:
    return int(case.parameters.get("Boundary") or 1) == 2


# ------------------------------------------------------------------------------------------------------- boxes

def _snap(v, case, dp):
    """Coordinates moved to the nearest lattice plane (drawbox snaps faces there)."""
    ref = np.asarray(case.lattice.ref, float)
    return ref + dp * np.floor((np.asarray(v, float) - ref) / dp + 0.5)


def _tank_box(pb, sh, dp, twod):
    lo = np.array(sh["lo"], float)
    hi = np.array(sh["hi"], float)
    layers = sh.get("layers") or [0.0]
    dmin = min(layers)
    lo, hi = lo - dmin * dp, hi + dmin * dp
    if not isinstance(sh["fill"], str):                 # a list of faces: the others are open
        for name, (a, side) in FACES.items():
            if name not in sh["fill"]:
                if side == 0:
                    lo[a] = -np.inf
                else:
                    hi[a] = np.inf
    return N.box_normals(pb, lo, hi, dp, fluid_inside=True, twod=twod)


def _block_box(pb, sh, dp, twod, is_wall_face):
    """Solid block: nearest exposed face of the box grown by the outermost layer, interface dp/2 beyond."""
    layers = sh.get("layers") or [0.0]
    dmax = max(layers)
    glo = np.array(sh["lo"], float) - dmax * dp - 0.5 * dp
    ghi = np.array(sh["hi"], float) + dmax * dp + 0.5 * dp
    axes = [0, 2] if twod else [0, 1, 2]
    dist = np.full((len(pb), 6), np.inf)
    sgn = np.zeros((len(pb), 6, 3))
    for a in axes:
        for side in (0, 1):
            if not is_wall_face(a, side):
                continue
            f = 2 * a + side
            dist[:, f] = (pb[:, a] - glo[a]) if side == 0 else (ghi[a] - pb[:, a])
            sgn[:, f, a] = -1.0 if side == 0 else 1.0
    dmin = dist.min(axis=1)
    tied = dist <= dmin[:, None] + 1e-9 * dp
    d = np.where(tied & np.isfinite(dist), dist, 0.0)
    vec = np.einsum("nf,nfa->na", d, sgn)
    nn, ln = N._unit(vec)
    # the middle layer of a block with an odd number of layers is as far from two opposite faces: their vectors
    # cancel and leave no direction (a rounding residue of ~1e-18 m), so the box cannot place it; the fluid-side
    # rules of compute() do
    cancelled = ln < 0.5 * np.where(np.isfinite(dmin), dmin, 0.0)
    ln = np.where(cancelled, np.nan, ln)
    return nn, ln


def _exposed_face_test(case, sh, dp, bound_keys, period=None):
    """is_wall_face(axis, side): most lattice nodes one dp beyond the block's outer layer on that face are not
    boundary (fluid or void). ``period``: per axis (low end, length) of a periodic axis, else None; there the nodes
    beyond a face are looked for across the periodic side (a plate that runs through a periodic channel meets its
    own other end: its end faces are not walls)."""
    lat = case.lattice
    layers = sh.get("layers") or [0.0]
    dmax = max(layers)
    lo = np.array(sh["lo"], float) - dmax * dp
    hi = np.array(sh["hi"], float) + dmax * dp

    def test(a, side):
        x = (lo[a] - dp) if side == 0 else (hi[a] + dp)
        if period is not None and period[a] is not None:
            p0, length = period[a]
            x = p0 + (x - p0) % length
        p = lat.plane_index(a, x)
        if p is None:
            return False                  # beyond the domain: nothing there
        ranges = [lat.index_range(b, lo[b], hi[b]) for b in range(3)]
        ranges[a] = (p, p)
        k = lat.block_keys(ranges)
        if len(k) == 0:
            return True
        return np.mean(np.isin(k, bound_keys)) < 0.5
    return test


# ------------------------------------------------------------------------------------------------------ meshes

def _mesh_offset(sh):
    """Outermost drawn layer of a surface-drawn mesh, in dp along its outward normal (None for a fill: measured
    from the particles, since a fill's outer nodes lie anywhere from on the surface to dp/2 inside it)."""
    layers = sh.get("layers")
    if sh["filled"]:
        return max(layers) if layers and max(layers) > 0 else None
    return max(layers) if layers else 0.0


def _mesh_2d_solid(geom, y2d):
    from shapely.ops import unary_union
    from sphcli.gencase.lattice import Polyline2D, lines_polyline, section_y
    parts = []
    if len(geom.faces):
        sec = section_y(geom, y2d)
        if len(sec.segs):
            parts.append(N.polyline_solid(Polyline2D(sec.segs, sec.normals, geom.path)))
    if len(geom.lines):
        parts.append(N.polyline_solid(lines_polyline(geom)))
    if not parts:
        raise UserError(f"{geom.path}: nothing of it lies in the 2D plane y = {y2d:g}: no normals from it")
    return unary_union(parts)


def _mesh_normals(pb, geom, dp, twod, y2d, offset, fluid_side="outside"):
    """Interface at ``offset + 1/2`` dp beyond the mesh surface on the fluid side; ``offset`` None: dp/2 beyond the
    outermost of the particles ``pb`` (their largest signed distance to the surface, positive on the fluid side)."""
    if twod:
        from shapely.geometry import JOIN_STYLE
        solid = _mesh_2d_solid(geom, y2d)
        if offset is None:
            import shapely
            pts = shapely.points(pb[:, [0, 2]])
            sd = shapely.distance(pts, solid.boundary) * np.where(shapely.contains(solid, pts), -1.0, 1.0)
            offset = float(np.clip(sd.max() / dp, -0.5, 0.5)) if len(sd) else 0.0
        if fluid_side == "inside":
            fl = solid.buffer(-offset * dp, join_style=JOIN_STYLE.mitre, mitre_limit=20.0) if offset else solid
            return N.polygon_normals(pb, dp, fluid=fl)
        if offset:
            solid = solid.buffer(offset * dp, join_style=JOIN_STYLE.mitre, mitre_limit=20.0)
        return N.polygon_normals(pb, dp, solid=solid)
    n, bd = N.mesh_normals(pb, geom, dp, fluid_side=fluid_side)
    if offset is None:
        offset = float(np.clip((0.5 * dp - bd).max() / dp, -0.5, 0.5)) if len(bd) else 0.0
    return n, bd + offset * dp


# -------------------------------------------------------------------------------------------------- entry points

def _from_normals_block(case, el, pb, dp, twod, y2d):
    from sphcli.gencase.mesh import GeometryError, load_geometry
    ctx = case.ctx
    geo = el.find("norgeometry")
    src = geo if geo is not None else el
    gf = src.find("geometryfile")
    for c in src:
        if isinstance(c.tag, str) and c.tag not in ("geometryfile", "distanceh", "norgeometry"):
            raise ctx.error(c, f"<normals> child <{c.tag}> is not supported (use <norgeometry><geometryfile "
                               f"file=\"...\"/></norgeometry>, or an empty <normals/> for automatic normals)",
                            NotSupportedError)
    if gf is None:
        return None
    if src.find("distanceh") is not None:
        warnings.warn(f"{case.path}: <normals><distanceh> has no effect: every boundary particle gets a normal",
                      stacklevel=3)
    fname = (gf.get("file") or "").replace("[CaseName]", case.name).strip()
    if not fname:
        raise ctx.error(gf, "missing attribute 'file'")
    try:
        geom = load_geometry(fname, base_dir=Path(case.path).parent)
    except GeometryError as exc:
        raise ctx.error(gf, exc.message) from None
    side = (gf.get("fluidside") or "outside").strip().lower()
    if side not in ("outside", "inside"):
        raise ctx.error(gf, "fluidside must be 'outside' or 'inside'")
    # DualSPHysics's normals geometry is the interface itself: offset -1/2 dp from our "dp/2 beyond" rule
    return _mesh_normals(pb, geom, dp, twod, y2d, -0.5, fluid_side=side)


def compute(case, pos, keys, is_bound, constants) -> tuple[np.ndarray, np.ndarray, dict]:
    """(normal (n, 3), bdist (n,), how: {source: count}) for all particles (zeros for the fluid)."""
    dp = float(constants["dp"])
    twod = bool(case.data2d)
    y2d = float(case.definition.data2dposy)
    n = len(pos)
    normal = np.zeros((n, 3))
    bdist = np.zeros(n)
    ib = np.flatnonzero(is_bound)
    pb = pos[ib]
    pf = pos[~is_bound]
    how = {}
    el = case.normals
    if el is not None:
        got = _from_normals_block(case, el, pb, dp, twod, y2d)
        if got is not None:
            normal[ib], bdist[ib] = got
            how["<normals> geometry"] = len(ib)
            return normal, bdist, how
    _tree = []

    def fluid_tree():
        if not _tree:
            from scipy.spatial import cKDTree
            _tree.append(cKDTree(pf))
        return _tree[0]

    own = owners(case, keys[ib])
    bound_keys = keys[ib]
    axes = [0, 2] if twod else [0, 1, 2]
    # periodic axes: (low end, period) as the run takes them (the particles' extent plus dp, DualSPHysics's rule)
    from sphcli.casedef.parameters import periodic_axes
    per = periodic_axes(case.parameters)
    period = [(float(pos[:, a].min()) - 0.5 * dp, float(np.ptp(pos[:, a])) + dp) if per[a] and n else None
              for a in range(3)] if any(per) else None
    # the fluid as the boundary sees it: on a periodic axis, with the images (one period away) of the fluid within
    # 4 dp of either side, so that a wall particle at a periodic side finds the water across it
    pf_real = pf
    if period is not None:
        extra = [pf]
        for a, pa in enumerate(period):
            if pa is None:
                continue
            p0, length = pa
            for near_side, shift in ((pf[:, a] < p0 + 4 * dp, length), (pf[:, a] >= p0 + length - 4 * dp, -length)):
                img = pf[near_side].copy()
                img[:, a] += shift
                extra.append(img)
        pf = np.concatenate(extra)
    left = np.zeros(len(ib), bool)
    for o in np.unique(own):
        sel = own == o
        sh = case.draw_shapes[o]["shape"] if o >= 0 else None
        p = pb[sel]
        if sh is not None and sh["kind"] == "box":
            sh = dict(sh, lo=_snap(sh["lo"], case, dp), hi=_snap(sh["hi"], case, dp))
            lo, hi = sh["lo"], sh["hi"]
            inside = np.ones(len(pf_real), bool)
            for a in axes:
                inside &= (pf_real[:, a] > lo[a]) & (pf_real[:, a] < hi[a])
            if inside.any():
                nn, dd = _tank_box(p, sh, dp, twod)
                tag = "box (tank)"
            else:
                nn, dd = _block_box(p, sh, dp, twod, _exposed_face_test(case, sh, dp, bound_keys, period))
                tag = "box (block)"
        elif sh is not None and sh["kind"] == "mesh":
            nn, dd = _mesh_normals(p, sh["geom"], dp, twod, y2d, _mesh_offset(sh))
            tag = f"mesh {Path(str(sh.get('file'))).name}"
        else:
            left[sel] = True
            continue
        # a particle the shape's rule cannot place (outside the shape's solid side, e.g. a layer node beyond the
        # end of an open polyline) falls back to the particle rule below
        bad = ~(np.isfinite(dd) & (dd > 0) & np.all(np.isfinite(nn), axis=1))
        # ... and so does one whose shape normal points away from the fluid it sees: a face of the shape that is
        # covered by other boundary (a paddle's foot on the bed) is not the interface the fluid meets
        if len(pf):
            dist, near = fluid_tree().query(p)
            facing = np.einsum("ij,ij->i", np.nan_to_num(nn), pf[near] - p)
            bad |= (dist < 2.0 * float(constants["h"])) & (facing <= 0.0)
        idx = np.flatnonzero(sel)
        left[idx[bad]] = True
        good = idx[~bad]
        normal[ib[good]] = nn[~bad]
        bdist[ib[good]] = dd[~bad]
        how[tag] = how.get(tag, 0) + int(len(good))
    if left.any():
        nn, dd = N.particle_normals(pb[left], pf, dp)
        normal[ib[left]] = nn
        bdist[ib[left]] = dd
        how["from particles"] = int(left.sum())
        _propagate_from_placed(pb, pf, normal, bdist, ib, left, dp, how)
    # a layer-0 node of a sloping bed can sit up to dp/2 above the drawn surface, on the fluid side of the interface
    # estimate (bdist <= 0): keep its normal and put its ghost node dp/2 away along it (bdist = dp/4)
    nb_, bb_ = normal[ib], bdist[ib]
    above = np.all(np.isfinite(nb_), axis=1) & np.isfinite(bb_) & (bb_ <= 0)
    if above.any():
        bdist[ib[above]] = 0.25 * dp
        how["on the fluid side of the interface, bdist dp/4"] = int(above.sum())
    # a dry particle (no fluid within 2h, e.g. the bed behind a paddle) that no rule could place takes the
    # normal of its nearest placed neighbour: its ghost sees no fluid, so only a usable vector is needed.
    # Wet particles that could not be placed are left for validate() to report.
    nb_, bb_ = normal[ib], bdist[ib]
    unplaced = ~_placed(nb_, bb_)
    if unplaced.any() and (~unplaced).any():
        h2 = 2.0 * float(constants["h"])
        dry = unplaced.copy()
        if len(pf):
            dist, _ = fluid_tree().query(pb[unplaced])
            dry[unplaced] = dist >= h2
        if dry.any():
            from scipy.spatial import cKDTree
            placed = np.flatnonzero(~unplaced)
            _, near = cKDTree(pb[placed]).query(pb[dry])
            normal[ib[dry]] = nb_[placed[near]]
            bdist[ib[dry]] = bb_[placed[near]]
            how["dry, from the nearest placed particle"] = int(dry.sum())
    return normal, bdist, how


def _placed(normal, bdist):
    """A usable normal: finite, with a finite positive distance (the rules give a NaN distance to what they cannot
    place, and the propagation takes only sources that face the water, so a zero vector is never a source)."""
    return np.all(np.isfinite(normal), axis=1) & np.isfinite(bdist) & (bdist > 0)


def _propagate_from_placed(pb, pf, normal, bdist, ib, left, dp, how, passes=10):
    """Particles the particle rule left without a normal take it from the placed boundary particles within 1.5 dp
    whose normal faces the water this particle sees (its nearest fluid particle): their mean normal, and their
    distance plus the offset along it, layer by layer. The case: an interior node of a filled paddle whose nearest
    face is the dry back face, with the water within 2h through its front face (the CIEM wedge at dp 0.14, node
    (-0.28, 0.28)); the particle rule alone sees only the particles it was given."""
    from scipy.spatial import cKDTree
    nb_, bb_ = normal[ib], bdist[ib]
    todo = left & ~_placed(nb_, bb_)
    if not todo.any() or not len(pf):
        return
    _, near = cKDTree(pf).query(pb)
    water = pf[near] - pb                 # towards the nearest fluid particle
    fixed = 0
    for _ in range(passes):
        ok = _placed(nb_, bb_)
        if not todo.any() or not ok.any():
            break
        src = np.flatnonzero(ok)
        tree = cKDTree(pb[src])
        newly = []
        for i, lst in zip(np.flatnonzero(todo), tree.query_ball_point(pb[todo], 1.5 * dp)):
            if not lst:
                continue
            w = src[lst]
            w = w[nb_[w] @ water[i] > 0]
            if not len(w):
                continue
            m = nb_[w].mean(axis=0)
            ln = np.linalg.norm(m)
            if ln == 0:
                continue
            m /= ln
            newly.append((i, m, float(np.mean(bb_[w] + (pb[w] - pb[i]) @ m))))
        if not newly:
            break
        for i, m, d in newly:
            nb_[i], bb_[i] = m, d
            todo[i] = False
        fixed += len(newly)
    if fixed:
        normal[ib], bdist[ib] = nb_, bb_
        how["from the placed neighbours"] = fixed


def validate(pos, normal, bdist, is_bound, idp, h, vtk_path) -> None:
    """UserError (and a VTK of the offenders at ``vtk_path``) unless every boundary normal is usable. The fluid-side
    check covers the particles within h of the wall's surface as the water within 2h sees it (see
    :func:`sphcli.gencase.normals.check_normals`)."""
    ib = np.flatnonzero(is_bound)
    N.validate_normals(pos[ib], normal[ib], bdist[ib], pos[~is_bound], vtk_path=vtk_path, radius=2.0 * h,
                       idp=idp[ib], depth=h)
