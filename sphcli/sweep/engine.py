"""A sweep's runs on dask.distributed: the run folders, one task per run, the progress bar, the reports.

The engine writes every run's case file before anything is sent (``runs/<run_id>/<Case>_Def.xml``: the base case
with the run's values, through :func:`sphcli.validation.cases.edit_case`), so the tasks need only the folder; the
run id is the varied values and a hash of that file, so a changed spec or base case makes new runs and never reuses
an old one. Runs with a DONE.json (or a FAILED.json, unless ``retry_failed``) are not sent again; when none is left
no cluster is started. Without a scheduler address the cluster is a LocalCluster of worker processes, one task at a
time each, as many as the cores hold runs of ``threads`` threads. With one, the scheduler's workers must see the
sweep folder at the same path (a shared file system) and have sphcli installed; start them with ``--nthreads 1``
so that each runs one simulation at a time. Cross-run metrics (E_v against the reference run,
:mod:`sphcli.sweep.crossrun`) are not sent with the tasks: the engine scores them here once every task has
finished, from the run folders, each time the sweep is run (so a re-run after a new reference or window rescores).
"""
from __future__ import annotations

import hashlib
import logging
import os
import re
import shutil
import subprocess
import sys
import time
import uuid
from pathlib import Path

from lxml import etree

from sphcli.errors import UserError
from sphcli.io.atomic import atomic_path
from sphcli.sweep import crossrun, report
from sphcli.sweep.metrics import crossrun_names, per_run_names
from sphcli.sweep.spec import SweepSpec, kind_of
from sphcli.sweep.task import PROJECT_ROOT, execute_run, read_result, run_stats

RUNS = "runs"


def _base_case(spec: SweepSpec) -> tuple[Path, Path | None]:
    """(base case file, folder whose geometry files go with it): the spec's case, or what its maker writes."""
    if spec.case is not None:
        return spec.case, spec.case.parent
    base = spec.out / "base" / spec.maker_output
    base.parent.mkdir(parents=True, exist_ok=True)
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(PROJECT_ROOT), os.environ.get("PYTHONPATH", "")]))
    with atomic_path(base) as tmp:
        proc = subprocess.run([sys.executable, str(spec.maker), *spec.maker_args, "--out", str(tmp)],
                              cwd=spec.maker.parent, env=env, capture_output=True, text=True)
        if proc.returncode != 0 or not Path(tmp).is_file() or Path(tmp).stat().st_size == 0:
            lines = [l for l in (proc.stderr + proc.stdout).splitlines() if l.strip()]
            raise UserError(f"maker: {spec.maker.name} {' '.join(spec.maker_args)} --out PATH failed (exit status "
                            f"{proc.returncode}: {lines[-1] if lines else 'no output'})", file=str(spec.path))
    return base, None


def _check_drop(spec: SweepSpec, base: Path):
    root = etree.parse(str(base)).getroot()
    for i, path in enumerate(spec.drop):
        if root.find(path) is None:
            raise UserError(f"drop[{i}]: the base case {base.name} has no element {path}", file=str(spec.path))


def _label(value) -> str:
    if isinstance(value, bool):
        return str(int(value))
    if isinstance(value, float):
        return f"{value:g}"
    return re.sub(r"[^A-Za-z0-9.+-]", "_", str(value))[:24]


def _existing_run_id(runs_dir: Path, digest: str, case_name: str, text: bytes) -> str | None:
    """The folder of a run with this very case file under another name, if there is one. The readable part of a run
    id lists the varied parameters, so adding a varied parameter to a spec renames every run; the hash does not
    change, and the runs already done must be found by it rather than run again."""
    for d in sorted(runs_dir.glob(f"*-{digest}")):
        xml = d / f"{case_name}_Def.xml"
        if d.is_dir() and xml.is_file() and xml.read_bytes() == text:
            return d.name
    return None


