"""``<geometry><commands><mainlist>``: a registry of draw-command handlers, run in document order.

Implemented here (DualSPHysics element -> handler):

* ``setmkbound mk`` / ``setmkfluid mk`` / ``setmkvoid``: the mk painted by later commands (mk numbers follow
  ``<mkconfig>``, :class:`sphcli.casedef.mk.MkConfig`: bound mk = mkbound + fluidcount + 1, fluid mk = mkfluid + 1;
  void erases nodes).
* ``setdrawmode mode="full|solid|face|wire"``: ``full`` draws a solid with its faces, ``face`` only the faces,
  ``solid`` only the nodes strictly inside (GenCase 5.0, measured: a 5 x 5 node box gives 25, 16 and 9);
  ``setshapemode`` (``actual``/``real``, ``dp``, ``bound``: what ``shapeout`` writes).
* ``shapeout file="NAME" reset="false"``: writes the shapes drawn since the start (or the last ``reset="true"``)
  as ``<Case>_NAME_Actual.vtk`` (:mod:`sphcli.gencase.shapeout`); the ``dp`` shape mode's ``_Dp.vtk`` files are not
  written (a warning says so).
* ``move x y z``, ``rotate ang x y z`` (degrees about the axis (x, y, z) through the origin), ``matrixreset``: the
  current transformation, applied to every later draw command (GenCase's matrix: a later ``move``/``rotate`` acts
  on the object before the earlier ones). Boxes and fills take translations only; shapes and mesh files take any.
* ``drawprism``, ``drawsphere``, ``drawcylinder``, ``drawpoint``, ``drawpoints``: :mod:`sphcli.gencase.draw_prims`.
* ``drawbathymetry`` (a bed from x y z soundings), ``redrawnear``, ``redraw``: :mod:`sphcli.gencase.draw_bathymetry`.
* ``drawbox``: ``<boxfill>`` ``solid`` | ``all`` | a ``|`` list of faces (bottom top left right front back:
  z-min z-max x-min x-max y-min y-max); ``<point/>`` and ``<size/>`` or ``<endpoint/>``; ``<layers vdp="0,1,2"/>``.
* ``fillbox x y z`` (the seed) with ``<modefill>void</modefill>``, ``<point/>`` and ``<size/>``/``<endpoint/>``;
  ``fillvoidpoint x y z``: the same flood fill over the whole domain (:mod:`sphcli.gencase.draw_prims`).

Lattice rule (DualSPHysics's): each command sets the lattice nodes it covers to the current mk; a later command
replaces what an earlier one put at the same node. Faces that do not lie on a lattice plane snap to the nearest one.

Our choices where DualSPHysics's behaviour is not spelled out (documented so a user can check them):

* ``<layers vdp="d0,d1,...">``: each value draws the selected faces again on the box grown by d*dp on every side
  (positive = outward, away from the box's inside; negative = inward). This is how DualSPHysics's mDBC examples use
  it: ``vdp="0,1,2"`` makes a 3-particle-thick tank whose inner faces stay where the box was drawn, and the normals
  geometry at ``vdp="-0.5"`` sits half a dp inside, on the fluid side. With ``boxfill`` solid, each layer draws the
  solid grown box (so the union is the box grown by the largest d).
* draw modes for boxes: ``full`` and ``solid`` draw what ``boxfill`` selects; ``face`` draws a solid box as its six
  faces; ``wire`` draws only the edges of the selected faces.
* fillbox: a flood fill (face-connected: 6 neighbours in 3D, 4 in 2D) of void nodes from the node nearest the seed,
  inside the fillbox's box; nodes drawn by earlier commands are walls. It paints with the current mk (normally the
  last ``setmkfluid``). A seed outside the box or on a drawn node is an error. Only ``modefill`` void is supported.
* a draw command before any ``setmkbound``/``setmkfluid``/``setmkvoid`` is an error (no silent default mk).
* a box reaching beyond [pointmin, pointmax] is clipped there, as DualSPHysics does, with a ``warning:`` line naming
  the box and the limit (``DrawState.warnings``).
* before a box, a fill or a mesh allocates its nodes, their number (with what is already drawn) is checked against the
  machine's memory (:func:`sphcli.gencase.nodes.check_node_budget`): a dp far too small is one error line with the
  estimate, not an out-of-memory crash.

Adding a command (e.g. ``drawfilestl``) from another module::

    # sphcli/gencase/draw_mesh.py
    from sphcli.gencase.draw import register

    @register("drawfilestl")
    def drawfilestl(elem, state):            # state: DrawState
        keys = ...                           # int64 node keys, from state.lattice (keys(), block_keys(), ...)
        state.paint(elem, keys)              # paints with the current mk, last writer wins

and list the module in ``PLUGIN_MODULES`` below (imported at the end of this one). Registering a name removes it from
``NOT_SUPPORTED``. Raise ``state.ctx.error(elem, "...")`` for a user mistake so the message carries file and line.
"""
from __future__ import annotations

