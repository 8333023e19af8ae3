"""sphcli.validation.waves analysis (with the fits of sphcli.analysis.waves) on synthetic gauge files: H, L and the
bound/free second-harmonic split are recovered from a known surface (no SPH run; < 1 s)."""
from __future__ import annotations

import math

import numpy as np
import pytest

from solver.waves import theory
from sphcli.analysis.waves import harmonics, standing_pattern, wave_energy
from sphcli.validation.waves import analyse_flume, read_gauges

H, T, D = 0.1, 1.5, 0.5


def write_gauges(d, xs, eta_fn, tmax=9.5, dt=0.02):
    t = np.arange(0, tmax + 1e-9, dt)
    for x in xs:
        z = D + eta_fn(x, t)
        rows = [f"{tt:.6f};{x};0;{zz:.7f};{x};0;0.2;{x};0;0.8" for tt, zz in zip(t, z)]
        (d / f"GaugesSWL_x{x:.2f}.csv").write_text("time;swlx;swly;swlz;p0x;p0y;p0z;p2x;p2y;p2z\n" + "\n".join(rows))


def test_recovers_height_length_and_harmonics(tmp_path):
    k = theory.wave_number(T, D)
    k2 = theory.wave_number(T / 2, D)
    w = 2 * math.pi / T
    Hs, ab, af = 0.093, 0.004, 0.0025
    on = lambda t: (t > 0.5).astype(float)     # the reading at t = 0 is the still level

    def eta(x, t):
        th = w * t - k * x
        return on(t) * (0.5 * Hs * np.cos(th) + ab * np.cos(2 * th) + af * np.cos(2 * w * t - k2 * x + 0.7))

    write_gauges(tmp_path, [1 + 0.25 * i for i in range(9)], eta)
    r = analyse_flume(tmp_path, H, T)
    assert r["ngauges"] >= 5
    assert r["H"] == pytest.approx(Hs, rel=1e-3)
    assert r["L"] == pytest.approx(2 * math.pi / k, rel=1e-3) and abs(r["L_err"]) < 1e-3
    assert r["a2_bound"] == pytest.approx(ab, rel=0.05)
    assert r["a2_free"] == pytest.approx(af, rel=0.05)


def test_wrong_wavelength_is_seen(tmp_path):
    k = 1.04 * theory.wave_number(T, D)          # a wave 4 % shorter than linear theory
    w = 2 * math.pi / T
    write_gauges(tmp_path, [1 + 0.25 * i for i in range(9)], lambda x, t: 0.05 * np.cos(w * t - k * x) * (t > 0.5))
    r = analyse_flume(tmp_path, H, T)
    assert r["L_err"] == pytest.approx(1 / 1.04 - 1, abs=2e-3)
    assert abs(r["L_err"]) > 0.03


def test_harmonics_fit():
    t = np.linspace(0, 6, 301)
    w = 2.0
    a0, a1, a2 = harmonics(t, 0.1 + 0.3 * np.cos(w * t + 0.4) + 0.05 * np.cos(2 * w * t - 1.0), w)
    assert a0 == pytest.approx(0.1) and abs(a1) == pytest.approx(0.3) and np.angle(a1) == pytest.approx(0.4)
    assert abs(a2) == pytest.approx(0.05) and np.angle(a2) == pytest.approx(-1.0)


@pytest.mark.parametrize("R, phi", [(1.0, 0.0), (0.3, 0.0), (0.6, 0.8)])
def test_standing_pattern_nodes_and_antinodes(tmp_path, R, phi):
    # eta = a [cos(w t - k s) + R cos(w t + k s + phi)], s = x - x_wall: antinode where 2ks + phi = 0, i.e.
    # s = -phi/(2k); node a quarter wave length further from the wall; |a_r/a_i| = R; antinode height 2a(1+R)
    k = theory.wave_number(T, D)
    w = 2 * math.pi / T
    a, xw = 0.04, 4.0
    xs = np.round(np.arange(0.5, 3.91, 0.25), 3)
    write_gauges(tmp_path, xs, lambda x, t: a * (np.cos(w * t - k * (x - xw)) + R * np.cos(w * t + k * (x - xw) + phi)),
                 tmax=12.0)
    p = standing_pattern(read_gauges(tmp_path), T, D, xw, 6.0, 12.0)
    # eta is read relative to each gauge's value at t = 0 (a constant offset: no first-harmonic content)
    assert p["x_antinode"] == pytest.approx(xw - phi / (2 * k), abs=1e-6)
    assert p["x_node"] == pytest.approx(xw - phi / (2 * k) - math.pi / (2 * k), abs=1e-6)
    assert p["reflection"] == pytest.approx(R, rel=1e-6)
    assert p["antinode_fit"] == pytest.approx(2 * a * (1 + R), rel=1e-6)


def test_wave_energy_is_variance_without_mean_level(tmp_path):
    # a sinusoid of amplitude a has var = a^2 / 2 whatever the mean level (a paddle left displaced shifts it)
    w = 2 * math.pi / T
    write_gauges(tmp_path, [1.0, 2.0], lambda x, t: -0.02 * (t > 0.1) + 0.03 * np.sin(w * t + x), tmax=12.0)
    assert wave_energy(read_gauges(tmp_path), 3.0, 12.0) == pytest.approx(0.03 ** 2 / 2, rel=2e-3)
