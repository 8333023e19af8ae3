"""``sph validate``: validation cases reported as error against run time (table + CSV + PNG)."""
from __future__ import annotations

import csv
from pathlib import Path

import click
import numpy as np

from sphcli.io.atomic import atomic_path


def _write_csv(rows, path: Path, keys):
    with atomic_path(path) as tmp:
        with open(tmp, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(keys)
            for r in rows:
                w.writerow([r.get(k) for k in keys])


def _table(rows, cols):
    head = " ".join(f"{name:>{width}}" for name, _, width, _ in cols)
    lines = [head, "-" * len(head)]
    for r in rows:
        lines.append(" ".join(f"{fmt(r[key]):>{width}}" for _, key, width, fmt in cols))
    return "\n".join(lines)


def sweep_options(sweep_help: str):
    """--sweep (what it runs as a sweep: ``sweep_help``), --workers and --scheduler, as every validation takes them."""
    def deco(fn):
        fn = click.option("--scheduler", metavar="ADDRESS", help="with --sweep: a running dask scheduler")(fn)
        fn = click.option("--workers", type=click.IntRange(min=1), help="with --sweep: LocalCluster worker "
                                                                        "processes")(fn)
        return click.option("--sweep", is_flag=True, help=sweep_help)(fn)
    return deco


@click.group("validate")
def validate_cmd():
    """Validation cases: dam break (front vs experiments), hydrostatic tank, floating box, stiff/extreme settings."""


@validate_cmd.command("dambreak")
@click.option("--dp", "dps", multiple=True, type=float, help="particle spacings (default 0.04 0.02 0.01)")
@click.option("--out", "outdir", default="validation", show_default=True, type=click.Path(file_okay=False))
@click.option("--threads", type=int)
@click.option("--symplectic", is_flag=True, help="StepAlgorithm 2 instead of the case's Verlet")
@sweep_options("run the dp list as a sweep (sph sweep: dask workers, OUT/sweep_dambreak/"
              "sweep.csv and sweep_pareto.png)")
def dambreak_cmd(dps, outdir, threads, symplectic, sweep, workers, scheduler):
    """2D dam-break front against Martin & Moyce (1952) and Koshizuka & Oka (1996), 0.4 <= T <= 2.5."""
    from sphcli.validation import dambreak
    out = Path(outdir)
    if sweep:
        from sphcli.sweep.validation import dambreak_sweep
        dambreak_sweep(dps or (0.04, 0.02, 0.01), out, step="symplectic" if symplectic else "verlet",
                       threads=threads, scheduler=scheduler, workers=workers, log=click.echo)
        return
    rows = []
    for dp in dps or (0.04, 0.02, 0.01):
        click.echo(f"dam break dp {dp:g} ...", err=True)
        rows.append(dambreak.run_case(dp, out / "runs", threads=threads,
                                      step="symplectic" if symplectic else "verlet"))
    cols = [("dp", "dp", 6, "{:g}".format), ("particles", "particles", 9, str), ("steps", "steps", 7, str),
            ("wall[s]", "wall_s", 8, "{:.1f}".format), ("Mpst/s", "Mpsteps_per_s", 7, "{:.2f}".format),
            ("err_MM[%]", "err_martin_moyce", 9, lambda v: f"{100 * v:.1f}"),
            ("err_KO[%]", "err_koshizuka_oka", 9, lambda v: f"{100 * v:.1f}"), ("excl", "excluded", 5, str)]
    click.echo(_table(rows, cols))
    if len(rows) >= 3:
        d1 = abs(rows[1]["err_koshizuka_oka"] - rows[0]["err_koshizuka_oka"])
        d2 = abs(rows[2]["err_koshizuka_oka"] - rows[1]["err_koshizuka_oka"])
        click.echo(f"convergence (KO error change): dp {rows[0]['dp']:g}->{rows[1]['dp']:g}: {100 * d1:.2f}%, "
                   f"dp {rows[1]['dp']:g}->{rows[2]['dp']:g}: {100 * d2:.2f}% "
                   f"({'converging' if d2 < d1 else 'NOT converging'})")
    _write_csv(rows, out / "dambreak.csv", ["dp", "step", "particles", "steps", "wall_s", "Mpsteps_per_s",
                                            "err_martin_moyce", "err_koshizuka_oka", "excluded"])
    dambreak.plot(rows, out / "dambreak.png")
    click.echo(f"wrote {out / 'dambreak.csv'} and {out / 'dambreak.png'}")


@validate_cmd.command("hydrostatic")
@click.option("--dp", "dps", multiple=True, type=float, help="particle spacings (default 0.04 0.02)")
@click.option("--out", "outdir", default="validation", show_default=True, type=click.Path(file_okay=False))
@click.option("--threads", type=int)
@sweep_options("run the dp list as a sweep (sph sweep: dask workers, "
              "OUT/sweep_hydrostatic/sweep.csv and sweep_pareto.png)")
def hydrostatic_cmd(dps, outdir, threads, sweep, workers, scheduler):
    """Still water in a tank for 2 s: pressure profile, spurious speed, exclusions."""
    from sphcli.validation import hydrostatic
    out = Path(outdir)
    if sweep:
        from sphcli.sweep.validation import hydrostatic_sweep
        hydrostatic_sweep(dps or (0.04, 0.02), out, threads=threads, scheduler=scheduler, workers=workers,
                          log=click.echo)
        return
    rows = []
    for dp in dps or (0.04, 0.02):
        click.echo(f"hydrostatic dp {dp:g} ...", err=True)
        rows.append(hydrostatic.run_case(dp, out / "runs", threads=threads))
    cols = [("dp", "dp", 6, "{:g}".format), ("particles", "particles", 9, str), ("steps", "steps", 7, str),
            ("wall[s]", "wall_s", 8, "{:.1f}".format), ("max|p-rgd|/rgd[%]", "max_press_err", 17,
                                                          lambda v: f"{100 * v:.2f}"),
            ("vmax/sqrt(gH)", "vmax_over_sqrtgH", 13, "{:.4f}".format), ("excl", "excluded", 5, str)]
    click.echo(_table(rows, cols))
    _write_csv(rows, out / "hydrostatic.csv", ["dp", "particles", "steps", "wall_s", "Mpsteps_per_s",
                                               "max_press_err", "vmax_over_sqrtgH", "excluded"])
    hydrostatic.plot(rows, out / "hydrostatic.png")
    click.echo(f"wrote {out / 'hydrostatic.csv'} and {out / 'hydrostatic.png'}")


@validate_cmd.command("floating")
@click.option("--dp", "dps", multiple=True, type=float, help="particle spacings (default 0.04 0.02 0.01)")
@click.option("--relativeweight", "relws", multiple=True, type=float, help="the box's relative weights "
              "(default 0.5 0.75)")
@click.option("--tmax", type=float, default=2.0, show_default=True)
@click.option("--boundary", "boundaries", multiple=True, type=click.Choice(["1", "2"]),
              help="boundary models: 1 DBC, 2 mDBC (default both)")
@click.option("--out", "outdir", default="validation", show_default=True, type=click.Path(file_okay=False))
@click.option("--threads", type=int)
@sweep_options("run the dp list as a sweep at relative weight 0.5 (sph sweep: dask "
              "workers, OUT/sweep_floating/sweep.csv and sweep_pareto.png)")
def floating_cmd(dps, relws, tmax, boundaries, outdir, threads, sweep, workers, scheduler):
    """A floating box settling at Archimedes' draft (cases/floating_box): equilibrium error against run time."""
    from sphcli.validation import floating
    out = Path(outdir)
    if sweep:
        from sphcli.sweep.validation import floating_sweep
        floating_sweep(dps or (0.04, 0.02, 0.01), out, threads=threads, scheduler=scheduler, workers=workers,
                       log=click.echo)
        return
    rows = []
    for boundary in boundaries or ("1", "2"):
        for relw in relws or (0.5, 0.75):
            for dp in dps or (0.04, 0.02, 0.01):
                click.echo(f"floating box, Boundary {boundary}, dp {dp:g}, relative weight {relw:g} ...", err=True)
                rows.append(floating.run_case(dp, relw, out / "runs", threads=threads, tmax=tmax,
                                              boundary=int(boundary)))
    cols = [("bound", "boundary", 5, str), ("rw", "relativeweight", 5, "{:g}".format), ("dp", "dp", 6, "{:g}".format),
            ("particles", "particles", 9, str), ("steps", "steps", 7, str), ("wall[s]", "wall_s", 8, "{:.1f}".format),
            ("z_sph", "z_sph", 8, "{:.4f}".format), ("z_Arch", "z_archimedes", 8, "{:.4f}".format),
            ("err/(H+dp)[%]", "err_over_height", 13, lambda v: f"{100 * v:.1f}"),
            ("offset/dp", "offset_over_dp", 9, "{:.2f}".format), ("excl", "excluded", 5, str)]
    click.echo(_table(rows, cols))
    _write_csv(rows, out / "floating.csv", ["boundary", "relativeweight", "dp", "particles", "steps", "wall_s",
                                            "Mpsteps_per_s", "z_sph", "z_archimedes", "err_over_height",
                                            "offset_over_dp", "excluded"])
    floating.plot(rows, out / "floating.png")
    click.echo(f"wrote {out / 'floating.csv'} and {out / 'floating.png'}")


@validate_cmd.command("stiff")
@click.option("--dp", type=float, default=0.04, show_default=True)
@click.option("--out", "outdir", default="validation", show_default=True, type=click.Path(file_okay=False))
@click.option("--threads", type=int)
def stiff_cmd(dp, outdir, threads):
    """coefsound 10/80, CFL 0.05/0.4, a 10 m dam break, DtMin above the stable step."""
    from sphcli.validation import stiff
    out = Path(outdir)
    rows = [stiff.run_case(name, out / "runs", dp=dp, threads=threads) for name in stiff.CASES]
    cols = [("case", "case", 16, str), ("dp", "dp", 5, "{:g}".format), ("steps", "steps", 6, str),
            ("wall[s]", "wall_s", 7, "{:.1f}".format), ("outcome", "outcome", 8, str),
            ("rho min..max", "rho_min", 12, "{:.0f}".format), ("", "rho_max", 5, "{:.0f}".format),
            ("front/L", "front_over_L", 7, "{:.2f}".format), ("excl", "excluded", 5, str)]
    click.echo(_table(rows, cols))
    for r in rows:
        if r["message"]:
            click.echo(f"  {r['case']}: {r['message']}")
    _write_csv(rows, out / "stiff.csv", ["case", "dp", "particles", "steps", "wall_s", "outcome", "t_end",
                                         "rho_min", "rho_max", "front_over_L", "excluded", "message"])
    click.echo(f"wrote {out / 'stiff.csv'}")


@validate_cmd.command("waves")
@click.option("--dp", "dps", multiple=True, type=float, help="particle spacings (default 0.02 0.01)")
@click.option("--out", "outdir", default="validation", show_default=True, type=click.Path(file_okay=False))
@click.option("--threads", type=int)
@click.option("--check", type=click.Choice(["hl", "harmonic", "flapharmonic", "subharmonic", "awas", "awasspectrum", "damping", "solitary", "flap",
                                           "spectrum", "focused", "all"]),
              default="hl",
              show_default=True, help="hl: H and L vs linear theory; harmonic: free 2nd harmonic, order 1 vs 2; "
                                      "flapharmonic: the same for a flap; subharmonic: free long waves of a "
                                      "JONSWAP sea, order 1 vs 2; awasspectrum: AWAS with a JONSWAP sea; "
                                      "awas: wall + AWAS; damping: wall + damping zone, reflection; solitary: "
                                      "piston_solitary height, celerity, tail; flap: flap vs piston H and L; spectrum: "
                                      "JONSWAP Hm0, Tp, band energy; focused: NewWave group place, time, crest")
@click.option("--periods", type=int, default=60, show_default=True,
              help="spectrum: peak periods of record (the issue asks for 150, or several seeds)")
@sweep_options("with --check hl: run the dp list as a sweep (sph sweep: dask workers, "
              "OUT/sweep_waves/sweep.csv and sweep_pareto.png)")
def waves_cmd(dps, outdir, threads, check, periods, sweep, workers, scheduler):
    """Piston flume (cases/piston_flume) against linear wave theory; AWAS against a vertical wall."""
    from sphcli.validation import waves
    out = Path(outdir)
    work = out / "runs"
    if sweep:
        if check != "hl":
            raise click.UsageError("--sweep runs the H and L check only (--check hl)")
        from sphcli.sweep.validation import waves_sweep
        waves_sweep(dps or (0.02, 0.01), out, threads=threads, scheduler=scheduler, workers=workers, log=click.echo)
        return

    def report(name, rows, keys, plot, data):
        _write_csv(rows, out / f"waves_{name}.csv", keys)
        plot(data, out / f"waves_{name}.png")
        click.echo(f"wrote {out / f'waves_{name}.csv'} and {out / f'waves_{name}.png'}")

    if check in ("hl", "all"):
        rows = waves.validate(dps=dps or (0.02, 0.01), workdir=work, threads=threads, out=click.echo)
        report("hl", rows, ["dp", "H_over_dp", "np", "wall", "H", "H_err", "L", "L_theory", "L_err", "reflection",
                            "ngauges", "ok"], waves.plot_hl, rows)
    if check in ("harmonic", "all"):
        res, ratio = waves.harmonic_check(dp=(dps or (0.02,))[0], workdir=work, threads=threads, out=click.echo)
        report("harmonic", [dict(r, ratio=ratio) for _, r in sorted(res.items())],
               ["order", "dp", "np", "wall", "H", "a2_bound", "a2_bound_theory", "a2_free", "a2_free_theory",
                "ratio"], waves.plot_harmonic, res)
    if check in ("flapharmonic", "all"):
        res, ratio = waves.harmonic_check(dp=(dps or (0.04,))[0], workdir=work, threads=threads, out=click.echo,
                                          paddle="flap")
        report("flapharmonic", [dict(r, ratio=ratio) for _, r in sorted(res.items())],
               ["paddle", "order", "dp", "np", "wall", "H", "a2_bound", "a2_bound_theory", "a2_free",
                "a2_free_theory", "ratio"], waves.plot_harmonic, res)
    if check in ("subharmonic", "all"):
        res, ratio = waves.subharmonic_check(dp=(dps or (0.04,))[0], workdir=work, threads=threads, out=click.echo)
        report("subharmonic", [dict(r, ratio=ratio) for _, r in sorted(res.items())],
               ["order", "dp", "np", "wall", "gauges", "E_long", "E_bound", "E_free", "ratio"],
               waves.plot_subharmonic, res)
    if check in ("awas", "all"):
        res, ratio = waves.awas_check(dp=(dps or (0.04,))[0], workdir=work, threads=threads, out=click.echo)
        report("awas", [dict(r, ratio=ratio) for _, r in sorted(res.items())],
               ["awas", "dp", "np", "wall", "x_antinode", "x_node", "x_node_theory", "reflection", "antinode_wall",
                "spread", "E_gen", "E_tail", "ratio"], waves.plot_awas, res)
    if check in ("awasspectrum", "all"):
        res, ratio = waves.awas_spectrum_check(dp=(dps or (0.04,))[0], workdir=work, threads=threads, out=click.echo)
        report("awasspectrum", [dict(r, ratio=ratio) for _, r in sorted(res.items())],
               ["awas", "dp", "np", "wall", "Hs", "Tp", "E_gen", "E_tail", "ratio"], waves.plot_awas_spectrum, res)
    if check in ("damping", "all"):
        res, refl = waves.damping_check(dp=(dps or (0.04,))[0], workdir=work, threads=threads, out=click.echo)
        report("damping", [r for _, r in sorted(res.items())],
               ["damping", "dp", "np", "wall", "reflection", "H_incident"], waves.plot_damping, res)
    if check in ("flap", "all"):
        rows = waves.flap_check(dp=(dps or (0.04,))[0], workdir=work, threads=threads, out=click.echo)
        report("flap", rows, ["paddle", "dp", "H_over_dp", "np", "wall", "H", "H_err", "L", "L_theory", "L_err",
                              "reflection", "ngauges"], waves.plot_hl, rows)
    if check in ("spectrum", "all"):
        res = waves.spectrum_check(dp=(dps or (0.04,))[0], workdir=work, threads=threads, out=click.echo,
                                   periods=periods)
        report("spectrum", [dict(r, dp=res["dp"], np=res["np"], wall=res["wall"], Hs=res["Hs"], Tp_target=res["Tp"])
                            for r in res["rows"]],
               ["dp", "np", "wall", "x", "Hm0", "Hs", "Tp", "Tp_target", "Tm01", "Tm02", "H13", "Hmax", "n_waves"],
               waves.plot_spectrum, res)
    if check in ("focused", "all"):
        res = waves.focused_check(dp=(dps or (0.02,))[0], workdir=work, threads=threads, out=click.echo)
        report("focused", [{k: v for k, v in res.items() if np.ndim(v) == 0}],
               ["dp", "np", "wall", "Hs", "Tp", "xf", "t_focus", "A_linear", "x_max", "t_max", "A_max", "x_err_Lp",
                "t_err_Tp", "A_err"], waves.plot_focused, res)
    if check in ("solitary", "all"):
        res = waves.solitary_check(dp=(dps or (0.02,))[0], workdir=work, threads=threads, out=click.echo)
        report("solitary", [dict(r, dp=res["dp"], np=res["np"], wall=res["wall"], c=res["c"], c_theory=res["c_theory"],
                                 H_target=res["H"]) for r in res["rows"]],
               ["dp", "np", "wall", "x", "H", "H_target", "t_crest", "t_crest_theory", "tail", "c", "c_theory"],
               waves.plot_solitary, res)

COMMANDS = [validate_cmd]