import importlib
import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from sphcli.errors import NotSupportedError, UserError
from sphcli.casedef.geometry import Canvas
from sphcli.casedef.mk import MkConfig
from sphcli.casedef.xmlutil import Ctx, children, nearest
from sphcli.gencase.mesh import GeometryError
from sphcli.gencase.nodes import Lattice, check_node_budget

Handler = Callable[[object, "DrawState"], None]
HANDLERS: dict[str, Handler] = {}

# DualSPHysics mainlist commands that exist but are not implemented yet: named, never silently skipped (a handler's
# @register takes its name off this set).
NOT_SUPPORTED = {
    "drawline", "drawlines", "drawtriangle", "drawtriangles", "drawpyramid",
    "drawellipsoid", "drawcone", "drawextrude", "drawpolygon",
    "drawfilecsv", "drawfilexyz",
    "fillpoint", "fillfigure", "fillcylinder", "fillsphere",
    "rotateline", "scale", "matrixpush", "matrixpop",
    "setactive", "setnormalinvert", "setnormaltrace", "setfrdrawmode", "resetdraw", "runlist",
    "setdrawnear", "setmknextbound", "list",
    "matrixstore", "matrixrestore",
}
PLUGIN_MODULES: list[str] = ["sphcli.gencase.draw_mesh",    # drawfilestl / drawfileply / drawfilevtk
                              "sphcli.gencase.draw_prims",   # drawprism / drawsphere / drawcylinder / drawpoint(s)
                              "sphcli.gencase.draw_bathymetry"]   # drawbathymetry / redrawnear / redraw

# box faces by their boxfill name: (axis, side), side 0 the low end of the axis, 1 the high end
FACES = {"bottom": (2, 0), "top": (2, 1), "left": (0, 0), "right": (0, 1), "front": (1, 0), "back": (1, 1)}
DRAWMODES = ("full", "solid", "face", "wire")


def register(name: str):
    def deco(fn: Handler) -> Handler:
        HANDLERS[name] = fn
        NOT_SUPPORTED.discard(name)
        return fn
    return deco


class Paints(list):
    """The paints of the mainlist (one dict each: line, tag, mk, keys, shape), in order; ``shapeouts`` holds the
    ``<shapeout>`` requests, each (element line, file name, the shapes to write, the shape modes), which
    :func:`sphcli.gencase.build.gencase` writes with the other files (they travel with ``CaseDef.draw_shapes``);
    ``files`` other VTK files a command asked for ({name after ``<Case>_``: bytes}, e.g. drawbathymetry's
    ``savegrid``)."""

    def __init__(self, *args):
        super().__init__(*args)
        self.shapeouts: list = []
        self.files: dict = {}


