"""The run driver behind ``sph run``: solver time loop, part files, statistics, exclusions, progress, resume.

Files in ``OUTDIR/data`` (each written to a temporary name and renamed, so a killed run never leaves a partial one):

* ``Part_NNNN.h5``   the particles every TimeOut (idp, float64 pos, vel, rhop; see :mod:`sphcli.io.partio`)
* ``Restart_NNNN.h5`` the full integrator state at that part (Verlet's previous step, dt...), so ``--resume``
  continues exactly; only the last two are kept
* ``PartOut_NNNN.csv`` particles excluded during the interval that ends at part NNNN: time, id, state, reason
* ``RunStats.csv``   per part: steps, dt mean/min/max, DtMin clamps, excluded, particles, wall time, speed
* ``Run.json``       which case the run belongs to (:func:`case_identity`), its TimeMax and TimeOut
* ``../Run.out``     the run log; ``Diagnostic.json`` when a run stops unstable

Runs never mix (docs/reliability.md): a run refuses a folder holding parts of another case or a longer run unless
``--overwrite`` (which clears them first) or ``--resume``; a shorter or equal earlier run of the same case is
replaced, its files cleared first. ``--resume`` refuses a restart of another case and falls back to the previous
restart when the newest is damaged. Temporary files of a killed run are removed at start; RunStats.csv keeps one row
per part (its row is written before the part, so a kill can only leave a row the resume drops).
"""
from __future__ import annotations

import hashlib
import json
import os
import re
import secrets
import shutil
import sys
import tempfile
import time
from pathlib import Path

import h5py
import numpy as np
from lxml import etree

from solver.simulation import Simulation, UnstableRun, set_threads
from solver.codes import REASONS

from sphcli.casedef import load_resolved_case
from sphcli.errors import DamagedFileError, SimulationError, UserError
from sphcli.io.atomic import TEMP_NAME, atomic_path, atomic_write_text, not_writable, remove_stale_temporaries
from sphcli.io.partio import (TYPE_FLOATING, TYPE_FLUID, PartData, create_checked, h5_create, h5_reason, list_parts,
                              part_path, read_particles, write_particles)
from sphcli.run.config import config_warnings, plain, solver_config

STATS_HEADER = "Part;Time [s];Steps;DtMean [s];DtMin [s];DtMax [s];DtMinClamped;Excluded;Np;Wall [s];PartSteps/s"
FLOATING_HEADER = ("Part;Time [s];Mkbound;CenterX [m];CenterY [m];CenterZ [m];VelX [m/s];VelY [m/s];VelZ [m/s];"
                   "OmegaX [rad/s];OmegaY [rad/s];OmegaZ [rad/s];ForceX [N];ForceY [N];ForceZ [N];"
                   "TorqueX [N m];TorqueY [N m];TorqueZ [N m]")
RUN_RECORD = "Run.json"
# parameters a continued run may change without becoming another case
RUN_LENGTH_KEYS = ("TimeMax", "TimeOut")


def available_cores() -> int:
    """Cores this process may use (its CPU affinity), at most numba's thread pool."""
    import numba
    try:
        cores = len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        cores = os.cpu_count() or 1
    return max(1, min(cores, numba.config.NUMBA_NUM_THREADS))


def resolve_threads(threads, warn) -> int | None:
    """The thread count to use: None (numba's default, all cores) when not given; 0 or more than the cores is
    clamped to the cores with a warning; a negative count is refused."""
    if threads is None:
        return None
    cores = available_cores()
    if threads < 0:
        raise UserError(f"--threads {threads}: expected a number of threads from 1 to {cores} (this machine's "
                        f"cores; 0 means all of them)")
    if threads == 0:
        warn(f"warning: --threads 0: using all {cores} cores")
        return cores
    if threads > cores:
        warn(f"warning: --threads {threads}: this machine has {cores} cores; using {cores}")
        return cores
    return threads


