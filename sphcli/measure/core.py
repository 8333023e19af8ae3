"""MeasureTool's role: interpolate particle fields at points over a range of parts; elevation by mass threshold.

Interpolation (see :mod:`sphcli.measure.kernel`): f(x) = sum_j V_j f_j W / sum_j V_j W, V_j = m_j/rho_j, with the
case's kernel and h (``constants["kernel"]``, which :func:`sphcli.io.bi4.open_parts` sets from the resolved case;
Wendland when absent), where the kernel sum reaches ``kclimit`` (0.5); the dummy value (0) elsewhere.

Pressure: two ways were compared against MeasureTool 5.0's CSV for DualSPHysics's 2D dam break (parts 0, 30, 50,
points (0.2, 0, 0.2) and (0.4, 0, 0.2)): the Tait pressure of the interpolated density, and the Shepard interpolation
of the per-particle Tait pressures. Both reproduce all six printed values to the CSV's 6 significant digits (they
differ from each other by < 0.01 Pa there), so the data cannot tell them apart; we default to Tait of the
interpolated density (``press_mode="tait"``) and offer ``"particle"``.

Elevation (MeasureTool ``-elevation``, DualSPHysics SWL gauges): along a vertical column of points the kernel-summed
fluid mass M(z) = sum_j m_j W is compared with ``coef * massfluid / dp^dim`` (coef 0.4 in 2D, 0.5 in 3D; i.e.
M dp^dim against coef times a particle's mass). From the bottom, the first point where M reaches the limit is found,
then the first point above it where M falls below; the surface is interpolated linearly between those two samples.
A column that never reaches the limit is dry and reports its bottom z; one that never falls below reports its top.
This reproduces MeasureTool's elevation CSV of the dam break to 1e-5 m (the CSV's printed precision).
"""
from __future__ import annotations

import re
import sys

import numpy as np

from sphcli.errors import UserError
from sphcli.io.partio import TYPE_FIXED, TYPE_FLOATING, TYPE_FLUID, TYPE_MOVING, PartData, tait_pressures
from sphcli.measure.kernel import DEFAULT_KERNEL, CellList, interpolate, kernel_sums, with_periodic_images

TYPE_SETS = {"all": {0, 1, 2, 3}, "bound": {0, 1, 2}, "fixed": {TYPE_FIXED}, "moving": {TYPE_MOVING},
             "floating": {TYPE_FLOATING}, "fluid": {TYPE_FLUID}}
VARS = ("vel", "rhop", "press", "mass", "vol", "idp")
UNITS = {"vel": "m/s", "rhop": "kg/m^3", "press": "Pa", "mass": "kg/m^dim", "vol": "-", "idp": "-"}
TITLES = {"vel": "Vel", "rhop": "Rhop", "press": "Press", "mass": "Mass", "vol": "Vol", "idp": "Idp"}


def warn(msg: str) -> None:
    print(f"warning: {msg}", file=sys.stderr, flush=True)


def parse_onlytype(spec: str | None) -> set[int]:
    """``fluid``, ``bound``, ``fluid|moving``, or MeasureTool's ``-all,+fluid`` (applied left to right)."""
    if spec is None or spec == "":
        return set(TYPE_SETS["fluid"])
    toks = [t for t in re.split(r"[,|\s]+", spec.strip()) if t]
    cur = set(TYPE_SETS["all"]) if toks and toks[0].startswith("-") else set()
    for t in toks:
        sign, name = (t[0], t[1:]) if t[0] in "+-" else ("+", t)
        if name.lower() not in TYPE_SETS:
            raise UserError(f"--onlytype: unknown particle type {name!r} (use {', '.join(TYPE_SETS)})")
        s = TYPE_SETS[name.lower()]
        cur = cur - s if sign == "-" else cur | s
    if not cur:
        raise UserError(f"--onlytype {spec!r} selects no particle type")
    return cur


def parse_mklist(spec: str | None) -> set[int] | None:
    if spec is None or spec == "":
        return None
    out = set()
    for t in re.split(r"[,\s]+", spec.strip()):
        if not t:
            continue
        m = re.fullmatch(r"(\d+)(?:-(\d+))?", t)
        if not m:
            raise UserError(f"--onlymk expects mk numbers like 1,3-5, got {t!r}")
        a, b = int(m.group(1)), int(m.group(2) or m.group(1))
        out.update(range(a, b + 1))
    return out


def parse_vars(spec: str) -> list[str]:
    out = []
    for t in re.split(r"[,\s]+", spec.strip()):
        if not t:
            continue
        t = t.lstrip("+").lower()
        if t not in VARS:
            raise UserError(f"--vars: unknown variable {t!r} (known: {', '.join(VARS)})")
        if t not in out:
            out.append(t)
    if not out:
        raise UserError("--vars is empty")
    return out


def select(d: PartData, types: set[int], mks: set[int] | None) -> np.ndarray:
    sel = np.isin(d.type, list(types))
    if mks is not None:
        sel &= np.isin(d.mk, list(mks))
    return sel


def dim_of(consts) -> int:
    return 2 if bool(consts.get("data2d", False)) else 3


def kernel_of(consts) -> str:
    """The case's kernel name ("wendland" or "cubic") from PartData constants; Wendland when not known."""
    return consts.get("kernel", DEFAULT_KERNEL)