@dataclass
class DrawState:
    ctx: Ctx
    lattice: Lattice
    mkconfig: MkConfig
    canvas: Canvas = None
    mk: int | None = None                 # current mk (0 = void); None until a setmk* command
    drawmode: str = "full"
    shapemode: str = ""
    log: list = field(default_factory=list)   # (line, command, nodes painted)
    warnings: list = field(default_factory=list)  # 'warning: ...' lines for sph gencase to print
    shapes: list = None                   # Paints: one dict per paint (line, tag, mk, keys, shape), + shapeouts
    matrix: np.ndarray = None             # 4 x 4 affine transformation of later draw commands (move, rotate)
    shapeout_from: int = 0                # first paint the next <shapeout> writes (after a reset="true")
    bound_only: bool = False              # the second lattice of a bcc boundary: fluid paints and fills are skipped

    def __post_init__(self):
        if self.canvas is None:
            self.canvas = Canvas(self.lattice)
        if self.shapes is None:
            self.shapes = Paints()
        if self.matrix is None:
            self.matrix = np.eye(4)
        # reading the file leniently (TinyXML-only defects) is said once, with the case's other warnings
        self.warnings = list(getattr(self.ctx, "warnings", [])) + self.warnings

    @property
    def skips_fluid(self) -> bool:
        """The bcc boundary lattice draws no fluid (GenCase's ``<lattice bound="2" fluid="1">``)."""
        return self.bound_only and self.mk is not None and bool(self.mkconfig.is_fluid(self.mk))

    @property
    def transformed(self) -> bool:
        return not np.array_equal(self.matrix, np.eye(4))

    def apply(self, pts) -> np.ndarray:
        """Points (n, 3) through the current transformation (``move`` / ``rotate``)."""
        p = np.asarray(pts, dtype=float).reshape(-1, 3)
        if not self.transformed:
            return p
        return p @ self.matrix[:3, :3].T + self.matrix[:3, 3]

    def translation_only(self, elem) -> np.ndarray:
        """The current translation; a rotation is refused by name for commands that draw on lattice planes."""
        if not np.array_equal(self.matrix[:3, :3], np.eye(3)):
            raise self.ctx.error(elem, f"<{elem.tag}> after a <rotate> is not supported yet (boxes are drawn on "
                                       f"lattice planes): draw it before the <rotate> or after <matrixreset/>",
                                 NotSupportedError)
        return self.matrix[:3, 3].copy()

    def paint(self, elem, keys: np.ndarray, shape: dict | None = None) -> int:
        """Paint ``keys`` with the current mk. ``shape`` (optional) describes the drawn geometry, e.g.
        ``{"kind": "box", "lo", "hi", "fill", "layers"}`` or ``{"kind": "mesh", "geom", "filled", "layers"}``;
        gencase uses it to compute mDBC normals of the nodes this command owns at the end."""
        if self.mk is None:
            raise self.ctx.error(elem, f"<{elem.tag}> before any <setmkbound>, <setmkfluid> or <setmkvoid>: "
                                       f"no mk to draw with")
        if self.skips_fluid:
            return 0
        n = self.canvas.paint(keys, self.mk)
        self.log.append((elem.sourceline, elem.tag, n))
        self.shapes.append({"line": elem.sourceline, "tag": elem.tag, "mk": self.mk,
                            "keys": np.asarray(keys, np.int64), "shape": shape})
        return n


def run_mainlist(mainlist, state: DrawState | None, *, collect=None, names_only: bool = False,
                 ctx: Ctx | None = None) -> None:
    """Run the commands in document order. With ``collect`` (``sph gencase --check``), a command's error is handed
    to it and the next commands still run; ``names_only`` (no lattice to draw on: the definition is wrong) only
    checks that every command is one we run."""
    ctx = state.ctx if state is not None else ctx
    known = set(HANDLERS) | NOT_SUPPORTED
    for elem in children(mainlist):
        try:
            fn = HANDLERS.get(elem.tag)
            if fn is None:
                if elem.tag in NOT_SUPPORTED:
                    raise ctx.error(elem, f"{elem.tag} is not supported yet", NotSupportedError)
                raise ctx.error(elem, f"unknown element <{elem.tag}> in <mainlist>{nearest(elem.tag, known)}")
            if not names_only:
                fn(elem, state)
        except UserError as exc:
            if collect is None:
                raise
            collect(exc)


