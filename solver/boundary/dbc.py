"""Dynamic boundary conditions (DBC; Dalrymple & Knio 2001, Crespo et al. 2007), as in DualSPHysics.

Boundary particles keep their prescribed velocity (zero, or the motion's) and evolve only their density, by the
continuity equation summed over their fluid neighbours,

    drho_b/dt = rho_b sum_j m_j (v_b - v_j) . grad_b W_bj / rho_j,

integrated with the fluid's scheme (Verlet: rho^{n+1} = rho^{n-1} + 2 dt drho^n, Euler every VerletSteps-th step;
symplectic: predictor rho^n + dt/2 drho^n, corrector rho^n (2 - eps)/(2 + eps)), never below rho0; a density above
RhopOutMax is fatal (code BOUND_OUT). The fluid sees boundary particles in the pair loop as neighbours with the
boundary mass and ViscoBoundFactor.
"""
from __future__ import annotations

from solver.features.base import Feature


class DBC(Feature):
    name = "dbc"
    order = 20

    def after_interaction(self, sim):
        sim.backend.bound_forces(sim.pos, sim.vel, sim.rho, sim.cell, 0, sim.nbound, sim.fcs, sim.g, sim.C, sim.ar,
                                 sim.viscdt)

    def after_update(self, sim, stage: str, dt: float, euler: bool):
        C, rhomax = sim.C, sim.cfg.rhopout_max
        if stage == "verlet":
            sim.backend.verlet_bound(sim.rho, sim.arrays["rhom1"], sim.ar, 0, sim.nbound, dt, euler, C.rhop0, rhomax,
                                     sim.code)
        else:
            sim.backend.symplectic_bound(sim.rho, sim.arrays["rhopre"], sim.ar, 0, sim.nbound, dt,
                                         0 if stage == "predictor" else 1, C.rhop0, rhomax, sim.code)

    def diagnostics(self, sim) -> dict:
        return {"boundary": "dbc"}
