"""GenCase's solid primitives in the mainlist: ``drawprism``, ``drawbeach``, ``drawsphere``, ``drawcylinder``,
``drawpoint(s)``, and ``fillvoidpoint``.

::

    <drawprism mask="1 | 2 | 6">         <!-- 2n points: the first polygon, then the second (point i joins point n+i) -->
        <point x="19" y="-1" z="1"/> ... <point x="19" y="1" z="1"/> ...
    </drawprism>
    <drawsphere radius="0.1"><point x="0" y="0" z="0"/></drawsphere>              <!-- the centre -->
    <drawcylinder radius="1" mask="0"><point .../><point .../></drawcylinder>      <!-- the axis' two ends -->
    <drawpoint x="0" y="0" z="1.2"/>
    <drawpoints><point x="0" y="0" z="1"/><point .../></drawpoints>

Every point goes through the current ``move``/``rotate`` (:class:`sphcli.gencase.draw.DrawState`).

**drawprism mask**: the faces *not* drawn, a ``|`` list of face numbers: 1 the first polygon, 2 the second, and
3 + i the side from point i to point i + 1 (0-based, the last side closing the polygon); 0 or no mask: none hidden.
This reading is ours (GenCase's guide gives no numbering); it is the one that makes every tutorial case draw what it
needs: a beach ``mask="1 | 2 | 6 | 7"`` over 4 points keeps the slope and the floor and hides the closing diagonal
and the two y ends (a 2D or periodic flume has no side walls), ``"1 | 2 | 3 | 6"`` hides the paddle's side and
the lid. A prism with hidden faces is open: only its drawn faces are drawn (as surfaces), whatever the draw mode.

**Draw modes** (``setdrawmode``) for a closed shape: ``full`` the nodes inside or on it (as a solid ``drawbox``:
within 1e-6 dp of the surface) plus GenCase's face band (:data:`sphcli.gencase.lattice.FACE_BAND`: spheres and
cylinders |s| <= 0.6 dp of their exact signed distance s, prisms the band of their faces), ``face`` the band alone,
``solid`` the nodes inside the band (GenCase's solid is the interior without the faces). ``wire`` is refused by name. Spheres and
cylinders use their exact signed distance; prisms the triangle mesh (:func:`sphcli.gencase.lattice.geometry_nodes`).
``drawcylinder mask`` other than 0 (hiding its covers) is refused by name.

``drawpoint`` paints the node nearest the point (ties round up, GenCase's index floor(x/dp + 1/2)); a point outside
[pointmin, pointmax] draws nothing and says so in a warning.

Each paint carries its shape as a triangle mesh (``{"kind": "mesh", "geom": ...}``): shapeout writes it and the mDBC
normals (:mod:`sphcli.gencase.case_normals`) use it like a mesh file's.
"""
from __future__ import annotations

import numpy as np

from sphcli.casedef.xmlutil import children
from sphcli.errors import NotSupportedError
from sphcli.gencase.draw import DrawState, _check_budget, _nodes_in, flood_fill, register
from sphcli.gencase.lattice import FACE_BAND, geometry_nodes, prism_geometry
from sphcli.gencase.mesh import Geometry, GeometryError, _clean
from sphcli.gencase.nodes import EPS

FACE_FIRST, FACE_SECOND, FACE_SIDE0 = 1, 2, 3


def _points(elem, state: DrawState, n_min: int) -> np.ndarray:
    ctx = state.ctx
    ctx.check_children(elem, {"point"})
    pts = [ctx.point(p) for p in children(elem, "point")]
    if len(pts) < n_min:
        raise ctx.error(elem, f"<{elem.tag}> needs at least {n_min} <point> children, got {len(pts)}")
    return state.apply(np.array(pts, dtype=float))


def _no_wire(elem, state: DrawState) -> None:
    if state.drawmode == "wire":
        raise state.ctx.error(elem, f"setdrawmode wire is not supported yet for <{elem.tag}>", NotSupportedError)


def _candidates(lat, lo, hi, elem, state: DrawState) -> np.ndarray:
    """(n, 3) node indices of the lattice box covering [lo, hi] (clipped to the domain)."""
    ranges = [lat.index_range(a, lo[a], hi[a]) for a in range(3)]
    _check_budget(elem, state, _nodes_in(ranges))
    if any(b < a for a, b in ranges):
        return np.zeros((0, 3), np.int64)
    axes = [np.arange(a, b + 1, dtype=np.int64) for a, b in ranges]
    g = np.meshgrid(*axes, indexing="ij")
    return np.column_stack([x.ravel() for x in g])


def _by_mode(sd: np.ndarray, mode: str) -> np.ndarray:
    """Which nodes a closed shape draws from their signed distance to its surface (in dp, negative inside): GenCase's
    face band (:data:`sphcli.gencase.lattice.FACE_BAND`) is the surface, full adds the inside, solid is the inside
    without the band (GenCase 5.0 draws 04_ExternalForces' sphere, r = 5 dp, as 739 nodes: r + 0.6 dp)."""
    if mode == "face":
        return np.abs(sd) <= FACE_BAND + EPS
    if mode == "solid":
        return sd < -FACE_BAND - EPS
    return sd <= FACE_BAND + EPS                       # full


