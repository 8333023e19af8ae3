"""``sph validate dambreak --sweep`` and ``sph validate hydrostatic --sweep``: the validation's dp list as a sweep
spec, run through :func:`run_sweep`, so the validation reports error against run time from the same code as
``sph sweep`` (and can use a cluster).

The spec (``OUT/sweep_<name>.toml``, kept, so ``sph sweep OUT/sweep_<name>.toml`` repeats the study) holds what the
validation's ``run_case`` sets. Dam break: the dp, TimeMax (T = 2.5 in the experiments' time, plus 0.01 s), TimeOut
0.01 s, the step algorithm, and no in-run gauges (``drop = ["execution/special"]``). Hydrostatic tank: the dp,
TimeMax 2 s, TimeOut 0.1 s. Piston flume (``sph validate waves --check hl --sweep``): the dp, TimeMax 9.5 s,
TimeOut 0.5 s, the template's wave. Floating box (``sph validate floating --sweep``): the dp, TimeMax 2 s, TimeOut
0.05 s, relative weight 0.5.
"""
from __future__ import annotations

import math
from pathlib import Path

from sphcli.io.atomic import atomic_write_text


def dambreak_spec_text(dps, step: str = "verlet", threads: int = 1) -> str:
    from sphcli.validation import dambreak
    from sphcli.validation.cases import template
    tmax = dambreak.T_MAX / math.sqrt(2 * dambreak.G / dambreak.L) + 0.01
    return (f'# written by `sph validate dambreak --sweep`: the dam-break validation as a sweep\n'
            f'case = "{template("dambreak2d").as_posix()}"\n'
            f'drop = ["execution/special"]\n'
            f'metrics = ["dambreak_front_ko", "dambreak_front_mm"]\n'
            f'threads = {int(threads)}\n'
            f'out = "sweep_dambreak"\n\n'
            f'[set]\nTimeMax = {tmax!r}\nTimeOut = 0.01\nStepAlgorithm = {1 if step == "verlet" else 2}\n\n'
            f'[grid]\ndp = [{", ".join(repr(float(d)) for d in dps)}]\n')


def hydrostatic_spec_text(dps, threads: int = 1, tmax: float = 2.0) -> str:
    from sphcli.validation.cases import template
    return (f'# written by `sph validate hydrostatic --sweep`: the hydrostatic-tank validation as a sweep\n'
            f'case = "{template("hydrostatic2d").as_posix()}"\n'
            f'metrics = ["hydrostatic_press_err", "hydrostatic_vmax"]\n'
            f'threads = {int(threads)}\n'
            f'out = "sweep_hydrostatic"\n\n'
            f'[set]\nTimeMax = {float(tmax)!r}\nTimeOut = 0.1\n\n'
            f'[grid]\ndp = [{", ".join(repr(float(d)) for d in dps)}]\n')


def waves_spec_text(dps, threads: int = 1, tmax: float = 9.5) -> str:
    """The piston flume's H and L check (``sph validate waves --check hl``): the template's regular wave (H 0.1 m,
    T 1.5 s, first order, one period of ramp), TimeMax 9.5 s, TimeOut 0.5 s, scored from its in-run gauges."""
    from sphcli.validation.cases import template
    return (f'# written by `sph validate waves --check hl --sweep`: the piston flume\'s H and L as a sweep\n'
            f'case = "{template("piston_flume").as_posix()}"\n'
            f'metrics = ["piston_H_err", "piston_L_err"]\n'
            f'threads = {int(threads)}\n'
            f'out = "sweep_waves"\n\n'
            f'[set]\nTimeMax = {float(tmax)!r}\nTimeOut = 0.5\n\n'
            f'[grid]\ndp = [{", ".join(repr(float(d)) for d in dps)}]\n')


def floating_spec_text(dps, threads: int = 1, tmax: float = 2.0) -> str:
    """The floating box (``sph validate floating``) at the template's relative weight (0.5): TimeMax 2 s, TimeOut
    0.05 s, scored by its equilibrium error."""
    from sphcli.validation.cases import template
    return (f'# written by `sph validate floating --sweep`: the floating box\'s equilibrium as a sweep\n'
            f'case = "{template("floating_box").as_posix()}"\n'
            f'metrics = ["floating_equilibrium_err"]\n'
            f'threads = {int(threads)}\n'
            f'out = "sweep_floating"\n\n'
            f'[set]\nTimeMax = {float(tmax)!r}\nTimeOut = 0.05\n\n'
            f'[grid]\ndp = [{", ".join(repr(float(d)) for d in dps)}]\n')


def floating_sweep(dps, outdir, *, threads=None, scheduler=None, workers=None, progress=True, log=print) -> dict:
    """The same for the floating box (reports in ``outdir/sweep_floating/``)."""
    return _run_spec(Path(outdir) / "sweep_floating.toml", floating_spec_text(dps, threads or 1), scheduler,
                     workers, progress, log)


def waves_sweep(dps, outdir, *, threads=None, scheduler=None, workers=None, progress=True, log=print) -> dict:
    """The same for the piston flume's H and L (reports in ``outdir/sweep_waves/``)."""
    return _run_spec(Path(outdir) / "sweep_waves.toml", waves_spec_text(dps, threads or 1), scheduler, workers,
                     progress, log)


def dambreak_sweep(dps, outdir, *, step="verlet", threads=None, scheduler=None, workers=None, progress=True,
                   log=print) -> dict:
    """Write the spec into ``outdir`` and run it; returns :func:`run_sweep`'s result (reports in
    ``outdir/sweep_dambreak/``)."""
    return _run_spec(Path(outdir) / "sweep_dambreak.toml", dambreak_spec_text(dps, step, threads or 1),
                     scheduler, workers, progress, log)


def hydrostatic_sweep(dps, outdir, *, threads=None, scheduler=None, workers=None, progress=True, log=print) -> dict:
    """The same for the hydrostatic tank (reports in ``outdir/sweep_hydrostatic/``)."""
    return _run_spec(Path(outdir) / "sweep_hydrostatic.toml", hydrostatic_spec_text(dps, threads or 1),
                     scheduler, workers, progress, log)


def _run_spec(path: Path, text: str, scheduler, workers, progress, log) -> dict:
    from sphcli.sweep.engine import run_sweep
    from sphcli.sweep.report import summary_lines
    from sphcli.sweep.spec import load_spec
    atomic_write_text(path, text)
    spec = load_spec(path)
    res = run_sweep(spec, scheduler=scheduler, workers=workers, progress=progress, log=log)
    for line in summary_lines(res, spec.metrics):
        log(line)
    return res