# ---------------------------------------------------------------------------------------------------------------
# state commands

def _set_mk(elem, state: DrawState, count_name: str, to_mk) -> None:
    """The current mk from ``mk`` (an mkbound or mkfluid number, 0 .. ``<mkconfig count_name>`` - 1)."""
    m = state.ctx.int_attr(elem, "mk", required=True)
    count = getattr(state.mkconfig, count_name)
    if not 0 <= m < count:
        raise state.ctx.error(elem, f"mk={m} is outside 0..{count - 1} (<mkconfig {count_name}={count}>)")
    state.mk = to_mk(m)


@register("setmkbound")
def _setmkbound(elem, state: DrawState):
    _set_mk(elem, state, "boundcount", state.mkconfig.bound_mk)


@register("setmkfluid")
def _setmkfluid(elem, state: DrawState):
    _set_mk(elem, state, "fluidcount", state.mkconfig.fluid_mk)


@register("setmkvoid")
def _setmkvoid(elem, state: DrawState):
    state.mk = 0


@register("setdrawmode")
def _setdrawmode(elem, state: DrawState):
    mode = (elem.get("mode") or "").strip().lower()
    if mode not in DRAWMODES:
        raise state.ctx.error(elem, f"mode=\"{elem.get('mode')}\" is not one of {', '.join(DRAWMODES)}")
    state.drawmode = mode


SHAPEMODES = {"actual": "actual", "real": "actual", "dp": "dp", "bound": "bound"}


@register("setshapemode")
def _setshapemode(elem, state: DrawState):
    """What ``shapeout`` writes: a ``|`` list of actual (or real), dp, bound."""
    text = (elem.text or elem.get("mode") or "").strip()
    modes = [t.strip().lower() for t in text.split("|") if t.strip()]
    for m in modes:
        if m not in SHAPEMODES:
            raise state.ctx.error(elem, f"shape mode {m!r} is not one of {', '.join(SHAPEMODES)}"
                                        f"{nearest(m, SHAPEMODES)}")
    state.shapemode = "|".join(dict.fromkeys(SHAPEMODES[m] for m in modes))


@register("shapeout")
def _shapeout(elem, state: DrawState):
    """Queue the shapes drawn so far (since the last ``reset="true"``) for ``<Case>_FILE_Actual.vtk``."""
    state.ctx.check_children(elem, set())
    name = (elem.get("file") or "").strip()
    if any(c in name for c in "/\\:"):
        raise state.ctx.error(elem, f"file=\"{name}\" must be a plain name (the file is written as "
                                    f"<Case>_{{file}}_Actual.vtk in the output folder)")
    reset = state.ctx.bool_attr(elem, "reset", False)
    shapes = [p for p in state.shapes[state.shapeout_from:] if p.get("shape") is not None and p["mk"]]
    modes = [m for m in (state.shapemode or "actual").split("|") if m]
    other = [m for m in modes if m != "actual"]
    if other:
        state.warnings.append(f"warning: {state.ctx.file}:{elem.sourceline} <shapeout>: shape mode "
                              f"{' and '.join(other)} (<setshapemode>) is not written yet: only the actual shapes, "
                              f"<Case>_{name}_Actual.vtk")
    state.shapes.shapeouts.append((elem.sourceline, name, shapes, modes))
    if reset:
        state.shapeout_from = len(state.shapes)


def _axis_rotation(axis, deg: float) -> np.ndarray:
    a = np.asarray(axis, dtype=float)
    a = a / np.linalg.norm(a)
    t = np.radians(deg)
    k = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + np.sin(t) * k + (1 - np.cos(t)) * (k @ k)


@register("move")
def _move(elem, state: DrawState):
    state.ctx.check_children(elem, set())
    m = np.eye(4)
    m[:3, 3] = state.ctx.point(elem)
    state.matrix = state.matrix @ m