def _paint_sdf(elem, state: DrawState, lo, hi, signed_distance, geom: Geometry) -> None:
    lat = state.lattice
    _no_wire(elem, state)
    ijk = _candidates(lat, np.asarray(lo) - lat.dp, np.asarray(hi) + lat.dp, elem, state)
    pos = lat.node_positions(ijk)
    keep = _by_mode(signed_distance(pos) / lat.dp, state.drawmode)
    state.paint(elem, lat.ijk_keys(ijk[keep]),
                shape={"kind": "mesh", "geom": geom, "filled": state.drawmode != "face", "layers": None,
                       "file": f"{elem.tag} (line {elem.sourceline})"})


def _positive(elem, state: DrawState, attr: str) -> float:
    v = state.ctx.float_attr(elem, attr, required=True)
    if not v > 0:
        raise state.ctx.error(elem, f"{attr}=\"{elem.get(attr)}\" must be positive")
    return v


@register("drawsphere")
def drawsphere(elem, state: DrawState):
    r = _positive(elem, state, "radius")
    c = _points(elem, state, 1)
    if len(c) != 1:
        raise state.ctx.error(elem, f"<drawsphere> takes one <point> (the centre), got {len(c)}")
    c = c[0]
    import trimesh
    mesh = trimesh.creation.icosphere(subdivisions=3, radius=r)
    geom = Geometry(np.asarray(mesh.vertices) + c, np.asarray(mesh.faces))
    _paint_sdf(elem, state, c - r, c + r, lambda p: np.linalg.norm(p - c, axis=1) - r, geom)


@register("drawcylinder")
def drawcylinder(elem, state: DrawState):
    ctx = state.ctx
    r = _positive(elem, state, "radius")
    mask = (elem.get("mask") or "0").strip()
    if mask not in ("", "0"):
        raise ctx.error(elem, f"drawcylinder mask=\"{mask}\" (covers or tube hidden) is not supported yet: only "
                              f"mask=\"0\"", NotSupportedError)
    pts = _points(elem, state, 2)
    if len(pts) != 2:
        raise ctx.error(elem, f"<drawcylinder> takes two <point> (the ends of its axis), got {len(pts)}")
    p1, p2 = pts
    axis = p2 - p1
    length = float(np.linalg.norm(axis))
    if not length > 0:
        raise ctx.error(elem, "the two <point> of <drawcylinder> coincide: its axis has no length")
    u = axis / length

    def sd(p):
        d = p - p1
        t = d @ u
        radial = np.linalg.norm(d - np.outer(t, u), axis=1)
        dr, dz = radial - r, np.maximum(-t, t - length)
        return np.minimum(np.maximum(dr, dz), 0.0) + np.hypot(np.maximum(dr, 0.0), np.maximum(dz, 0.0))

    import trimesh
    mesh = trimesh.creation.cylinder(radius=r, segment=np.array([p1, p2]), sections=64)
    geom = Geometry(np.asarray(mesh.vertices), np.asarray(mesh.faces))
    lo, hi = np.minimum(p1, p2) - r, np.maximum(p1, p2) + r
    _paint_sdf(elem, state, lo, hi, sd, geom)


def _mask(elem, state: DrawState, nsides: int) -> set:
    text = (elem.get("mask") or "0").strip()
    out = set()
    for t in text.split("|"):
        t = t.strip()
        if not t:
            continue
        try:
            v = int(t)
        except ValueError:
            raise state.ctx.error(elem, f"mask=\"{text}\": {t!r} is not a face number") from None
        if v < 0:
            raise state.ctx.error(elem, f"mask=\"{text}\": face {v} is not a face number (1, 2: the polygons; "
                                        f"3..{FACE_SIDE0 + nsides - 1}: the sides)")
        if v:                    # a number beyond the faces hides nothing (the tutorial beaches give 7 over 4 sides)
            out.add(v)
    return out


@register("drawprism")
def drawprism(elem, state: DrawState):
    _draw_prism_points(elem, state, _points(elem, state, 6))


