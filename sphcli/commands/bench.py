"""``sph bench``: solver speed, memory, time per phase and compile-time figures on the 2D dam break (prints; never
asserts)."""
from __future__ import annotations

import math
import tempfile

import click


def _positive_dps(ctx, param, values):
    """--dp values finite and positive, checked before any case is built (one error line, see sphcli.cli)."""
    for v in values:
        if not (math.isfinite(v) and v > 0):
            raise click.BadParameter(f"{v:g}: expected a finite particle spacing greater than 0")
    return values


@click.command("bench")
@click.option("--dp", "dps", multiple=True, type=float, callback=_positive_dps, help="default 0.01 0.005")
@click.option("--threads", "threads_list", multiple=True, type=click.IntRange(min=1), help="default 1 2")
@click.option("--steps", "nsteps", default=100, show_default=True, type=click.IntRange(min=1),
              help="steps per timed block")
@click.option("--repeats", default=3, show_default=True, type=click.IntRange(min=1),
              help="timed blocks; the median is reported")
@click.option("--quick", is_flag=True, help="dp 0.01 only, 2 threads, Verlet and symplectic, DDT 0 vs 2")
@click.option("--case", "case_dir", type=click.Path(exists=True, file_okay=False),
              help="instead: time sph run's own loop on this gencase output (a copy of it), to --tmax")
@click.option("--tmax", type=click.FloatRange(min=0, min_open=True), default=1.0, show_default=True,
              help="with --case: simulated seconds per repeat")
def bench_cmd(dps, threads_list, nsteps, repeats, quick, case_dir, tmax):
    """Particle-steps/s, interactions/s, bytes per particle, compile time (median of repeats).

    With --case: sph run's own loop (gauges, AWAS, part writes at the case's TimeOut) on a gencase output, wall time
    per repeat and the time per step by phase."""
    if case_dir:
        _bench_case(case_dir, tmax, threads_list, repeats)
        return
    from sphcli.run.bench import compile_times, run_config
    rows = []
    with tempfile.TemporaryDirectory() as work:
        configs = []
        if quick:
            configs = [(0.01, "verlet", 2, 2), (0.01, "symplectic", 2, 2), (0.01, "verlet", 2, 0)]
        else:
            for dp in dps or (0.01, 0.005):
                for th in threads_list or (1, 2):
                    for step in ("verlet", "symplectic"):
                        configs.append((dp, step, th, 2))
                configs.append((dp, "verlet", max(threads_list or (2,)), 0))
        for dp, step, th, ddt in configs:
            click.echo(f"  dp {dp:g} {step} {th} thread(s) DensityDT {ddt} ...", err=True)
            rows.append(run_config(dp, step, th, ddt=ddt, nsteps=nsteps, repeats=repeats, workdir=work))
        ct = compile_times(work)
    head = (f"{'dp':>6} {'particles':>9} {'step':>10} {'thr':>3} {'DDT':>3} {'ms/step':>8} {'Mpsteps/s':>9} "
            f"{'Minter/s':>8} {'B/particle':>10} {'peak B/p':>8}")
    click.echo(head)
    click.echo("-" * len(head))
    for r in rows:
        click.echo(f"{r['dp']:>6g} {r['particles']:>9} {r['step']:>10} {r['threads']:>3} {r['ddt']:>3} "
                   f"{r['ms_per_step']:>8.2f} {r['psteps_per_s'] / 1e6:>9.2f} {r['interactions_per_s'] / 1e6:>8.1f} "
                   f"{r['state_bytes_per_particle']:>10.0f} {r['peak_growth_bytes_per_particle']:>8.0f}")
    click.echo("time per step by phase, ms (one more block, the backend's calls timed):")
    names = list(rows[0]["phases_ms"]) if rows else []
    click.echo(f"{'dp':>6} {'step':>10} {'thr':>3} {'DDT':>3} " + " ".join(f"{n:>13}" for n in names))
    for r in rows:
        click.echo(f"{r['dp']:>6g} {r['step']:>10} {r['threads']:>3} {r['ddt']:>3} "
                   + " ".join(f"{r['phases_ms'][n]:>13.3f}" for n in names))
    click.echo(f"numba compile: first process {ct['first_process_s']:.1f} s (first step {ct['first_step_s']:.1f} s); "
               f"cached process {ct['cached_process_s']:.1f} s (first step {ct['cached_first_step_s']:.2f} s)")
    click.echo("(medians of the timed blocks; a shared machine is noisy: compare figures from the same run)")


def _bench_case(case_dir, tmax, threads_list, repeats):
    from sphcli.run.bench import run_loop_breakdown
    for th in threads_list or (2,):
        r = run_loop_breakdown(case_dir, tmax, th, repeats)
        lo, hi = r["wall_spread_s"]
        first = r["repeats"][0]
        click.echo(f"{r['case']}: {first['particles']} particles, {first['steps']} steps to t = {tmax:g} s, {th} "
                   f"thread(s): wall {r['wall_median_s']:.2f} s (median of {repeats}, {lo:.2f} .. {hi:.2f}), "
                   f"{r['psteps_median'] / 1e6:.3f} M particle-steps/s")
        total = sum(r["phases_ms"].values())
        click.echo("  ms/step by phase (last repeat): " + ", ".join(
            f"{k} {v:.3f} ({100 * v / total:.0f} %)" for k, v in sorted(r["phases_ms"].items(), key=lambda kv: -kv[1])
            if v > 0))


COMMANDS = [bench_cmd]
