"""mDBC hydrostatic tank (cases/hydrostatic2d_mdbc, 4 wall layers): the pressure interpolated at probes (as
MeasureTool) is within 2% of rho0 g depth from the first fluid layer to z = 0.9 m, on the centre line and on the
first fluid column next to each wall, averaged over t in [1.0, 1.5] s (the acoustic ringing of the initial state,
period 4H/c0 = 0.065 s, averages out); the fluid speed stays below 0.01 sqrt(g H); nothing is excluded."""
import math
import time

import numpy as np

from sphcli.measure.core import measure_part
from sphcli.io.partio import TYPE_FLUID, list_parts, read_particles
from sphcli.run.runner import Run
from sphcli.validation.cases import prepare

DP = 0.04


def test_hydrostatic_mdbc_pressure_up_to_the_wall(tmp_path):
    out = prepare("hydrostatic2d_mdbc", tmp_path, "hm", dp=DP, parameters={"TimeMax": 1.5, "TimeOut": 0.025})
    run = Run(out, threads=1, progress=False, log=lambda *a: None)
    t0 = time.perf_counter()
    run.run()
    wall = time.perf_counter() - t0
    zs = np.r_[DP, np.arange(0.1, 0.91, 0.1)]
    cols = {"centre": 0.5, "left wall": DP, "right wall": 1.0 - DP}
    acc = {k: [] for k in cols}
    ref = []
    vmax = 0.0
    for _, path in list_parts(out):
        p = read_particles(path)
        if p.time < 1.0 - 1e-9:
            continue
        fluid = p.type == TYPE_FLUID
        top = float(p.pos[fluid, 2].max()) + 0.5 * DP
        ref.append(1000.0 * 9.81 * (top - zs))
        for k, x in cols.items():
            pts = np.column_stack([np.full_like(zs, x), np.zeros_like(zs), zs])
            acc[k].append(measure_part(p, pts, ["press"], types={TYPE_FLUID})["press"])
        vmax = max(vmax, float(np.sqrt((p.vel[fluid].astype(float) ** 2).sum(1)).max()))
    exact = np.mean(ref, axis=0)
    errs = {k: np.abs(np.mean(v, axis=0) - exact) / exact for k, v in acc.items()}
    worst = max(float(e.max()) for e in errs.values())
    print(f"\nhydrostatic2d_mdbc dp {DP}: {run.sim.ntotal} particles ({run.sim.nbound} boundary), max pressure error "
          f"{100 * worst:.2f}% (" + ", ".join(f"{k} {100 * e.max():.2f}%" for k, e in errs.items()) +
          f"), vmax/sqrt(gH) {vmax / math.sqrt(9.81):.4f}, wall {wall:.1f} s")
    assert worst < 0.02
    assert vmax < 0.01 * math.sqrt(9.81 * 1.0)
    assert run.sim.n == run.sim.ntotal