@register("rotate")
def _rotate(elem, state: DrawState):
    ctx = state.ctx
    ctx.check_children(elem, set())
    ang = ctx.float_attr(elem, "ang", required=True)
    axis = ctx.point(elem)
    if not any(axis):
        raise ctx.error(elem, "the rotation axis (x, y, z) is zero; give e.g. x=\"0\" y=\"1\" z=\"0\"")
    m = np.eye(4)
    m[:3, :3] = _axis_rotation(axis, ang)
    state.matrix = state.matrix @ m


@register("matrixreset")
def _matrixreset(elem, state: DrawState):
    state.ctx.check_children(elem, set())
    state.matrix = np.eye(4)


# ---------------------------------------------------------------------------------------------------------------
# boxes

def _box_corners(elem, state: DrawState):
    """(lo, hi) of a box from <point/> and <size/> or <endpoint/>."""
    ctx = state.ctx
    p = ctx.child(elem, "point", required=True)
    s, e = ctx.child(elem, "size"), ctx.child(elem, "endpoint")
    if (s is None) == (e is None):
        raise ctx.error(elem, f"<{elem.tag}> needs exactly one of <size> and <endpoint>")
    p0 = np.array(ctx.point(p))
    p1 = p0 + np.array(ctx.point(s)) if s is not None else np.array(ctx.point(e))
    if state.transformed:
        t = state.translation_only(elem)
        p0, p1 = p0 + t, p1 + t
    return np.minimum(p0, p1), np.maximum(p0, p1)


def _face_keys(lat: Lattice, lo, hi, axis: int, side: int) -> np.ndarray:
    p = lat.plane_index(axis, hi[axis] if side else lo[axis])
    if p is None:
        return np.empty(0, np.int64)
    ranges = [lat.index_range(b, lo[b], hi[b]) for b in range(3)]
    ranges[axis] = (p, p)
    return lat.block_keys(ranges)


def _edge_keys(lat: Lattice, lo, hi, axis: int, side: int) -> list[np.ndarray]:
    """The four edges of one face: lines along each in-face axis, at both ends of the other in-face axis."""
    out = []
    p = lat.plane_index(axis, hi[axis] if side else lo[axis])
    if p is None:
        return out
    others = [b for b in range(3) if b != axis]
    for along, fixed in (others, others[::-1]):
        for v in (lo[fixed], hi[fixed]):
            q = lat.plane_index(fixed, v)
            if q is None:
                continue
            ranges = [None, None, None]
            ranges[axis], ranges[fixed] = (p, p), (q, q)
            ranges[along] = lat.index_range(along, lo[along], hi[along])
            out.append(lat.block_keys(ranges))
    return out


def _parse_boxfill(elem, state: DrawState):
    bf = state.ctx.child(elem, "boxfill")
    text = (bf.text or "").strip().lower() if bf is not None else "solid"
    if text == "solid":
        return "solid"
    if text == "all":
        return list(FACES)
    faces = [t.strip() for t in text.split("|")]
    for f in faces:
        if f not in FACES:
            raise state.ctx.error(bf, f"boxfill face {f!r} is not one of solid, all, "
                                      f"{', '.join(FACES)}{nearest(f, FACES)}")
    return list(dict.fromkeys(faces))


def _parse_layers(elem, state: DrawState) -> list[float]:
    le = state.ctx.child(elem, "layers")
    if le is None:
        return [0.0]
    text = le.get("vdp")
    if text is None or not text.strip():
        raise state.ctx.error(le, "missing attribute 'vdp' (e.g. vdp=\"0,1,2\")")
    return [state.ctx.number(le, "vdp", t) for t in text.split(",")]


