"""``drawbathymetry``, ``redrawnear`` and ``redraw``: a sea bed from scattered x y z soundings (DualSPHysics 5.2+,
tutorial 18_Bathymetry), thickened and trimmed on the lattice.

::

    <drawbathymetry>
        <zpoints file="Bathymetry.xyz">          <!-- x y z per line (spaces, tabs or commas), case XML's folder -->
            <move x="-439998.30" y="-1148505.00" z="0" />
            <rotate angx="0" angy="0" angz="0" />  <!-- degrees, about x then y then z, through the origin -->
            <scale x="1" y="1" z="1.8" />
            <selection><point x="170" y="20" /><size x="110" y="70" /></selection>
        </zpoints>
        <grid dp="2">
            <initdomain><point x="200" y="30" /><size x="60" y="40" /></initdomain>
            <expands>
                <xmin size="10" z="15" size2="8" z2="15" />   <!-- also xmax, ymin, ymax -->
            </expands>
            <periodicy rampwidth="4" flatwidth="1" />
            <finalmove x="-185" y="-30" z="-21" />
        </grid>
        <savepoints value="true" />              <!-- <Case>_Bathymetry_Points.vtk: the selected soundings -->
        <savegrid value="true" />                <!-- <Case>_Bathymetry_Grid.vtk: the bed surface drawn -->
    </drawbathymetry>

GenCase's source is closed and this element has no published definition (GenCase 5.0 rejects it, so there are no
particle counts to fit against), so this is our reading of its names, each step documented so a user can check it:

1. ``zpoints``: the soundings move, then rotate, then scale (the order the tutorial lists them: UTM coordinates
   moved to the local origin, then an exaggeration of z), then those whose x, y lie in ``selection`` are kept.
2. ``grid``: nodes every ``dp`` over ``initdomain`` (point to point + size, both ends included). A node's z is
   the linear interpolation of the soundings on their Delaunay triangulation (a TIN: survey tracks leave most
   cells without a sounding, so no cell average), the nearest sounding's z outside their hull.
3. ``expands``: each side grows by ``size`` with z going linearly from the edge's own z to ``z``, then by
   ``size2`` with z going on linearly to ``z2`` (default: ``z``, a flat strip), in grid steps (the last one
   shortened to end at the size); x sides first, then y sides across the grown x range.
4. ``periodicy``: both y edges take the mean of the two edge profiles; within ``flatwidth`` of an edge a row is that
   mean, and over the next ``rampwidth`` it blends linearly back to its own z: the bed joins up across a periodic y
   side.
5. ``finalmove`` (and the mainlist's ``<move>``); the bed is drawn with the current mk as a height field: each
   lattice column over the grid takes the nodes between the lowest and the highest of the bed's (bilinear) height
   at the column and halfway to its neighbours, so it is closed to a fill however steep (a triangle surface's face
   band is not, where a 2D section runs along grid lines). The triangles (two per cell, normal up) are the shape that
   ``shapeout``, ``savegrid`` and mDBC's normals see.

``redrawnear targettp="void|bound|fluid" [targetmk] bordertp="bound|fluid" [bordermk] times="N"`` with an optional
``<dirfilter>bottom|top|left|right|front|back</dirfilter>``: N times over, the nodes of the target kind (and mk: an
mkbound or mkfluid number of that kind) next to a node of the border kind (and mk) take the current mk; what one
pass paints is border for the next when it is of the border kind, so ``times`` is a thickness in nodes. Next to:
the 26 (2D: 8) surrounding nodes; with a dirfilter, only the node on that side of the border node (bottom: the one
below). This thickens a surface into a bed (the tutorial: ``times="3"``, bottom).

``redraw mkbound="N"`` (or ``mkfluid="N"``): the nodes of that mk take the current mk (after ``<setmkvoid/>``:
they are erased).
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from sphcli.errors import NotSupportedError
from sphcli.gencase.draw import DrawState, _check_budget, register
from sphcli.gencase.mesh import Geometry, _rot

SIDES = ("xmin", "xmax", "ymin", "ymax")
DIRECTIONS = {"bottom": (0, 0, -1), "top": (0, 0, 1), "left": (-1, 0, 0), "right": (1, 0, 0),
              "front": (0, -1, 0), "back": (0, 1, 0)}
KINDS = ("void", "bound", "fluid")


# ---------------------------------------------------------------------------------------------------------------
# soundings

def read_xyz(path: Path, ctx, elem) -> np.ndarray:
    """(n, 3) soundings of an x y z text file, read by the project's row reader
    (:func:`sphcli.casedef.wavepaddles.numeric_rows`: blanks, ',' or ';' between numbers; blank and '#' lines and a
    header skipped); a row that is not at least three numbers is an error naming the file and line."""
    from sphcli.casedef.wavepaddles import numeric_rows
    from sphcli.errors import CaseError

    if not path.is_file():
        raise ctx.error(elem, f"file=\"{path.name}\": no such file (looked in {path.parent})")
    rows = []
    try:
        for n, vals in numeric_rows(path):
            if len(vals) < 3:
                raise CaseError(f"row of {len(vals)} number(s)", file=str(path), line=n)
            rows.append(vals[:3])
    except CaseError as exc:
        raise ctx.error(elem, f"{path.name}:{exc.line}: expected three numbers x y z: {exc.message}") from None
    if not rows:
        raise ctx.error(elem, f"{path.name}: no x y z points in the file")
    return np.array(rows, dtype=np.float64)


def _xy(ctx, elem) -> tuple[float, float]:
    return ctx.float_attr(elem, "x", 0.0), ctx.float_attr(elem, "y", 0.0)


def _rect(ctx, elem, what: str):
    """(lo, hi) of a <point x y/> <size x y/> pair."""
    ctx.check_children(elem, {"point", "size"})
    p = np.array(_xy(ctx, ctx.child(elem, "point", required=True)))
    s = np.array(_xy(ctx, ctx.child(elem, "size", required=True)))
    if np.any(s <= 0):
        raise ctx.error(elem, f"<{what}><size> must be positive in x and y, got ({s[0]:g}, {s[1]:g})")
    return p, p + s


def soundings(zp, ctx, base: Path) -> np.ndarray:
    """The selected soundings of a <zpoints> (steps 1 of the module doc)."""
    ctx.check_children(zp, {"move", "rotate", "scale", "selection"})
    fname = (zp.get("file") or "").strip()
    if not fname:
        raise ctx.error(zp, "missing attribute 'file' (the x y z soundings, relative to the case XML's folder)")
    pts = read_xyz(base / fname, ctx, zp)
    mv, ro, sc = ctx.child(zp, "move"), ctx.child(zp, "rotate"), ctx.child(zp, "scale")
    if mv is not None:
        pts = pts + np.array(ctx.point(mv))
    if ro is not None:
        rot = np.eye(3)
        for axis, name in enumerate(("angx", "angy", "angz")):
            rot = _rot(axis, ctx.float_attr(ro, name, 0.0)) @ rot
        pts = pts @ rot.T
    if sc is not None:
        pts = pts * np.array(ctx.point(sc, 1.0))
    sel = ctx.child(zp, "selection")
    if sel is not None:
        lo, hi = _rect(ctx, sel, "selection")
        keep = (pts[:, 0] >= lo[0]) & (pts[:, 0] <= hi[0]) & (pts[:, 1] >= lo[1]) & (pts[:, 1] <= hi[1])
        pts = pts[keep]
        if not len(pts):
            raise ctx.error(sel, f"no sounding of {fname} lies in the selection x {lo[0]:g}..{hi[0]:g}, "
                                 f"y {lo[1]:g}..{hi[1]:g} (after move, rotate and scale)")
    return pts


# ---------------------------------------------------------------------------------------------------------------
# the bed grid

def axis_nodes(lo: float, hi: float, dp: float) -> np.ndarray:
    """lo, lo + dp, ..., hi (both ends; the last step shortened when the length is not a multiple of dp)."""
    n = max(int(math.floor((hi - lo) / dp + 1e-9)), 0)
    x = lo + dp * np.arange(n + 1)
    if hi - x[-1] > 1e-9 * dp:
        x = np.append(x, hi)
    return x


def grid_from_soundings(pts: np.ndarray, xs: np.ndarray, ys: np.ndarray) -> np.ndarray:
    """z[i, j] at (xs[i], ys[j]): linear interpolation on the soundings' Delaunay triangulation (a TIN), the
    nearest sounding's z outside their hull."""
    from scipy.interpolate import griddata

    X, Y = np.meshgrid(xs, ys, indexing="ij")
    z = np.full(X.shape, np.nan)
    if len(pts) >= 3:
        try:
            z = griddata((pts[:, 0], pts[:, 1]), pts[:, 2], (X, Y), method="linear")
        except Exception:          # a degenerate (collinear) set: the nearest sounding's z everywhere
            pass
    out = np.isnan(z)
    if out.any():
        z[out] = griddata((pts[:, 0], pts[:, 1]), pts[:, 2], (X[out], Y[out]), method="nearest")
    return z


