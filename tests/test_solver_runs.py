"""Runs of the solver through the CLI pipeline (gencase -> run) at coarse dp: physics, guards, files, resume."""
import json
import math
import subprocess
import sys
import time

import numpy as np
import pytest

from sphcli.io.partio import list_parts, read_particles
from sphcli.run.runner import Run
from sphcli.validation import dambreak, hydrostatic


def quiet_run(outdir, **kw):
    r = Run(outdir, progress=False, log=lambda *a: None, **kw)
    r.run()
    return r


def test_dambreak_front_against_experiments(tmp_path):
    # dp 0.04 (1501 particles) to T = 2.5. Measured here: 12.5% vs Martin & Moyce, 8.8% vs Koshizuka & Oka.
    # The targets at dp 0.01 (20% and 15%) bound the coarse run too: WCSPH fronts run 5-15% ahead.
    row = dambreak.run_case(0.04, tmp_path, threads=2)
    assert row["excluded"] == 0
    assert row["err_martin_moyce"] < 0.20
    assert row["err_koshizuka_oka"] < 0.15
    # the front must be ahead of the experiment (WCSPH without gate), not behind: mean signed error > 0
    s = row["series"]
    ref = dambreak.load_reference()["Koshizuka & Oka 1996"]
    sel = (ref[:, 0] >= 0.4) & (ref[:, 0] <= 2.5)
    zs = np.interp(ref[sel, 0], s[:, 0] * math.sqrt(2 * 9.81), s[:, 1])
    assert np.mean(zs - ref[sel, 1]) > 0


def test_symplectic_and_verlet_agree(dambreak_case):
    a = quiet_run(dambreak_case("v", parameters={"StepAlgorithm": 1, "TimeMax": 0.2}))
    b = quiet_run(dambreak_case("s", parameters={"StepAlgorithm": 2, "TimeMax": 0.2}))
    fa = dambreak.front_series(a.outdir)[-1, 1]
    fb = dambreak.front_series(b.outdir)[-1, 1]
    assert abs(fa - fb) / fa < 0.02     # two second-order integrators, same physics: fronts within 2%


def test_hydrostatic_tank(tmp_path):
    # 1 m still water, 3 DBC layers, 2 s at dp 0.04: pressure within 2% of rho g depth at 0.1..0.9 m,
    # spurious speed below 0.01 sqrt(gH), nothing excluded (issue targets)
    row = hydrostatic.run_case(0.04, tmp_path, threads=2)
    assert row["excluded"] == 0
    assert row["max_press_err"] < 0.02
    assert row["vmax_over_sqrtgH"] < 0.01


@pytest.mark.parametrize("params", [{"ViscoTreatment": 2, "Visco": 1e-6, "DensityDT": 3, "StepAlgorithm": 2},
                                    {"Kernel": 1, "DensityDT": 1}, {"DensityDT": 0}])
def test_other_models_run_clean(dambreak_case, params):
    # laminar+SPS with Fourtakas full (the one-pass loop), cubic spline + Molteni, no DDT (the 2D symmetric loop):
    # 0.1 s of dam break, finite and nothing lost. Each model set is one more compilation of the pair loop (20-40 s
    # of one core from an empty cache), so Fourtakas full rides with SPS; the 2D loop's DDT with no boundary drop
    # is Molteni's path, and the Fourtakas function is the default scene's.
    r = quiet_run(dambreak_case("m", parameters=params))
    p = read_particles(list_parts(r.outdir)[-1][1])
    assert np.isfinite(p.pos).all() and np.isfinite(p.rhop).all()
    assert r.sim.n == r.sim.ntotal
    assert 990 < p.rhop.min() and p.rhop.max() < 1060


def test_part_files_stats_and_no_temporaries(dambreak_case):
    r = quiet_run(dambreak_case())
    parts = list_parts(r.outdir)
    assert [k for k, _ in parts] == list(range(6))           # TimeMax 0.1 / TimeOut 0.02 + part 0
    p = read_particles(parts[-1][1])
    assert p.pos.dtype == np.float64 and set(p.extra) == set()  # DBC scene: only idp/pos/vel/rhop
    assert p.time >= 0.1
    assert not list((r.outdir / "data").glob(".*tmp"))
    rows = (r.outdir / "data" / "RunStats.csv").read_text().splitlines()
    assert rows[0].startswith("Part;Time") and len(rows) == 7
    steps = int(rows[-1].split(";")[2])
    assert steps > 0


def test_resume_reaches_the_same_state(dambreak_case):
    full = quiet_run(dambreak_case("full"))
    cut = dambreak_case("cut", parameters={"TimeMax": 0.06})
    quiet_run(cut)
    # continue the same folder to the full TimeMax
    resumed = Run(cut, overrides={"tmax": 0.1}, progress=False, log=lambda *a: None, resume=True)
    resumed.run()
    a = read_particles(list_parts(full.outdir)[-1][1])
    b = read_particles(list_parts(cut)[-1][1])
    assert a.time == b.time
    np.testing.assert_array_equal(a.pos, b.pos)        # bit for bit: the restart file holds the Verlet state
    np.testing.assert_array_equal(a.rhop, b.rhop)