def prepare(spec: SweepSpec) -> list[dict]:
    """Write each run's case file into its folder (once) and return the tasks, in spec order."""
    from sphcli.validation.cases import GEOMETRY_SUFFIXES, edit_case
    base, geometry_dir = _base_case(spec)
    _check_drop(spec, base)
    case_name = base.name[:-len("_Def.xml")]
    varied = spec.varied

    def drop(root):
        for path in spec.drop:
            el = root.find(path)
            el.getparent().remove(el)

    tasks = []
    runs_dir = spec.out / RUNS
    runs_dir.mkdir(parents=True, exist_ok=True)
    for rs in spec.runs:
        kinds = {k: kind_of(k) for k in rs.params}
        scratch = runs_dir / f".{uuid.uuid4().hex[:8]}_Def.xml"
        try:
            edit_case(base, scratch, dp=rs.params.get("dp"),
                      constants={k: v for k, v in rs.params.items() if kinds[k] == "constant"},
                      parameters={k: (int(v) if isinstance(v, bool) else v) for k, v in rs.params.items()
                                  if kinds[k] == "parameter"},
                      xml_edit=drop if spec.drop else None)
            text = scratch.read_bytes()
        finally:
            scratch.unlink(missing_ok=True)
        digest = hashlib.sha1(text).hexdigest()[:8]
        readable = "_".join(f"{k}{_label(rs.params[k])}" for k in varied if k in rs.params) or "run"
        run_id = _existing_run_id(runs_dir, digest, case_name, text) or f"{readable}-{digest}"
        run_dir = (runs_dir / run_id).resolve()
        xml = run_dir / f"{case_name}_Def.xml"
        if not xml.is_file() or xml.read_bytes() != text:
            with atomic_path(xml) as tmp:
                Path(tmp).write_bytes(text)
        if geometry_dir is not None:
            for f in geometry_dir.iterdir():
                if f.is_file() and f.suffix.lower() in GEOMETRY_SUFFIXES and not (run_dir / f.name).exists():
                    with atomic_path(run_dir / f.name) as tmp:
                        shutil.copyfile(f, tmp)
        tasks.append({"run_id": run_id, "run_dir": str(run_dir), "case_name": case_name, "params": rs.params,
                      "metrics": per_run_names(spec.metrics), "threads": spec.threads, "time_limit": spec.time_limit})
    return tasks


def cores() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        return os.cpu_count() or 1


def _connect(scheduler: str | None, workers: int | None, threads: int):
    """(client, cluster or None): the scheduler at ``scheduler``, or a LocalCluster of worker processes."""
    from distributed import Client, LocalCluster
    if scheduler:
        try:
            return Client(scheduler, timeout="20s"), None
        except (OSError, TimeoutError, ValueError) as exc:
            raise UserError(f"--scheduler {scheduler}: cannot connect to a dask scheduler there ({exc}); start one "
                            f"with `dask scheduler` and its workers with `dask worker {scheduler} --nthreads 1`") \
                from None
    n = workers or max(1, cores() // threads)
    cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None,
                           silence_logs=logging.ERROR)
    return Client(cluster), cluster


def _running_note(task: dict) -> str:
    s = run_stats(task["run_dir"])
    return f"{task['run_id'].rsplit('-', 1)[0]} t={s['time']:.3g}" if s["last_part"] is not None else ""