def _ramp_steps(size: float, dp: float) -> np.ndarray:
    return axis_nodes(0.0, size, dp)[1:] if size > 0 else np.empty(0)


def expand(xs, ys, z, side: str, size: float, zt: float, size2: float, z2: float, dp: float):
    """Grow the grid on one side (step 3 of the module doc)."""
    axis = 0 if side[0] == "x" else 1
    low = side.endswith("min")
    coords = xs if axis == 0 else ys
    edge = z[0, :] if (axis == 0 and low) else z[-1, :] if axis == 0 else z[:, 0] if low else z[:, -1]
    s1, s2 = _ramp_steps(size, dp), _ramp_steps(size2, dp)
    rows = [edge + (zt - edge) * (s / size) for s in s1] + [np.full_like(edge, zt + (z2 - zt) * (s / size2))
                                                          for s in s2]
    dist = np.concatenate([s1, size + s2])
    if not len(dist):
        return xs, ys, z
    new = np.array(rows)                       # (n, len of the other axis)
    start = coords[0] if low else coords[-1]
    pos = start - dist if low else start + dist
    if low:
        pos, new = pos[::-1], new[::-1]
    if axis == 0:
        xs = np.concatenate([pos, xs]) if low else np.concatenate([xs, pos])
        z = np.vstack([new, z]) if low else np.vstack([z, new])
    else:
        ys = np.concatenate([pos, ys]) if low else np.concatenate([ys, pos])
        z = np.hstack([new.T, z]) if low else np.hstack([z, new.T])
    return xs, ys, z


