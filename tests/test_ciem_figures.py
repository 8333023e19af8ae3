"""The CIEM pipeline's figure logic on synthetic series (closed forms, no SPH run): dry gauges get no H, the
travel times that say whether a figure is settled, and the mass balance of the net flux through a section."""
from __future__ import annotations

import importlib.util
import math
from pathlib import Path

import numpy as np
import pytest

from solver.waves import theory
from sphcli.analysis import waves
from sphcli.measure.csvio import read_measure_csv, write_measure_csv

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def figures():
    spec = importlib.util.spec_from_file_location("ciem_figures", ROOT / "cases" / "ciem_flume" / "figures.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_a_gauge_dry_at_times_gets_no_height():
    """A wet gauge keeps its H; a gauge whose surface sits on the bottom of its line for part of the record (what a
    swl gauge reports while dry) gets no H, its dry share is the share of those samples, its envelopes stay."""
    T, a = 2.0, 0.1
    t = np.arange(0.0, 20.0, 0.01)
    wet = a * np.sin(2 * math.pi * t / T)
    bottom = -0.05
    swash = np.maximum(wet, bottom)                    # clipped at the line's bottom: dry below it
    st = waves.wave_height_stats(t, np.column_stack([wet, swash]), dry_level=np.array([-1.0, bottom]))
    assert st["H_mean"][0] == pytest.approx(2 * a, rel=1e-3)
    assert st["dry_fraction"][0] == 0.0
    assert math.isnan(st["H_mean"][1]) and st["n_waves"][1] == 0
    # share of a sine period below -a/2: (1/2 - asin(1/2)/pi) = 1/3
    assert st["dry_fraction"][1] == pytest.approx(1 / 3, abs=0.01)
    assert st["trough"][1] == pytest.approx(bottom)
    without = waves.wave_height_stats(t, swash[:, None])       # no gauge bottoms: the old reading, a finite H
    assert without["H_mean"][0] == pytest.approx(a + 0.05, rel=1e-2)


def test_elevation_csv_keeps_the_gauge_line_bottoms(tmp_path):
    p = tmp_path / "el.csv"
    write_measure_csv(p, [("PosX [m]:", [1.0, 2.0]), ("PosY [m]:", [0, 0]), ("PosZmin [m]:", [-2.0, -1.5]),
                          ("PosZmax [m]:", [1.0, 1.2])], ["Elevation_a [m]", "Elevation_b [m]"], np.arange(3),
                      np.array([0.0, 0.1, 0.2]), np.zeros((3, 2)))
    c = read_measure_csv(p)
    assert list(c.positions["zmin"]) == [-2.0, -1.5]
    assert list(c.positions["zmax"]) == [1.0, 1.2]


def test_travel_times_follow_the_group_velocity(figures):
    """Over the flat bed (h 2.65 m up to x = 32.86 m) the arrival time is x / cg; the reflection comes back later
    than twice the time to the shoreline minus the arrival, by construction, and the shoreline is where the bed
    rises through z = 0."""
    T = 6.0
    tt = figures.TravelTimes(T)
    cg = theory.group_velocity(T, 2.65)
    assert tt.arrive(30.0) == pytest.approx(30.0 / cg, rel=1e-3)
    assert 70.0 < tt.shore < 90.0
    assert tt.reflected(5.0) == pytest.approx(2 * tt.arrive(tt.shore) - 5.0 / cg, rel=1e-3)
    assert tt.reflected(5.0) > tt.arrive(tt.shore) > tt.arrive(60.0)


def test_settled_says_why(figures):
    assert figures.settled(20.0, 40.0, 6.0, 15.0, "x") == "yes"
    assert figures.settled(10.0, 40.0, 6.0, 15.0, "the wave").startswith("no: T0 10 s is before the wave")
    assert "under two periods" in figures.settled(20.0, 30.0, 6.0, 15.0, "x")


def test_shoreward_volume_rate_is_the_mean_level_rise(figures, tmp_path):
    """A surface rising uniformly at r m/s over gauges from x = 40 to 72 m (all wet: the bed is below -0.8 m
    there), with waves on it: the volume shoreward of x grows at r (72 - x) (the waves average out over whole
    periods)."""
    T, r = 6.0, 0.002
    x = np.arange(40.0, 72.01, 1.0)
    t = np.arange(0.0, 36.0, 0.05)
    eta = r * t[:, None] + 0.2 * np.sin(2 * math.pi * t[:, None] / T - 0.2 * x[None, :])
    p = tmp_path / "ciem_Elevation.csv"
    write_measure_csv(p, [("PosX [m]:", x), ("PosY [m]:", 0 * x), ("PosZmin [m]:", -3 + 0 * x),
                          ("PosZmax [m]:", 2 + 0 * x)], [f"Elevation_{k} [m]" for k in range(len(x))],
                      np.arange(len(t)), t, eta)
    el = read_measure_csv(p)
    xs = np.array([40.0, 50.0, 60.0])
    got = figures.shoreward_volume_rate(el, xs, 0.0, T)
    assert np.allclose(got, r * (72.0 - xs), rtol=1e-6), got
    # a level that does not change: no growth, whatever the waves
    el.data = el.data - r * t[:, None]
    assert np.allclose(figures.shoreward_volume_rate(el, xs, 0.0, T), 0.0, atol=1e-6)   # the CSV has 6 digits
