"""Floating bodies (solver.features.floating, DualSPHysics's <floatings>).

Exact checks first, each of which a wrong sign, mass or integration step fails:
* a body in air falls as z0 - g t^2/2 (both integrators integrate a constant acceleration exactly) and stays rigid;
* a body spinning in air (no gravity, no neighbours) turns at its initial angular velocity: after t every particle
  is at the rotation by w t of its start, to rounding;
* a fluid block thrown at a body with no gravity: fluid and body exchange momentum exactly (the body's force is the
  reaction of the pair loop's terms), so the total momentum is conserved to rounding (symplectic, whose fluid and
  body updates use the same accelerations).
The physics check (a box floating at Archimedes' draft) runs the whole pipeline in test_floating_case.py.
"""
from __future__ import annotations

import numpy as np
import pytest

from solver.config import Choices, SolverConfig
from solver.features.floating import FloatingBody, rodrigues
from solver.simulation import Simulation

DP = 0.05
RHO0 = 1000.0


def _cfg(step, bodies, gravity=(0.0, 0.0, -9.81), ftpause=0.0, boundary="dbc"):
    h = 1.3 * np.sqrt(2) * DP
    c0 = 20.0
    b = c0 ** 2 * RHO0 / 7
    # the damping tests' choice set (Fourtakas DDT): no extra pair-loop compilation in the suite
    return SolverConfig(choices=Choices(dim=2, step=step, ddt="fourtakas", boundary=boundary), dp=DP, h=h, c0=c0,
                        rhop0=RHO0, gamma=7.0, b=b, gravity=gravity, massfluid=RHO0 * DP ** 2, massbound=RHO0 * DP ** 2,
                        domain_min=(-2.0, 0.0, -2.0), domain_max=(4.0, 0.0, 4.0), floatings=tuple(bodies),
                        ftpause=ftpause)


def _box(x0, z0, nx, nz):
    return np.array([(x0 + i * DP, 0.0, z0 + k * DP) for i in range(nx) for k in range(nz)])


def _body_of(pts, id_begin, mass, velocity=(0.0, 0.0, 0.0), omega=(0.0, 0.0, 0.0)):
    """The FloatingBody of particles ``pts`` (centre and inertia of the points, each of mass mass/N: GenCase's)."""
    c = pts.mean(axis=0)
    r = pts - c
    m = mass / len(pts)
    inertia = m * (np.eye(3) * (r * r).sum() - r.T @ r)
    return FloatingBody(mk=50, id_begin=id_begin, id_end=id_begin + len(pts), mass=mass, centre=tuple(c),
                        inertia=tuple(inertia.ravel()), velocity=velocity, omega=omega)


def _scene(step, body_pts, fluid_pts, mass, gravity=(0.0, 0.0, -9.81), fluid_vel=(0.0, 0.0, 0.0), normals=None,
           **body_kw):
    pos = np.vstack([body_pts, fluid_pts])
    nb_ = len(body_pts)
    is_bound = np.arange(len(pos)) < nb_
    vel = np.zeros_like(pos)
    vel[nb_:] = fluid_vel
    body = _body_of(body_pts, 0, mass, **body_kw)
    extra = {}
    if normals is not None:           # mDBC: per-particle normals and interface distances (fluid rows ignored)
        n = np.zeros_like(pos)
        n[:nb_] = normals
        extra = {"normals": n, "bdist": np.full(len(pos), 0.5 * DP)}
    sim = Simulation(_cfg(step, [body], gravity, boundary="mdbc" if normals is not None else "dbc"), pos, vel,
                     np.full(len(pos), RHO0), np.arange(len(pos)), is_bound, **extra)
    return sim, body


def _body_rows(sim):
    """The body's particles in id order (the boundary sort moves them)."""
    nb_ = sim.nbound
    rows = np.nonzero(sim.float_body[:nb_] >= 0)[0]
    return rows[np.argsort(sim.idp[rows])]