def case_identity(xml_path: Path, idp: np.ndarray, pos: np.ndarray) -> str:
    """sha256 of the resolved case (Case.xml, canonical, without TimeMax/TimeOut, which a continued run may change)
    and of the initial particles (ids and positions): a regenerated case with other particles or settings differs."""
    root = etree.parse(str(xml_path)).getroot()
    for key in RUN_LENGTH_KEYS:
        for el in root.findall(f".//parameters/parameter[@key='{key}']"):
            el.getparent().remove(el)
    h = hashlib.sha256(etree.tostring(root, method="c14n", with_comments=False))
    h.update(np.ascontiguousarray(idp, dtype=np.uint32).tobytes())
    h.update(np.ascontiguousarray(pos, dtype=np.float64).tobytes())
    return h.hexdigest()[:32]


def plain_numbers(text: str) -> str:
    """``np.float64(0.5)`` -> ``0.5`` in a message (numpy 2's repr inside tuples)."""
    return re.sub(r"np\.(?:float|int|uint)\d*\(([^()]*)\)", r"\1", str(text))


def _part_range(numbers) -> str:
    numbers = sorted(numbers)
    return f"part {numbers[0]}" if len(numbers) == 1 else f"parts {numbers[0]}-{numbers[-1]}"


class Run:
    def __init__(self, outdir, overrides=None, threads=None, resume=False, cell_div=2, log=print,
                 progress=True, overwrite=False):
        self.outdir = Path(outdir)
        self.log_fn = log
        self._early_log = []           # lines logged before Run.out is open
        if resume and overwrite:
            raise UserError("--resume and --overwrite exclude each other: --resume continues the run in the "
                            "folder, --overwrite clears it and starts again")
        self.threads = resolve_threads(threads, self._log_early)
        self.case = load_resolved_case(self.outdir)
        init = self._read_initial_particles()
        self.cfg, self.params = solver_config(self.case, overrides, cell_div=cell_div,
                                              extent=(init.pos.min(axis=0), init.pos.max(axis=0)))
        for line in config_warnings(self.cfg):
            self._log_early(line)
        self.tmax = float(self.params["TimeMax"])
        self.tout = float(self.params["TimeOut"])
        self.progress = progress
        self.datadir = self.outdir / "data"
        self.case_id = case_identity(self.case.xml_path, init.idp, init.pos)
        self._prepare_folder(resume, overwrite)
        set_threads(self.threads)
        self.init = init
        is_bound = init.type != TYPE_FLUID
        if np.any(init.type == TYPE_FLOATING) and not self.case.floatings:
            raise UserError("the particle file has floating particles but the case lists no floating body (no "
                            "<floating> block in <execution><particles>): run sph gencase again",
                            file=str(self.case.xml_path))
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
        # adopt: the solver takes the initial file's arrays instead of copying them (start-up peak). They are put in
        # the solver's dtypes here, one at a time, before it allocates its own (the file's float32 velocities and
        # densities and uint32 ids alive beside the whole state were 22 B per particle of the peak)
        init.vel = np.asarray(init.vel, dtype=np.float64)
        init.rhop = np.asarray(init.rhop, dtype=np.float64)
        init.idp = np.asarray(init.idp, dtype=np.int64)
        self.sim = Simulation(self.cfg, init.pos, init.vel, init.rhop, init.idp, is_bound, adopt=True, **mdbc)
        # the solver holds the state now (its positions are the initial file's array, adopted): keep only the case
        # facts of the initial file (memory per particle)
        del is_bound, mdbc
        init.pos = init.vel = init.rhop = init.idp = None
        init.extra = {}
        self.part = 0
        self.stats_rows = []
        self.floating_rows = []        # data/FloatingMotion.csv: one row per body per part
        self.resumed_from = None
        self._is_fluid = np.zeros(0, dtype=bool)
        self.gauges = self._make_gauges()
        if resume:
            self._resume()
            if self.gauges is not None:
                self.gauges.truncate_after(self.sim.time)
        self._logfile = self._open_log()

    # --------------------------------------------------------------------------------------------- folder
    def _log_early(self, msg: str):
        self.log_fn(msg)
        self._early_log.append(msg)

    def _open_log(self):
        try:
            f = open(self.outdir / "Run.out", "a")
        except OSError as exc:
            raise not_writable(self.outdir / "Run.out", exc) from None
        for line in self._early_log:
            f.write(line + "\n")
        f.flush()
        return f

    def _read_initial_particles(self) -> PartData:
        path = self.case.particles_path
        try:
            init = read_particles(path)
        except DamagedFileError as exc:
            raise UserError(f"{exc.message.split('; the file')[0]}: the initial particles of the case are "
                            f"damaged; run `sph gencase` again", file=str(path)) from None
        np_case = int(self.case.counts.get("casenp", init.n))
        if init.n != np_case:
            raise UserError(f"holds {init.n} particles but {self.case.xml_path.name} says {np_case}: the two files "
                            f"come from different gencase runs; run `sph gencase` again", file=str(path))
        return init

    def _read_record(self) -> dict | None:
        path = self.datadir / RUN_RECORD
        if not path.is_file():
            return None
        try:
            rec = json.loads(path.read_text())
            return rec if isinstance(rec, dict) else {}
        except (OSError, ValueError):
            return {}           # unreadable: a run of unknown case

    def _run_files(self) -> list[Path]:
        """Every file of an earlier run in data/ (parts, restarts, exclusions, statistics, the record)."""
        if not self.datadir.is_dir():
            return []
        pats = ("Part_[0-9][0-9][0-9][0-9].h5", "Restart_[0-9][0-9][0-9][0-9].h5",
                "PartOut_[0-9][0-9][0-9][0-9].csv", "RunStats.csv", RUN_RECORD)
        return sorted(p for pat in pats for p in self.datadir.glob(pat))

    def _prepare_folder(self, resume: bool, overwrite: bool):
        """Check the folder can be written, remove what killed runs left, and decide what to do with an earlier
        run in data/: continue it (--resume), clear it (--overwrite, or a shorter run of this case), or refuse."""
        for folder in (self.outdir, self.datadir):
            if folder.exists() and not folder.is_dir():
                raise UserError("is a file, where the run writes its folder: move it away", file=str(folder))
            try:
                folder.mkdir(parents=True, exist_ok=True)
                fd, probe = tempfile.mkstemp(prefix=".probe.", suffix=".tmp", dir=folder)
                os.close(fd)
                os.unlink(probe)
            except OSError as exc:
                raise not_writable(folder, exc) from None
        for folder in (self.outdir, self.datadir):
            remove_stale_temporaries(folder)
        for old in self.outdir.glob(".data.*.tmp"):      # a clearing of data/ that was killed half-way
            if old.is_dir() and TEMP_NAME.match(old.name):
                shutil.rmtree(old, ignore_errors=True)
        self.record = self._read_record()
        if resume:
            return
        parts = [k for k, _ in list_parts(self.outdir)]
        restarts = list(self.datadir.glob("Restart_[0-9][0-9][0-9][0-9].h5"))
        if overwrite:
            if self._run_files():
                self._log_early(f"--overwrite: clearing the earlier run in {self.datadir}"
                                + (f" ({_part_range(parts)})" if parts else ""))
                self._clear_data()
            return
        if not parts and not restarts:
            if self._run_files():
                self._clear_data()           # statistics or a record without parts: a run killed before part 0
            return
        rec = self.record
        what = _part_range(parts) if parts else "restart files"
        if rec is None or rec.get("case_id") != self.case_id:
            if not rec:
                why = f"of a run of unknown case (no readable data/{RUN_RECORD} says which case it belongs to)"
            else:
                why = (f"of another case (data/{RUN_RECORD}: {rec.get('case', '?')}, {rec.get('particles', '?')} "
                       f"particles; this case: {self.case.name}, {self.case.counts.get('casenp')} particles)")
            raise UserError(f"holds {what} {why}; `sph run --overwrite` clears them, or run the case in another "
                            f"folder", file=str(self.datadir))
        # how far the earlier run got: its last part (the last one sits at its TimeMax, not at a TimeOut multiple)
        reach = min((max(parts) if parts else 0) * float(rec.get("timeout", self.tout)),
                    float(rec.get("timemax", float("inf"))))
        if reach > self.tmax * (1 + 1e-9) + 1e-12:
            raise UserError(f"holds a longer run of this case ({what}, to t = {plain(reach)} s; this run ends at "
                            f"TimeMax = {plain(self.tmax)} s): `sph run --overwrite` replaces it, --resume "
                            f"continues it, or run into another folder", file=str(self.datadir))
        self._log_early(f"replacing the earlier run of this case in {self.datadir} ({what})")
        self._clear_data()

    def _clear_data(self):
        """Remove data/ as one step (renamed aside, then deleted), so a kill leaves either the old run or none."""
        aside = self.outdir / f".data.{secrets.token_hex(4)}.tmp"
        os.replace(self.datadir, aside)
        self.datadir.mkdir()
        shutil.rmtree(aside, ignore_errors=True)
        (self.outdir / "Diagnostic.json").unlink(missing_ok=True)
        self.record = None

    def _write_record(self):
        rec = {"case": self.case.name, "case_xml": self.case.xml_path.name, "case_id": self.case_id,
               "particles": int(self.case.counts.get("casenp", 0)), "timemax": self.tmax, "timeout": self.tout}
        atomic_write_text(self.datadir / RUN_RECORD, json.dumps(rec, indent=1) + "\n")
        self.record = rec

    def _periodic_constants(self) -> dict:
        """periodic_lo and period (per axis, 0 where not periodic) of a periodic run, for its part files and gauges;
        nothing for a run that is not periodic."""
        if not any(self.cfg.choices.periodic):
            return {}
        return {"periodic_lo": tuple(float(x) for x in self.cfg.domain_min),
                "period": tuple(float(x) for x in self.cfg.period),
                "period_incz": tuple(float(x) for x in self.cfg.period_incz)}

    def _make_gauges(self):
        if self.case.gauges is None:
            return None
        from sphcli.measure.inrun import InRunGauges
        c = dict(self.case.constants, timeout=self.tout, timemax=self.tmax, h=self.cfg.h,
                 kernel=self.cfg.choices.kernel, **self._periodic_constants())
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
                        constants={**self.case.constants.part_attributes(), **self._periodic_constants()},
                        counts=self.case.counts,
                        mkblocks=self.case.mkblocks)

    def _write_restart(self, part: int):
        st = self.sim.restart_state(copy=False)     # the one record: solver state, features, motion provider
        with atomic_path(self.datadir / f"Restart_{part:04d}.h5") as tmp:
            with h5_create(tmp) as f:        # checksummed, as the part files (a damaged restart is found)
                for k, v in st.items():
                    if isinstance(v, np.ndarray):
                        create_checked(f, k, v)
                    else:
                        f.attrs[k] = v
                f.attrs["part"] = part
                f.attrs["case_id"] = self.case_id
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

    def _write_floating(self, part: int):
        """data/FloatingMotion.csv: each body's centre, velocity, angular velocity and the force of the fluid and the
        other boundaries on it, at every part."""
        f = self.sim.feature("floating")
        if f is None:
            return
        self.floating_rows = [r for r in self.floating_rows if _row_part(r) != part]
        table = f.bodies_table()
        for k, b in enumerate(f.bodies):
            vals = list(table[k, 0:9]) + list(f.sums[k, 0:6])
            self.floating_rows.append(f"{part};{self.sim.time:.9g};{b.mk};" + ";".join(f"{v:.9g}" for v in vals))
        atomic_write_text(self.datadir / "FloatingMotion.csv",
                          "\n".join([FLOATING_HEADER] + self.floating_rows) + "\n")

    def _save_part(self, part: int, wall: float):
        st = self.sim.stats
        nexcl = self._write_excluded(part)
        # the statistics row first, then the part, then its restart: a kill in between leaves at most a row (or an
        # exclusion file) beyond the last part with a restart, which --resume drops
        speed = st.steps * self.sim.n / wall if wall > 0 else 0.0
        self.stats_rows = [r for r in self.stats_rows if _row_part(r) != part]
        self.stats_rows.append(f"{part};{self.sim.time:.9g};{st.steps};{st.dt_mean:.6g};"
                               f"{(st.dt_min if st.steps else 0):.6g};{st.dt_max:.6g};{st.dtmin_clamped};"
                               f"{nexcl};{self.sim.n};{wall:.4g};{speed:.4g}")
        self._write_stats()
        write_particles(part_path(self.outdir, part), self._part_data(part))
        self._write_floating(part)
        self._write_restart(part)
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
        """Continue from the newest part that has a usable restart; a damaged newest restart (or part) falls back to
        the previous one with a warning. A restart of another case is refused."""
        parts = dict(list_parts(self.outdir))
        restarts = {int(p.stem.split("_")[1]): p for p in self.datadir.glob("Restart_[0-9][0-9][0-9][0-9].h5")}
        common = sorted(set(parts) & set(restarts), reverse=True)
        if not common:
            raise UserError(f"nothing to resume (no part file with its restart state); run without --resume",
                            file=str(self.datadir))
        rec = self.record
        if rec and rec.get("case_id") not in (None, self.case_id):
            raise UserError(f"the run in this folder belongs to another case (data/{RUN_RECORD}: {rec.get('case')}, "
                            f"{rec.get('particles')} particles; this case: {self.case.name}, "
                            f"{self.case.counts.get('casenp')} particles): cannot resume it; `sph run --overwrite` "
                            f"starts this case afresh", file=str(self.datadir))
        st = None
        for i, part in enumerate(common):
            try:
                st = self._read_restart(restarts[part], part)
                read_particles(parts[part])
                break
            except DamagedFileError as exc:
                if i + 1 < len(common):
                    self._log_early(f"warning: {exc.format()}; resuming from part {common[i + 1]} instead")
                    continue
                raise UserError(f"{exc.message}; no earlier restart to fall back on: run without --resume (or "
                                f"--overwrite) to start again", file=exc.file) from None
        self.sim.load_restart_state(st)            # the motion provider's state included
        self.part = part
        # parts, restarts, exclusions and statistics after the resume point belong to the abandoned run
        for p in list(parts):
            if p > part:
                parts[p].unlink(missing_ok=True)
        for p, path in restarts.items():
            if p > part:
                path.unlink(missing_ok=True)
        for f in self.datadir.glob("PartOut_[0-9][0-9][0-9][0-9].csv"):
            if int(f.stem.split("_")[1]) > part:
                f.unlink()
        stats = self.datadir / "RunStats.csv"
        if stats.exists():
            kept = {}
            for r in stats.read_text(errors="replace").splitlines()[1:]:
                k = _row_part(r)
                if k is not None and k <= part:
                    kept[k] = r                     # one row per part: the last one written
            self.stats_rows = [kept[k] for k in sorted(kept)]
            self._write_stats()
        fm = self.datadir / "FloatingMotion.csv"
        if fm.exists():
            self.floating_rows = [r for r in fm.read_text(errors="replace").splitlines()[1:]
                                  if _row_part(r) is not None and _row_part(r) <= part]
        self._write_record()          # this run's TimeMax from now on (an older run without a record adopts one)
        self.resumed_from = part

    def _read_restart(self, path: Path, part: int) -> dict:
        """A restart record, checked against this case: another case's is refused (UserError), a damaged one raises
        DamagedFileError (the caller falls back to the previous)."""
        try:
            with h5py.File(path, "r") as f:
                st = {k: f[k][()] for k in f.keys()}
                attrs = {k: f.attrs[k] for k in f.attrs.keys()}
        except (OSError, ValueError, TypeError, KeyError, RuntimeError) as exc:
            raise DamagedFileError(f"not a readable restart file ({h5_reason(exc)}); it is truncated or damaged",
                                   file=str(path)) from None
        cid = attrs.pop("case_id", None)
        if cid is not None and str(cid) != self.case_id:
            raise UserError(f"is a restart of another case (not the particles and settings of "
                            f"{self.case.xml_path}): cannot resume from it; `sph run --overwrite` starts this case "
                            f"afresh", file=str(path))
        st.update(attrs)
        problem = self._restart_problem(st, part)
        if problem:
            raise DamagedFileError(f"unusable restart file ({problem})", file=str(path))
        return st

    def _restart_problem(self, st: dict, part: int) -> str | None:
        sim = self.sim
        for key in ("idp", "pos", "vel", "rho", "time"):
            if key not in st:
                return f"{key} is missing"
        idp = np.asarray(st["idp"])
        n = idp.shape[0] if idp.ndim == 1 else -1
        if n < 0 or not np.issubdtype(idp.dtype, np.integer):
            return f"idp has shape {idp.shape} and type {idp.dtype}"
        if int(st.get("part", part)) != part:
            return f"it says part {int(st['part'])}"
        if n > sim.ntotal or (n and (int(idp.min()) < 0 or int(idp.max()) >= sim.ntotal)):
            return f"{n} particles with ids up to {int(idp.max()) if n else 0}; the case has {sim.ntotal}"
        if len(np.unique(idp)) != n:
            return "repeated particle ids"
        if int(np.count_nonzero(idp < sim.nbound)) != sim.nbound:
            return f"{int(np.count_nonzero(idp < sim.nbound))} boundary particles; the case has {sim.nbound}"
        for name, spec in sim._specs.items():
            if spec.restart != "save" or name not in st:
                continue
            a = np.asarray(st[name])
            want = (n,) + tuple(sim.arrays[name].shape[1:])
            if a.shape != want:
                return f"{name} has shape {a.shape}, expected {want}"
            if np.issubdtype(a.dtype, np.floating) and not np.isfinite(a).all():
                return f"{name} holds NaN or infinite values"
        for key in ("time", "dt_next"):
            if key in st and not np.isfinite(float(st[key])):
                return f"{key} is {plain(st[key])}"
        return None

    # --------------------------------------------------------------------------------------------- loop
    def run(self):
        sim, cfg = self.sim, self.cfg
        ch = cfg.choices
        if self.resumed_from is None:
            self._write_record()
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
        for line in damping_lines(sim) + accinput_lines(sim) + floating_lines(sim):
            self.log(line)
        bar = None
        if self.progress and sys.stderr.isatty():
            from tqdm import tqdm
            bar = tqdm(total=self.tmax, initial=min(sim.time, self.tmax), unit="s sim", dynamic_ncols=True,
                       bar_format="{l_bar}{bar}| t={n:.4f}/{total:.4g} s [{elapsed}<{remaining}{postfix}]")
        elif self.progress:            # a log or a make pipeline: one plain line every PLAIN_PROGRESS_S seconds
            bar = PlainProgress(self.tmax, min(sim.time, self.tmax))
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
            if "message" in diag:
                diag["message"] = plain_numbers(diag["message"])
            atomic_write_text(self.outdir / "Diagnostic.json", json.dumps(diag, indent=1, default=str))
            why = plain_numbers(exc)
            self.log(f"run stopped: {why}. Last good part: {part_path(self.outdir, self.part)}; "
                     f"details in {self.outdir / 'Diagnostic.json'}")
            raise SimulationError(f"{why} (last good part {self.part}; see {self.outdir / 'Diagnostic.json'})")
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


