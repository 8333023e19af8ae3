"""Particle shifting (solver.features.shifting, DualSPHysics's Shifting 1-3 with ShiftCoef and ShiftTFS).

* the pair loop's sums on a still tank at t = 0: inside the fluid grad C = 0 and div r = 2 (2D); at the free
  surface div r falls below ShiftTFS = 1.5; particles next to a wall are flagged (Shifting 1 ignores boundaries);
* a still tank stays still with shifting (dp 0.04, 1 s: largest displacement 0.139 dp, against 0.141 dp without);
* the issue's check on the dam break (dp 0.04, symplectic, Fourtakas DDT, 1 s): shifting lowers the density noise
  (rms of each particle's density minus the mean of its neighbours within 2 dp, a pressure-noise measure) and the
  clumping (1st percentile of the nearest-neighbour distance). Measured at t = 0.5, 0.75, 1.0 s: noise 0.520 /
  1.573 / 0.314 kg/m^3 with shifting against 0.796 / 2.460 / 0.462 without (-32 to -36 %); tolerance: the mean
  over those times at most 0.8 of the run without.
"""
from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial import cKDTree

from sphcli.io.partio import list_parts, read_particles
from sphcli.run.runner import Run
from sphcli.validation.cases import prepare

PARAMS = {"DensityDT": 2, "StepAlgorithm": 2}


def _run(tmp_path, case, tag, tmax, shifting, **kw):
    p = dict(PARAMS, TimeMax=tmax, TimeOut=tmax / 4, Shifting=shifting, ShiftTFS=1.5 if shifting else 0.0)
    out = prepare(case, tmp_path, tag, dp=0.04, parameters=p)
    run = Run(out, progress=False, log=lambda *a: None)
    return run, out


def test_pair_loop_sums_on_a_still_tank(tmp_path):
    run, _ = _run(tmp_path, "hydrostatic2d", "sums", 0.01, 1)
    sim = run.sim
    sim._interact(0.0, step_start=True)
    nb, n = sim.nbound, sim.n
    pos = sim.pos[nb:n]
    grad, det = sim.arrays["shiftgrad"][nb:n], sim.arrays["shiftdet"][nb:n]
    h, dp = sim.cfg.h, sim.cfg.dp
    zmax = pos[:, 2].max()
    inner = (pos[:, 0] > pos[:, 0].min() + 3 * h) & (pos[:, 0] < pos[:, 0].max() - 3 * h) \
        & (pos[:, 2] > pos[:, 2].min() + 3 * h) & (pos[:, 2] < zmax - 3 * h)
    assert inner.sum() > 50
    assert np.all(np.abs(grad[inner]) * dp < 1e-3)                     # a full, regular support: no gradient
    assert np.allclose(det[inner], 2.0, atol=0.05)                    # div r = dim inside the fluid
    top = pos[:, 2] > zmax - 0.5 * dp
    assert np.all(det[top] < 1.5)                                     # the free surface: below ShiftTFS
    near_wall = pos[:, 0] < pos[:, 0].min() + 0.5 * dp
    assert np.all(np.isnan(grad[near_wall, 0]))                       # Shifting 1: boundary neighbours cancel it


def test_still_tank_stays_still_with_shifting(tmp_path):
    run, out = _run(tmp_path, "hydrostatic2d", "still", 1.0, 1)
    run.run()
    parts = list_parts(out)
    init, last = read_particles(parts[0][1]), read_particles(parts[-1][1])
    fl0, fl1 = init.type == 3, last.type == 3
    i = np.searchsorted(last.idp, init.idp[fl0])
    disp = np.linalg.norm(last.pos[i] - init.pos[fl0], axis=1) / 0.04
    assert fl1.sum() == fl0.sum() and disp.max() < 0.2


def _noise(part, dp):
    fl = part.type == 3
    p = part.pos[fl][:, [0, 2]]
    rho = part.rhop[fl].astype(float)
    tree = cKDTree(p)
    nbrs = tree.query_ball_point(p, 2.0 * dp)
    rough = np.array([rho[i] - rho[[j for j in nb if j != i]].mean() if len(nb) > 1 else 0.0
                      for i, nb in enumerate(nbrs)])
    nn = tree.query(p, k=2)[0][:, 1] / dp
    return float(np.sqrt(np.mean(rough ** 2))), float(np.percentile(nn, 1))


@pytest.mark.validation     # 26 s (two dam-break runs): in make validate, out of the CI budget
def test_dam_break_noise_is_lower_with_shifting(tmp_path):
    res = {}
    for shifting in (0, 1):
        run, out = _run(tmp_path, "dambreak2d", f"db{shifting}", 1.0, shifting)
        run.run()
        res[shifting] = [_noise(read_particles(p), 0.04) for _, p in list_parts(out)[2:]]   # t = 0.5, 0.75, 1
    noise0 = np.mean([r[0] for r in res[0]])
    noise1 = np.mean([r[0] for r in res[1]])
    assert noise1 < 0.8 * noise0, (res[0], res[1])
    assert all(a[1] < b[1] for a, b in zip(res[0], res[1]))            # fewer clumped pairs at every time
