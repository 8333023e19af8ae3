"""Wave generation and absorption against theory, at the coarse dp CI can afford (sphcli.validation.waves).

* Second-order generation (Madsen 1971): a piston moving with the first-order (Biesel) signal also makes a spurious
  free second harmonic; waveorder 2 adds the 2 omega paddle term that cancels it. The issue's criterion: with
  waveorder 2 the free second harmonic's amplitude is at most half of waveorder 1's. The wave (h 0.5 m, T 2.2 s,
  H 0.1 m, kh 0.69) is chosen so that the spurious wave (theory ~5.9 mm) stands well above what the SPH model makes
  by itself; at dp 0.04 the split gave 5.33 mm (order 1) and 0.64 mm (order 2): ratio 0.12.
* AWAS against a vertical wall (h 0.5 m, T 1.5 s, H 0.1 m, 4 m flume): the standing pattern sits where linear
  theory puts it (antinode at the wall, node L/4 in front), the antinode height at the wall is near 2H and steady
  with AWAS, it drifts without; after the paddle stops the wave energy left with AWAS is below 10 % of the run
  without (at dp 0.04: node 3.26 m vs 3.29 m, 1.80 H, spread 17 % vs 46 %, energy ratio 0.032).

The second-order test runs at dp 0.05 (H/dp 2: ratio 0.13 there). The AWAS test needs dp 0.04: at dp 0.05 the
run without AWAS detunes (its antinode falls from 2.0 H to 0.9 H over the generation), so little energy is left in
it at the stop and the ratio is 0.135 although AWAS absorbs as well as at dp 0.04 (energy left 2.8e-5 m^2 vs
2.2e-5). Tolerances at these dp: the wave decays ~10-15 % over the flume, so "near twice H" is 2H within 25 %; node
and antinode within 0.05 L (14 cm, 3.5 dp) of theory; the per-period spread with AWAS below 25 % and below the
spread without AWAS.
"""
from __future__ import annotations

import numpy as np
import pytest

from solver.waves import theory
from sphcli.validation import waves

DP = 0.05            # second-order test
DP_AWAS = 0.04


@pytest.mark.validation
def test_second_order_paddle_removes_the_free_second_harmonic(tmp_path):
    # a 14 m flume and gauges over x = 1 .. 5 m (half the 8.3 m beat of bound and free waves) keep it affordable
    res, ratio = waves.harmonic_check(dp=DP, workdir=tmp_path, parallel=True, flume=14.0, tmax=13.0,
                                      gauges=tuple(np.round(np.arange(1.0, 5.01, 0.25), 3)), out=print)
    H = waves.HARMONIC_WAVE["H"]
    f = theory.wave_facts(H, waves.HARMONIC_WAVE["T"], waves.DEPTH)
    a_free_theory = float(theory.piston_transfer(theory.wave_number(waves.HARMONIC_WAVE["T"] / 2, waves.DEPTH) * waves.DEPTH)
                          * theory.madsen_second_order_amplitude(H, f.k, waves.DEPTH))
    # order 1: the spurious free wave is there, within 50 % of Madsen's amplitude (scaled by the generated H^2)
    scale = (res[1]["H"] / H) ** 2
    assert res[1]["a2_free"] == pytest.approx(a_free_theory * scale, rel=0.5)
    assert ratio <= 0.5
    for order in (1, 2):
        assert abs(res[order]["L_err"]) < 0.05


@pytest.mark.validation
def test_awas_standing_wave_and_absorption(tmp_path):
    res, ratio = waves.awas_check(dp=DP_AWAS, workdir=tmp_path, parallel=True, out=print)
    H, T = 0.1, 1.5
    L = theory.wave_length(T, waves.DEPTH)
    flume = 4.0
    for awas in (False, True):
        r = res[awas]
        assert abs(r["x_node"] - (flume - L / 4)) < 0.05 * L
        assert abs(r["x_antinode"] - flume) < 0.05 * L
    on, off = res[True], res[False]
    assert on["antinode_wall"] == pytest.approx(2 * H, rel=0.25)
    assert len(on["per_period"]) >= 6
    assert on["spread"] < 0.25 and on["spread"] < off["spread"]
    assert ratio < 0.10
