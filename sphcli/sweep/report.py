"""What a sweep leaves beside its runs: ``sweep.csv`` (one row per run) and ``sweep_pareto.png`` (error against wall
time with the Pareto front: the runs no other run beats on both), both written atomically."""
from __future__ import annotations

import csv
import math

from sphcli.io.atomic import atomic_path

STAT_KEYS = ("particles", "steps", "wall_s", "particle_steps_per_s")


def pareto_front(costs, errors) -> list[bool]:
    """For points (cost, error), both to minimise: True where no other point is at least as good in both and better
    in one. Points with a NaN or None are never on the front."""
    pts = [(float(c), float(e)) if c is not None and e is not None else (math.nan, math.nan)
           for c, e in zip(costs, errors)]
    front = []
    for i, (c, e) in enumerate(pts):
        if not (math.isfinite(c) and math.isfinite(e)):
            front.append(False)
            continue
        beaten = any(j != i and math.isfinite(c2) and math.isfinite(e2) and c2 <= c and e2 <= e and (c2 < c or e2 < e)
                     for j, (c2, e2) in enumerate(pts))
        front.append(not beaten)
    return front


def _value(v):
    if v is None:
        return ""
    if isinstance(v, bool):
        return int(v)
    if isinstance(v, float):
        return repr(v)
    return v


def param_keys(results) -> list[str]:
    keys = []
    for r in results:
        keys += [k for k in r.get("params", {}) if k not in keys]
    return keys


def write_csv(results, metrics, pareto_metric, path, reference=None):
    """One row per run: id, status, parameters, run statistics, metrics, Pareto membership, failure reason; with a
    cross-run metric also ``reference`` (1 on the run the cross-run metrics compare with: not measurements)."""
    params = param_keys(results)
    done = [r.get("status") == "done" for r in results]
    front = pareto_front([r.get("wall_s") if d else None for r, d in zip(results, done)],
                         [r.get("metrics", {}).get(pareto_metric) if d else None for r, d in zip(results, done)]) \
        if pareto_metric else [False] * len(results)
    head = ["run_id", "status", *params, *STAT_KEYS, *metrics, "pareto", *(["reference"] if reference else []),
            "reason"]
    with atomic_path(path) as tmp:
        with open(tmp, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(head)
            for r, on_front in zip(results, front):
                m = r.get("metrics", {})
                w.writerow([r["run_id"], r.get("status", "?"), *[_value(r["params"].get(k)) for k in params],
                            *[_value(r.get(k)) for k in STAT_KEYS], *[_value(m.get(k)) for k in metrics],
                            int(on_front), *([int(r["run_id"] == reference)] if reference else []),
                            r.get("reason", "")])


def plot_pareto(results, metric: str, varied: list[str], path, reference=None):
    """Error against wall time, one panel per varied parameter (one series per value), the Pareto front dashed and
    its runs ringed. Only finished runs with a finite metric are drawn. ``reference``: the run id a cross-run metric
    compares with (marked; it scores 0 by construction, and the axis says it is not measurements)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    runs = [r for r in results if r.get("status") == "done"
            and r.get("metrics", {}).get(metric) is not None and math.isfinite(r["metrics"][metric])
            and r.get("wall_s") is not None]
    panels = varied or [None]
    fig, axes = plt.subplots(1, len(panels), figsize=(5.2 * len(panels), 4.2), squeeze=False)
    walls = [r["wall_s"] for r in runs]
    errs = [r["metrics"][metric] for r in runs]
    front = [r for r, f in zip(runs, pareto_front(walls, errs)) if f]
    front.sort(key=lambda r: r["wall_s"])
    for ax, key in zip(axes[0], panels):
        values = [] if key is None else sorted({r["params"].get(key) for r in runs}, key=repr)
        groups = [(None, runs)] if key is None else [(v, [r for r in runs if r["params"].get(key) == v])
                                                     for v in values]
        for v, group in groups:
            ax.plot([r["wall_s"] for r in group], [r["metrics"][metric] for r in group], "o",
                    label="runs" if key is None else f"{key} = {v:g}" if isinstance(v, float) else f"{key} = {v}")
        if front:
            ax.step([r["wall_s"] for r in front], [r["metrics"][metric] for r in front], "k--", where="post",
                    lw=1, label="Pareto front")
            ax.plot([r["wall_s"] for r in front], [r["metrics"][metric] for r in front], "o", mfc="none",
                    mec="k", ms=11)
        if walls and min(walls) > 0 and max(walls) > 10 * min(walls):
            ax.set_xscale("log")
        ref = [r for r in runs if reference is not None and r["run_id"] == reference]
        if ref:
            ax.plot([ref[0]["wall_s"]], [ref[0]["metrics"][metric]], "k*", ms=12, label="reference run")
        ax.set_xlabel("wall time of the run [s]")
        ax.set_ylabel(metric + ("" if reference is None else " vs the reference run"))
        ax.set_title(f"{metric} against run time" + ("" if key is None else f" (by {key})")
                     + ("" if reference is None else f"\nreference: run {reference.rsplit('-', 1)[0]}\n(a run, not measurements)"),
                     fontsize=9)
        if runs:
            ax.legend(fontsize=8)
        else:
            ax.text(0.5, 0.5, f"no finished run with a finite {metric}", ha="center", transform=ax.transAxes)
    fig.tight_layout()
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=110, format="png")
    plt.close(fig)


def summary_lines(res: dict, metrics) -> list[str]:
    """The table ``sph sweep`` prints: one line per run, then the counts and the files written."""
    rows = res["results"]
    width = max([len(r["run_id"]) for r in rows] + [3])
    cols = [max(10, len(m)) for m in metrics]
    lines = [f"{'run':<{width}} {'status':>6} {'particles':>9} {'steps':>7} {'wall[s]':>8}"
             + "".join(f" {m:>{w}}" for m, w in zip(metrics, cols))]
    for r in rows:
        wall = f"{r['wall_s']:.2f}" if r.get("status") == "done" else ""
        line = (f"{r['run_id']:<{width}} {r.get('status', '?'):>6} {str(r.get('particles') or ''):>9} "
                f"{str(r.get('steps') or ''):>7} {wall:>8}")
        for m, w in zip(metrics, cols):
            v = r.get("metrics", {}).get(m)
            line += f" {'' if v is None else f'{v:.4g}':>{w}}"
        lines.append(line)
    lines.append(f"{res['ran']} run now, {res['skipped']} finished before, {res['failed']} failed"
                 + (" (reasons in runs/<run_id>/FAILED.json and sweep.csv)" if res["failed"] else "")
                 + (f", {res['pending']} not finished (--report: not run)" if res.get("pending") else ""))
    lines += res.get("notes", [])[:1]
    lines.append(f"wrote {res['csv']}" + (f" and {res['png']}" if res["png"] else " (no metric: no Pareto plot)"))
    return lines