def _row_part(row: str) -> int | None:
    """The part number of a RunStats.csv row (None for a damaged row)."""
    try:
        return int(row.split(";", 1)[0])
    except ValueError:
        return None


PLAIN_PROGRESS_S = 30.0


class PlainProgress:
    """Progress for a stderr that is not a terminal (a log file, ``make``): the same facts as the bar (simulated
    time, steps/s, part, particles, ETA) as one line at most every :data:`PLAIN_PROGRESS_S` seconds and at the
    end, instead of a bar redrawn with carriage returns."""

    def __init__(self, total: float, initial: float):
        self.total, self.n = float(total), float(initial)
        self.t0 = self.last = time.perf_counter()
        self.n0 = self.n
        self.postfix = ""

    def set_postfix_str(self, text: str):
        self.postfix = text

    def update(self, dn: float):
        self.n += dn
        now = time.perf_counter()
        if now - self.last >= PLAIN_PROGRESS_S:
            self._line(now)

    def _line(self, now):
        self.last = now
        done = self.n - self.n0
        eta = (self.total - self.n) * (now - self.t0) / done if done > 0 else float("nan")
        eta_txt = time.strftime("%H:%M:%S", time.gmtime(eta)) if eta == eta else "?"
        print(f"t = {self.n:.4f}/{self.total:.4g} s, {self.postfix}, elapsed "
              f"{time.strftime('%H:%M:%S', time.gmtime(now - self.t0))}, ETA {eta_txt}", file=sys.stderr, flush=True)

    def close(self):
        self._line(time.perf_counter())