@pytest.mark.parametrize("step", ["verlet", "symplectic"])
def test_a_body_in_air_falls_at_g_and_stays_rigid(step):
    body_pts = _box(0.0, 2.0, 4, 3)
    fluid_pts = _box(2.5, -1.0, 6, 4)          # far away: the body feels nothing
    sim, body = _scene(step, body_pts, fluid_pts, mass=3.0)
    t = 0.0
    for _ in range(40):
        t += sim.step()
    sim.sync_motion()
    f = sim.feature("floating")
    z_exact = body.centre[2] - 0.5 * 9.81 * t * t
    assert abs(f.centre[0, 2] - z_exact) < 1e-9
    assert abs(f.vel[0, 2] + 9.81 * t) < 1e-9
    assert np.all(f.vel[0, :2] == 0.0) and np.all(f.omega == 0.0)
    rows = _body_rows(sim)
    moved = sim.pos[rows] - body_pts
    np.testing.assert_allclose(moved, np.tile([0.0, 0.0, z_exact - body.centre[2]], (len(rows), 1)), atol=1e-9)
    np.testing.assert_allclose(sim.vel[rows, 2], -9.81 * t, atol=1e-9)


@pytest.mark.parametrize("step, boundary", [("verlet", "dbc"), ("symplectic", "dbc"), ("symplectic", "mdbc")])
def test_a_spinning_body_turns_at_its_angular_velocity(step, boundary):
    body_pts = _box(0.0, 2.0, 5, 2)
    fluid_pts = _box(2.5, -1.0, 6, 4)
    w = 3.0                                     # rad/s about y (the 2D rotation axis)
    c0 = body_pts.mean(axis=0)
    normals0 = None
    if boundary == "mdbc":                      # outward unit normals of the box's particles (any field will do)
        r = body_pts - c0
        normals0 = r / np.linalg.norm(r, axis=1)[:, None]
    sim, body = _scene(step, body_pts, fluid_pts, mass=2.0, gravity=(0.0, 0.0, 0.0), omega=(0.0, w, 0.0),
                       normals=normals0)
    t = 0.0
    for _ in range(60):
        t += sim.step()
    sim.sync_motion()
    c = np.array(body.centre)
    expect = c + (body_pts - c) @ rodrigues([0.0, w * t, 0.0]).T
    rows = _body_rows(sim)
    np.testing.assert_allclose(sim.pos[rows], expect, atol=1e-9)
    assert w * t > 0.05                          # it did turn by a measurable angle
    # rigid velocities: v = w x (r - c)
    r = sim.pos[rows] - c
    np.testing.assert_allclose(sim.vel[rows], np.cross([0.0, w, 0.0], r), atol=1e-9)
    if boundary == "mdbc":                      # mDBC's normals turn with the body
        np.testing.assert_allclose(sim.bound_normal[rows], normals0 @ rodrigues([0.0, w * t, 0.0]).T, atol=1e-9)


def test_fluid_and_body_exchange_momentum_exactly():
    body_pts = _box(0.0, 0.0, 3, 8)
    fluid_pts = _box(-0.6, 0.05, 8, 6)          # a block moving at the body (+x), no gravity
    sim, body = _scene("symplectic", body_pts, fluid_pts, mass=1.5, gravity=(0.0, 0.0, 0.0),
                       fluid_vel=(1.5, 0.0, 0.0))
    f = sim.feature("floating")
    mf = sim.cfg.massfluid

    def momentum():
        nb_, n = sim.nbound, sim.n
        return mf * sim.vel[nb_:n].sum(axis=0) + body.mass * f.vel[0]

    p0 = momentum()
    for _ in range(150):
        sim.step()
    p1 = momentum()
    assert f.vel[0, 0] > 0.02                   # the body was pushed (the fluid reached it)
    assert f.omega[0, 1] != 0.0                 # off-centre impact: it turns too
    assert np.abs(p1 - p0).max() < 1e-9 * abs(p0[0])