def run_sweep(spec: SweepSpec, *, scheduler=None, workers=None, retry_failed=False, progress=True,
              log=print, report_only=False) -> dict:
    """Run what is left of a sweep and write its reports. Returns {'results': [...in spec order], 'ran', 'skipped',
    'failed', 'csv', 'png'}. ``report_only``: run nothing, report the runs finished so far (the others are rows with
    status ``pending``: a long sweep can be scored while it runs, or after it was stopped)."""
    tasks = prepare(spec)
    results, todo = {}, []
    for t in tasks:
        old = read_result(t["run_dir"])
        if old is not None and (old.get("status") == "done" or not retry_failed):
            results[t["run_id"]] = dict(old, skipped=True)
        elif report_only:
            results[t["run_id"]] = {"run_id": t["run_id"], "params": t["params"], "status": "pending",
                                    "skipped": True}
        else:
            todo.append(dict(t, retry_failed=retry_failed))
    log(f"sweep {spec.path.name}: {len(tasks)} run{'s' * (len(tasks) != 1)} in {spec.out / RUNS}; "
        f"{len(results)} finished before, "
        f"{len(todo)} to run" + (f" ({spec.threads} thread{'s' * (spec.threads > 1)} each)" if todo else ""))
    if todo:
        _run_tasks(todo, results, len(tasks), scheduler, workers, spec.threads, progress, log)
    ordered = [dict(results[t["run_id"]], metrics=dict(results[t["run_id"]].get("metrics", {}))) for t in tasks]
    cross = crossrun_names(spec.metrics)
    notes, reference = [], None
    if cross:
        reference = tasks[spec.reference_index]["run_id"]
        notes = crossrun.score(ordered, [t["run_dir"] for t in tasks], cross, spec.reference_index, spec.ev, log)
    csv_path = spec.out / "sweep.csv"
    report.write_csv(ordered, spec.metrics, spec.pareto, csv_path, reference=reference)
    png = None
    if spec.pareto:
        png = spec.out / "sweep_pareto.png"
        report.plot_pareto(ordered, spec.pareto, spec.varied, png,
                           reference=reference if spec.pareto in cross else None)
    ran = sum(1 for r in ordered if not r.get("skipped"))
    pending = sum(1 for r in ordered if r.get("status") == "pending")
    return {"results": ordered, "ran": ran, "skipped": len(ordered) - ran - pending, "pending": pending,
            "failed": sum(1 for r in ordered if r.get("status") not in ("done", "pending")), "csv": csv_path,
            "png": png, "notes": notes}


def _run_tasks(todo, results, total, scheduler, workers, threads, progress, log):
    from tqdm import tqdm
    client, cluster = _connect(scheduler, workers, threads)
    bar = tqdm(total=total, initial=total - len(todo), unit="run", disable=not progress, dynamic_ncols=True,
               file=sys.stderr)
    try:
        if cluster is not None:
            log(f"LocalCluster: {len(cluster.workers)} worker processes x 1 task, {threads} numba thread"
                f"{'s' * (threads > 1)} per run")
        futures = {client.submit(execute_run, t, key=f"sph-run-{t['run_id']}-{uuid.uuid4().hex[:6]}", pure=False):
                   t for t in todo}
        pending = dict(futures)
        while pending:
            finished = [f for f in pending if f.done()]
            for f in finished:
                t = pending.pop(f)
                try:
                    r = f.result()
                except Exception as exc:         # the task never returned: its worker died again and again
                    r = _lost(t, exc)
                results[t["run_id"]] = r
                bar.update(1)
                bar.write(_one_line(r))
            if pending:
                notes = [n for n in (_running_note(t) for t in pending.values()) if n]
                bar.set_postfix_str("; ".join(notes[:3]), refresh=True)
                time.sleep(0.5)
    finally:
        bar.close()
        client.close()
        if cluster is not None:
            cluster.close()


def _lost(task: dict, exc: Exception) -> dict:
    """The record of a task that raised instead of returning one (a worker killed at every try, a bug)."""
    import json
    from sphcli.io.atomic import atomic_write_text
    from sphcli.sweep.task import FAILED
    r = {"run_id": task["run_id"], "params": task["params"], "status": "failed", "stage": "dask",
         "reason": f"{type(exc).__name__}: {' '.join(str(exc).split())}"}
    atomic_write_text(Path(task["run_dir"]) / FAILED, json.dumps(r, indent=1) + "\n")
    return r


def _one_line(r: dict) -> str:
    if r.get("status") == "done":
        m = ", ".join(f"{k} {'none' if v is None else f'{v:.4g}'}" for k, v in r.get("metrics", {}).items())
        return (f"done   {r['run_id']}: {r.get('particles')} particles, {r.get('steps')} steps, "
                f"{r.get('wall_s', 0):.2f} s" + (", resumed" if r.get("resumed") else "") + (f"; {m}" if m else ""))
    if r.get("status") == "busy":
        return f"BUSY   {r['run_id']}: {r.get('reason')} (not run now)"
    return f"FAILED {r['run_id']} ({r.get('stage')}): {r.get('reason')}"
