"""The run driver behind ``sph run``: solver time loop, part files, statistics, exclusions, progress, resume.

Files in ``OUTDIR/data`` (each written to a temporary name and renamed, so a killed run never leaves a partial one):

* ``Part_NNNN.h5``   the particles every TimeOut (idp, float64 pos, vel, rhop; see :mod:`sphcli.io.partio`)
* ``Restart_NNNN.h5`` the full integrator state at that part (Verlet's previous step, dt...), so ``--resume``
  continues exactly; only the last two are kept
* ``PartOut_NNNN.csv`` particles excluded during the interval that ends at part NNNN: time, id, state, reason
* ``RunStats.csv``   per part: steps, dt mean/min/max, DtMin clamps, excluded, particles, wall time, speed
* ``../Run.out``     the run log; ``Diagnostic.json`` when a run stops unstable
"""
from __future__ import annotations

import json
import time
from pathlib import Path

import h5py
import numpy as np

from solver.simulation import Simulation, UnstableRun, set_threads
from solver.codes import REASONS

from sphcli.casedef import load_resolved_case
from sphcli.errors import SimulationError, UserError
from sphcli.io.atomic import atomic_path, atomic_write_text
from sphcli.io.partio import TYPE_FLUID, PartData, list_parts, part_path, read_particles, write_particles
from sphcli.run.config import solver_config

STATS_HEADER = "Part;Time [s];Steps;DtMean [s];DtMin [s];DtMax [s];DtMinClamped;Excluded;Np;Wall [s];PartSteps/s"