def test_resume_after_kill(dambreak_case):
    out = dambreak_case("kill", parameters={"TimeMax": 0.3, "TimeOut": 0.01})
    proc = subprocess.Popen([sys.executable, "-m", "sphcli.cli", "run", str(out), "--quiet"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    t0 = time.time()
    while len(list_parts(out)) < 4 and time.time() - t0 < 120:
        time.sleep(0.05)
    proc.kill()
    proc.wait()
    done = len(list_parts(out))
    assert 4 <= done < 31, "the run must have been killed part-way"
    res = subprocess.run([sys.executable, "-m", "sphcli.cli", "run", str(out), "--quiet", "--resume"],
                         capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    parts = list_parts(out)
    assert [k for k, _ in parts] == list(range(31))
    assert read_particles(parts[-1][1]).time >= 0.3


def test_dtmin_above_stable_step_stops_cleanly(dambreak_case):
    out = dambreak_case("dtmin", parameters={"CoefDtMin": 3.0})
    res = subprocess.run([sys.executable, "-m", "sphcli.cli", "run", str(out), "--quiet"],
                         capture_output=True, text=True)
    assert res.returncode == 3
    assert "DtMin" in res.stderr and "Traceback" not in res.stderr
    diag = json.loads((out / "Diagnostic.json").read_text())
    assert diag["check"] == "DtMin" and diag["last_good_part"] == 0
    assert np.isfinite(read_particles(list_parts(out)[0][1]).rhop).all()


def test_nan_stops_with_diagnostic_and_keeps_last_part(dambreak_case):
    r = Run(dambreak_case("nan"), progress=False, log=lambda *a: None)
    sim = r.sim
    orig_step = sim.step
    calls = {"n": 0}

    def poisoned_step():
        calls["n"] += 1
        if calls["n"] == 200:
            sim.vel[sim.nbound + 5, 0] = np.nan
        return orig_step()

    sim.step = poisoned_step
    from sphcli.errors import SimulationError
    with pytest.raises(SimulationError, match="NaN"):
        r.run()
    diag = json.loads((r.outdir / "Diagnostic.json").read_text())
    assert diag["check"] == "NaN" and diag["count"] >= 1 and len(diag["ids"]) >= 1
    good = list_parts(r.outdir)[-1][1]
    assert np.isfinite(read_particles(good).vel).all()


def test_excluded_particle_recorded_with_reason(dambreak_case):
    r = Run(dambreak_case("excl"), progress=False, log=lambda *a: None)
    sim = r.sim
    i = sim.nbound + 10
    fast_id = int(sim.idp[i])
    # put it near the top of the domain, thrown upwards at 30 m/s: it leaves the domain within a few steps
    sim.pos[i, 2] = sim.cfg.domain_max[2] - 0.05
    sim.vel[i] = (0.0, 0.0, 30.0)
    sim.velm1[i] = sim.vel[i]
    sim.backend.cells(sim.pos, sim.nbound, sim.n, sim.g, sim.cell)
    sim._resort_fluid()
    r.run()
    assert sim.n == sim.ntotal - 1
    out = list((r.outdir / "data").glob("PartOut_*.csv"))
    assert len(out) == 1
    rows = out[0].read_text().splitlines()
    assert rows[0].startswith("Time [s];Idp")
    fields = rows[1].split(";")
    assert int(fields[1]) == fast_id
    assert fields[-1] in ("left the domain", "moved too far in one step", "density out of range")


def test_dbc_scene_allocates_only_what_it_uses(dambreak_case):
    r = Run(dambreak_case(), progress=False, log=lambda *a: None)
    s = r.sim
    assert not hasattr(s, "bound_obj") and not hasattr(s, "bound_pos0")  # no motion arrays
    assert not hasattr(s, "bound_normal")                                # no mDBC arrays
    assert not hasattr(s, "pospre") and hasattr(s, "velm1")              # Verlet: no symplectic copies
    assert not hasattr(s, "tau") and not hasattr(s, "gradvel")           # no SPS arrays
    assert [f.name for f in s.features] == ["dbc"]
    r2 = Run(dambreak_case("sym", parameters={"StepAlgorithm": 2}), progress=False, log=lambda *a: None)
    assert hasattr(r2.sim, "pospre") and not hasattr(r2.sim, "velm1")


@pytest.mark.validation     # 23 s of compiling the 2h-cell variants: in make validate, out of the CI budget
def test_cells_of_h_give_the_same_physics(dambreak_case):
    # the neighbour search with cells of h (5x5 cells in 2D) visits the same pairs as with cells of 2h (3x3)
    a = quiet_run(dambreak_case("c2h", parameters={"TimeMax": 0.04}), cell_div=1)
    b = quiet_run(dambreak_case("ch", parameters={"TimeMax": 0.04}), cell_div=2)
    pa = read_particles(list_parts(a.outdir)[-1][1])
    pb = read_particles(list_parts(b.outdir)[-1][1])
    assert pa.time == pytest.approx(pb.time, rel=1e-9)
    np.testing.assert_allclose(pa.pos, pb.pos, atol=1e-9)    # only the summation order differs
