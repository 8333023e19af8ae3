"""Solver benchmark: particle-steps/s, pair interactions/s, memory per particle, numba compile time.

Each configuration runs in a fresh subprocess (clean memory figures, its own thread count): gencase of the 2D dam
break at the requested dp, one step to compile (or load the cache), then timed blocks of steps; the median of the
blocks is reported. Interactions are the ordered pairs within the kernel support that the pair loop evaluates:
each fluid particle with all its neighbours, each boundary particle with its fluid neighbours. Memory per
particle: the solver's state arrays (``B/particle``) and the peak of all numpy buffers traced by tracemalloc from
loading the case to writing a part file after some steps (``peak B/p``: reading, sorting, snapshots included).
Phases: one more block of steps with the backend wrapped by :class:`PhaseTimer`, milliseconds per step of each
group of backend calls (:data:`PHASES`) and of the Python between them.
"""
from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def count_interactions(sim) -> int:
    from scipy.spatial import cKDTree
    n, nb = sim.n, sim.nbound
    r = 2.0 * sim.cfg.h
    fluid = sim.pos[nb:n]
    everything = cKDTree(sim.pos[:n])
    ftree = cKDTree(fluid)
    fluid_pairs = int(everything.query_ball_point(fluid, r, return_length=True).sum()) - (n - nb)
    bound_pairs = int(ftree.query_ball_point(sim.pos[:nb], r, return_length=True).sum()) if nb else 0
    return fluid_pairs + bound_pairs


#: the solver phases the bench reports, by the backend calls that make them up (everything else in a step is the
#: Python around them: feature hooks, exclusion collection, the time step's bookkeeping)
PHASES = {
    "pair loop": ("fluid_forces",),
    "boundary": ("bound_forces", "mdbc_density"),
    "sort": ("sort", "permute", "cells"),
    "update": ("verlet_fluid", "verlet_bound", "symplectic_predictor", "symplectic_corrector", "symplectic_bound"),
    "pressure": ("pressure",),
    "dt": ("step_maxima",),
    "motion": ("rigid_translation", "rigid_motion"),
    "features": ("damping", "sps_tau", "add_group_acceleration"),
}


class _Timed:
    """A callable that adds its wall time to ``seconds[name]`` (wraps one bound method of the run)."""

    def __init__(self, fn, seconds: dict, name: str):
        self.fn, self.seconds, self.name = fn, seconds, name

    def __call__(self, *args, **kw):
        t0 = time.perf_counter()
        try:
            return self.fn(*args, **kw)
        finally:
            self.seconds[self.name] = self.seconds.get(self.name, 0.0) + time.perf_counter() - t0


class PhaseTimer:
    """Wraps a simulation's backend so that each call of its methods adds its wall time to ``seconds[name]``
    (numba calls run to completion, so the times are the phases'). Only the bench installs it: a run pays
    nothing."""

    def __init__(self, backend):
        self._backend = backend
        self.seconds: dict[str, float] = {}

    def __getattr__(self, name):
        attr = getattr(self._backend, name)
        return _Timed(attr, self.seconds, name) if callable(attr) else attr

    def phases(self, total: float) -> dict:
        """Seconds per phase of :data:`PHASES`, plus ``python`` (the rest of ``total``)."""
        out = {ph: sum(self.seconds.get(n, 0.0) for n in names) for ph, names in PHASES.items()}
        known = {n for names in PHASES.values() for n in names}
        out["other backend"] = sum(v for n, v in self.seconds.items() if n not in known)
        out["python"] = max(total - sum(out.values()), 0.0)
        return out


def phase_breakdown(sim, nsteps: int) -> dict:
    """Milliseconds per step of each phase over ``nsteps`` steps of ``sim`` (its backend wrapped meanwhile)."""
    real = sim.backend
    timer = PhaseTimer(real)
    sim.backend = timer
    try:
        t0 = time.perf_counter()
        for _ in range(nsteps):
            sim.step()
        total = time.perf_counter() - t0
    finally:
        sim.backend = real
    return {k: 1e3 * v / nsteps for k, v in timer.phases(total).items()}


def measure(dp: float, step: str, threads: int, ddt: int, nsteps: int, repeats: int, workdir: str) -> dict:
    """Runs inside the subprocess."""
    from solver.simulation import set_threads
    from sphcli.run.runner import Run
    from sphcli.validation.cases import prepare

    def no_gauges(root):
        special = root.find("execution/special")
        if special is not None:
            special.getparent().remove(special)

    out = prepare("dambreak2d", Path(workdir), f"bench_dp{dp:g}_{step}_ddt{ddt}", dp=dp,
                  parameters={"TimeMax": 1.0, "TimeOut": 1.0, "DensityDT": ddt,
                              "StepAlgorithm": 1 if step == "verlet" else 2}, xml_edit=no_gauges)
    set_threads(threads)
    import gc
    import tracemalloc
    # load (or compile) the numba functions first, so the traced memory below is the run's, not the compiler's
    # overwrite: the folder is the benchmark's scratch (a repeat finds the part written by the one before)
    warm = Run(out, threads=threads, progress=False, log=lambda *a: None, overwrite=True)
    warm.sim.step()
    warm._save_part(1, 1.0)           # the part writer's numba function too
    del warm
    gc.collect()
    # memory: numpy buffers traced from reading the case to a part file written after some steps (the peak is
    # what a run needs per particle; numba's compiler memory is not traced: it does not grow with particles)
    tracemalloc.start()
    run = Run(out, threads=threads, progress=False, log=lambda *a: None, overwrite=True)
    sim = run.sim
    t0 = time.perf_counter()
    sim.step()
    first_step = time.perf_counter() - t0
    for _ in range(20):      # leave the initial transient
        sim.step()
    run._save_part(1, 1.0)
    peak_traced = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(nsteps):
            sim.step()
        times.append((time.perf_counter() - t0) / nsteps)
    per_step = statistics.median(times)
    phases = phase_breakdown(sim, nsteps)           # after the timed blocks: the timer's calls cost a little
    inter = count_interactions(sim) * (2 if step == "symplectic" else 1)
    return {"dp": dp, "step": step, "threads": threads, "ddt": ddt, "particles": sim.n,
            "psteps_per_s": sim.n / per_step, "interactions_per_s": inter / per_step,
            "interactions_per_step": inter, "ms_per_step": 1e3 * per_step,
            "runs_ms": [round(1e3 * t, 3) for t in times], "phases_ms": phases,
            "first_step_s": first_step, "state_bytes_per_particle": sim.memory_bytes() / sim.ntotal,
            "peak_growth_bytes_per_particle": peak_traced / sim.ntotal}


