"""Modified dynamic boundary conditions (mDBC; English et al. 2022, Comput. Part. Mech. 9, 911-925).

Each boundary particle b has a unit normal n_b (into the fluid) and the distance d_b from it to the boundary
interface (half a dp beyond the outermost boundary layer). Its ghost node is the mirror of b across the interface,
``x_g = x_b + 2 d_b n_b``. Before every interaction the backend's ``mdbc_density`` sets, for every boundary particle,

* at the ghost node, from the FLUID particles j only (V_j = m_j / rho_j, r = x_g - x_j, W = W(r), grad W = F(r) r),
  the first-order kernel-corrected density and density gradient (Liu & Liu 2006): with the Taylor expansion
  rho_j = rho_g - grad(rho)_g . r, weighting by V_j W and by V_j grad W gives the (dim+1) x (dim+1) system

      [ sum V W        -sum V W r^T      ] [ rho_g        ]   [ sum m W      ]
      [ sum V grad W   -sum V grad W r^T ] [ grad(rho)_g  ] = [ sum m grad W ]

* then ``rho_b = rho_g + grad(rho)_g . (x_b - x_g)`` (the ghost value extrapolated back along the normal: exact for
  a hydrostatic field, whatever the layer);
* when |det| of that matrix is below ``det_limit`` (1e-3, DualSPHysics's default: the matrix is dimensionless in
  its determinant, ~1 for a full support, so 1e-3 means the fluid covers only a sliver of the ghost's support),
  the Shepard (zeroth-order) value ``sum m W / sum V W`` at the ghost node, not extrapolated; the same when the
  kernel sum ``sum V W`` at the ghost is below 0.5 (the kernel's ``FIRST_ORDER_SUM``; our addition, MeasureTool's
  kclimit): there a few fluid particles (a thin surge front) can give a matrix above the determinant limit but a
  gradient so poorly determined that extrapolating it over the ghost distance (up to ~9 dp for a 5th layer) gives
  densities far outside the fluid's (seen in cases/mdbc_bed2d at dp 0.04: 1500 kg/m^3 from one fluid neighbour);
* with no fluid in the ghost's support, or a kernel sum ``sum V W`` below ``sum_limit`` (DualSPHysics's
  MdbcThreshold, default 0), rho0.

The extrapolated value is limited to the range of the fluid densities in the ghost's support, widened by
``rho0 |g| (2 d_b + 2h) / c0^2`` (the hydrostatic density change over the extrapolation distance plus a kernel
radius), a min/max limiter in the spirit of Barth & Jespersen (1989) and our addition: without it a surge front
hitting a slope (cases/mdbc_bed2d) extrapolated a poorly determined gradient to 1350-1500 kg/m^3 in a deep layer;
with it a still fluid is still reproduced exactly (the tests check a linear field to 1e-6).

As with DBC the result is never below rho0 (our choice, documented: it keeps walls from pulling on the fluid at a
free surface where the extrapolation can undershoot). The boundary continuity equation (DBC) is not used.

Boundary velocity, DualSPHysics's ``SlipMode``:

* 1 (``Choices.slip == "dbc"``): the prescribed one (0 for fixed walls, the motion's for moving ones); the fluid sees
  boundary particles in the pair loop exactly as with DBC.
* 2 (``"noslip"``, English et al. 2022): the ghost's velocity v_g from the same first-order system as its density
  (three more right-hand sides: sum V_j W v_j and sum V_j grad W v_j; exact for a linear velocity field even where
  the wall cuts the ghost's support, which a Shepard value ``sum V W v / sum V W`` is not: in a Poiseuille channel
  at H/dp 20 Shepard made the wall too sticky, -2.8 % of u_max, the first-order value +2.6 %, most of it the
  laminar operator's own deficit), Shepard where the density falls back to Shepard; the boundary particle takes
  ``v_b = 2 v_wall - v_g``,
  the velocity mirrored through the interface, so that the velocity interpolated across it is v_wall there. The
  pair loop's viscous (and continuity) terms then see a wall that sticks at the interface, half a dp beyond the
  boundary particles, instead of a layer of particles at rest. v_wall is the motion's velocity for moving
  particles and 0 for fixed ones. A ghost with no fluid around it gives v_b = v_wall.
* 3 (free slip) is refused by name at run (sphcli.run.config).

Periodic scenes: the ghost node of a wall particle near a periodic side sees the fluid across it (the wrapped cell
windows of the pair loops; a ghost beyond the side is first brought back into the period).

Arrays (boundary block, matched by id on a resume): ``bound_normal`` (nbound, 3) and ``bound_bdist`` (nbound,), from
the constructor's ``normals`` / ``bdist`` (gencase); they follow the boundary sort; the motion feature turns the
normals of rotating objects (flaps) and the floating feature those of floating bodies. The kernel is the backend's ``mdbc_density`` (CPU: :mod:`solver.backends.cpu.mdbc`),
compiled per :class:`solver.config.Choices` and only built for mDBC scenes; ``cfg.extra`` may set ``mdbc_det_limit``
and ``mdbc_sum_limit``.
"""
from __future__ import annotations