def periodic_y(ys, z, rampwidth: float, flatwidth: float) -> np.ndarray:
    """Both y edges on their mean profile, blended back over rampwidth (step 4 of the module doc)."""
    mean = 0.5 * (z[:, 0] + z[:, -1])
    d = np.minimum(ys - ys[0], ys[-1] - ys)
    w = np.where(d <= flatwidth + 1e-12, 1.0,
                 np.clip(1.0 - (d - flatwidth) / rampwidth, 0.0, 1.0) if rampwidth > 0 else 0.0)
    return w[None, :] * mean[:, None] + (1.0 - w[None, :]) * z


def grid_surface(xs, ys, z, path: str = "") -> Geometry:
    """The bed as a triangle mesh: two triangles per grid cell, wound with the normal up (+z)."""
    X, Y = np.meshgrid(xs, ys, indexing="ij")
    verts = np.column_stack([X.ravel(), Y.ravel(), z.ravel()])
    nx, ny = len(xs), len(ys)
    i, j = np.meshgrid(np.arange(nx - 1), np.arange(ny - 1), indexing="ij")
    a = (i * ny + j).ravel()
    b, c, d = a + ny, a + ny + 1, a + 1
    faces = np.concatenate([np.column_stack([a, b, c]), np.column_stack([a, c, d])])
    return Geometry(verts, faces, np.zeros((0, 2), np.int64), path)


