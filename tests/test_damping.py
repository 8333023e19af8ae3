"""Damping zones (solver.features.damping, DualSPHysics's <damping><dampingzone>).

The exact check: a block of fluid translating uniformly with no gravity and no walls is an exact SPH solution (every
density stays rho0, so pressure, density rates, viscosity and DDT are all zero). Inside a zone the only change of
velocity is then the damping law itself, so after N steps each component must equal v0 * prod_k f_c(dt_k): the
law, applied once per step with the step's dt, after the full update (Verlet and symplectic). On top of that: the
numba kernel against the numpy reference on random points (ramp, overlimit, factorxyz, <domain> prism), the case
parser's errors, and a scene without zones having no damping feature.
"""
from __future__ import annotations

import numpy as np
import pytest

from solver.backends.cpu.damping import apply_damping
from solver.config import Choices, SolverConfig
from solver.features.damping import DampingZone
from solver.simulation import Simulation
from sphcli.casedef import load_case_def
from sphcli.errors import CaseError, NotSupportedError

from test_special_sections import PISTON_CASE

DP = 0.05


def _cfg(step, damping=(), gravity=(0.0, 0.0, 0.0)):
    h = 1.3 * np.sqrt(2) * DP
    c0 = 20.0
    b = c0 ** 2 * 1000 / 7
    # Fourtakas DDT: the dam break's and the piston flume's compiled loops (no extra compilation in the suite); with
    # no gravity its hydrostatic term is 0 and equal densities give no diffusion, so the translation stays exact
    return SolverConfig(choices=Choices(dim=2, step=step, ddt="fourtakas"), dp=DP, h=h, c0=c0, rhop0=1000.0,
                        gamma=7.0, b=b,
                        gravity=gravity, massfluid=1000 * DP ** 2, massbound=1000 * DP ** 2,
                        domain_min=(-1.0, 0.0, -1.0), domain_max=(3.0, 0.0, 2.0), damping=tuple(damping))


def _block(nx=12, nz=8):
    pos = np.array([(i * DP, 0.0, k * DP) for i in range(nx) for k in range(nz)])
    return pos, np.zeros(len(pos), bool)


@pytest.mark.parametrize("step", ["verlet", "symplectic"])
def test_uniform_translation_decays_by_the_law(step):
    # the whole block lies beyond limitmax (full reduction), so f_c = 1 - dt redumax factor_c at every step
    zone = DampingZone(limitmin=(-0.6, 0, 0), limitmax=(-0.5, 0, 0), overlimit=10.0, redumax=30.0,
                       factorxyz=(1.0, 0.0, 0.5))
    pos, is_bound = _block()
    v0 = np.array([0.4, 0.0, -0.2])
    sim = Simulation(_cfg(step, [zone]), pos, np.tile(v0, (len(pos), 1)), np.full(len(pos), 1000.0),
                     np.arange(len(pos)), is_bound)
    expect, older = v0.copy(), v0.copy()      # Verlet: v^{n+1} = v^{n-1} + 2 dt a, so it damps v^{n-1}
    for _ in range(25):
        dt = sim.step()
        f = np.clip(1.0 - dt * 30.0 * np.array([1.0, 0.0, 0.5]), 0.0, None)
        if step == "verlet":
            expect, older = f * older, expect
        else:
            expect = f * expect
    assert sim.n == len(pos)
    np.testing.assert_allclose(sim.vel[:sim.n], np.tile(expect, (sim.n, 1)), rtol=1e-12, atol=1e-15)
    assert expect[0] < 0.9 * v0[0]          # the check has teeth: 25 steps damp x by more than 10 %


def test_without_zones_nothing_is_built_and_the_block_keeps_its_speed():
    pos, is_bound = _block()
    v0 = np.array([0.4, 0.0, -0.2])
    sim = Simulation(_cfg("verlet"), pos, np.tile(v0, (len(pos), 1)), np.full(len(pos), 1000.0),
                     np.arange(len(pos)), is_bound)
    assert sim.feature("damping") is None
    for _ in range(5):
        sim.step()
    np.testing.assert_allclose(sim.vel[:sim.n], np.tile(v0, (sim.n, 1)), rtol=1e-12)


def test_first_step_factor_follows_the_ramp():
    # the zone's ramp crosses the block: after one step (no forces yet) each particle's velocity is v0 times the
    # reference factor at its updated position
    zone = DampingZone(limitmin=(0.1, 0, 0), limitmax=(0.45, 0, 0), overlimit=0.1, redumax=40.0)
    pos, is_bound = _block()
    v0 = np.array([0.3, 0.0, 0.1])
    sim = Simulation(_cfg("verlet", [zone]), pos, np.tile(v0, (len(pos), 1)), np.full(len(pos), 1000.0),
                     np.arange(len(pos)), is_bound)
    dt = sim.step()
    f = zone.factor(sim.pos[:sim.n], dt)
    np.testing.assert_allclose(sim.vel[:sim.n], f * v0, rtol=1e-12, atol=1e-15)
    # the three regions are all there: untouched before limitmin and past limitmax + overlimit, ramped, full
    fx = f[:, 0]
    assert (fx == 1.0).sum() > 0 and ((fx < 1.0) & (fx > 1 - dt * 40 + 1e-12)).sum() > 0
    assert np.isclose(fx.min(), 1 - dt * 40)