def measure_part(d: PartData, points, vars_, types=None, mks=None, kclimit=0.5, dummy=0.0, press_mode="tait",
                 warn_outside=True):
    """Values at ``points`` for one part: dict var -> (m,) or (m,3) array."""
    c = d.constants
    sel = select(d, types if types is not None else TYPE_SETS["fluid"], mks)
    pos = d.pos[sel]
    rho = d.rhop[sel].astype(np.float64)
    mass = d.mass()[sel]
    vol = mass / rho
    fields = np.column_stack([d.vel[sel].astype(np.float64), rho, d.pressure()[sel]])
    pos, vol, mass, fields, rows = with_periodic_images(pos, c, 2.0 * c["h"], vol, mass, fields)
    out, s0, ms, near = interpolate(points, pos, vol, mass, fields, c["h"], bool(c.get("data2d")), kclimit, dummy,
                                    kernel=kernel_of(c))
    res = {}
    for v in vars_:
        if v == "vel":
            res[v] = out[:, 0:3]
        elif v == "rhop":
            res[v] = out[:, 3]
        elif v == "press":
            if press_mode == "particle":
                res[v] = out[:, 4]
            else:
                ok = s0 >= kclimit
                p = np.full(len(s0), float(dummy))
                p[ok] = tait_pressures(out[ok, 3], c)
                res[v] = p
        elif v == "mass":
            res[v] = ms
        elif v == "vol":
            res[v] = s0
        elif v == "idp":
            res[v] = np.where(near >= 0, d.idp[sel][rows[np.maximum(near, 0)]].astype(np.float64), -1.0)
    if warn_outside:
        warn_outside_points(d, points, f"they get the dummy value {float(dummy):g}")
    return res


def outside_points(d: PartData, points, xy_only: bool = False) -> np.ndarray:
    """Indices of the points farther than the kernel support (2h) from the particles' extent (all particles of the
    part, any type; in 2D the plane's y is not compared; ``xy_only``: z not compared either, for gauge columns)."""
    if not d.n:
        return np.arange(len(points))
    c = d.constants
    lo = d.pos.min(axis=0) - 2 * c["h"]
    hi = d.pos.max(axis=0) + 2 * c["h"]
    if dim_of(c) == 2:
        lo[1], hi[1] = -np.inf, np.inf
    if xy_only:
        lo[2], hi[2] = -np.inf, np.inf
    return np.nonzero(np.any((points < lo) | (points > hi), axis=1))[0]


def _xyz(p) -> str:
    return "(" + ", ".join(f"{float(v):g}" for v in p) + ")"


def warn_outside_points(d: PartData, points, what: str, names=None, xy_only: bool = False) -> None:
    """One warning line naming the points (or gauges) outside the particles' extent, instead of silent dummies."""
    idx = outside_points(d, np.asarray(points, dtype=float), xy_only)
    if not len(idx):
        return
    lo, hi = (d.pos.min(axis=0), d.pos.max(axis=0)) if d.n else (np.zeros(3), np.zeros(3))
    kind = "gauge" if names is not None else "point"
    shown = ", ".join(f"{kind} {names[k] if names is not None else int(k)} {_xyz(points[k])}" for k in idx[:5]) \
        + (f" and {len(idx) - 5} more" if len(idx) > 5 else "")
    warn(f"{len(idx)} {kind}{'s' if len(idx) > 1 else ''} outside the particles' extent {_xyz(lo)} - {_xyz(hi)} "
         f"of part {d.part}: {shown}; {what}")


def elevation_columns(d: PartData, cols, types=None, mks=None, coefmass=None, masslimit=None):
    """Surface z per column (list of (m_i, 3) arrays sorted by z) by the mass-threshold rule (module doc)."""
    c = d.constants
    dim = dim_of(c)
    coef = coefmass if coefmass is not None else (0.4 if dim == 2 else 0.5)
    limit = masslimit if masslimit is not None else coef * c["massfluid"] / c["dp"] ** dim
    sel = select(d, types if types is not None else TYPE_SETS["fluid"], mks)
    mass = d.mass()[sel]
    pos, mass, rho, _ = with_periodic_images(d.pos[sel], c, 2.0 * c["h"], mass, d.rhop[sel])
    pts = np.vstack(cols)
    cells = CellList(pos, 2.0 * c["h"], dim == 2)
    _, ms, _, _ = kernel_sums(pts, pos, mass / np.maximum(rho, 1e-12), mass, np.zeros((len(pos), 0)),
                              c["h"], dim == 2, cells, kernel=kernel_of(c))
    out, k0 = np.empty(len(cols)), 0
    for i, col in enumerate(cols):
        m = ms[k0:k0 + len(col)]
        k0 += len(col)
        out[i] = surface_from_mass(col[:, 2], m, limit)
    return out


def surface_from_mass(z, m, limit) -> float:
    wet = np.nonzero(m >= limit)[0]
    if len(wet) == 0:
        return float(z[0])
    a = wet[0]
    below = np.nonzero(m[a:] < limit)[0]
    if len(below) == 0:
        return float(z[-1])
    b = a + below[0]
    j = b - 1
    return float(z[j] + (m[j] - limit) / (m[j] - m[b]) * (z[b] - z[j]))
