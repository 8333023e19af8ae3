"""The particle system and its time loop: sort -> interaction -> time step -> update + checks.

:class:`Simulation` owns the state arrays (boundary block first, fluid block after, each sorted by cell) and
advances them one step at a time. It allocates only what the scene's choices need: Verlet keeps v^{n-1} and
rho^{n-1}, Symplectic keeps the step-start copies, SPS keeps the velocity gradient and stress; nothing else.
The caller (the run driver in sphcli) decides when to write part files and handles progress and resume.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numba as nb
import numpy as np

from . import integrators as integ
from .config import SolverConfig
from .interaction import build_interaction
from .neighbours import Grid, compute_cells, counting_sort, permute_1d, permute_rows
from .terms.sps import compute_sps_tau


class UnstableRun(Exception):
    """The run cannot go on (NaN, NaN time step, boundary particle out of range, DtMin above the stable step).

    ``diagnostic`` is a dict: step, time, check, message, and the offending particles (ids, positions).
    """

    def __init__(self, message: str, diagnostic: dict):
        super().__init__(message)
        self.diagnostic = diagnostic


@dataclass
class StepStats:
    """Counters since the last reset (one part interval)."""
    steps: int = 0
    dt_sum: float = 0.0
    dt_min: float = math.inf
    dt_max: float = 0.0
    dtmin_clamped: int = 0
    excluded: dict = field(default_factory=dict)

    def add_dt(self, dt: float):
        self.steps += 1
        self.dt_sum += dt
        self.dt_min = min(self.dt_min, dt)
        self.dt_max = max(self.dt_max, dt)

    @property
    def dt_mean(self) -> float:
        return self.dt_sum / self.steps if self.steps else 0.0


class Simulation:
    """WCSPH state and stepping for one scene.

    Parameters are the resolved :class:`SolverConfig` and the initial particles (any order; boundary particles are
    those with ``is_bound`` true). Ids are kept with the particles through every sort.

    Moving boundaries (only for scenes with motion): ``moving_obj`` gives, per particle, the index of the moving
    object it belongs to (-1 for fixed boundary and fluid). :meth:`set_motion` installs a function
    ``motion(t) -> (displacement (nobj, 3), velocity (nobj, 3))`` of rigid translations from the initial position;
    before each interaction the moving particles are put at ``pos0 + displacement(t)`` with velocity ``velocity(t)``
    and the boundary block is re-sorted. A scene without motion allocates none of this.

    mDBC (only for ``Choices.boundary == "mdbc"``): ``normals`` (n, 3) and ``bdist`` (n,), per particle in the
    order of ``pos`` (fluid rows ignored), the unit normal into the fluid and the distance to the boundary interface
    (see :mod:`solver.mdbc`). They follow the boundary block through every sort (moving particles translate, so
    their normal is unchanged). Before each interaction the boundary densities are set from the ghost nodes; the
    boundary continuity equation (DBC) is not used. A DBC scene allocates no normal arrays.
    """

    def __init__(self, cfg: SolverConfig, pos, vel, rho, idp, is_bound, time: float = 0.0, moving_obj=None,
                 normals=None, bdist=None, adopt: bool = False):
        self.cfg = cfg
        self.ch = cfg.choices
        self.C = cfg.constants()
        self.grid = Grid.build(cfg.domain_min, cfg.domain_max, cfg.cell_size, self.ch.cell_div, self.ch.dim)
        self.g = self.grid.args()
        self.fluid_forces, self.bound_forces = build_interaction(self.ch)
        self.time = float(time)
        self.nstep = 0
        self.verlet_counter = 0
        self.dt_next = cfg.dtini_value       # symplectic: the step uses the dt of the previous corrector
        self.last_dt = 0.0
        self.stats = StepStats()
        self.excluded_log = []               # list of dicts (arrays) since last drain
        self.nchunk = max(1, nb.get_num_threads())

        is_bound = np.asarray(is_bound, dtype=bool)
        n = len(is_bound)
        self.ntotal = n
        self.nbound = int(is_bound.sum())
        self.n = n
        front = bool(is_bound[:self.nbound].all())     # boundary block already first (gencase's order)
        order = None if front else np.concatenate([np.nonzero(is_bound)[0], np.nonzero(~is_bound)[0]])
        del is_bound

        def bound_rows(a, dtype):
            """The boundary block's rows of a per-particle input, in the solver's order: always a copy (the sorts
            permute it in place; the caller's array must stay as it was)."""
            a = np.asarray(a, dtype=dtype)
            return np.array(a[:self.nbound] if order is None else a[order][:self.nbound], order="C", copy=True)

        def state_array(src, shape, dtype):
            src = np.asarray(src)
            if front:
                if adopt and src.dtype == dtype and src.shape == shape and src.flags.c_contiguous:
                    return src                     # take the caller's array: no second copy at start-up
                return np.array(src, dtype=dtype, order="C").reshape(shape)
            dst = np.empty(shape, dtype=dtype)
            dst[...] = src[order]                  # gathered in the input's dtype (no float64 temporaries)
            return dst

        # the state in the solver's dtypes and order (boundary block first)
        self.pos = state_array(pos, (n, 3), np.float64)
        self.vel = state_array(vel, (n, 3), np.float64)
        self.rho = state_array(rho, (n,), np.float64)
        self.idp = state_array(idp, (n,), np.int64)
        self.motion = None
        if moving_obj is not None and np.any(bound_rows(moving_obj, np.int64) >= 0):
            # moving particles: initial positions and object index, kept for the boundary block only
            self.bound_obj = bound_rows(moving_obj, np.int64)
            self.bound_pos0 = self.pos[:self.nbound].copy()
            self.nmoving_obj = int(self.bound_obj.max()) + 1
        else:
            self.bound_obj = None
        # ---- mDBC: boundary normals and interface distances (boundary block only; mDBC scenes only)
        self.bound_normal = self.bound_bdist = None
        if self.ch.boundary == "mdbc":
            from .mdbc import DET_LIMIT, build_mdbc, check_normals
            if normals is None or bdist is None:
                raise ValueError("an mDBC scene needs normals and bdist for its boundary particles")
            self.bound_normal = bound_rows(normals, np.float64)
            self.bound_bdist = bound_rows(bdist, np.float64)
            check_normals(self.bound_normal, self.bound_bdist, self.nbound)
            self.mdbc_density = build_mdbc(self.ch)
            self.mdbc_limits = (float(cfg.extra.get("mdbc_det_limit", DET_LIMIT)),
                                float(cfg.extra.get("mdbc_sum_limit", 0.0)))
        # ---- end mDBC
        self.cell = np.empty(n, dtype=np.int64)
        self.code = np.zeros(n, dtype=np.int8)
        self.press = np.empty(n)
        self.ace = np.zeros((n, 3))
        self.ar = np.zeros(n)
        self.viscdt = np.zeros(n)
        # integrator memory: only what the chosen scheme needs
        if self.ch.step == "verlet":
            self.velm1 = self.vel.copy()
            self.rhom1 = self.rho.copy()
        else:
            self.pospre = np.empty((n, 3))
            self.velpre = np.empty((n, 3))
            self.rhopre = np.empty(n)
        empty6 = np.empty((0, 6))
        if self.ch.visco == "laminar_sps":
            self.gradvel = np.zeros((n, 6))
            self.tau = np.zeros((n, 6))
        else:
            self.gradvel = empty6
            self.tau = empty6
        # sort buffers
        ncells = self.grid.ncells
        # cell tables in int32: they scale with the domain, not the fluid (up to 2^31 particles)
        self.fcs = np.empty(ncells + 1, dtype=np.int32)
        self.bcs = np.empty(ncells + 1, dtype=np.int32)
        self._counts = np.empty(ncells + 2, dtype=np.int32)
        self._order = np.empty(n, dtype=np.int64)
        self._s3 = np.empty((n, 3))
        self._s1 = np.empty(n)
        self._si = np.empty(n, dtype=np.int64)
        self._s6 = np.empty((n, 6)) if self.ch.visco == "laminar_sps" else empty6
        self.lim = (cfg.rhopout_min, cfg.rhopout_max, (0.9 * cfg.cell_size) ** 2)

        # initial checks and sort: boundaries once (fixed), fluid every step
        compute_cells(self.pos, 0, n, self.g, self.cell)
        outside = np.nonzero(self.cell[:n] == ncells)[0]
        if len(outside):
            i = outside[0]
            raise UnstableRun(
                f"{len(outside)} particle(s) start outside the simulation domain, e.g. id {self.idp[i]} at "
                f"{tuple(np.round(self.pos[i], 6))}; domain {cfg.domain_min} .. {cfg.domain_max}",
                {"check": "domain", "step": 0, "time": self.time, "ids": self.idp[outside[:20]].tolist()})
        self._sort_block(0, self.nbound, self.bcs, bound=True)
        self._sort_block(self.nbound, self.n, self.fcs, bound=False)

    # ------------------------------------------------------------------ sorting
    def _arrays_following_particles(self, bound: bool):
        rows = [self.pos, self.vel]
        ones = [self.rho]
        ints = [self.idp, self.cell]
        if self.ch.step == "verlet":
            rows.append(self.velm1)
            ones.append(self.rhom1)
        elif not bound:
            rows += [self.pospre, self.velpre]
            ones.append(self.rhopre)
        else:
            ones.append(self.rhopre)
        return rows, ones, ints

    def _sort_block(self, start, end, cellstart, bound):
        ncells = self.grid.ncells
        new_end = counting_sort(self.cell, start, end, ncells, cellstart, self._order, self._counts)
        rows, ones, ints = self._arrays_following_particles(bound)
        for a in rows:
            permute_rows(a, self._order, start, end, self._s3)
        for a in ones:
            permute_1d(a, self._order, start, end, self._s1)
        for a in ints:
            permute_1d(a, self._order, start, end, self._si)
        if self.ch.visco == "laminar_sps" and not bound:
            permute_rows(self.tau, self._order, start, end, self._s6)
        if bound and self.bound_obj is not None:
            permute_rows(self.bound_pos0, self._order, start, end, self._s3)
            permute_1d(self.bound_obj, self._order, start, end, self._si)
        if bound and self.bound_normal is not None:          # mDBC normals follow their particles
            permute_rows(self.bound_normal, self._order, start, end, self._s3)
            permute_1d(self.bound_bdist, self._order, start, end, self._s1)
        return new_end

    def _resort_fluid(self):
        self.n = self._sort_block(self.nbound, self.n, self.fcs, bound=False)

    # ------------------------------------------------------------------ motion
    def set_motion(self, motion, between_steps=None):
        """Install ``motion(t) -> (displacement (nobj,3), velocity (nobj,3))`` for the moving objects, called at
        each step's start (and midpoint). ``between_steps(t)``, same signature, gives the positions for a part
        file or restart written at the current time without side effects (a feedback motion such as AWAS
        measures and updates only at a step's start); default: ``motion``."""
        if self.bound_obj is None:
            raise ValueError("this scene has no moving boundary particles")
        self.motion = motion
        self.motion_between_steps = between_steps or motion

    def _move_boundaries(self, t: float, motion=None):
        """Put the moving particles where the motion says they are at time t, then re-sort the boundary block."""
        disp, vel = (motion or self.motion)(t)
        disp = np.asarray(disp, dtype=np.float64).reshape(self.nmoving_obj, 3)
        vel = np.asarray(vel, dtype=np.float64).reshape(self.nmoving_obj, 3)
        apply_rigid_translation(self.pos, self.vel, self.bound_pos0, self.bound_obj, disp, vel, self.nbound)
        compute_cells(self.pos, 0, self.nbound, self.g, self.cell)
        if np.any(self.cell[:self.nbound] == self.grid.ncells):
            bad = np.nonzero(self.cell[:self.nbound] == self.grid.ncells)[0]
            self._fail("boundary", f"{len(bad)} moving boundary particle(s) left the domain", bad)
        self._sort_block(0, self.nbound, self.bcs, bound=True)

    # ------------------------------------------------------------------ physics
    def _interact(self):
        C = self.C
        if self.bound_normal is not None:                    # mDBC: boundary densities from the ghost nodes
            self.mdbc_density(self.pos, self.rho, self.bound_normal, self.bound_bdist, self.nbound, self.fcs,
                              self.g, C, self.mdbc_limits[0], self.mdbc_limits[1], self.cfg.rhopout_max,
                              self.code)
        integ.prepare(self.rho, 0, self.n, C.b, C.inv_rhop0, C.gamma, self.press)
        self.fluid_forces(self.pos, self.vel, self.rho, self.press, self.cell, self.nbound, self.n, self.fcs,
                          self.bcs, self.g, C, self.ace, self.ar, self.viscdt, self.gradvel, self.tau)
        if self.bound_normal is None:                        # DBC: boundary continuity equation
            self.bound_forces(self.pos, self.vel, self.rho, self.cell, 0, self.nbound, self.fcs, self.g, C,
                              self.ar, self.viscdt)
        if self.ch.visco == "laminar_sps":
            compute_sps_tau(self.gradvel, self.rho, self.nbound, self.n, C, self.tau)

    def _dt_from_forces(self) -> float:
        cfg = self.cfg
        if cfg.dtfixed > 0:
            return cfg.dtfixed
        vstart = 0 if cfg.dt_all_particles else self.nbound
        a2, v2, vd = integ.step_maxima(self.ace, self.vel, self.viscdt, self.nbound, vstart, self.n, self.nchunk)
        h = cfg.h
        dtf = math.sqrt(h / math.sqrt(a2)) if a2 > 0 else math.inf
        dtcv = h / (max(cfg.c0, 10.0 * math.sqrt(v2)) + h * vd)
        dt = cfg.cflnumber * min(dtf, dtcv)
        if not math.isfinite(dt):
            self._fail("time step", f"the time step is {dt} (max |a|^2 = {a2}, max |v|^2 = {v2})")
        dtmin = cfg.dtmin_value
        if dt < dtmin:
            self.stats.dtmin_clamped += 1
            stable = dt / cfg.cflnumber   # the CFL = 1 limit: beyond it no explicit step is stable
            if dtmin > stable:
                self._fail("DtMin", f"DtMin = {dtmin:.4g} s is larger than the stable time step {stable:.4g} s "
                                    f"(CFL 1); lower DtMin/CoefDtMin or refine the case")
            dt = dtmin
        return dt

    def _fail(self, check, message, idx=None):
        diag = {"check": check, "step": self.nstep, "time": self.time, "message": message}
        if idx is not None and len(idx):
            diag["ids"] = self.idp[idx[:20]].tolist()
            diag["positions"] = self.pos[idx[:20]].tolist()
            diag["count"] = int(len(idx))
        raise UnstableRun(f"step {self.nstep}, t = {self.time:.6g} s: {check}: {message}", diag)

    def _collect_exclusions(self):
        nb_ = self.nbound
        codes = self.code[nb_:self.n]
        bad = np.nonzero(codes)[0]
        idx = bad + nb_
        # NaN first: it spreads to the boundary within the step, and the fluid particle is the cause
        fatal = idx[self.code[idx] == integ.NOT_FINITE]
        if len(fatal):
            i = fatal[0]
            self._fail("NaN", f"{len(fatal)} fluid particle(s) have NaN or infinite values, e.g. id "
                              f"{self.idp[i]} near {tuple(np.round(self.pos[i], 6))}", fatal)
        if nb_:
            bbad = np.nonzero(self.code[:nb_])[0]
            if len(bbad):
                i = bbad[0]
                check = "NaN" if not np.isfinite(self.rho[i]) else "boundary"
                self._fail(check, f"{len(bbad)} boundary particle(s) would be excluded (density "
                                  f"{self.rho[i]:.6g} outside [.., {self.cfg.rhopout_max}]), e.g. id "
                                  f"{self.idp[i]} at {tuple(np.round(self.pos[i], 6))}", bbad)
        if len(bad) == 0:
            return
        rec = {"time": self.time, "idp": self.idp[idx].copy(), "pos": self.pos[idx].copy(),
               "vel": self.vel[idx].copy(), "rhop": self.rho[idx].copy(), "reason": self.code[idx].copy()}
        self.excluded_log.append(rec)
        for k in rec["reason"]:
            name = integ.REASONS[int(k)]
            self.stats.excluded[name] = self.stats.excluded.get(name, 0) + 1
        nfluid0 = self.ntotal - self.nbound
        gone = nfluid0 - (self.n - self.nbound) + len(idx)
        if gone > self.cfg.parts_out_max * nfluid0:
            reasons = ", ".join(f"{v} {k}" for k, v in self.stats.excluded.items())
            self._fail("PartsOutMax", f"{gone} of {nfluid0} fluid particles excluded, more than PartsOutMax = "
                                      f"{self.cfg.parts_out_max:g} of them (this interval: {reasons}); the run is "
                                      f"unstable: lower the CFL number or use the symplectic integrator", idx)

    # ------------------------------------------------------------------ stepping
    def step(self) -> float:
        """Advance one time step; returns dt. Raises UnstableRun with a diagnostic when the run cannot go on."""
        if self.ch.step == "verlet":
            dt = self._step_verlet()
        else:
            dt = self._step_symplectic()
        self.nstep += 1
        self.time += dt
        self.last_dt = dt
        self.stats.add_dt(dt)
        return dt

    def _step_verlet(self) -> float:
        C, cfg = self.C, self.cfg
        if self.motion is not None:
            self._move_boundaries(self.time)
        self._interact()
        dt = self._dt_from_forces()
        self.verlet_counter += 1
        euler = self.verlet_counter >= cfg.verlet_steps
        if euler:
            self.verlet_counter = 0
        integ.verlet_fluid(self.pos, self.vel, self.rho, self.velm1, self.rhom1, self.ace, self.ar, self.nbound,
                           self.n, dt, euler, C.gx, C.gy, C.gz, self.lim, self.g, self.cell, self.code)
        if self.bound_normal is None:                        # DBC only (mDBC sets them in _interact)
            integ.verlet_bound(self.rho, self.rhom1, self.ar, 0, self.nbound, dt, euler, C.rhop0,
                               cfg.rhopout_max, self.code)
        self._collect_exclusions()
        self._resort_fluid()
        return dt

    def _step_symplectic(self) -> float:
        C, cfg = self.C, self.cfg
        dt = self.dt_next
        if self.motion is not None:
            self._move_boundaries(self.time)
        self._interact()
        integ.symplectic_predictor_fluid(self.pos, self.vel, self.rho, self.pospre, self.velpre, self.rhopre,
                                         self.ace, self.ar, self.nbound, self.n, dt, C.gx, C.gy, C.gz,
                                         self.lim, self.g, self.cell, self.code)
        if self.bound_normal is None:
            integ.symplectic_bound(self.rho, self.rhopre, self.ar, 0, self.nbound, dt, 0, C.rhop0,
                                   cfg.rhopout_max, self.code)
        self._collect_exclusions()
        self._resort_fluid()
        if self.motion is not None:
            self._move_boundaries(self.time + 0.5 * dt)
        self._interact()
        integ.symplectic_corrector_fluid(self.pos, self.vel, self.rho, self.pospre, self.velpre, self.rhopre,
                                         self.ace, self.ar, self.nbound, self.n, dt, C.gx, C.gy, C.gz,
                                         self.lim, self.g, self.cell, self.code)
        if self.bound_normal is None:
            integ.symplectic_bound(self.rho, self.rhopre, self.ar, 0, self.nbound, dt, 1, C.rhop0,
                                   cfg.rhopout_max, self.code)
        self._collect_exclusions()
        self.dt_next = self._dt_from_forces()
        self._resort_fluid()
        return dt

    # ------------------------------------------------------------------ state access
    def sync_motion(self):
        """Put moving boundaries where the motion has them at ``self.time``. A step moves them at its start (and,
        symplectic, at its midpoint), so between steps they sit at the last step's start or midpoint; part files
        and restarts call this so that positions match their time stamp. Idempotent: the next step moves them to
        the same place."""
        if self.motion is not None:
            self._move_boundaries(self.time, self.motion_between_steps)

    def snapshot(self, copy: bool = True):
        """The particles still in the run: (idp, pos, vel, rho), moving boundaries at ``self.time``;
        ``copy=False`` gives views (for an immediate write: no extra memory per particle)."""
        self.sync_motion()
        n = self.n
        out = self.idp[:n], self.pos[:n], self.vel[:n], self.rho[:n]
        return tuple(a.copy() for a in out) if copy else out

    def drain_excluded(self):
        """Excluded-particle records since the last call (list of dicts with time, idp, pos, vel, rhop, reason)."""
        out, self.excluded_log = self.excluded_log, []
        return out

    def restart_state(self, copy: bool = True) -> dict:
        """Everything needed to continue bit-for-bit from here (written next to each part file); ``copy=False``
        gives views of the state arrays, for an immediate write."""
        self.sync_motion()
        n = self.n
        take = (lambda a: a[:n].copy()) if copy else (lambda a: a[:n])
        st = {"time": self.time, "nstep": self.nstep, "verlet_counter": self.verlet_counter,
              "dt_next": self.dt_next, "idp": take(self.idp), "pos": take(self.pos), "vel": take(self.vel),
              "rho": take(self.rho)}
        if self.ch.step == "verlet":
            st["velm1"] = take(self.velm1)
            st["rhom1"] = take(self.rhom1)
        if self.ch.visco == "laminar_sps":
            st["tau"] = take(self.tau)
        return st

    def load_restart_state(self, st: dict):
        """Overwrite the state with a restart record whose particle set matches (by id)."""
        n = len(st["idp"])
        idp = np.asarray(st["idp"], dtype=np.int64)
        is_bound = idp < self.nbound        # boundary particles have the lowest ids (DualSPHysics numbering)
        order = np.concatenate([np.nonzero(is_bound)[0], np.nonzero(~is_bound)[0]])
        if self.bound_obj is not None:
            # the moving particles' reference positions follow their ids into the new order
            by_id = np.argsort(self.idp[:self.nbound])
            new_ids = idp[order][:self.nbound]
            src = by_id[np.searchsorted(self.idp[:self.nbound][by_id], new_ids)]
            self.bound_pos0[:] = self.bound_pos0[src]
            self.bound_obj[:] = self.bound_obj[src]
        if self.bound_normal is not None:
            # mDBC normals follow their ids into the new order
            by_id = np.argsort(self.idp[:self.nbound])
            src = by_id[np.searchsorted(self.idp[:self.nbound][by_id], idp[order][:self.nbound])]
            self.bound_normal[:] = self.bound_normal[src]
            self.bound_bdist[:] = self.bound_bdist[src]
        self.n = n
        self.idp[:n] = idp[order]
        self.pos[:n] = st["pos"][order]
        self.vel[:n] = st["vel"][order]
        self.rho[:n] = st["rho"][order]
        if self.ch.step == "verlet":
            self.velm1[:n] = st.get("velm1", st["vel"])[order]
            self.rhom1[:n] = st.get("rhom1", st["rho"])[order]
        if self.ch.visco == "laminar_sps" and "tau" in st:
            self.tau[:n] = st["tau"][order]
        self.time = float(st["time"])
        self.nstep = int(st.get("nstep", 0))
        self.verlet_counter = int(st.get("verlet_counter", 0))
        self.dt_next = float(st.get("dt_next", self.cfg.dtini_value))
        compute_cells(self.pos, 0, n, self.g, self.cell)
        self._sort_block(0, self.nbound, self.bcs, bound=True)
        self._resort_fluid()

    def memory_bytes(self) -> int:
        return sum(a.nbytes for a in self.__dict__.values() if isinstance(a, np.ndarray))


@nb.njit(cache=True)
def apply_rigid_translation(pos, vel, pos0, obj, disp, objvel, nbound):
    for i in range(nbound):
        k = obj[i]
        if k >= 0:
            for a in range(3):
                pos[i, a] = pos0[i, a] + disp[k, a]
                vel[i, a] = objvel[k, a]


def set_threads(n: int | None):
    if n:
        nb.set_num_threads(min(int(n), nb.config.NUMBA_NUM_THREADS))