def test_kernel_matches_reference_with_domain():
    rng = np.random.default_rng(3)
    pos = rng.uniform(-1.0, 3.0, size=(4000, 3))
    vel = rng.normal(size=(4000, 3))
    zones = [DampingZone(limitmin=(0.5, 0.2, 0.0), limitmax=(1.5, 0.6, 0.3), overlimit=0.4, redumax=30.0,
                         factorxyz=(1.0, 0.3, 0.0)),
             DampingZone(limitmin=(2.0, 0, 0), limitmax=(1.0, 0, 0), redumax=5.0,
                         domain=(0.0, 1.5, ((2.5, -0.5), (0.0, 0.0), (2.5, 2.0), (0.5, 2.5))))]
    dt = 0.01
    expect = vel.copy()
    for z in zones:
        expect *= z.factor(pos, dt)
    got = vel.copy()
    apply_damping(pos, got, 0, len(pos), dt, np.vstack([z.row() for z in zones]))
    np.testing.assert_allclose(got, expect, rtol=1e-13)
    assert (got != vel).any(axis=1).sum() > 400        # a good share of the points is damped


def test_domain_must_be_convex():
    with pytest.raises(ValueError, match="convex"):
        DampingZone(limitmin=(0, 0, 0), limitmax=(1, 0, 0),
                    domain=(0.0, 1.0, ((0, 0), (1, 0), (0.2, 0.2), (0, 1))))


# ---------------------------------------------------------------------------------------------- the case XML
def _case(tmp_path, zone_xml):
    text = PISTON_CASE.read_text()
    src = tmp_path / "Damp_Def.xml"
    src.write_text(text.replace("<wavepaddles>", f"<damping>{zone_xml}</damping>\n<wavepaddles>", 1))
    return src


def test_case_zone_is_read_with_dualsphysics_defaults(tmp_path):
    c = load_case_def(_case(tmp_path, '<dampingzone><limitmin x="5" y="0" z="0" /><limitmax x="7.5" y="0" z="0" />'
                                      '</dampingzone>'))
    (z,) = c.damping
    assert z.limitmin == (5.0, 0.0, 0.0) and z.limitmax == (7.5, 0.0, 0.0)
    assert z.overlimit == 0.0 and z.redumax == 10.0 and z.factorxyz == (1.0, 1.0, 1.0) and z.domain is None


@pytest.mark.parametrize("zone, words", [
    ('<dampingzone><limitmin x="5" /><limitmax x="5" /></dampingzone>', "limitmax equals limitmin"),
    ('<dampingzone><limitmin x="5" /><limitmax x="7" /><factorxyz x="2" /></dampingzone>', "[0, 1]"),
    ('<dampingzone><limitmin x="5" /><limitmax x="7" /><redumax value="-1" /></dampingzone>', "redumax"),
    ('<dampingzone><limitmax x="7" /></dampingzone>', "missing <limitmin>"),
    ('<dampingzone><limitmin x="5" /><limitmax x="7" /><overlimt value="1" /></dampingzone>', "overlimit"),
    ('', "holds no <dampingzone>"),
])
def test_case_zone_errors(tmp_path, zone, words):
    src = _case(tmp_path, zone)
    with pytest.raises(CaseError) as e:
        load_case_def(src)
    assert words in str(e.value) and "Damp_Def.xml:" in str(e.value)


def test_other_zone_kinds_are_refused_by_name(tmp_path):
    with pytest.raises(NotSupportedError, match="dampingbox"):
        load_case_def(_case(tmp_path, "<dampingbox></dampingbox>"))


def test_run_logs_the_zone_and_damps_the_flume_end(tmp_path):
    # gencase -> sph run of the piston flume at coarse dp with a zone over its last 3 m: the run names the zone and
    # how much fluid it holds, and the fluid in the fully damped part moves less than in the same run without it
    from sphcli.io.partio import TYPE_FLUID, list_parts, read_particles
    from sphcli.validation.waves import run_flume
    lines = []
    speeds = {}
    for on in (False, True):
        out, _, _ = run_flume(0.1, tmp_path, tmax=0.6, damping=(5.0, 7.0, 1.0, 50.0) if on else None,
                              tag=f"d{int(on)}", gauges=(), reuse=False, log=lines.append)
        p = read_particles(list_parts(out)[-1][1])
        far = (p.type == TYPE_FLUID) & (p.pos[:, 0] > 7.0)
        speeds[on] = float(np.abs(p.vel[far]).max())
    zone_lines = [ln for ln in lines if ln.startswith("damping zone 0:")]
    assert len(zone_lines) == 1 and "fluid particles in it" in zone_lines[0] and "warning" not in zone_lines[0]
    assert speeds[True] < 0.5 * speeds[False]


@pytest.mark.validation
def test_damping_zone_absorbs_a_regular_wave(tmp_path):
    # issue 13: a regular wave into a zone in front of a wall reflects less than 5 % (incident/reflected fit);
    # measured here at dp 0.04: 0.015 with the zone, 0.78 without (docs/results/waves/waves_damping.csv)
    from sphcli.validation.waves import damping_check
    res, refl = damping_check(dp=0.04, workdir=tmp_path, threads=2, out=lambda *a: None, parallel=True)
    assert refl < 0.05
    assert res[False]["reflection"] > 0.5
