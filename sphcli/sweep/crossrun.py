"""Cross-run metrics: scores of a run against another run of the same sweep (the reference), computed by the engine
once every task has finished, from the run folders alone (no simulation).

``ciem_Ev`` / ``ciem_Ev_error`` are Altomare et al. (2023) Appendix B's E_v and its dimensional error (Tables B.1,
B.2) with the sweep's reference run in place of the measured profiles, which are not available to us (they are "on
request", van der Zanden et al. 2018). What they are computed on:

* input: the run's in-run velocity gauges, ``GaugesVel_<name>.csv`` in the run folder (``<gauges><velocity>``, the
  CIEM case's points every 0.5 m on x = 49..64 m and every 0.1 m from 0.1 m above the bed up to z = -0.35 m, below
  the wave trough: where the paper's LDA/ADV profiles are). A point with no fluid around it reads 0, as the gauge
  writes it.
* time window: the time average of the horizontal velocity u over N whole wave periods after ``t0``
  (:func:`sphcli.analysis.averaging.time_average`); T is the case's piston wave period unless ``[ev] period`` is
  given, t0 = 12 s by default (the 2-period ramp; the Makefile's T0) and N the whole periods the reference has
  after t0, the same window for every run. The gauges' last sample comes one output interval before TimeMax
  (~35.975 s in a 36 s run), so the CIEM spec takes t0 = 11.9 s: 4 periods, 11.9-35.9 s. The paper averages 23
  periods after 60 s of 200 s.
* profiles: u_mean(x, z) per point, written to ``EvProfiles.csv`` in the run folder (``sph analyse profiles``'s
  columns, so ``sph analyse ev RUN/EvProfiles.csv REF/EvProfiles.csv`` gives the same numbers).
* E_v: V(x) = the vertical mean of u_mean over the points at x (:func:`sphcli.analysis.fields.vertical_average`),
  E_v = int |V - V_ref| dx / int |V_ref| dx and error = mean_x |V - V_ref| [m/s] over the x range of the points
  (optionally ``[ev] x = [xmin, xmax]``): :func:`sphcli.analysis.fields.ev_metric`, the function of ``sph analyse
  ev``. Every run must have the reference's points; the reference scores 0.

The reference is the run the spec names (``reference = {dp = 0.1, Visco = 0.028}``: the one run with those
values) or else the run with the smallest dp (it must be the only one).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from sphcli.errors import UserError

VEL_PREFIX = "GaugesVel_"
PROFILES = "EvProfiles.csv"
NO_MEASUREMENTS = "against the reference run, not measurements (no measured profiles are available)"
EV_KEYS = ("period", "t0", "nwaves", "x")
EV_T0 = 12.0


@dataclass(frozen=True)
class EvWindow:
    """The averaging window and x range shared by every run of a sweep."""
    period: float | None = None      # None: the case's piston wave period
    t0: float = EV_T0
    nwaves: int | None = None        # None: the reference's whole periods after t0
    x: tuple | None = None           # (xmin, xmax) or None: every point


@dataclass
class Profiles:
    """Time-averaged velocity at the gauge points of one run: x, z, u_mean, w_mean (one entry per point)."""
    run_dir: Path
    names: list
    x: np.ndarray
    z: np.ndarray
    u: np.ndarray
    w: np.ndarray
    period: float
    nwaves: int


def _velocity_gauges(run_dir: Path) -> dict:
    """{gauge name: path} of the run's in-run velocity gauge CSVs."""
    return {p.name[len(VEL_PREFIX):-len(".csv")]: p for p in sorted(run_dir.glob(f"{VEL_PREFIX}*.csv"))}


def _case_period(run_dir: Path) -> float:
    from sphcli.casedef import load_resolved_case
    try:
        case = load_resolved_case(run_dir)
    except UserError as exc:
        raise UserError(f"ciem_Ev needs the wave period: the run's case cannot be read ({exc.format()}); give "
                        f"[ev] period = T in the spec", file=str(run_dir)) from None
    pistons = case.wavepaddles.pistons if case.wavepaddles is not None else []
    if not pistons:
        raise UserError("ciem_Ev needs the wave period: the case has no <wavepaddles><piston>; give [ev] period = T "
                        "in the spec", file=str(run_dir))
    return float(pistons[0].waveperiod)


