"""In-run gauges (``<execution><special><gauges>`` of the case XML), sampled by ``sph run`` during the simulation.

The driver's contract::

    g = InRunGauges.from_xml(gauges_element, constants, outdir)   # None when the case has no <gauges>
    ...each step, after the particles are updated to time t:
    if g is not None and t >= g.next_time():
        g.sample(t, pos, vel, rhop, is_fluid)      # (n,3) float64, (n,3), (n,), (n,) bool; any order
    ...at each part (and at the end):  g.flush()   # writes outdir/GaugesSWL_<name>.csv ... atomically
    ...on resume from time t0:         g.truncate_after(t0)   # reloads the CSVs, drops samples after t0

``constants`` needs dp, h, massfluid, data2d; optional timeout and timemax (TimeOut / TimeMax: computedt and
outputdt default to TimeOut as in DualSPHysics; without timeout they default to 0, every call).

XML (DualSPHysics's names): ``<default>`` with computedt value, computetime start end, output value (default false:
as in DualSPHysics, gauges write CSVs only with ``<output value="true"/>``), outputdt value, outputtime start end;
each gauge may override them. Gauges:

* ``<swl name>``: point0, point2, pointdp (coefdp | value; default coefdp 0.5), masslimit (coef | value; default coef
  0.4 in 2D, 0.5 in 3D). Samples the line point0 -> point2 every pointdp; the kernel-summed fluid mass
  M = sum_j m_j W is compared with the limit (coef * massfluid, or value [kg], divided by dp^dim). From point0, the
  first point where M reaches the limit is found, then the first one beyond it where M falls below; the surface
  point is interpolated linearly between them (a line that never reaches the limit reports point0, one that never
  falls below reports point2). Same rule as ``sph gauge`` / ``sph measure --elevation``.
* ``<velocity name><point x y z/>``: Shepard-interpolated fluid velocity (kernel sum >= 0.5, else 0).
* ``<maxz name>``: point0, height (value), distlimit (coefdp | value, default coefdp 1): the highest fluid particle
  within distlimit (horizontally) of the vertical line from point0 up to point0.z + height (point0.z if none).
* ``<force>``: NotSupportedError for now.

CSV files (semicolon, DualSPHysics-like names): ``GaugesSWL_<name>.csv`` (time [s];swlx [m];swly [m];swlz [m];
pos0x..pos2z), ``GaugesVel_<name>.csv`` (time [s];velx [m/s];vely [m/s];velz [m/s];posx [m];posy [m];posz [m]),
``GaugesMaxZ_<name>.csv`` (time [s];zmax [m];posx [m];posy [m];posz [m]).

Cost: fluid particles in the bounding box of all gauge points (+2h) are counting-sorted into 2h cells (O(n)) and the
numba kernel sum visits only neighbour cells of each sample point.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from sphcli.errors import CaseError, NotSupportedError
from sphcli.io.atomic import atomic_write_text
from sphcli.measure.csvio import fmt
from sphcli.measure.kernel import CellList, kernel_sums

_EPS = 1e-9


def _f(el, attr, default=None, what=None):
    if el is None:
        return default
    v = el.get(attr)
    if v is None:
        return default
    try:
        return float(v)
    except ValueError:
        raise CaseError(f"attribute {attr}={v!r} is not a number", element=what or el.tag,
                        line=getattr(el, "sourceline", None)) from None


def _point(el, what):
    if el is None:
        raise CaseError("missing point", element=what)
    return np.array([_f(el, "x", 0.0), _f(el, "y", 0.0), _f(el, "z", 0.0)])


def _bool(el, default):
    if el is None or el.get("value") is None:
        return default
    return el.get("value").strip().lower() in ("1", "true", "yes")


@dataclass
class _Timing:
    computedt: float
    cstart: float
    cend: float
    output: bool
    outputdt: float
    ostart: float
    oend: float

    @classmethod
    def parse(cls, el, base: "_Timing"):
        if el is None:
            return base
        ct, ot = el.find("computetime"), el.find("outputtime")
        return cls(_f(el.find("computedt"), "value", base.computedt), _f(ct, "start", base.cstart),
                   _f(ct, "end", base.cend), _bool(el.find("output"), base.output),
                   _f(el.find("outputdt"), "value", base.outputdt), _f(ot, "start", base.ostart),
                   _f(ot, "end", base.oend))


@dataclass
class _Gauge:
    kind: str            # swl | vel | maxz
    name: str
    timing: _Timing
    points: np.ndarray   # sample points (m, 3)
    info: dict = field(default_factory=dict)
    times: list = field(default_factory=list)
    rows: list = field(default_factory=list)
    next_due: float = 0.0
    last_t: float = -math.inf

    @property
    def filename(self):
        return {"swl": "GaugesSWL", "vel": "GaugesVel", "maxz": "GaugesMaxZ"}[self.kind] + f"_{self.name}.csv"

    @property
    def header(self):
        if self.kind == "swl":
            return ["time [s]", "swlx [m]", "swly [m]", "swlz [m]", "pos0x [m]", "pos0y [m]", "pos0z [m]",
                    "pos2x [m]", "pos2y [m]", "pos2z [m]"]
        if self.kind == "vel":
            return ["time [s]", "velx [m/s]", "vely [m/s]", "velz [m/s]", "posx [m]", "posy [m]", "posz [m]"]
        return ["time [s]", "zmax [m]", "posx [m]", "posy [m]", "posz [m]"]

    def schedule_after(self, t):
        tm = self.timing
        self.last_t = t
        if tm.computedt <= 0:
            self.next_due = t
        else:
            k = math.floor((t - tm.cstart) / tm.computedt + 1e-6) + 1
            self.next_due = tm.cstart + max(k, 0) * tm.computedt

    def due(self, t):
        tm = self.timing
        if t < tm.cstart - _EPS or t > tm.cend + _EPS or t <= self.last_t:
            return False
        return t >= self.next_due - _EPS * max(1.0, abs(t))

    def next_time(self):
        tm = self.timing
        if self.next_due > tm.cend + _EPS:
            return math.inf
        return max(self.next_due, tm.cstart)


class InRunGauges:
    """Gauges sampled during the run; see the module docstring for the XML, the API and the CSV files."""

    def __init__(self, gauges, constants, outdir):
        self.gauges: list[_Gauge] = gauges
        self.c = dict(constants)
        self.outdir = Path(outdir)
        self.dim = 2 if bool(self.c.get("data2d", False)) else 3
        self.h = float(self.c["h"])
        self.dp = float(self.c["dp"])
        self.massfluid = float(self.c["massfluid"])
        allp = [g.points for g in gauges]
        self._pts = np.vstack(allp) if allp else np.zeros((0, 3))
        self._lo = self._pts.min(axis=0) - 2.0 * self.h if len(self._pts) else None
        self._hi = self._pts.max(axis=0) + 2.0 * self.h if len(self._pts) else None
        self._maxz_reach = max([g.info.get("distlimit", 0.0) for g in gauges if g.kind == "maxz"] + [0.0])

    # ------------------------------------------------------------------ construction
    @classmethod
    def from_xml(cls, gauges_element, constants, outdir):
        if gauges_element is None:
            return None
        c = constants
        for key in ("dp", "h", "massfluid"):
            if key not in c:
                raise CaseError(f"in-run gauges need the case constant {key!r}", element="gauges")
        dp = float(c["dp"])
        dim = 2 if bool(c.get("data2d", False)) else 3
        tout = float(c.get("timeout", c.get("TimeOut", 0.0)) or 0.0)
        tmax = float(c.get("timemax", c.get("TimeMax", math.inf)) or math.inf)
        base = _Timing(tout, 0.0, tmax, False, tout, 0.0, tmax)
        base = _Timing.parse(gauges_element.find("default"), base)
        gauges, names = [], set()
        for el in gauges_element:
            tag = el.tag if isinstance(el.tag, str) else ""
            if tag in ("default", "") or tag.startswith("_"):
                continue
            name = el.get("name")
            if not name:
                raise CaseError("gauge needs a name attribute", element=tag, line=getattr(el, "sourceline", None))
            if (tag, name) in names:
                raise CaseError(f"duplicate gauge name {name!r}", element=tag, line=getattr(el, "sourceline", None))
            names.add((tag, name))
            timing = _Timing.parse(el, base)
            if tag == "swl":
                p0, p2 = _point(el.find("point0"), "swl/point0"), _point(el.find("point2"), "swl/point2")
                pd = el.find("pointdp")
                step = _f(pd, "value", None) or (_f(pd, "coefdp", 0.5) * dp)
                if step <= 0:
                    raise CaseError("pointdp must be positive", element="swl/pointdp")
                length = float(np.linalg.norm(p2 - p0))
                if length <= 0:
                    raise CaseError(f"swl gauge {name!r}: point0 and point2 are the same point; a free-surface gauge "
                                    "needs a line (one point would return a constant)", element="swl",
                                    line=getattr(el, "sourceline", None))
                n = int(math.floor(length / step + 1e-9)) + 1
                s = np.minimum(np.arange(n) * step, length)
                if s[-1] < length - 1e-12:
                    s = np.append(s, length)
                pts = p0 + np.outer(s / length, p2 - p0)
                ml = el.find("masslimit")
                mass = _f(ml, "value", None)
                if mass is None:
                    mass = _f(ml, "coef", 0.4 if dim == 2 else 0.5) * float(c["massfluid"])
                gauges.append(_Gauge("swl", name, timing, pts, {"p0": p0, "p2": p2, "s": s,
                                                                 "limit": mass / dp ** dim}))
            elif tag == "velocity":
                gauges.append(_Gauge("vel", name, timing, _point(el.find("point"), "velocity/point")[None, :]))
            elif tag == "maxz":
                p0 = _point(el.find("point0"), "maxz/point0")
                height = _f(el.find("height"), "value", None)
                if height is None:
                    raise CaseError(f"maxz gauge {name!r} needs <height value>", element="maxz")
                dl = el.find("distlimit")
                dist = _f(dl, "value", None) or _f(dl, "coefdp", 1.0) * dp
                gauges.append(_Gauge("maxz", name, timing, np.array([p0, p0 + [0, 0, height]]),
                                     {"p0": p0, "height": height, "distlimit": dist}))
            elif tag == "force":
                raise NotSupportedError("force gauges are not supported yet", element="gauges/force",
                                        line=getattr(el, "sourceline", None))
            else:
                raise CaseError(f"unknown gauge type <{tag}> (swl, velocity, maxz, force)", element="gauges",
                                line=getattr(el, "sourceline", None))
        for g in gauges:
            g.next_due = g.timing.cstart
        return cls(gauges, constants, outdir)

    # ------------------------------------------------------------------ sampling
    def next_time(self) -> float:
        """Earliest simulated time at which some gauge is due (inf when none will be)."""
        return min([g.next_time() for g in self.gauges] + [math.inf])

    def sample(self, t, pos, vel, rhop, is_fluid) -> None:
        """Evaluate every gauge due at time t from the particle arrays (any order; only fluid particles count)."""
        due = [g for g in self.gauges if g.due(t)]
        if not due:
            return
        pos = np.asarray(pos, dtype=np.float64)
        fl = np.asarray(is_fluid, dtype=bool).copy()
        if self._lo is not None:
            reach = np.array([self._maxz_reach, self._maxz_reach, 0.0])
            lo = self._lo - reach
            hi = self._hi + reach
            inbox = np.all((pos >= lo) & (pos <= hi), axis=1) if self.dim == 3 else \
                (pos[:, 0] >= lo[0]) & (pos[:, 0] <= hi[0]) & (pos[:, 2] >= lo[2])
            fl &= inbox
        idx = np.nonzero(fl)[0]
        p = pos[idx]
        rho = np.asarray(rhop, dtype=np.float64)[idx]
        v = np.asarray(vel, dtype=np.float64)[idx]
        mass = np.full(len(idx), self.massfluid)
        vol = mass / np.maximum(rho, 1e-12)
        cells = CellList(p, 2.0 * self.h, self.dim == 2)
        need_pts = [g for g in due if g.kind in ("swl", "vel")]
        if need_pts:
            pts = np.vstack([g.points for g in need_pts])
            s0, ms, fs, _ = kernel_sums(pts, p, vol, mass, v, self.h, self.dim == 2, cells)
        k0 = 0
        for g in due:
            if g.kind == "swl":
                m = ms[k0:k0 + len(g.points)]
                k0 += len(g.points)
                row = list(self._swl_point(g, m)) + list(g.info["p0"]) + list(g.info["p2"])
            elif g.kind == "vel":
                sk, fk = s0[k0], fs[k0]
                k0 += 1
                vv = fk / sk if sk >= 0.5 else np.zeros(3)
                row = list(vv) + list(g.points[0])
            else:
                p0, dl = g.info["p0"], g.info["distlimit"]
                dh = np.hypot(p[:, 0] - p0[0], p[:, 1] - p0[1]) if self.dim == 3 else np.abs(p[:, 0] - p0[0])
                sel = (dh <= dl) & (p[:, 2] >= p0[2]) & (p[:, 2] <= p0[2] + g.info["height"])
                zmax = float(p[sel, 2].max()) if np.any(sel) else float(p0[2])
                row = [zmax] + list(p0)
            g.times.append(float(t))
            g.rows.append(row)
            g.schedule_after(t)

    @staticmethod
    def _swl_point(g, m):
        lim, s, p0, p2 = g.info["limit"], g.info["s"], g.info["p0"], g.info["p2"]
        wet = np.nonzero(m >= lim)[0]
        if len(wet) == 0:
            sv = s[0]
        else:
            a = wet[0]
            below = np.nonzero(m[a:] < lim)[0]
            if len(below) == 0:
                sv = s[-1]
            else:
                b = a + below[0]
                j = b - 1
                sv = s[j] + (m[j] - lim) / (m[j] - m[b]) * (s[b] - s[j])
        L = s[-1]
        return p0 + (p2 - p0) * (sv / L)

    # ------------------------------------------------------------------ output
    def _selected_rows(self, g):
        tm = g.timing
        out, nxt = [], -math.inf
        for t, r in zip(g.times, g.rows):
            if t < tm.ostart - _EPS or t > tm.oend + _EPS:
                continue
            if tm.outputdt > 0 and t < nxt - _EPS:
                continue
            out.append((t, r))
            if tm.outputdt > 0:
                nxt = tm.ostart + (math.floor((t - tm.ostart) / tm.outputdt + 1e-6) + 1) * tm.outputdt
        return out

    def flush(self) -> list[Path]:
        """Write the CSV of every gauge with output enabled (atomically: never a partial file)."""
        written = []
        for g in self.gauges:
            if not g.timing.output:
                continue
            lines = [";".join(g.header)]
            for t, r in self._selected_rows(g):
                lines.append(";".join([fmt(t, 9)] + [fmt(x, 7) for x in r]))
            path = self.outdir / g.filename
            atomic_write_text(path, "\n".join(lines) + "\n")
            written.append(path)
        return written

    def truncate_after(self, t) -> None:
        """Resume at time t: reload the existing CSVs, drop samples after t and reschedule from there."""
        for g in self.gauges:
            path = self.outdir / g.filename
            times, rows = [], []
            if path.is_file():
                for line in path.read_text().splitlines()[1:]:
                    if not line.strip():
                        continue
                    vals = [float(x) for x in line.split(";")]
                    if vals[0] <= t + _EPS:
                        times.append(vals[0])
                        rows.append(vals[1:])
            else:
                keep = [k for k, tt in enumerate(g.times) if tt <= t + _EPS]
                times = [g.times[k] for k in keep]
                rows = [g.rows[k] for k in keep]
            g.times, g.rows = times, rows
            if times:
                g.schedule_after(times[-1])
            else:
                g.last_t = -math.inf
                g.next_due = g.timing.cstart