def heightfield_keys(lat, xs, ys, z) -> np.ndarray:
    """The lattice nodes of a bed z(x, y) (step 5 of the module doc): in each lattice column over the grid, the
    nodes from the lowest to the highest of the bed's height at the column and halfway to its 4 neighbours (2D: 2),
    each rounded to the nearest node. Neighbouring columns then share the node at their halfway height, so the bed
    is closed to a face-connected fill (fillbox) however steep it is."""
    from scipy.interpolate import RegularGridInterpolator

    dp = lat.dp
    i0 = max(int(math.ceil((xs[0] - lat.ref[0]) / dp - 1e-9)), int(lat.lo[0]))
    i1 = min(int(math.floor((xs[-1] - lat.ref[0]) / dp + 1e-9)), int(lat.hi[0]))
    if lat.data2d:
        if not ys[0] - 1e-9 <= lat.posy <= ys[-1] + 1e-9:
            return np.empty(0, np.int64)
        jj = np.array([lat.j2d])
        yv = np.array([lat.posy])
    else:
        j0 = max(int(math.ceil((ys[0] - lat.ref[1]) / dp - 1e-9)), int(lat.lo[1]))
        j1 = min(int(math.floor((ys[-1] - lat.ref[1]) / dp + 1e-9)), int(lat.hi[1]))
        jj = np.arange(j0, j1 + 1)
        yv = lat.ref[1] + jj * dp
    ii = np.arange(i0, i1 + 1)
    if not len(ii) or not len(jj):
        return np.empty(0, np.int64)
    f = RegularGridInterpolator((xs, ys), z, method="linear", bounds_error=False, fill_value=None)
    xv = lat.ref[0] + ii * dp
    X, Y = np.meshgrid(xv, yv, indexing="ij")
    xlo, xhi, ylo, yhi = xs[0], xs[-1], ys[0], ys[-1]

    def at(dx, dy):
        return f(np.column_stack([np.clip(X + dx, xlo, xhi).ravel(), np.clip(Y + dy, ylo, yhi).ravel()]))

    zs = [at(0.0, 0.0), at(-dp / 2, 0.0), at(dp / 2, 0.0)]
    if not lat.data2d:
        zs += [at(0.0, -dp / 2), at(0.0, dp / 2)]
    zs = np.array(zs)
    klo = np.floor((zs.min(axis=0) - lat.ref[2]) / dp + 0.5).astype(np.int64)
    khi = np.floor((zs.max(axis=0) - lat.ref[2]) / dp + 0.5).astype(np.int64)
    klo, khi = np.maximum(klo, lat.lo[2]), np.minimum(khi, lat.hi[2])
    n = np.maximum(khi - klo + 1, 0)
    ci = np.repeat(np.repeat(ii, len(jj)), n)
    cj = np.repeat(np.tile(jj, len(ii)), n)
    start = np.repeat(klo, n)
    offs = np.arange(n.sum()) - np.repeat(np.cumsum(n) - n, n)
    return np.unique(lat.keys(ci, cj, start + offs))


def _points_vtk(title: str, pts: np.ndarray) -> bytes:
    out = ["# vtk DataFile Version 3.0", title, "ASCII", "DATASET POLYDATA", f"POINTS {len(pts)} double"]
    out += [f"{x!r} {y!r} {z!r}" for x, y, z in pts.tolist()]
    out.append(f"VERTICES {len(pts)} {2 * len(pts)}")
    out += [f"1 {i}" for i in range(len(pts))]
    return ("\n".join(out) + "\n").encode()


