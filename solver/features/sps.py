"""Laminar + SPS: Smagorinsky sub-particle-scale stress (Dalrymple & Rogers 2006; Gotoh et al. 2001), the
``laminar_sps`` viscosity.

Velocity gradient from the neighbours, grad v_i = sum_j V_j (v_j - v_i) (x) grad_i W, stored per particle as
(xx, xy, xz, yy, yz, zz) with the off-diagonal entries holding du/dy + dv/dx (twice the strain rate).
With |S|^2 = 2 S:S, the eddy viscosity nu_t = (Cs dp)^2 |S| and the stress (divided by rho^2, as it enters
the momentum equation dv_i/dt += sum_j m_j (tau_i/rho_i^2 + tau_j/rho_j^2) . grad_i W):

    tau/rho^2 = (2 nu_t S - (2/3) nu_t div(v) I - (2/3) CI dp^2 |S|^2 I) / rho,   Cs = 0.12, CI = 0.0066.

The pair loop (compiled with the SPS terms for ``Choices.visco == "laminar_sps"``) stores the gradient in
``gradvel`` and uses ``tau`` of the last interaction; after each interaction the backend's ``sps_tau`` computes the
new stress (CPU: :mod:`solver.backends.cpu.sps`). Arrays: ``tau`` (fluid rows, follows the fluid sort, in the restart
record) and ``gradvel`` (a work array, rewritten at each interaction).
"""
from __future__ import annotations

from solver.features.base import ArraySpec, Feature


class SubParticleStress(Feature):
    name = "sps"
    order = 30
    arrays = (ArraySpec("tau", (6,), block="fluid", restart="save"),
              ArraySpec("gradvel", (6,), block="fluid", sort=False))

    @classmethod
    def build(cls, sim, inputs):
        return cls() if sim.ch.visco == "laminar_sps" else None

    def after_interaction(self, sim):
        a = sim.arrays
        sim.backend.sps_tau(a["gradvel"], sim.rho, sim.nbound, sim.n, sim.C, a["tau"])

    def diagnostics(self, sim) -> dict:
        return {"sps_cs": sim.cfg.sps_cs, "sps_ci": sim.cfg.sps_ci}