def _warn_clipped(elem, state: DrawState, lo, hi, layers) -> None:
    """A box reaching beyond [pointmin, pointmax] loses its nodes there (DualSPHysics clips the same way): say so,
    naming the box and the limit, since a fluid column cut short is a different case. A fluid box counts with its
    outward layers; a boundary box without them (outward wall layers running out of the domain are common)."""
    lat = state.lattice
    if state.mk is None or state.mk == 0:
        return
    grow = max(max(layers), 0.0) * lat.dp if state.mkconfig.is_fluid(state.mk) else 0.0
    glo, ghi = lo - grow, hi + grow
    for a, name in enumerate("xyz"):
        if lat.data2d and a == 1:
            continue
        first = math.floor((glo[a] - lat.ref[a]) / lat.dp + 0.5)
        last = math.floor((ghi[a] - lat.ref[a]) / lat.dp + 0.5)
        for side, over, edge in (("pointmin", first < lat.lo[a], glo[a]), ("pointmax", last > lat.hi[a], ghi[a])):
            if not over:
                continue
            limit = float(lat.ref[a] + (lat.lo[a] if side == "pointmin" else lat.hi[a]) * lat.dp)
            kind, n = state.mkconfig.setmk(state.mk)
            state.warnings.append(
                f"warning: {state.ctx.file}:{elem.sourceline} <{elem.tag}> ({kind} {n}) reaches {name} = {edge:.6g}, "
                f"beyond {side}.{name} (last lattice node at {name} = {limit:.6g}): its nodes outside "
                f"[pointmin, pointmax] are not drawn (DualSPHysics clips the same way); enlarge the definition "
                f"or the box is cut there")


def _nodes_in(ranges) -> int:
    n = 1
    for a, b in ranges:
        n *= max(b - a + 1, 0)
    return n


def _faces_budget(lat: Lattice, glo, ghi, faces, nlayers: int) -> int:
    """Upper bound of the nodes a face box draws: each face's area in nodes, times the layers."""
    ranges = [lat.index_range(a, glo[a], ghi[a]) for a in range(3)]
    n = 0
    for f in faces:
        axis, _ = FACES[f]
        n += _nodes_in([r if b != axis else (0, 0) for b, r in enumerate(ranges)])
    return n * nlayers


def _check_budget(elem, state: DrawState, n: int) -> None:
    """Refuse, before allocating, a command whose nodes would not fit in memory (:func:`nodes.check_node_budget`)."""
    try:
        check_node_budget(n, state.canvas.size())
    except GeometryError as exc:
        raise state.ctx.error(elem, exc.message) from None


def _interior(lat: Lattice, axis: int, vmin: float, vmax: float, rng):
    """The index range of ``rng`` without the nodes on the box's faces (the planes of vmin and vmax); a 2D case's y
    is its plane, not a face."""
    if lat.data2d and axis == 1:
        return rng
    a, b = rng
    if lat.plane_index(axis, vmin) == a:
        a += 1
    if lat.plane_index(axis, vmax) == b:
        b -= 1
    return a, b


@register("drawbox")
def _drawbox(elem, state: DrawState):
    ctx, lat = state.ctx, state.lattice
    ctx.check_children(elem, {"boxfill", "point", "size", "endpoint", "layers"})
    lo, hi = _box_corners(elem, state)
    fill = _parse_boxfill(elem, state)
    if fill == "solid" and state.drawmode in ("face", "wire"):
        # a 2D case's plane is not a face: a 5 x 5 box in face mode is its 16-node outline (GenCase 5.0)
        fill = [f for f in FACES if not (lat.data2d and FACES[f][0] == 1)]
    parts = []
    layers = _parse_layers(elem, state)
    grow = max(max(layers), 0.0) * lat.dp
    _check_budget(elem, state, _nodes_in([lat.index_range(a, lo[a] - grow, hi[a] + grow) for a in range(3)])
                  if fill == "solid" else _faces_budget(lat, lo - grow, hi + grow, fill, len(layers)))
    for d in layers:
        glo, ghi = lo - d * lat.dp, hi + d * lat.dp
        if np.any(ghi < glo - 1e-12):
            continue                      # an inward layer thicker than the box: nothing left
        if fill == "solid":
            ranges = [lat.index_range(a, glo[a], ghi[a]) for a in range(3)]
            if state.drawmode == "solid":     # GenCase's solid mode: the nodes strictly inside, no face
                ranges = [_interior(lat, a, glo[a], ghi[a], r) for a, r in enumerate(ranges)]
            parts.append(lat.block_keys(ranges))
            continue
        for f in fill:
            axis, side = FACES[f]
            if state.drawmode == "wire":
                parts.extend(_edge_keys(lat, glo, ghi, axis, side))
            else:
                parts.append(_face_keys(lat, glo, ghi, axis, side))
    keys = np.unique(np.concatenate(parts)) if parts else np.empty(0, np.int64)
    _warn_clipped(elem, state, lo, hi, _parse_layers(elem, state))
    state.paint(elem, keys, shape={"kind": "box", "lo": lo, "hi": hi, "fill": fill,
                                   "layers": _parse_layers(elem, state)})