def _draw_prism_points(elem, state: DrawState, pts: np.ndarray) -> None:
    """A prism from 2n points (the first polygon, then the second), with the element's ``mask``."""
    ctx, lat = state.ctx, state.lattice
    if len(pts) % 2:
        raise ctx.error(elem, f"<drawprism> needs an even number of <point> (two polygons of the same size), got "
                              f"{len(pts)}")
    n = len(pts) // 2
    hidden = _mask(elem, state, n)
    _no_wire(elem, state)
    try:
        g = prism_geometry(pts[:n], pts[n:], path=f"drawprism (line {elem.sourceline})")
    except GeometryError as exc:
        raise ctx.error(elem, exc.message) from None
    # face number of each triangle, in prism_geometry's order: first polygon, second polygon, then 2 per side
    ids = np.array([FACE_FIRST] * (n - 2) + [FACE_SECOND] * (n - 2)
                   + [FACE_SIDE0 + i for i in range(n) for _ in (0, 1)])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    shape = {"kind": "mesh", "filled": False, "layers": None, "file": g.path}
    if hidden:
        keep = ~np.isin(ids, sorted(hidden))
        geom = _clean(Geometry(g.vertices, g.faces[keep], path=g.path))
        if len(geom.faces) == 0:
            raise ctx.error(elem, f"mask=\"{elem.get('mask')}\" hides every face of the prism: nothing to draw")
        _check_budget(elem, state, _nodes_in([lat.index_range(a, lo[a] - lat.dp, hi[a] + lat.dp)
                                              for a in range(3)]))
        ijk = geometry_nodes(geom, lat, fill=False).ijk
        state.paint(elem, lat.ijk_keys(ijk), shape=dict(shape, geom=geom))
        return
    geom = _clean(g)
    _check_budget(elem, state, _nodes_in([lat.index_range(a, lo[a] - lat.dp, hi[a] + lat.dp) for a in range(3)]))
    try:
        if state.drawmode == "face":
            ijk = geometry_nodes(geom, lat, fill=False).ijk
        else:
            ijk = geometry_nodes(geom, lat, fill=True, element=elem.tag, line=elem.sourceline).ijk
            if state.drawmode == "full":      # GenCase: the inside and the faces' band
                ijk = np.unique(np.concatenate([ijk, geometry_nodes(geom, lat, fill=False).ijk]), axis=0)
            if state.drawmode == "solid":
                bk = lat.ijk_keys(geometry_nodes(geom, lat, fill=False).ijk)
                ijk = ijk[~np.isin(lat.ijk_keys(ijk), bk)]
    except GeometryError as exc:
        raise ctx.error(elem, exc.message) from None
    state.paint(elem, lat.ijk_keys(ijk), shape=dict(shape, geom=geom, filled=state.drawmode != "face"))


@register("drawbeach")
def drawbeach(elem, state: DrawState):
    """A beach or channel section: the polygon of the <point>s (in x-z, at y = their y) swept across the flume to
    its mirror at -y, drawn as the prism between the two (so ``mask`` numbers its faces as drawprism's: 1 and 2
    the polygons at +y and -y, 3 + i the side from point i to i + 1). Our reading (GenCase documents no more than
    the name): it gives GenCase 5.0's counts on every mk of 02_Periodicity, whose 2D outlines at y = 0 hide the
    polygons (``mask="1|2"``) and are filled by ``fillvoidpoint``."""
    ctx = state.ctx
    ctx.check_children(elem, {"point"})
    raw = np.array([ctx.point(p) for p in children(elem, "point")], dtype=float)
    if len(raw) < 3:
        raise ctx.error(elem, f"<drawbeach> needs at least 3 <point> children (its polygon), got {len(raw)}")
    if np.ptp(raw[:, 1]) > 0:
        raise ctx.error(elem, "the <point>s of <drawbeach> must share one y (the half width the polygon is swept "
                              f"across), got y from {raw[:, 1].min():g} to {raw[:, 1].max():g}")
    if raw[0, 1] == 0:
        raise ctx.error(elem, "<drawbeach> points at y = 0 give a beach of no width: set y to its half width")
    mirror = raw * np.array([1.0, -1.0, 1.0])
    pts = np.vstack([raw, mirror])
    _draw_prism_points(elem, state, state.apply(pts))


@register("fillvoidpoint")
def fillvoidpoint(elem, state: DrawState):
    """The void region around a point, over the whole domain, with the current mk: ``fillbox`` without a box
    (the region is face-connected and bounded by every node drawn so far)."""
    state.ctx.check_children(elem, set())
    if state.skips_fluid:           # a fluid fill on the bcc boundary lattice: nothing to draw
        return
    seed = np.asarray(state.ctx.point(elem), float)
    if state.transformed:
        seed = seed + state.translation_only(elem)
    lat = state.lattice
    ranges = [(int(lat.lo[a]), int(lat.hi[a])) for a in range(3)]
    flood_fill(elem, state, seed, ranges, "fillvoidpoint")


def _paint_points(elem, state: DrawState, pts: np.ndarray) -> None:
    lat = state.lattice
    ijk = [lat.node_index(p) for p in pts]
    inside = [q for q in ijk if lat.in_domain(q)]
    out = len(ijk) - len(inside)
    if out:
        state.warnings.append(f"warning: {state.ctx.file}:{elem.sourceline} <{elem.tag}>: {out} of {len(ijk)} "
                              f"points lie outside [pointmin, pointmax]: not drawn")
    keys = lat.ijk_keys(np.array(inside, np.int64).reshape(-1, 3)) if inside else np.empty(0, np.int64)
    state.paint(elem, np.unique(keys), shape=None)


@register("drawpoint")
def drawpoint(elem, state: DrawState):
    state.ctx.check_children(elem, set())
    _paint_points(elem, state, state.apply(np.array([state.ctx.point(elem)])))


@register("drawpoints")
def drawpoints(elem, state: DrawState):
    _paint_points(elem, state, _points(elem, state, 1))