def run_config(dp, step, threads, ddt=2, nsteps=100, repeats=3, cache_dir=None, workdir=None) -> dict:
    env = dict(os.environ)
    if cache_dir:
        env["NUMBA_CACHE_DIR"] = str(cache_dir)
    env["NUMBA_NUM_THREADS"] = str(max(threads, 1))
    code = ("import json,sys; from sphcli.run.bench import measure; "
            f"print('RESULT'+json.dumps(measure({dp!r},{step!r},{threads},{ddt},{nsteps},{repeats},{str(workdir)!r})))")
    t0 = time.perf_counter()
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    if res.returncode != 0:
        raise RuntimeError(res.stderr[-2000:])
    line = [x for x in res.stdout.splitlines() if x.startswith("RESULT")][-1]
    out = json.loads(line[6:])
    out["process_s"] = time.perf_counter() - t0
    return out


def compile_times(workdir) -> dict:
    """First start with an empty numba cache, then a cached start (wall time of the whole process, and step 1)."""
    with tempfile.TemporaryDirectory() as cache:
        cold = run_config(0.04, "verlet", 2, nsteps=5, repeats=1, cache_dir=cache, workdir=workdir)
        warm = run_config(0.04, "verlet", 2, nsteps=5, repeats=1, cache_dir=cache, workdir=workdir)
    return {"first_process_s": cold["process_s"], "first_step_s": cold["first_step_s"],
            "cached_process_s": warm["process_s"], "cached_first_step_s": warm["first_step_s"]}


class _TimedProvider:
    """A motion provider whose ``step_start`` (AWAS measures the fluid there) and ``motion``/``rotation`` calls are
    timed into ``seconds['motion/AWAS']``; everything else passes through."""

    def __init__(self, provider, seconds: dict):
        self._p, self._s = provider, seconds

    def __getattr__(self, name):
        attr = getattr(self._p, name)
        if name in ("step_start", "motion", "rotation") and callable(attr):
            return _Timed(attr, self._s, "motion/AWAS")
        return attr


def run_loop_breakdown(outdir, tmax: float, threads: int, repeats: int = 3) -> dict:
    """What ``sph run`` does, timed: the run's own loop (:meth:`sphcli.run.runner.Run.run`: time step, sorting,
    exclusion checks, motion and AWAS, in-run gauges, part writes at the case's TimeOut) from t = 0 to ``tmax`` on
    the gencase output ``outdir`` (a copy: the folder is left as it was), ``repeats`` times after a warm-up run that
    compiles or loads the numba cache. Per repeat: wall time, steps, particle-steps/s; for the last repeat the time
    per step by phase (:data:`PHASES` of the backend's calls, motion/AWAS, gauges, output, and the Python between)."""
    import shutil
    from solver.simulation import set_threads
    from sphcli.run.runner import Run
    set_threads(threads)
    src = Path(outdir)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp) / src.name
        shutil.copytree(src, work, ignore=shutil.ignore_patterns("data", "Run.*", "*.done"))
        quiet = dict(threads=threads, progress=False, log=lambda *a: None, overwrite=True)
        warm = Run(work, overrides={"tmax": tmax}, **quiet)
        warm.sim.step()
        del warm
        for rep in range(repeats):
            run = Run(work, overrides={"tmax": tmax}, **quiet)
            timer = PhaseTimer(run.sim.backend)
            seconds = timer.seconds
            timed = rep == repeats - 1            # the wrappers cost a little: time phases on the last repeat only
            if timed:
                run.sim.backend = timer
                run._sample_gauges = _Timed(run._sample_gauges, seconds, "gauges")
                run._save_part = _Timed(run._save_part, seconds, "output")
                mf = run.sim.feature("motion")
                if mf is not None and getattr(mf, "provider", None) is not None:
                    mf.provider = _TimedProvider(mf.provider, seconds)
            t0 = time.perf_counter()
            summary = run.run()
            wall = time.perf_counter() - t0
            row = {"wall_s": wall, "steps": summary["steps"], "particles": run.sim.n,
                   "psteps_per_s": summary["steps"] * run.sim.n / wall, "ms_per_step": 1e3 * wall / summary["steps"]}
            if timed:
                extra = {k: seconds.pop(k, 0.0) for k in ("gauges", "output", "motion/AWAS")}
                ph = timer.phases(wall - sum(extra.values()))
                ph.update(extra)
                row["phases_ms"] = {k: 1e3 * v / summary["steps"] for k, v in ph.items()}
            rows.append(row)
    walls = [r["wall_s"] for r in rows]
    return {"case": src.name, "threads": threads, "tmax": tmax, "repeats": rows,
            "wall_median_s": statistics.median(walls), "wall_spread_s": (min(walls), max(walls)),
            "psteps_median": statistics.median(r["psteps_per_s"] for r in rows), "phases_ms": rows[-1]["phases_ms"]}
