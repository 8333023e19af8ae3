"""Hydrostatic tank: 1 m of still water, DBC walls, 2 s (``cases/hydrostatic2d``).

Checks, at the end of the run: the pressure interpolated at probes on the tank's centre line (the case's kernel,
Shepard-normalised, as MeasureTool) against p = rho0 g depth, for 0.1 <= z <= 0.9 m (away from the bottom
layer); depth is measured from the free surface, the top fluid particle + dp/2. The largest fluid speed must stay
below 0.01 sqrt(g H), and no particle may be excluded.
"""
from __future__ import annotations

import math
import time
from pathlib import Path

import numpy as np

from sphcli.measure.core import measure_part
from sphcli.io.bi4 import open_parts
from sphcli.io.partio import TYPE_FLUID, list_parts
from sphcli.run.runner import Run
from sphcli.validation.cases import prepare

G = 9.81
H = 1.0
Z_PROBES = np.round(np.arange(0.1, 0.91, 0.1), 6)


def pressure_profile(outdir, part_path=None):
    """(z, p_sph, p_exact, vmax) at the last part (or the given one)."""
    path = part_path or list_parts(outdir)[-1][1]
    p = open_parts(path)[0][1]()              # with the case's kernel for the interpolation
    fluid = p.type == TYPE_FLUID
    dp = p.constants["dp"]
    top = float(p.pos[fluid, 2].max()) + 0.5 * dp
    xmid = 0.5 * (p.pos[fluid, 0].min() + p.pos[fluid, 0].max())
    pts = np.array([[xmid, float(p.constants.get("data2dposy", 0.0)), z] for z in Z_PROBES])
    press = measure_part(p, pts, ["press"], types={TYPE_FLUID})["press"]
    exact = p.constants["rhop0"] * G * (top - Z_PROBES)
    vmax = float(np.sqrt((p.vel[fluid].astype(np.float64) ** 2).sum(axis=1)).max())
    return Z_PROBES, press, exact, vmax, p.time


def run_case(dp: float, workdir: Path, threads=None, tmax=2.0, progress=False, log=lambda *a: None) -> dict:
    out = prepare("hydrostatic2d", workdir, f"hydrostatic_dp{dp:g}", dp=dp,
                  parameters={"TimeMax": tmax, "TimeOut": 0.1})
    run = Run(out, threads=threads, progress=progress, log=log)
    t0 = time.perf_counter()
    summary = run.run()
    wall = time.perf_counter() - t0
    z, p, exact, vmax, t = pressure_profile(out)
    rel = np.abs(p - exact) / exact
    return {"case": "hydrostatic2d", "dp": dp, "particles": run.sim.ntotal, "steps": summary["steps"],
            "wall_s": wall, "Mpsteps_per_s": summary["particle_steps_per_s"] / 1e6,
            "max_press_err": float(rel.max()), "vmax_over_sqrtgH": vmax / math.sqrt(G * H),
            "excluded": run.sim.ntotal - run.sim.n, "time": t, "outdir": str(out),
            "profile": (z, p, exact)}


def plot(rows, png: Path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(5, 4.5))
    for r in rows:
        z, p, exact = r["profile"]
        ax.plot(p / 1000, z, "o-", label=f"sphcli dp {r['dp']:g} ({r['wall_s']:.0f} s)")
    z, p, exact = rows[-1]["profile"]
    ax.plot(exact / 1000, z, "k--", label="rho0 g depth")
    ax.set_xlabel("pressure [kPa]")
    ax.set_ylabel("z [m]")
    ax.set_title("hydrostatic tank at t = 2 s")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)