def time_averaged_profiles(run_dir, window: EvWindow, names=None) -> Profiles:
    """u_mean, w_mean at each velocity gauge of a run (only ``names`` when given: a missing one is an error naming
    the run folder and the file), over the window's whole periods."""
    from sphcli.analysis import averaging
    from sphcli.analysis.io import read_table
    run_dir = Path(run_dir)
    found = _velocity_gauges(run_dir)
    if names is None:
        if not found:
            raise UserError(f"no {VEL_PREFIX}*.csv: ciem_Ev scores the in-run velocity gauges (<gauges><velocity> "
                            f"with <output value=\"true\"/>); did the run keep them (the spec's drop)?",
                            file=str(run_dir))
        names = list(found)
    missing = [n for n in names if n not in found]
    if missing:
        raise UserError(f"{VEL_PREFIX}{missing[0]}.csv is missing ({len(missing)} of the reference run's "
                        f"{len(names)} velocity gauges missing): E_v compares the run's gauges with the reference's",
                        file=str(run_dir))
    period = window.period if window.period is not None else _case_period(run_dir)
    x, z, u, w, nwaves = [], [], [], [], window.nwaves
    for name in names:
        path = found[name]
        tab = read_table(path, need=("time", "velx", "velz", "posx", "posz"))
        if len(tab["time"]) < 2:
            raise UserError("fewer than 2 samples: the run is too short for ciem_Ev", file=str(path))
        try:
            ub = averaging.time_average(tab["time"], tab["velx"], period, window.t0, nwaves)
            wb = averaging.time_average(tab["time"], tab["velz"], period, window.t0, nwaves)
        except UserError as exc:
            raise UserError(f"ciem_Ev time average (T {period:g} s, t0 {window.t0:g} s): {exc.message}",
                            file=str(path)) from None
        if nwaves is None:       # the first gauge fixes N for the others (and, from the reference, the other runs)
            nwaves = int(math.floor((tab["time"][-1] - window.t0) / period + 1e-9))
        x.append(tab["posx"][0])
        z.append(tab["posz"][0])
        u.append(ub)
        w.append(wb)
    return Profiles(run_dir, list(names), np.array(x), np.array(z), np.array(u), np.array(w), period, int(nwaves))


def write_profiles(p: Profiles) -> Path:
    """``EvProfiles.csv`` in the run folder, the columns of ``sph analyse profiles`` (x;z;u_mean;w_mean)."""
    from sphcli.analysis.io import write_table
    path = p.run_dir / PROFILES
    write_table(path, ["x [m]", "z [m]", "u_mean [m/s]", "w_mean [m/s]"], [p.x, p.z, p.u, p.w])
    return path


def _in_range(p: Profiles, x_range):
    if x_range is None:
        return np.ones(len(p.x), bool)
    return (p.x >= x_range[0] - 1e-9) & (p.x <= x_range[1] + 1e-9)


def ev_between(run: Profiles, ref: Profiles, x_range=None) -> dict:
    """{ciem_Ev, ciem_Ev_error} of a run's profiles against the reference's (same gauge points)."""
    from sphcli.analysis import fields
    at = {n: k for k, n in enumerate(run.names)}
    idx = np.array([at[n] for n in ref.names])
    moved = np.nonzero((np.abs(run.x[idx] - ref.x) > 1e-6) | (np.abs(run.z[idx] - ref.z) > 1e-6))[0]
    if len(moved):
        k = moved[0]
        raise UserError(f"{VEL_PREFIX}{ref.names[k]}.csv is at (x {run.x[idx[k]]:g}, z {run.z[idx[k]]:g}), the "
                        f"reference's at (x {ref.x[k]:g}, z {ref.z[k]:g}): E_v compares the same points",
                        file=str(run.run_dir))
    sel = _in_range(ref, x_range)
    if not np.any(sel):
        raise UserError(f"no velocity gauge within [ev] x = {list(x_range)}", file=str(ref.run_dir))
    xr, Vr = fields.vertical_average(ref.x[sel], ref.z[sel], ref.u[sel])
    xs, Vs = fields.vertical_average(ref.x[sel], ref.z[sel], run.u[idx][sel])
    ev, err = fields.ev_metric(xr, Vr, xs, Vs)
    return {"ciem_Ev": ev, "ciem_Ev_error": err}


