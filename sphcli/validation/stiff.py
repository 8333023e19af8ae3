"""Stiff and extreme settings on the 2D dam break: the run must finish without NaN, or stop with a diagnostic.

| name | change | expected |
|---|---|---|
| coefsound10 / coefsound80 | coefsound 10 (soft, large density variations) / 80 (stiff, small dt) | finishes |
| cfl0.05 / cfl0.4 | CFL number (0.4 with the symplectic integrator) | finishes |
| cfl0.4_verlet | CFL 0.4 with Verlet, beyond its stability limit (about 0.25 here) | exclusions recorded with their reason, no NaN |
| dambreak10m | the whole case scaled by 5: a 10 m high column | finishes |
| dtmin_too_large | DtMin = 3 h/c0, above the stable step | stops with the DtMin message, no NaN |

For each: steps, wall time, front position at the end, min/max density, excluded particles, outcome.
"""
from __future__ import annotations

import math
import time
from pathlib import Path

import numpy as np

from sphcli.errors import SimulationError
from sphcli.io.partio import TYPE_FLUID, list_parts, read_particles
from sphcli.run.runner import Run
from sphcli.validation.cases import prepare


def _scale_geometry(factor: float):
    def edit(root):
        special = root.find("execution/special")
        if special is not None:
            special.getparent().remove(special)
        d = root.find("casedef/geometry/definition")
        for tag in ("pointmin", "pointmax"):
            el = d.find(tag)
            for a in ("x", "z"):
                el.set(a, repr(float(el.get(a)) * factor))
        for box in root.iter("drawbox"):
            for tag in ("point", "size"):
                el = box.find(tag)
                for a in ("x", "z"):
                    el.set(a, repr(float(el.get(a)) * factor))
    return edit


def _no_gauges(root):
    special = root.find("execution/special")
    if special is not None:
        special.getparent().remove(special)


CASES = {
    "coefsound10": dict(constants={"coefsound": 10}),
    "coefsound80": dict(constants={"coefsound": 80}),
    "cfl0.05": dict(constants={"cflnumber": 0.05}),
    "cfl0.4": dict(constants={"cflnumber": 0.4}, parameters={"StepAlgorithm": 2}),
    "cfl0.4_verlet": dict(constants={"cflnumber": 0.4}),
    "dambreak10m": dict(scale=5.0),
    "dtmin_too_large": dict(dtmin_coef=3.0),
}


def run_case(name: str, workdir: Path, dp: float = 0.04, tmax: float = 0.3, threads=None) -> dict:
    spec = CASES[name]
    scale = spec.get("scale", 1.0)
    params = {"TimeMax": tmax * math.sqrt(scale), "TimeOut": 0.05 * math.sqrt(scale)}
    params.update(spec.get("parameters", {}))
    if "dtmin_coef" in spec:
        params["CoefDtMin"] = spec["dtmin_coef"]
    out = prepare("dambreak2d", workdir, f"stiff_{name}", dp=dp * scale, constants=spec.get("constants"),
                  parameters=params, xml_edit=_scale_geometry(scale) if scale != 1.0 else _no_gauges)
    run = Run(out, threads=threads, progress=False, log=lambda *a: None)
    t0 = time.perf_counter()
    outcome, message = "finished", ""
    try:
        run.run()
    except SimulationError as exc:
        outcome, message = "stopped", str(exc)
    wall = time.perf_counter() - t0
    last = read_particles(list_parts(out)[-1][1])
    fluid = last.type == TYPE_FLUID
    rho = last.rhop[fluid]
    finite = bool(np.all(np.isfinite(last.pos)) and np.all(np.isfinite(last.vel)) and np.all(np.isfinite(rho)))
    return {"case": name, "dp": dp * scale, "particles": run.sim.ntotal, "steps": run.sim.nstep, "wall_s": wall,
            "outcome": outcome, "message": message, "t_end": run.sim.time, "last_part": last.part,
            "last_part_finite": finite, "rho_min": float(rho.min()), "rho_max": float(rho.max()),
            "front_over_L": float(last.pos[fluid, 0].max() / scale), "excluded": run.sim.ntotal - run.sim.n,
            "diagnostic": (out / "Diagnostic.json").exists(), "outdir": str(out)}
