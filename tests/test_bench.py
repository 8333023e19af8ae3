"""`sph bench` drives the runner on a scratch folder: a repeat in the same folder (its cold/cached start-up pair
does this) must not be refused as "another run" by the run-folder rules of `sph run` (it was, once)."""
from __future__ import annotations

from sphcli.run.bench import measure


def test_repeated_measure_in_one_folder(tmp_path):
    for _ in range(2):
        r = measure(0.04, "verlet", 1, 2, 2, 1, str(tmp_path))
        assert r["particles"] > 1000 and r["ms_per_step"] > 0 and r["psteps_per_s"] > 0


def test_phase_breakdown_adds_up(tmp_path):
    """The phases of one block of steps: every backend call lands in a named phase (none in "other backend"), and
    the phases a Verlet step has are all timed. (Which phase is largest is a benchmark's finding, not a test's: it
    was asserted here, and failed when a 3-step block on a loaded machine put another phase above the faster
    symmetric pair loop.)"""
    r = measure(0.04, "verlet", 1, 2, 3, 1, str(tmp_path))
    ph = r["phases_ms"]
    assert ph["other backend"] == 0.0
    assert ph["pair loop"] > 0 and ph["sort"] > 0 and ph["update"] > 0 and ph["dt"] > 0
    assert all(v >= 0 for v in ph.values())



def test_case_bench_times_the_run_loop(tmp_path):
    """`sph bench --case`: sph run's own loop (the piston flume: motion, in-run gauges, part writes) on a copy of a
    gencase output; the phases of the timed repeat add up to its wall time, gauges and output are timed, and the
    case folder is left as it was (no part file, no run record)."""
    from sphcli.run.bench import run_loop_breakdown
    from sphcli.validation.cases import prepare
    out = prepare("piston_flume", tmp_path, "pf", dp=0.05, parameters={"TimeMax": 1.0, "TimeOut": 0.02})
    before = sorted(p.name for p in out.iterdir())
    r = run_loop_breakdown(out, 0.04, 1, repeats=2)
    assert len(r["repeats"]) == 2 and all(x["steps"] > 0 for x in r["repeats"])
    ph, last = r["phases_ms"], r["repeats"][-1]
    assert ph["output"] > 0 and ph["pair loop"] > 0 and ph["motion/AWAS"] > 0
    assert abs(sum(ph.values()) - last["ms_per_step"]) < 1e-6 * last["ms_per_step"] + 1e-9
    assert sorted(p.name for p in out.iterdir()) == before