def select_reference(params_list, reference: dict | None, spec_path=None) -> int:
    """Index of the reference run: the one whose parameters include all of ``reference``, or else the one with the
    smallest dp. UserError naming the spec's ``reference`` when none or several match."""
    if reference:
        hits = [i for i, p in enumerate(params_list)
                if all(k in p and p[k] == v for k, v in reference.items())]
        want = ", ".join(f"{k} = {v!r}" for k, v in reference.items())
        if not hits:
            raise UserError(f"reference: no run has {want}", file=None if spec_path is None else str(spec_path))
        if len(hits) > 1:
            raise UserError(f"reference: {len(hits)} runs have {want} (runs {', '.join(str(i + 1) for i in hits)}): "
                            f"add the parameters that tell them apart", file=None if spec_path is None
                            else str(spec_path))
        return hits[0]
    if not params_list or any("dp" not in p for p in params_list):
        raise UserError("reference: the runs do not all set dp, so the finest run is unknown: name the reference "
                        "run, e.g. reference = {dp = 0.1}", file=None if spec_path is None else str(spec_path))
    finest = min(p["dp"] for p in params_list)
    hits = [i for i, p in enumerate(params_list) if p["dp"] == finest]
    if len(hits) > 1:
        raise UserError(f"reference: {len(hits)} runs have the smallest dp {finest:g}: name one, e.g. reference = "
                        f"{{dp = {finest:g}, Visco = ...}}", file=None if spec_path is None else str(spec_path))
    return hits[0]


def score(results, run_dirs, names, ref_index: int, window: EvWindow, log=print) -> list[str]:
    """Add the cross-run metrics ``names`` to each finished run's ``metrics`` (in place; the reference scores 0) and
    return the notes for the summary (the first says what the reference is). A run whose inputs cannot be read gets
    None and its error in ``reason`` (and ``log``)."""
    if not names:
        return []
    ref, ref_dir = results[ref_index], Path(run_dirs[ref_index])
    about = f"{', '.join(names)} {NO_MEASUREMENTS}: reference run {ref['run_id']}"
    for r in results:
        if r.get("status") == "done":
            r.setdefault("metrics", {}).update({n: None for n in names})
    if ref.get("status") != "done":
        return [f"{about} is {str(ref.get('status', 'not run')).upper()}: nothing scored"]
    try:
        ref_p = time_averaged_profiles(ref_dir, window)
        write_profiles(ref_p)
    except UserError as exc:
        ref["reason"] = " ".join(exc.format().split())
        return [f"{about}: not scored: {ref['reason']}"]
    same = EvWindow(ref_p.period, window.t0, ref_p.nwaves, window.x)
    notes = [f"{about} (u averaged over {ref_p.nwaves} periods of {ref_p.period:g} s after t0 = {window.t0:g} s, "
             f"{len(ref_p.names)} velocity gauges" + (f", x {window.x[0]:g}..{window.x[1]:g} m" if window.x else "")
             + ")"]
    for r, d in zip(results, run_dirs):
        if r.get("status") != "done":
            continue
        try:
            p = ref_p if Path(d) == ref_dir else time_averaged_profiles(d, same, ref_p.names)
            if p is not ref_p:
                write_profiles(p)
            values = ev_between(p, ref_p, window.x)
        except UserError as exc:
            msg = " ".join(exc.format().split())
            r["reason"] = msg
            notes.append(f"{r['run_id']}: not scored: {msg}")
            log(notes[-1])
            continue
        r["metrics"].update({n: (values[n] if math.isfinite(values[n]) else None) for n in names})
    return notes