import numpy as np

from solver.features.base import ArraySpec, Feature

DET_LIMIT = 1e-3
NO_MOTION = np.empty(0, np.int64)     # bound_obj of a scene without moving boundaries


def turn_normals(normal, obj, rot, rot_now):
    """Turn the normals of the rows of each rigid object k (``obj[row] == k``; -1: not moved) from the rotation
    ``rot_now[k]`` they are at to ``rot[k]`` (both (nobj, 3, 3), since the start), in place; returns the rotation
    they are at now (``rot`` copied). Moving and floating objects call it: the normals are not in the restart
    record, so in memory they are always at the rotation the caller last gave (the start's in a new process)."""
    if np.array_equal(rot, rot_now):
        return rot_now
    turn = rot @ np.transpose(rot_now, (0, 2, 1))
    rows = np.nonzero(obj >= 0)[0]
    normal[rows] = np.einsum("rij,rj->ri", turn[obj[rows]], normal[rows])
    return rot.copy()


def check_normals(normal, bdist, nbound: int) -> None:
    """ValueError unless the boundary normals are finite, of the right shape and the distances are >= 0."""
    if normal.shape != (nbound, 3) or bdist.shape != (nbound,):
        raise ValueError(f"mDBC: normals {normal.shape} / bdist {bdist.shape} do not match {nbound} boundary "
                         f"particles")
    if not (np.all(np.isfinite(normal)) and np.all(np.isfinite(bdist))):
        raise ValueError("mDBC: boundary normals or distances are not finite")
    if np.any(bdist < 0):
        raise ValueError("mDBC: negative boundary-interface distance")


class MDBC(Feature):
    name = "mdbc"
    order = 20
    inputs = ("normals", "bdist")
    arrays = (ArraySpec("bound_normal", (3,), block="bound", restart="id"),
              ArraySpec("bound_bdist", block="bound", restart="id"))

    def __init__(self, det_limit: float, sum_limit: float):
        self.det_limit = det_limit
        self.sum_limit = sum_limit

    @classmethod
    def build(cls, sim, inputs):
        if inputs.get("normals") is None or inputs.get("bdist") is None:
            raise ValueError("an mDBC scene needs normals and bdist for its boundary particles")
        extra = sim.cfg.extra
        return cls(float(extra.get("mdbc_det_limit", DET_LIMIT)), float(extra.get("mdbc_sum_limit", 0.0)))

    def initial_arrays(self, sim, inputs) -> dict:
        normal = inputs.bound_rows(inputs.get("normals"), np.float64)
        bdist = inputs.bound_rows(inputs.get("bdist"), np.float64)
        check_normals(normal, bdist, sim.nbound)
        return {"bound_normal": normal, "bound_bdist": bdist}

    def before_interaction(self, sim, t: float, step_start: bool):
        """Boundary densities (with no-slip also velocities) from the ghost nodes (the boundary continuity equation
        is not used). Runs after the motion feature, which has just put the moving particles' own velocity in vel."""
        a = sim.arrays
        bound_obj = a["bound_obj"] if "bound_obj" in a else NO_MOTION   # the motion feature's, when there is one
        sim.backend.mdbc_density(sim.pos, sim.vel, sim.rho, a["bound_normal"], a["bound_bdist"], bound_obj,
                                 sim.nbound, sim.fcs, sim.g, sim.C, self.det_limit, self.sum_limit,
                                 sim.cfg.rhopout_max, sim.code)

    def diagnostics(self, sim) -> dict:
        return {"boundary": "mdbc", "det_limit": self.det_limit, "sum_limit": self.sum_limit}