@register("drawbathymetry")
def drawbathymetry(elem, state: DrawState):
    from sphcli.gencase.shapeout import polydata

    ctx = state.ctx
    ctx.check_children(elem, {"zpoints", "grid", "savepoints", "savegrid"})
    if state.drawmode == "wire":
        raise ctx.error(elem, "setdrawmode wire is not supported for drawbathymetry", NotSupportedError)
    base = Path(ctx.file).parent
    zp = ctx.child(elem, "zpoints", required=True)
    pts = soundings(zp, ctx, base)
    grid = ctx.child(elem, "grid", required=True)
    ctx.check_children(grid, {"initdomain", "expands", "periodicy", "finalmove"})
    gdp = ctx.float_attr(grid, "dp", required=True)
    if not gdp > 0:
        raise ctx.error(grid, f"dp=\"{grid.get('dp')}\" must be positive (the bed grid's spacing)")
    init = ctx.child(grid, "initdomain", required=True)
    lo, hi = _rect(ctx, init, "initdomain")
    xs, ys = axis_nodes(lo[0], hi[0], gdp), axis_nodes(lo[1], hi[1], gdp)
    if len(xs) * len(ys) > 20_000_000:
        raise ctx.error(grid, f"the bed grid has {len(xs)} x {len(ys)} nodes: raise <grid dp> ({gdp:g})")
    z = grid_from_soundings(pts, xs, ys)
    ex = ctx.child(grid, "expands")
    if ex is not None:
        ctx.check_children(ex, set(SIDES))
        for side in SIDES:
            e = ctx.child(ex, side)
            if e is None:
                continue
            size = ctx.float_attr(e, "size", 0.0)
            size2 = ctx.float_attr(e, "size2", 0.0)
            if size < 0 or size2 < 0:
                raise ctx.error(e, "size and size2 must not be negative")
            zt = ctx.float_attr(e, "z", required=size > 0)
            zt = float(np.nanmean(z)) if zt is None else zt
            z2 = ctx.float_attr(e, "z2", zt)
            xs, ys, z = expand(xs, ys, z, side, size, zt, size2, z2, gdp)
    per = ctx.child(grid, "periodicy")
    if per is not None:
        ramp, flat = ctx.float_attr(per, "rampwidth", 0.0), ctx.float_attr(per, "flatwidth", 0.0)
        if ramp < 0 or flat < 0:
            raise ctx.error(per, "rampwidth and flatwidth must not be negative")
        z = periodic_y(ys, z, ramp, flat)
    fm = ctx.child(grid, "finalmove")
    shift = np.array(ctx.point(fm)) if fm is not None else np.zeros(3)
    xs, ys, z = xs + shift[0], ys + shift[1], z + shift[2]
    if state.transformed:             # the mainlist's <move> (a rotated height field is no height field)
        t = state.translation_only(elem)
        xs, ys, z = xs + t[0], ys + t[1], z + t[2]
    geom = grid_surface(xs, ys, z, path=str(base / (zp.get("file") or "").strip()))
    lat = state.lattice
    keys = heightfield_keys(lat, xs, ys, z)
    _check_budget(elem, state, len(keys))
    state.paint(elem, keys, shape={"kind": "mesh", "geom": geom, "filled": False, "layers": None,
                                   "file": geom.path})
    files = state.shapes.files
    tag = "Bathymetry" if not any(k.startswith("Bathymetry") for k in files) else f"Bathymetry{elem.sourceline}"
    sp, sg = ctx.child(elem, "savepoints"), ctx.child(elem, "savegrid")
    if sp is not None and ctx.bool_attr(sp, "value", False):
        files[f"{tag}_Points.vtk"] = _points_vtk(f"drawbathymetry line {elem.sourceline}: soundings", pts + shift)
    if sg is not None and ctx.bool_attr(sg, "value", False):
        files[f"{tag}_Grid.vtk"] = polydata(f"drawbathymetry line {elem.sourceline}: bed grid",
                                            [{"mk": state.mk, "line": elem.sourceline,
                                              "shape": {"kind": "mesh", "geom": geom}}])


# ---------------------------------------------------------------------------------------------------------------
# repainting by neighbourhood and by mk

def _absolute_mk(state: DrawState, elem, kind: str, attr: str) -> int:
    """The absolute mk of the mkbound/mkfluid number in ``attr`` (``kind`` "bound" or "fluid"), range-checked."""
    n = state.ctx.int_attr(elem, attr, required=True)
    count = state.mkconfig.boundcount if kind == "bound" else state.mkconfig.fluidcount
    if not 0 <= n < count:
        raise state.ctx.error(elem, f"{attr}={n} is outside 0..{count - 1} (<mkconfig>)")
    return state.mkconfig.bound_mk(n) if kind == "bound" else state.mkconfig.fluid_mk(n)


def _kind_mk(state: DrawState, elem, tp_attr: str, mk_attr: str, allowed=KINDS):
    """(kind, mk or None) of a redrawnear side: the kind, and the absolute mk of an mkbound/mkfluid number."""
    ctx = state.ctx
    tp = (elem.get(tp_attr) or "").strip().lower()
    if tp not in allowed:
        raise ctx.error(elem, f"{tp_attr}=\"{elem.get(tp_attr) or ''}\" must be one of {', '.join(allowed)}")
    if elem.get(mk_attr) is None:
        return tp, None
    if tp == "void":
        raise ctx.error(elem, f"{mk_attr} does not apply to {tp_attr}=\"void\"")
    return tp, _absolute_mk(state, elem, tp, mk_attr)


