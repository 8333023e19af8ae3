"""One run of a sweep, in its own folder, as a dask task: gencase -> run -> metrics; the result is a file.

The folder ``runs/<run_id>/`` holds the run's ``*_Def.xml`` (written by the engine before the task is sent), then
what ``sph gencase`` and ``sph run`` write there, ``sweep.log`` (their output), and at the end ``DONE.json``
(parameters, particles, steps, wall time, particle-steps/s, metrics) or ``FAILED.json`` (stage and reason).
gencase and run are subprocesses (``python -m sphcli.cli``) with ``NUMBA_NUM_THREADS`` and ``--threads`` set to
the sweep's threads per run, so a run's time limit can kill it and a killed worker takes its run down with it
(Linux: the child gets SIGKILL when the worker thread that started it dies). Each stage is skipped when its output
is complete: gencase when the case XML it writes last exists, run when its last part reached TimeMax; a run with
restart files continues with ``sph run --resume``, so an interrupted run costs at most its last TimeOut. A run
folder is locked while a task works in it (two sweeps over one folder never run the same run twice at once).
"""
from __future__ import annotations

import contextlib
import fcntl
import json
import math
import os
import signal
import socket
import subprocess
import sys
import time
import traceback
from pathlib import Path

import sphcli
from sphcli.io.atomic import atomic_write_text

DONE, FAILED, LOG, LOCK = "DONE.json", "FAILED.json", "sweep.log", ".sweep.lock"
PROJECT_ROOT = Path(sphcli.__file__).resolve().parents[1]


class StageFailed(Exception):
    def __init__(self, stage: str, reason: str):
        super().__init__(f"{stage}: {reason}")
        self.stage, self.reason = stage, reason


def read_result(run_dir) -> dict | None:
    """The DONE.json or FAILED.json of a run folder (None when it has neither)."""
    for name in (DONE, FAILED):
        path = Path(run_dir) / name
        if path.is_file():
            try:
                return json.loads(path.read_text())
            except (OSError, ValueError):
                return None
    return None


def run_stats(run_dir) -> dict:
    """Particles, steps, wall time [s] and particle-steps/s of a run from its data/RunStats.csv, over every part
    (so a resumed run counts the time of each piece once) and its last simulated time."""
    rows = []
    path = Path(run_dir) / "data" / "RunStats.csv"
    if path.is_file():
        for line in path.read_text().splitlines()[1:]:
            cells = line.split(";")
            if len(cells) >= 10:
                with contextlib.suppress(ValueError):
                    rows.append((int(cells[0]), float(cells[1]), int(cells[2]), int(cells[8]), float(cells[9])))
    steps = sum(r[2] for r in rows)
    wall = sum(r[4] for r in rows)
    psteps = sum(r[2] * r[3] for r in rows)
    particles = None
    with contextlib.suppress(OSError, ValueError):
        particles = json.loads((Path(run_dir) / "data" / "Run.json").read_text()).get("particles")
    return {"particles": particles, "steps": steps, "wall_s": wall,
            "particle_steps_per_s": psteps / wall if wall > 0 else 0.0,
            "last_part": rows[-1][0] if rows else None, "time": rows[-1][1] if rows else 0.0}


def run_complete(run_dir, tmax: float) -> bool:
    """The run's last statistics row reached TimeMax and its part file is there (the row is written first)."""
    s = run_stats(run_dir)
    if s["last_part"] is None:
        return False
    part = Path(run_dir) / "data" / f"Part_{s['last_part']:04d}.h5"
    return part.is_file() and s["time"] >= tmax * (1 - 1e-9)


def _die_with_parent():
    """In the child before exec: SIGKILL when the thread that started it dies (Linux), so a killed or closed
    worker never leaves its simulation running."""
    with contextlib.suppress(Exception):
        _LIBC.prctl(1, signal.SIGKILL)        # PR_SET_PDEATHSIG


try:
    import ctypes
    _LIBC = ctypes.CDLL(None, use_errno=True) if sys.platform.startswith("linux") else None
except OSError:
    _LIBC = None


