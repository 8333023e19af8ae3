"""The backend seam: the compute kernels a :class:`solver.simulation.Simulation` calls, behind one small interface.

``Simulation`` and the features (:mod:`solver.features`, :mod:`solver.boundary`) own the state and decide what
happens in a step; a :class:`Backend` does the per-particle work: the neighbour search (cells, counting sort, the
permutation of the arrays that follow the particles), the pair interaction (fluid side and, for DBC, boundary side),
the integrator updates, the time-step reductions and the kernels of the boundary models and features. They never
call numba (or any other compiler) themselves, so a new backend (a GPU one) is a new folder here plus one line in
:data:`BACKENDS`.

A backend is made per scene by :func:`make_backend` from the scene's :class:`solver.config.Choices`: the CPU backend
compiles each loop for those choices (the choice-dependent terms are inlined, so no branch on a model choice is left
in a loop) and keeps the compiled functions cached per choice set. All arrays are numpy arrays owned by the caller;
index arguments are absolute (``[start, end)`` of the state arrays, boundary block first). ``g`` is
:meth:`solver.grid.Grid.args`, ``C`` the :class:`solver.config.Constants`, ``lim`` ``(rhomin, rhomax, maxdisp2)``.
"""
from __future__ import annotations

import importlib

import numpy as np

from solver.config import Choices

# backend name -> "module:class"; a new backend is one line here (and its folder)
BACKENDS = {"cpu": "solver.backends.cpu:CpuBackend"}