@register("fillbox")
def _fillbox(elem, state: DrawState):
    ctx, lat = state.ctx, state.lattice
    ctx.check_children(elem, {"modefill", "point", "size", "endpoint"})
    if state.skips_fluid:           # a fluid fill on the bcc boundary lattice: nothing to draw
        return
    mf = ctx.child(elem, "modefill")
    mode = (mf.text or "").strip().lower() if mf is not None else "void"
    if mode != "void":
        raise ctx.error(mf, f"modefill {mode!r} is not supported yet (only void)", NotSupportedError)
    seed = ctx.point(elem)
    lo, hi = _box_corners(elem, state)
    if state.transformed:
        seed = tuple(np.asarray(seed) + state.translation_only(elem))
    ranges = [lat.cell_range(a, lo[a], hi[a]) for a in range(3)]      # GenCase: whole cells inside the box
    flood_fill(elem, state, seed, ranges, "fillbox")


def flood_fill(elem, state: DrawState, seed, ranges, what: str) -> None:
    """Paint the void nodes face-connected to the node nearest ``seed`` inside the index box ``ranges`` (drawn
    nodes are walls) with the current mk: ``fillbox`` and ``fillvoidpoint``."""
    from scipy import ndimage

    ctx, lat = state.ctx, state.lattice
    sijk = lat.node_index(seed)
    if not all(ranges[a][0] <= sijk[a] <= ranges[a][1] for a in range(3)):
        where = "the fillbox box (or the domain)" if what == "fillbox" else "the domain"
        raise ctx.error(elem, f"{what} seed ({seed[0]:g}, {seed[1]:g}, {seed[2]:g}) is outside {where}: no void "
                              f"region to fill")
    shape = tuple(b - a + 1 for a, b in ranges)
    _check_budget(elem, state, _nodes_in(ranges))
    wall = np.zeros(shape, dtype=bool)
    keys, mks = state.canvas.resolve()
    if len(keys):
        i, j, k = lat.unkey(keys)
        sel = (mks != 0) & (i >= ranges[0][0]) & (i <= ranges[0][1]) & (j >= ranges[1][0]) & (j <= ranges[1][1]) \
            & (k >= ranges[2][0]) & (k <= ranges[2][1])
        wall[i[sel] - ranges[0][0], j[sel] - ranges[1][0], k[sel] - ranges[2][0]] = True
    local = tuple(sijk[a] - ranges[a][0] for a in range(3))
    if wall[local]:
        raise ctx.error(elem, f"{what} seed ({seed[0]:g}, {seed[1]:g}, {seed[2]:g}) lands on a drawn node "
                              f"(mk {int(mks[np.searchsorted(keys, lat.keys(*sijk))])}), not in a void region")
    labels, _ = ndimage.label(~wall, structure=ndimage.generate_binary_structure(3, 1))
    region = labels == labels[local]
    del labels
    li, lj, lk = np.nonzero(region)
    state.paint(elem, lat.keys(li + ranges[0][0], lj + ranges[1][0], lk + ranges[2][0]))


for _mod in PLUGIN_MODULES:
    importlib.import_module(_mod)