def _call(stage: str, args: list[str], run_dir: Path, env: dict, deadline: float | None, limit: float | None):
    """Run ``python -m sphcli.cli ARGS`` with its output appended to the run's log; StageFailed on a non-zero exit
    (with the command's error line) or at the deadline (the process group is killed)."""
    log = run_dir / LOG
    with open(log, "a") as f:
        f.write(f"$ sph {' '.join(args)}\n")
        f.flush()
        start = f.tell()
        proc = subprocess.Popen([sys.executable, "-m", "sphcli.cli", *args], stdout=f, stderr=subprocess.STDOUT,
                                stdin=subprocess.DEVNULL, env=env, cwd=run_dir, start_new_session=True,
                                preexec_fn=_die_with_parent if _LIBC is not None else None)
        try:
            timeout = None if deadline is None else max(deadline - time.monotonic(), 0.0)
            code = proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            with contextlib.suppress(ProcessLookupError):
                os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
            f.write(f"killed: time limit of {limit:g} s\n")
            raise StageFailed(stage, f"time limit ({limit:g} s per run) reached; the run keeps its parts and "
                                     f"restarts: `sph sweep --retry-failed` continues it") from None
        except BaseException:
            with contextlib.suppress(ProcessLookupError):
                os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
            raise
    if code != 0:
        text = log.read_text(errors="replace")[start:]
        lines = [l for l in text.splitlines() if l.strip()]
        said = [l for l in lines if l.startswith(("error:", "simulation stopped:", "internal error:"))]
        why = said[-1] if said else (lines[-1] if lines else "no output")
        raise StageFailed(stage, f"exit status {code}: {why}")


@contextlib.contextmanager
def _locked(run_dir: Path):
    """An exclusive lock on the run folder, or None when another task holds it."""
    fd = os.open(run_dir / LOCK, os.O_RDWR | os.O_CREAT, 0o666)
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            yield False
            return
        yield True
    finally:
        os.close(fd)


def execute_run(task: dict) -> dict:
    """The dask task of one run. ``task``: run_id, run_dir (absolute), case_name, params, metrics, threads,
    time_limit (s or None), retry_failed. Returns the DONE/FAILED record (``skipped`` when it was there before)."""
    run_dir = Path(task["run_dir"])
    with _locked(run_dir) as mine:
        if not mine:
            return {"run_id": task["run_id"], "status": "busy", "params": task["params"],
                    "reason": "another task is working in this run folder"}
        old = read_result(run_dir)
        if old is not None and (old.get("status") == "done" or not task.get("retry_failed")):
            return dict(old, skipped=True)
        with contextlib.suppress(FileNotFoundError):
            (run_dir / FAILED).unlink()
        return _execute(task, run_dir)


def _execute(task: dict, run_dir: Path) -> dict:
    t0 = time.monotonic()
    limit = task.get("time_limit")
    deadline = None if limit is None else t0 + float(limit)
    threads = int(task["threads"])
    env = dict(os.environ, NUMBA_NUM_THREADS=str(threads), OMP_NUM_THREADS="1",
               PYTHONPATH=os.pathsep.join([str(PROJECT_ROOT)] + [p for p in
                                          os.environ.get("PYTHONPATH", "").split(os.pathsep) if p]))
    record = {"run_id": task["run_id"], "params": task["params"], "threads": threads, "host": socket.gethostname()}
    stage = "gencase"
    resumed = False
    try:
        xml = run_dir / f"{task['case_name']}_Def.xml"
        if not (run_dir / f"{task['case_name']}.xml").is_file():     # gencase writes the case XML last
            _call("gencase", ["gencase", xml.name, "."], run_dir, env, deadline, limit)
        stage = "run"
        from sphcli.casedef import load_resolved_case
        tmax = float(load_resolved_case(run_dir).parameters["TimeMax"])
        if not run_complete(run_dir, tmax):
            args = ["run", ".", "--threads", str(threads), "--quiet"]
            if any((run_dir / "data").glob("Restart_[0-9][0-9][0-9][0-9].h5")):
                args.append("--resume")
                resumed = True
            _call("run", args, run_dir, env, deadline, limit)
        stage = "metrics"
        from sphcli.sweep import metrics
        values = metrics.compute(task["metrics"], run_dir)
    except StageFailed as exc:
        return _failed(run_dir, record, exc.stage, exc.reason, t0)
    except Exception as exc:       # a metric that cannot score this run: recorded, the sweep goes on
        from sphcli.errors import UserError
        reason = exc.format() if isinstance(exc, UserError) else f"{type(exc).__name__}: {exc}"
        with open(run_dir / LOG, "a") as f:
            f.write(f"{stage} failed:\n{traceback.format_exc()}")
        return _failed(run_dir, record, stage, " ".join(reason.split()), t0)
    record.update(status="done", **{k: v for k, v in run_stats(run_dir).items() if k not in ("last_part",)},
                  metrics={k: (v if math.isfinite(v) else None) for k, v in values.items()},   # NaN: null
                  resumed=resumed, elapsed_s=time.monotonic() - t0)
    atomic_write_text(run_dir / DONE, json.dumps(record, indent=1) + "\n")
    return record


def _failed(run_dir: Path, record: dict, stage: str, reason: str, t0: float) -> dict:
    record = dict(record, status="failed", stage=stage, reason=reason, elapsed_s=time.monotonic() - t0,
                  **{k: v for k, v in run_stats(run_dir).items() if k in ("particles", "steps", "wall_s", "time")})
    atomic_write_text(run_dir / FAILED, json.dumps(record, indent=1) + "\n")
    return record
