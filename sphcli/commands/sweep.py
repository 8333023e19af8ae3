"""``sph sweep SPEC.toml``: the runs of a parameter study on dask.distributed, scored and reported as error against
wall time (:mod:`sphcli.sweep`)."""
from __future__ import annotations

import click


@click.command("sweep")
@click.argument("spec_path", metavar="SPEC.toml", type=click.Path(dir_okay=False), required=False)
@click.option("--out", type=click.Path(file_okay=False), help="sweep folder (default: the spec's `out`, or the "
              "spec's name beside it)")
@click.option("--scheduler", metavar="ADDRESS", help="a running dask scheduler (tcp://host:8786) instead of a "
              "LocalCluster; its workers must see the sweep folder at the same path")
@click.option("--workers", type=click.IntRange(min=1), help="LocalCluster worker processes (default: cores / "
              "threads per run)")
@click.option("--threads", type=click.IntRange(min=1), help="numba threads per run (overrides the spec's threads)")
@click.option("--retry-failed", is_flag=True, help="run the runs with a FAILED.json again (resuming where they "
              "stopped)")
@click.option("--list", "list_only", is_flag=True, help="print the runs and their parameters; run nothing")
@click.option("--report", "report_only", is_flag=True, help="write sweep.csv and the plot from the runs finished so "
              "far (cross-run scores included once the reference is done); run nothing")
@click.option("--list-metrics", is_flag=True, help="print the metric names a spec can use")
@click.option("--quiet", is_flag=True, help="no progress bar")
def sweep_cmd(spec_path, out, scheduler, workers, threads, retry_failed, list_only, report_only, list_metrics,
              quiet):
    """Run the parameter sets of SPEC.toml (base case, [grid] / [[runs]], metrics, threads, time_limit), one dask task
    per run in OUT/runs/<run_id>/; write OUT/sweep.csv and OUT/sweep_pareto.png. A run with a DONE.json is not run
    again; an interrupted run resumes from its restart files."""
    from sphcli.sweep.metrics import METRICS, NOT_IMPLEMENTED
    if list_metrics:
        for name, m in METRICS.items():
            click.echo(f"{name:<24} {m.description}")
        for name, why in NOT_IMPLEMENTED.items():
            click.echo(f"{name:<24} (not implemented: {why})")
        return
    if spec_path is None:
        raise click.UsageError("give the sweep's SPEC.toml (or --list-metrics)")
    if scheduler and workers:
        raise click.UsageError("--workers sizes the LocalCluster; with --scheduler the scheduler's own workers run "
                               "the tasks: give one of the two")
    from sphcli.sweep.spec import load_spec
    spec = load_spec(spec_path, out=out)
    if threads:
        spec.threads = threads
    if list_only:
        from sphcli.sweep.engine import prepare
        for t in prepare(spec):
            click.echo(f"{t['run_id']}: " + ", ".join(f"{k} = {v}" for k, v in t["params"].items()))
        click.echo(f"{len(spec.runs)} runs; varied: {', '.join(spec.varied) or 'nothing'}")
        return
    from sphcli.sweep.engine import run_sweep
    res = run_sweep(spec, scheduler=scheduler, workers=workers, retry_failed=retry_failed, progress=not quiet,
                    log=click.echo, report_only=report_only)
    from sphcli.sweep.report import summary_lines
    for line in summary_lines(res, spec.metrics):
        click.echo(line)


COMMANDS = [sweep_cmd]