class Backend:
    """The kernels of one scene. Every method works in place on the arrays it is given (nothing is returned unless
    stated). Exclusion codes are :mod:`solver.codes`."""

    name = ""

    # ---- arrays: the state lives in arrays the backend can compute on
    def empty(self, shape, dtype=np.float64):
        """An uninitialised array of the backend's memory."""
        raise NotImplementedError

    def zeros(self, shape, dtype=np.float64):
        raise NotImplementedError

    # ---- neighbour search (:mod:`solver.grid`)
    def cells(self, pos, start, end, g, cell):
        """cell[i] = the cell of pos[i] for i in [start, end), ``ncells`` when outside the grid."""
        raise NotImplementedError

    def sort(self, cell, start, end, ncells, cellstart, order) -> int:
        """Stable counting sort of [start, end) by cell: ``order[start:end]`` (new position -> old index),
        ``cellstart[0..ncells]`` (absolute start of each cell; it has ncells + 2 entries, the last one scratch);
        returns the end of the particles still in the run."""
        raise NotImplementedError

    def permute(self, arr, order, start, end, scratch):
        """arr[start:end] = arr[order[start:end]] (rows of a 2D array, or a 1D one), through ``scratch`` (same row
        shape and dtype, at least ``end`` rows)."""
        raise NotImplementedError

    # ---- interaction
    def pressure(self, rho, start, end, C, press):
        """Tait pressure of [start, end) (:mod:`solver.terms.eos`)."""
        raise NotImplementedError

    def fluid_forces(self, pos, vel, rho, press, cell, nbound, n, fcs, bcs, g, C, ace, ar, viscdt, gradvel, tau):
        """Accelerations ``ace``, density rates ``ar`` and viscous-dt terms ``viscdt`` of the fluid [nbound, n) from
        their fluid (``fcs``) and boundary (``bcs``) neighbours; with SPS also the velocity gradient ``gradvel`` and
        the stress ``tau`` of the last interaction (zero-length arrays otherwise)."""
        raise NotImplementedError

    def bound_forces(self, pos, vel, rho, cell, bstart, bend, fcs, g, C, ar, viscdt):
        """DBC: ``ar`` and ``viscdt`` of the boundary particles [bstart, bend) from their fluid neighbours."""
        raise NotImplementedError

    # ---- integrator updates (each writes the new cell and the exclusion code of each particle)
    def verlet_fluid(self, pos, vel, rho, velm1, rhom1, ace, ar, start, end, dt, euler, gx, gy, gz, lim, g, cell,
                     code, shiftgrad, shiftdet, shift_ah, shift_tfs, shift_coeftfs):
        """The shift arguments: the pair loop's sum of V_j grad W and div(r) (zero-length: no shifting), ShiftCoef h,
        ShiftTFS and dim - ShiftTFS (:mod:`solver.features.shifting`)."""
        raise NotImplementedError

    def verlet_bound(self, rho, rhom1, ar, start, end, dt, euler, rhop0, rhomax, code):
        raise NotImplementedError

    def symplectic_predictor(self, pos, vel, rho, pospre, velpre, rhopre, ace, ar, start, end, dt, gx, gy, gz, lim,
                             g, cell, code):
        raise NotImplementedError

    def symplectic_corrector(self, pos, vel, rho, pospre, velpre, rhopre, ace, ar, start, end, dt, gx, gy, gz, lim,
                             g, cell, code, shiftgrad, shiftdet, shift_ah, shift_tfs, shift_coeftfs):
        raise NotImplementedError

    def symplectic_bound(self, rho, rhopre, ar, start, end, dt, stage, rhop0, rhomax, code):
        """stage 0: predictor (saves rho^n in ``rhopre``); 1: corrector."""
        raise NotImplementedError

    # ---- time step
    def step_maxima(self, ace, vel, viscdt, fstart, vstart, end):
        """(max |a|^2 over [fstart, end), max |v|^2 over [vstart, end), max viscdt over [0, end))."""
        raise NotImplementedError

    # ---- boundary models and features
    def mdbc_density(self, pos, vel, rho, normal, bdist, bound_obj, nbound, fcs, g, C, det_limit, sum_limit,
                     rhomax, code):
        """mDBC: the boundary densities (and with no-slip the boundary velocities) from their ghost nodes
        (:mod:`solver.boundary.mdbc`)."""
        raise NotImplementedError

    def sps_tau(self, gradvel, rho, start, end, C, tau):
        """SPS: the stress of [start, end) from its velocity gradient (:mod:`solver.features.sps`)."""
        raise NotImplementedError

    def rigid_translation(self, pos, vel, pos0, obj, disp, objvel, nbound):
        """Moving boundaries: pos = pos0 + disp[obj], vel = objvel[obj] where obj >= 0
        (:mod:`solver.features.motion`)."""
        raise NotImplementedError

    def rigid_motion(self, pos, vel, pos0, obj, disp, objvel, rot, centre, omega, nbound):
        """Moving boundaries that rotate: pos = c + R (pos0 - c) + disp, vel = objvel + omega x (pos - c - disp)
        per object (R (nobj, 3, 3), c and omega (nobj, 3)) (:mod:`solver.features.motion`)."""
        raise NotImplementedError

    def damping(self, pos, vel, start, end, dt, zones):
        """Damping zones: scale the velocities of the fluid [start, end) by each zone's factors (rows of ``zones``,
        :data:`solver.features.damping.ZONE_COLUMNS`; :mod:`solver.features.damping`)."""
        raise NotImplementedError

    def add_group_acceleration(self, ace, pos, vel, idp, start, end, table):
        """External accelerations: the linear and rotation terms of group k (rows of ``table``,
        :data:`solver.features.accinput.TABLE_COLUMNS`) added to the fluid particles in [start, end) whose id lies
        in [table[k, 0], table[k, 1]) (:mod:`solver.features.accinput`)."""
        raise NotImplementedError

    def floating_forces(self, pos, vel, rho, press, cell, nbound, fobj, fcs, bcs, g, C, tau, force, ar):
        """Floating bodies: the force of the fluid and of the other boundaries on each floating particle (rows
        with ``fobj >= 0``), and the other boundaries' continuity term added to its ``ar``
        (:mod:`solver.features.floating`)."""
        raise NotImplementedError

    def floating_sums(self, pos, force, fobj, nbound, centre, out):
        """Floating bodies: per body, the sum of its particles' forces and their torque about ``centre``."""
        raise NotImplementedError


def make_backend(choices: Choices, name: str = "cpu") -> Backend:
    """The backend ``name`` for a scene's choices."""
    if name not in BACKENDS:
        raise ValueError(f"unknown backend {name!r} (known: {', '.join(BACKENDS)})")
    module, cls = BACKENDS[name].split(":")
    return getattr(importlib.import_module(module), cls)(choices)


def set_threads(n: int | None):
    """Threads of the CPU backend (numba's thread pool); None or 0 leaves the default."""
    from .cpu import set_threads as cpu_threads
    cpu_threads(n)
