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