def _of_kind(state: DrawState, mks: np.ndarray, kind: str, mk) -> np.ndarray:
    if mk is not None:
        return mks == mk
    if kind == "void":
        return mks == 0
    fluid = state.mkconfig.is_fluid(mks)
    return fluid if kind == "fluid" else (mks != 0) & ~fluid


def _offsets(lat, dirs) -> np.ndarray:
    if dirs:
        off = np.array([DIRECTIONS[d] for d in dirs], np.int64)
    else:
        r = np.arange(-1, 2)
        off = np.array(np.meshgrid(r, r, r, indexing="ij")).reshape(3, -1).T
        off = off[np.any(off != 0, axis=1)]
    if lat.data2d:
        off = off[off[:, 1] == 0]
    return off


@register("redrawnear")
def redrawnear(elem, state: DrawState):
    ctx, lat = state.ctx, state.lattice
    ctx.check_children(elem, {"dirfilter"})
    target = _kind_mk(state, elem, "targettp", "targetmk")
    border = _kind_mk(state, elem, "bordertp", "bordermk", allowed=("bound", "fluid"))
    times = ctx.int_attr(elem, "times", 1)
    if times < 1:
        raise ctx.error(elem, f"times={times} must be at least 1")
    dirs = []
    df = ctx.child(elem, "dirfilter")
    if df is not None:
        dirs = [t.strip().lower() for t in (df.text or "").split("|") if t.strip()]
        bad = [d for d in dirs if d not in DIRECTIONS]
        if bad or not dirs:
            raise ctx.error(df, f"dirfilter {'|'.join(bad) or '(empty)'}: expected a | list of "
                                f"{', '.join(DIRECTIONS)}")
    if state.mk is None:
        raise ctx.error(elem, "<redrawnear> before any <setmkbound>, <setmkfluid> or <setmkvoid>: no mk to draw with")
    if state.skips_fluid:           # the bcc boundary lattice draws no fluid
        return
    off = _offsets(lat, dirs)
    painted = []
    for _ in range(times):
        keys, mks = state.canvas.resolve()
        b = lat.key_ijk(keys[_of_kind(state, mks, *border)])
        if not len(b):
            break
        cand = (b[:, None, :] + off[None, :, :]).reshape(-1, 3)
        inside = np.all((cand >= lat.lo) & (cand <= lat.hi), axis=1)
        ck = np.unique(lat.ijk_keys(cand[inside]))
        idx = np.minimum(np.searchsorted(keys, ck), len(keys) - 1)    # keys holds the border: not empty
        present = keys[idx] == ck
        cmk = np.where(present, mks[idx], 0)
        hit = ck[_of_kind(state, cmk, *target) & (present | (target[0] == "void"))]
        if not len(hit):
            break
        _check_budget(elem, state, len(hit))
        state.canvas.paint(hit, state.mk)      # pass by pass (each pass's paint is the next one's border);
        painted.append(hit)                    # logged once below, as state.paint would
    allkeys = np.unique(np.concatenate(painted)) if painted else np.empty(0, np.int64)
    state.log.append((elem.sourceline, elem.tag, len(allkeys)))
    state.shapes.append({"line": elem.sourceline, "tag": elem.tag, "mk": state.mk, "keys": allkeys, "shape": None})


@register("redraw")
def redraw(elem, state: DrawState):
    ctx = state.ctx
    ctx.check_children(elem, set())
    given = [a for a in ("mkbound", "mkfluid") if elem.get(a) is not None]
    if len(given) != 1:
        raise ctx.error(elem, "<redraw> needs exactly one of mkbound=\"N\" and mkfluid=\"N\" (the nodes to repaint)")
    mk = _absolute_mk(state, elem, "bound" if given[0] == "mkbound" else "fluid", given[0])
    keys, mks = state.canvas.resolve()
    state.paint(elem, keys[mks == mk])