class Run:
    def __init__(self, outdir, overrides=None, threads=None, resume=False, cell_div=2, log=print,
                 progress=True):
        self.outdir = Path(outdir)
        self.case = load_resolved_case(self.outdir)
        self.cfg, self.params = solver_config(self.case, overrides, cell_div=cell_div)
        self.tmax = float(self.params["TimeMax"])
        self.tout = float(self.params["TimeOut"])
        self.log_fn = log
        self.progress = progress
        self.datadir = self.outdir / "data"
        self.datadir.mkdir(parents=True, exist_ok=True)
        set_threads(threads)
        init = read_particles(self.case.particles_path)
        self.init = init
        is_bound = init.type != TYPE_FLUID
        if np.any(init.type == 2):
            raise UserError("floating bodies are not supported yet", file=str(self.case.xml_path))
        mdbc = {}
        if self.cfg.choices.boundary == "mdbc":       # normals from the initial particle file (gencase)
            if "normal" not in init.extra or "bdist" not in init.extra:
                raise UserError(f"{self.case.particles_path}: the case asks for mDBC (Boundary = 2) but the "
                                f"particle file has no normals; run sph gencase again", file=str(self.case.xml_path))
            mdbc = {"normals": init.extra["normal"], "bdist": init.extra["bdist"]}
        from sphcli.run.motion import build_motion_driver
        self.motion = build_motion_driver(self.case, init, self.outdir, h=self.cfg.h, log=log)
        if self.motion is not None:     # the moving particles and their motion provider
            mdbc.update(moving_obj=self.motion.moving_obj, motion=self.motion)
        # adopt: the solver takes the float64 positions of the initial file instead of copying them (start-up peak)
        self.sim = Simulation(self.cfg, init.pos, init.vel, init.rhop, init.idp, is_bound, adopt=True, **mdbc)
        # the solver holds the state now (its positions are the initial file's array, adopted): keep only the case
        # facts of the initial file (memory per particle)
        del is_bound, mdbc
        init.pos = init.vel = init.rhop = init.idp = None
        init.extra = {}
        self.part = 0
        self.stats_rows = []
        self._is_fluid = np.zeros(0, dtype=bool)
        self.gauges = self._make_gauges()
        if resume:
            self._resume()
            if self.gauges is not None:
                self.gauges.truncate_after(self.sim.time)
        self._logfile = open(self.outdir / "Run.out", "a")

    def _make_gauges(self):
        if self.case.gauges is None:
            return None
        from sphcli.measure.inrun import InRunGauges
        c = dict(self.case.constants, timeout=self.tout, timemax=self.tmax, h=self.cfg.h,
                 kernel=self.cfg.choices.kernel)
        return InRunGauges.from_spec(self.case.gauges, c, self.outdir)

    def _sample_gauges(self):
        sim = self.sim
        n = sim.n
        if len(self._is_fluid) < n:
            self._is_fluid = np.arange(sim.ntotal) >= sim.nbound
        self.gauges.sample(sim.time, sim.pos[:n], sim.vel[:n], sim.rho[:n], self._is_fluid[:n])

    # --------------------------------------------------------------------------------------------- output
    def log(self, msg: str):
        self.log_fn(msg)
        self._logfile.write(msg + "\n")
        self._logfile.flush()

    def _part_data(self, part: int) -> PartData:
        idp, pos, vel, rho = self.sim.snapshot(copy=False)   # written at once: views suffice
        # the case facts come from the resolved case (Case.xml), the one source of the constants
        return PartData(idp=idp, pos=pos, vel=vel, rhop=rho, time=self.sim.time, part=part, step=self.sim.nstep,
                        constants=self.case.constants.part_attributes(), counts=self.case.counts,
                        mkblocks=self.case.mkblocks)

    def _write_restart(self, part: int):
        st = self.sim.restart_state(copy=False)     # the one record: solver state, features, motion provider
        with atomic_path(self.datadir / f"Restart_{part:04d}.h5") as tmp:
            with h5py.File(tmp, "w") as f:
                for k, v in st.items():
                    if isinstance(v, np.ndarray):
                        f.create_dataset(k, data=v)
                    else:
                        f.attrs[k] = v
                f.attrs["part"] = part
        for old in self.datadir.glob("Restart_[0-9][0-9][0-9][0-9].h5"):
            if int(old.stem.split("_")[1]) < part - 1:
                old.unlink(missing_ok=True)

    def _write_excluded(self, part: int):
        recs = self.sim.drain_excluded()
        if not recs:
            return 0
        lines = ["Time [s];Idp;PosX;PosY;PosZ;VelX;VelY;VelZ;Rhop;Reason"]
        count = 0
        for r in recs:
            for k in range(len(r["idp"])):
                p, v = r["pos"][k], r["vel"][k]
                lines.append(f"{r['time']:.9g};{r['idp'][k]};{p[0]:.9g};{p[1]:.9g};{p[2]:.9g};{v[0]:.6g};"
                             f"{v[1]:.6g};{v[2]:.6g};{r['rhop'][k]:.6g};{REASONS[int(r['reason'][k])]}")
                count += 1
        atomic_write_text(self.datadir / f"PartOut_{part:04d}.csv", "\n".join(lines) + "\n")
        return count

    def _write_stats(self):
        atomic_write_text(self.datadir / "RunStats.csv", "\n".join([STATS_HEADER] + self.stats_rows) + "\n")

    def _save_part(self, part: int, wall: float):
        st = self.sim.stats
        nexcl = self._write_excluded(part)
        write_particles(part_path(self.outdir, part), self._part_data(part))
        self._write_restart(part)
        speed = st.steps * self.sim.n / wall if wall > 0 else 0.0
        self.stats_rows.append(f"{part};{self.sim.time:.9g};{st.steps};{st.dt_mean:.6g};"
                               f"{(st.dt_min if st.steps else 0):.6g};{st.dt_max:.6g};{st.dtmin_clamped};"
                               f"{nexcl};{self.sim.n};{wall:.4g};{speed:.4g}")
        self._write_stats()
        if self.gauges is not None:
            self.gauges.flush()
        if self.motion is not None:
            self.motion.flush()
        if st.dtmin_clamped:
            self.log(f"warning: part {part}: the time step was clamped to DtMin = {self.cfg.dtmin_value:.4g} s "
                     f"in {st.dtmin_clamped} of {st.steps} steps")
        if nexcl:
            reasons = ", ".join(f"{v} {k}" for k, v in st.excluded.items())
            self.log(f"part {part}: {nexcl} fluid particle(s) excluded ({reasons}); see data/PartOut_{part:04d}.csv")
        self.sim.stats = type(st)()

    # --------------------------------------------------------------------------------------------- resume
    def _resume(self):
        parts = dict(list_parts(self.outdir))
        restarts = {int(p.stem.split("_")[1]): p for p in self.datadir.glob("Restart_[0-9][0-9][0-9][0-9].h5")}
        common = sorted(set(parts) & set(restarts))
        if not common:
            raise UserError(f"{self.datadir}: nothing to resume (no part file with its restart state); "
                            f"run without --resume")
        part = common[-1]
        with h5py.File(restarts[part], "r") as f:
            st = {k: f[k][()] for k in f.keys()}
            st.update({k: f.attrs[k] for k in f.attrs.keys()})
        self.sim.load_restart_state(st)            # the motion provider's state included
        self.part = part
        # parts, exclusions and statistics after the resume point belong to the abandoned run
        for p in list(parts):
            if p > part:
                parts[p].unlink(missing_ok=True)
        for f in self.datadir.glob("PartOut_[0-9][0-9][0-9][0-9].csv"):
            if int(f.stem.split("_")[1]) > part:
                f.unlink()
        stats = self.datadir / "RunStats.csv"
        if stats.exists():
            rows = stats.read_text().splitlines()[1:]
            self.stats_rows = [r for r in rows if r and int(r.split(";")[0]) <= part]
        self.resumed_from = part

    # --------------------------------------------------------------------------------------------- loop
    def run(self):
        sim, cfg = self.sim, self.cfg
        ch = cfg.choices
        if self.part == 0 and not getattr(self, "resumed_from", None):
            self.log(f"sph run {self.outdir}: {sim.ntotal} particles ({sim.nbound} boundary, "
                     f"{sim.ntotal - sim.nbound} fluid), {ch.dim}D, kernel {ch.kernel}, visco {ch.visco} "
                     f"{cfg.visco:g} (bound x{cfg.visco_bound_factor:g}), DDT {ch.ddt} {cfg.ddt_value:g}, "
                     f"{ch.step}, h {cfg.h:.6g}, c0 {cfg.c0:.6g}, CFL {cfg.cflnumber:g}, DtMin "
                     f"{cfg.dtmin_value:.4g}, TimeMax {self.tmax:g}, TimeOut {self.tout:g}")
            if self.gauges is not None:
                self._sample_gauges()
            self._save_part(0, 0.0)
        else:
            self.log(f"resuming {self.outdir} from part {self.part} at t = {sim.time:.6g} s")
        for line in (self.motion.describe() if self.motion is not None else []):
            self.log(line)
        bar = None
        if self.progress:
            from tqdm import tqdm
            bar = tqdm(total=self.tmax, initial=min(sim.time, self.tmax), unit="s sim", dynamic_ncols=True,
                       bar_format="{l_bar}{bar}| t={n:.4f}/{total:.4g} s [{elapsed}<{remaining}{postfix}]")
        t_wall0 = time.perf_counter()
        wall_part = time.perf_counter()
        steps0 = sim.nstep
        eps = 1e-12 * max(1.0, self.tmax)
        try:
            while sim.time < self.tmax - eps:
                next_out = min(self.tmax, (self.part + 1) * self.tout)
                gauges = self.gauges
                while sim.time < next_out - eps:
                    sim.step()
                    if gauges is not None and sim.time >= gauges.next_time():
                        self._sample_gauges()
                self.part += 1
                now = time.perf_counter()
                self._save_part(self.part, now - wall_part)
                wall_part = now
                if bar is not None:
                    rate = (sim.nstep - steps0) / max(now - t_wall0, 1e-9)
                    bar.set_postfix_str(f"{rate:.0f} steps/s, part {self.part}, np {sim.n}")
                    bar.update(min(sim.time, self.tmax) - bar.n)
        except UnstableRun as exc:
            diag = dict(exc.diagnostic)
            diag["last_good_part"] = self.part
            atomic_write_text(self.outdir / "Diagnostic.json", json.dumps(diag, indent=1, default=str))
            self.log(f"run stopped: {exc}. Last good part: {part_path(self.outdir, self.part)}; "
                     f"details in {self.outdir / 'Diagnostic.json'}")
            raise SimulationError(f"{exc} (last good part {self.part}; see {self.outdir / 'Diagnostic.json'})")
        except KeyboardInterrupt:
            self.log(f"interrupted at t = {sim.time:.6g} s; last complete part {self.part}; continue with "
                     f"`sph run {self.outdir} --resume`")
            raise
        finally:
            if bar is not None:
                bar.close()
        wall = time.perf_counter() - t_wall0
        nsteps = sim.nstep - steps0
        self.summary = {"steps": nsteps, "wall": wall, "parts": self.part, "np": sim.n,
                        "particle_steps_per_s": nsteps * sim.n / wall if wall > 0 else 0.0}
        self.log(f"finished: t = {sim.time:.6g} s, {nsteps} steps in {wall:.2f} s "
                 f"({self.summary['particle_steps_per_s'] / 1e6:.2f} M particle-steps/s), {self.part} parts, "
                 f"{sim.ntotal - sim.n} particles excluded in all")
        self._logfile.close()
        return self.summary
