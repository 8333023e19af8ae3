"""``sph validate dambreak --sweep``: the validation's dp list as a sweep spec, run through :func:`run_sweep`, so the
validation reports error against run time from the same code as ``sph sweep`` (and can use a cluster).

The spec (``OUT/sweep_dambreak.toml``, kept, so ``sph sweep OUT/sweep_dambreak.toml`` repeats the study) holds
what :func:`sphcli.validation.dambreak.run_case` sets: the dp, TimeMax (T = 2.5 in the experiments' time, plus
0.01 s), TimeOut 0.01 s, the step algorithm, and no in-run gauges (``drop = ["execution/special"]``).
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


def dambreak_sweep(dps, outdir, *, step="verlet", threads=None, scheduler=None, workers=None, progress=True,
                   log=print) -> dict:
    """Write the spec into ``outdir`` and run it; returns :func:`run_sweep`'s result (reports in
    ``outdir/sweep_dambreak/``)."""
    from sphcli.sweep.engine import run_sweep
    from sphcli.sweep.report import summary_lines
    from sphcli.sweep.spec import load_spec
    path = Path(outdir) / "sweep_dambreak.toml"
    atomic_write_text(path, dambreak_spec_text(dps, step, threads or 1))
    spec = load_spec(path)
    res = run_sweep(spec, scheduler=scheduler, workers=workers, progress=progress, log=log)
    for line in summary_lines(res, spec.metrics):
        log(line)
    return res
