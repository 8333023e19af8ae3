"""The metrics a sweep scores its runs with: a registration table of name -> the project's own analysis.

A metric reads one finished run folder (gencase + run output) and returns one number, an error to minimise (the
Pareto plot puts it against wall time). Metrics of one family share one analysis per run (the piston flume's H and L
come from one fit), so a family is a function ``run folder -> {metric: value}`` and each name points at its key.
A new metric: write the family function over the validation or analysis code that computes it (no copy of it here)
and add its names to :data:`METRICS`. A name in :data:`NOT_IMPLEMENTED` is refused with its reason.
A cross-run metric (``crossrun=True``: E_v against the sweep's reference run) is not computed by the run's task but by
the engine once every task has finished (:mod:`sphcli.sweep.crossrun`); its ``family`` is None.
"""
from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

from sphcli.casedef.xmlutil import nearest


def _dambreak(run_dir: Path) -> dict:
    """Surge front against the experiments, as ``sph validate dambreak`` scores it."""
    from sphcli.validation import dambreak
    series = dambreak.front_series(run_dir)
    refs = dambreak.load_reference()
    return {"dambreak_front_mm": dambreak.front_error(series, refs["Martin & Moyce 1952"]),
            "dambreak_front_ko": dambreak.front_error(series, refs["Koshizuka & Oka 1996"])}


def _hydrostatic(run_dir: Path) -> dict:
    """Pressure profile and spurious speed at the last part, as ``sph validate hydrostatic`` scores them."""
    import numpy as np
    from sphcli.validation import hydrostatic
    _, press, exact, vmax, _ = hydrostatic.pressure_profile(run_dir)
    return {"hydrostatic_press_err": float(np.max(np.abs(press - exact) / exact)),
            "hydrostatic_vmax": vmax / math.sqrt(hydrostatic.G * hydrostatic.H)}


def _piston(run_dir: Path) -> dict:
    """Generated H and L of the case's piston against linear theory (``sph validate waves --check hl``), from the
    in-run free-surface gauges; the flume length is the initial fluid's extent."""
    import numpy as np
    from sphcli.casedef import load_resolved_case
    from sphcli.errors import UserError
    from sphcli.io.partio import TYPE_FLUID, read_particles
    from sphcli.validation import waves
    case = load_resolved_case(run_dir)
    if not case.wavepaddles.pistons:
        raise UserError("piston_H_err / piston_L_err: the case has no <wavepaddles><piston>", file=str(run_dir))
    p = case.wavepaddles.pistons[0]
    init = read_particles(case.particles_path)
    fluid_x = init.pos[init.type == TYPE_FLUID, 0]
    flume = float(np.max(fluid_x)) + 0.5 * float(case.constants["dp"])
    r = waves.analyse_flume(run_dir, p.waveheight, p.waveperiod, depth=p.depth, flume=flume, ramp=p.ramp,
                            start=p.start)
    return {"piston_H_err": abs(r["H_err"]), "piston_L_err": abs(r["L_err"])}


def _floating(run_dir: Path) -> dict:
    """The floating box's equilibrium against Archimedes (``sph validate floating``)."""
    from sphcli.validation import floating
    return {"floating_equilibrium_err": floating.equilibrium(run_dir)["err_over_height"]}


@dataclass(frozen=True)
class Metric:
    family: Callable[[Path], dict] | None
    description: str
    crossrun: bool = False


METRICS: dict[str, Metric] = {
    "dambreak_front_mm": Metric(_dambreak, "dam-break surge front, mean relative error vs Martin & Moyce (1952), "
                                "0.4 <= T <= 2.5 (cases/dambreak2d)"),
    "dambreak_front_ko": Metric(_dambreak, "dam-break surge front, mean relative error vs Koshizuka & Oka (1996), "
                                "0.4 <= T <= 2.5 (cases/dambreak2d)"),
    "hydrostatic_press_err": Metric(_hydrostatic, "hydrostatic tank, max |p - rho0 g depth| / (rho0 g depth) on the "
                                    "centre line, 0.1 <= z <= 0.9 m, last part (cases/hydrostatic2d)"),
    "hydrostatic_vmax": Metric(_hydrostatic, "hydrostatic tank, largest fluid speed / sqrt(g H), last part"),
    "piston_H_err": Metric(_piston, "piston flume, |H / H_target - 1| of the incident wave (in-run SWL gauges)"),
    "piston_L_err": Metric(_piston, "piston flume, |L / L_linear - 1| of the incident wave (in-run SWL gauges)"),
    "floating_equilibrium_err": Metric(_floating, "floating box, |z - z_Archimedes| / (H + dp) of the body's centre "
                                       "over its last heave period (cases/floating_box)"),
    "ciem_Ev": Metric(None, "cross-run: Altomare et al. (2023) App. B E_v = int |V - V_ref| dx / int |V_ref| dx, V(x) "
                      "the vertical mean of the time-averaged u at the in-run velocity gauges (CIEM: x 49-64 m, "
                      "below the trough), V_ref the sweep's reference run (finest dp or `reference`), not "
                      "measurements; [ev] period, t0 (12 s), nwaves, x", crossrun=True),
    "ciem_Ev_error": Metric(None, "cross-run: the same, mean_x |V - V_ref| [m/s] (the tables' 'Error')",
                            crossrun=True),
}

NOT_IMPLEMENTED = {
    "ciem_Ev_measured": "E_v against the CIEM measured velocity profiles (the paper's own score) needs the "
                        "measurements, which are not shipped (available on request, van der Zanden et al. 2018): "
                        "use ciem_Ev, scored against the sweep's finest run",
}


def crossrun_names(names) -> list[str]:
    """The cross-run metrics among ``names`` (spec order)."""
    return [n for n in names if METRICS[n].crossrun]


def per_run_names(names) -> list[str]:
    """The metrics among ``names`` that a run's task computes."""
    return [n for n in names if not METRICS[n].crossrun]


def check_metric(name: str) -> str | None:
    """Why ``name`` cannot be used as a metric, or None."""
    if name in METRICS:
        return None
    if name in NOT_IMPLEMENTED:
        return f"metric {name!r}: {NOT_IMPLEMENTED[name]}"
    return (f"unknown metric {name!r}{nearest(name, list(METRICS) + list(NOT_IMPLEMENTED))}; known: "
            f"{', '.join(METRICS)}")


def compute(names, run_dir) -> dict:
    """{name: value} for the metrics ``names`` of a finished run (each family computed once)."""
    run_dir = Path(run_dir)
    cache, out = {}, {}
    for name in per_run_names(names):
        family = METRICS[name].family
        if family not in cache:
            with warnings.catch_warnings():      # a run too short for the metric gives NaN, said in the table
                warnings.simplefilter("ignore", RuntimeWarning)
                cache[family] = family(run_dir)
        out[name] = float(cache[family][name])
    return out