def damping_lines(sim) -> list[str]:
    """One log line per damping zone: where it is, its law, and how many fluid particles it holds now (a zone with
    none at the start is probably misplaced: said, not refused)."""
    f = sim.feature("damping")
    if f is None:
        return []
    out = []
    pos = sim.pos[sim.nbound:sim.n]
    for k, z in enumerate(f.zones):
        held = int(np.count_nonzero(np.any(z.factor(pos, 1.0) != 1.0, axis=1))) if z.redumax > 0 else 0
        where = " inside its <domain>" if z.domain is not None else ""
        out.append(f"damping zone {k}: from {_pt(z.limitmin)} to {_pt(z.limitmax)} (+{z.overlimit:g} m), redumax "
                   f"{z.redumax:g} 1/s, factorxyz {_pt(z.factorxyz)}; {held} fluid particles in it{where}"
                   + ("" if held else " (warning: no fluid in the zone: check limitmin/limitmax)"))
    return out


def accinput_lines(sim) -> list[str]:
    """One log line per external-acceleration group: its particles, series, window and gravity."""
    f = sim.feature("accinputs")
    if f is None:
        return []
    out = []
    for g in f.groups:
        rot = bool(np.any(np.asarray(g.acc)[:, 3:] != 0.0))
        out.append(f"accinput: particles id {g.id_begin}..{g.id_end - 1}, {len(g.times)} samples over "
                   f"{g.times[0]:g}..{g.times[-1]:g} s, active {g.start:g}..{g.end:g} s, global gravity "
                   f"{'on' if g.globalgravity else 'off'}" + (f", rotation about {_pt(g.centre)}" if rot else ""))
    return out


def floating_lines(sim) -> list[str]:
    """One log line per floating body: its particles, mass, centre and the FtPause."""
    f = sim.feature("floating")
    if f is None:
        return []
    out = []
    for k, b in enumerate(f.bodies):
        out.append(f"floating mkbound {b.mk}: {b.id_end - b.id_begin} particles (ids {b.id_begin}..{b.id_end - 1}), "
                   f"mass {b.mass:.6g} kg, centre {_pt(b.centre)}"
                   + (f", held until FtPause = {f.pause:g} s" if f.pause > 0 else ""))
    return out


def _pt(p) -> str:
    return "(" + ", ".join(f"{float(v):g}" for v in p) + ")"