@pytest.mark.parametrize("step, tol", [("symplectic", 1e-6), ("verlet", 2e-3)])
def test_a_tumbling_body_keeps_its_angular_momentum_and_energy(step, tol):
    # torque-free rotation of an asymmetric body (I = diag(1, 2, 3)) off its principal axes: Euler's equations in
    # the world frame (with the gyroscopic term w x I w) keep L = I_w w and the energy w . I_w w, while w itself
    # tumbles. Without the gyroscopic term w would stay constant and L would turn with the body.
    from types import SimpleNamespace as NS
    from solver.features.floating import FloatingBodies
    inertia = np.diag([1.0, 2.0, 3.0])
    body = FloatingBody(mk=1, id_begin=0, id_end=10, mass=1.0, centre=(0.0, 0.0, 0.0),
                        inertia=tuple(inertia.ravel()), omega=(1.0, 0.2, 0.5))
    sim = NS(ch=NS(dim=3, step=step), cfg=NS(ftpause=0.0, gravity=(0.0, 0.0, 0.0)), time=0.0)
    f = FloatingBodies(sim, [body])
    w0 = f.omega[0].copy()
    L0, E0 = inertia @ w0, w0 @ inertia @ w0
    dt = 1e-3
    for _ in range(5000):
        if step == "symplectic":
            f.begin_step()
            f.update_accelerations()
            f.after_update(sim, "predictor", dt, False)
            f.update_accelerations()
            f.after_update(sim, "corrector", dt, False)
        else:
            f.update_accelerations()
            f.after_update(sim, "verlet", dt, False)
        sim.time += dt
    iw = f._world_inertia(0)
    w = f.omega[0]
    assert np.abs(w - w0).max() > 0.3                            # it tumbles
    assert np.abs(iw @ w - L0).max() < tol * np.linalg.norm(L0)
    assert abs(w @ iw @ w - E0) < tol * E0
    np.testing.assert_allclose(f.rot[0] @ f.rot[0].T, np.eye(3), atol=1e-12)   # still a rotation


def test_a_fast_body_bounds_the_time_step():
    # DualSPHysics's DtAllParticles = 0 counts fluid and floating particles: a body at 5 m/s (c0 = 20 m/s) must
    # take the step down to CFL h / (10 |v|), as a fluid particle that fast would; no gravity, fluid at rest, so
    # nothing else limits it (and the step stays above DtMin = 0.05 h / c0)
    body_pts = _box(0.0, 2.0, 4, 3)
    fluid_pts = _box(2.5, -1.0, 6, 4)
    sim, body = _scene("verlet", body_pts, fluid_pts, mass=3.0, gravity=(0.0, 0.0, 0.0), velocity=(0.0, 0.0, -5.0))
    dt = sim.step()
    assert dt == pytest.approx(sim.cfg.cflnumber * sim.cfg.h / (10.0 * 5.0), rel=1e-12)


def test_mdbc_normals_of_a_rotating_moving_object_turn_with_it():
    # a prescribed rotation (a flap) with mDBC: the moving particles' normals turn by R(t), the fixed ones stay
    from solver.features.motion import FluidView  # noqa: F401  (the provider protocol's view type)
    w = 2.0
    moving_pts = _box(0.0, 2.0, 4, 3)
    fixed_pts = _box(0.0, 0.0, 4, 1)
    fluid_pts = _box(2.5, -1.0, 6, 4)
    pos = np.vstack([moving_pts, fixed_pts, fluid_pts])
    nb_ = len(moving_pts) + len(fixed_pts)
    c = moving_pts.mean(axis=0)

    class Spin:
        feedback = False

        def step_start(self, t, dt, fluid):
            pass

        def motion(self, t):
            return np.zeros((1, 3)), np.zeros((1, 3))

        def rotation(self, t):
            return rodrigues([0.0, w * t, 0.0])[None], c[None], np.array([[0.0, w, 0.0]])

        def restart_state(self):
            return {}

        def load_restart_state(self, st, time):
            pass

    normals = np.zeros_like(pos)
    normals[:nb_] = [0.6, 0.0, 0.8]
    obj = np.full(len(pos), -1)
    obj[:len(moving_pts)] = 0
    cfg = _cfg("symplectic", [], gravity=(0.0, 0.0, 0.0), boundary="mdbc")
    sim = Simulation(cfg, pos, np.zeros_like(pos), np.full(len(pos), RHO0), np.arange(len(pos)),
                     np.arange(len(pos)) < nb_, moving_obj=obj, motion=Spin(), normals=normals,
                     bdist=np.full(len(pos), 0.5 * DP))
    for _ in range(40):
        sim.step()
    sim.sync_motion()
    rows = np.arange(sim.nbound)
    moving = sim.bound_obj[rows] >= 0
    expect = np.array([0.6, 0.0, 0.8]) @ rodrigues([0.0, w * sim.time, 0.0]).T
    np.testing.assert_allclose(sim.bound_normal[rows[moving]], np.tile(expect, (moving.sum(), 1)), atol=1e-12)
    np.testing.assert_array_equal(sim.bound_normal[rows[~moving]], np.tile([0.6, 0.0, 0.8], ((~moving).sum(), 1)))
    assert w * sim.time > 0.05
