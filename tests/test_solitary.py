"""Solitary-wave piston (solver.waves.solitary, DualSPHysics's <piston_solitary>).

The motion against its closed form (Goring 1978): X = (H / (k h)) tanh(k (c tau - X)) holds, the velocity is the
wave's depth-averaged velocity c eta / (h + eta) at the paddle and the time derivative of the displacement, the stroke
is 2 H / (k h); k and c of the three theories; several waves start where DualSPHysics's startcoef puts them; the
parser's defaults and errors. The wave the SPH flume makes is checked by ``sph validate waves --check solitary``
(validation mark: minutes).
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from solver.waves.solitary import SolitaryMotion, solitary_k_c
from sphcli.casedef import load_case_def
from sphcli.errors import CaseError

from test_special_sections import PISTON_CASE

G = 9.81


@pytest.mark.parametrize("theory, k, c", [
    (1, math.sqrt(3 * 0.12 / (4 * 0.4 ** 2 * 0.52)), math.sqrt(G * 0.52)),
    (2, math.sqrt(3 * 0.12 / (4 * 0.4 ** 3)), math.sqrt(G * 0.52)),
    (3, math.sqrt(3 * 0.12 / (4 * 0.4 ** 3)), math.sqrt(G * 0.4) * 1.15),
])
def test_wave_number_and_celerity_of_each_theory(theory, k, c):
    kk, cc = solitary_k_c(0.12, 0.4, theory, G)
    assert kk == pytest.approx(k, rel=1e-12) and cc == pytest.approx(c, rel=1e-12)


@pytest.mark.parametrize("theory", [1, 2, 3])
def test_paddle_motion_is_goring_closed_form(theory):
    m = SolitaryMotion([0.12], 0.4, theory=theory, start=0.5, g=G)
    w = m.waves[0]
    ts = np.linspace(0.0, w.t_end + 1.0, 8001)
    X = np.array([m.displacement(t) for t in ts])
    V = np.array([m.velocity(t) for t in ts])
    assert X[ts <= 0.5].max() == 0.0 and V[ts <= 0.5].max() == 0.0      # at rest, where drawn, before start
    assert X[-1] == pytest.approx(w.stroke * (1 - 2 * 1e-3), rel=2e-3)    # tanh(+-3.8+..) ~ +-0.999
    assert w.stroke == pytest.approx(2 * 0.12 / (w.k * 0.4), rel=1e-12)
    assert np.all(np.diff(X) >= -1e-15)                                   # forward only
    # the implicit relation and the velocity law at every moving instant
    moving = (ts > w.start) & (ts < w.t_end)
    Xc = X[moving] + w.x_start                                            # centred displacement
    th = w.k * (w.c * (ts[moving] - w.t_crest) - Xc)
    np.testing.assert_allclose(Xc, w.amp * np.tanh(th), atol=1e-12)
    eta = 0.12 / np.cosh(th) ** 2
    np.testing.assert_allclose(V[moving], w.c * eta / (0.4 + eta), rtol=1e-12)
    # and the velocity is the derivative of the displacement (central differences, away from the motion's ends)
    dXdt = np.gradient(X, ts)
    inner = moving & (ts > w.start + 0.05) & (ts < w.t_end - 0.05)
    assert np.abs(dXdt[inner] - V[inner]).max() < 1e-3 * V.max()
    assert V.max() == pytest.approx(w.c * 0.12 / 0.52, rel=1e-3)          # crest: c H / (h + H)


def test_several_waves_start_after_startcoef_times_the_previous_duration():
    m = SolitaryMotion([0.12, 0.18, 0.24], 0.4, theory=1, start=0.2, startcoefs=[0.6, 1.0], g=G)
    a, b, c = m.waves
    assert b.start == pytest.approx(a.start + 0.6 * a.duration) and c.start == pytest.approx(b.start + b.duration)
    assert m.max_excursion() == pytest.approx(a.stroke + b.stroke + c.stroke)
    assert m.displacement(c.t_end + 1) == pytest.approx(sum(w.stroke * math.tanh(3.8 + w.H / 0.4) for w in m.waves),
                                                       rel=1e-3)


def test_mccowan_limit_refused():
    with pytest.raises(ValueError, match="McCowan"):
        SolitaryMotion([0.35], 0.4)


# ---------------------------------------------------------------------------------------------- the case XML
def _case(tmp_path, paddle):
    text = PISTON_CASE.read_text()
    a, b = text.index("<piston>"), text.index("</piston>") + len("</piston>")
    src = tmp_path / "Sol_Def.xml"
    src.write_text(text[:a] + paddle + text[b:])
    return src


def test_case_reads_dualsphysics_defaults(tmp_path):
    c = load_case_def(_case(tmp_path, '<piston_solitary><mkbound value="1" /><depth value="0.5" />'
                                      '<waveheight value="0.1" /><waves value="2" /></piston_solitary>'))
    (p,) = c.wavepaddles.pistons
    assert (p.theory, p.start, p.durationcoef, p.heights, p.startcoefs) == (2, 0.0, 1.0, (0.1, 0.1), (1.0,))
    assert "solitary piston, 2 wave(s), theory 2 Boussinesq" in p.describe()


@pytest.mark.parametrize("body, words", [
    ('<mkbound value="1" /><depth value="0.5" /><waveheight value="0.45" />', "McCowan"),
    ('<mkbound value="1" /><depth value="0.5" /><waveheight value="0.1" /><theory value="4" />', "theory must be"),
    ('<mkbound value="1" /><depth value="0.5" /><waveheight value="0.1" /><waveheight3 value="0.1" />',
     "<waves> is 1"),
    ('<mkbound value="1" /><depth value="0.5" /><wavehight value="0.1" />', "unknown element <wavehight>"),
])
def test_case_errors(tmp_path, body, words):
    with pytest.raises(CaseError) as e:
        load_case_def(_case(tmp_path, f"<piston_solitary>{body}</piston_solitary>"))
    assert words in str(e.value) and "Sol_Def.xml:" in str(e.value)


@pytest.mark.validation
def test_solitary_wave_in_the_flume(tmp_path):
    # issue 13 at dp 0.02 (H/dp = 5): crest heights within 5 %, celerity within 3 % of sqrt(g (h + H)), tail < 10 % H
    from sphcli.validation.waves import solitary_check
    res = solitary_check(dp=0.02, workdir=tmp_path, threads=2, out=lambda *a: None)
    assert abs(res["c_err"]) < 0.03
    assert res["H_err_max"] < 0.05
    assert res["tail_max"] < 0.10
