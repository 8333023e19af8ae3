"""2D dam break: surge-front position against Martin & Moyce (1952) and Koshizuka & Oka (1996).

The case is ``cases/dambreak2d`` (DualSPHysics's own 2D dam break: a 1 m wide, 2 m high column, L = 1 m) at
the dp asked for. The front is the leading fluid particle on the floor: the largest x among fluid particles
less than 0.1 L above the floor, taken from every part file (TimeOut 0.01 s). In the experiments' variables
T = t sqrt(2g/L), Z = x_front/L, the error is the mean relative error |Z_sph(T) - Z_exp| / Z_exp over the data
points with 0.4 <= T <= 2.5, Z_sph interpolated linearly between parts.

Weakly-compressible SPH runs ahead of these experiments (their gate release slows the early front; published
SPH fronts are typically 5-15% ahead). The error is reported as it is: no time shift, no fit.
"""
from __future__ import annotations

import math
import time
from importlib import resources
from pathlib import Path

import numpy as np

from sphcli.io.partio import TYPE_FLUID, list_parts, read_particles
from sphcli.run.runner import Run
from sphcli.validation.cases import prepare

G = 9.81
L = 1.0          # column width [m]
T_MIN, T_MAX = 0.4, 2.5


def load_reference() -> dict[str, np.ndarray]:
    """{'Martin & Moyce 1952': (T, Z), 'Koshizuka & Oka 1996': (T, Z)}, T ascending."""
    base = resources.files("sphcli") / "data" / "dam_break"

    def read(name):
        return np.loadtxt(str(base / name), delimiter=",", comments="#", skiprows=3)

    mm = np.vstack([read("martin_moyce1952_n2_a1.125in.csv"), read("martin_moyce1952_n2_a2.25in.csv")])
    mm = mm[np.argsort(mm[:, 0])]
    ko = read("koshizuka_oka1996_front.csv")
    return {"Martin & Moyce 1952": mm, "Koshizuka & Oka 1996": ko}


def front_series(outdir) -> np.ndarray:
    """(t, x_front) for every part of a dam-break run."""
    rows = []
    for _, path in list_parts(outdir):
        p = read_particles(path)
        fluid = p.type == TYPE_FLUID
        z0 = 0.0  # floor (boundary particle centres)
        low = fluid & (p.pos[:, 2] < z0 + 0.1 * L)
        rows.append((p.time, float(p.pos[low, 0].max()) if low.any() else math.nan))
    return np.array(rows)


def front_error(series: np.ndarray, reference: np.ndarray) -> float:
    """Mean relative error of Z = x/L against a reference (T, Z) on 0.4 <= T <= 2.5."""
    T = series[:, 0] * math.sqrt(2 * G / L)
    Z = series[:, 1] / L
    sel = (reference[:, 0] >= T_MIN) & (reference[:, 0] <= T_MAX) & (reference[:, 0] <= T.max())
    ref = reference[sel]
    zs = np.interp(ref[:, 0], T, Z)
    return float(np.mean(np.abs(zs - ref[:, 1]) / ref[:, 1]))


def run_case(dp: float, workdir: Path, threads=None, step: str = "verlet", tmax: float | None = None,
             progress=False, log=lambda *a: None) -> dict:
    """gencase + run + errors for one dp; returns a table row."""
    tmax = tmax if tmax is not None else T_MAX / math.sqrt(2 * G / L) + 0.01

    def no_gauges(root):
        special = root.find("execution/special")
        if special is not None:
            special.getparent().remove(special)

    tag = f"dambreak_dp{dp:g}_{step}"
    out = prepare("dambreak2d", workdir, tag, dp=dp,
                  parameters={"TimeMax": tmax, "TimeOut": 0.01, "StepAlgorithm": 1 if step == "verlet" else 2},
                  xml_edit=no_gauges)
    run = Run(out, threads=threads, progress=progress, log=log)
    t0 = time.perf_counter()
    summary = run.run()
    wall = time.perf_counter() - t0
    series = front_series(out)
    refs = load_reference()
    np_ = run.sim.ntotal
    return {"case": "dambreak2d", "dp": dp, "step": step, "particles": np_, "steps": summary["steps"],
            "wall_s": wall, "Mpsteps_per_s": summary["particle_steps_per_s"] / 1e6,
            "err_martin_moyce": front_error(series, refs["Martin & Moyce 1952"]),
            "err_koshizuka_oka": front_error(series, refs["Koshizuka & Oka 1996"]),
            "excluded": np_ - run.sim.n, "outdir": str(out), "series": series}


def plot(rows: list[dict], png: Path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    refs = load_reference()
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.2))
    for name, ref in refs.items():
        a1.plot(ref[:, 0], ref[:, 1], "o" if "Martin" in name else "s", mfc="none", label=name)
    for r in rows:
        s = r["series"]
        a1.plot(s[:, 0] * math.sqrt(2 * G / L), s[:, 1] / L, "-", label=f"sphcli dp {r['dp']:g}")
    a1.set_xlim(0, 3.0)
    a1.set_ylim(0.8, 4.2)
    a1.axvspan(T_MIN, T_MAX, color="0.93", zorder=0)
    a1.set_xlabel("T = t sqrt(2g/L)")
    a1.set_ylabel("Z = x_front / L")
    a1.legend(fontsize=8)
    a1.set_title("2D dam-break surge front")
    walls = [r["wall_s"] for r in rows]
    a2.semilogx(walls, [100 * r["err_martin_moyce"] for r in rows], "o-", label="vs Martin & Moyce")
    a2.semilogx(walls, [100 * r["err_koshizuka_oka"] for r in rows], "s-", label="vs Koshizuka & Oka")
    for r in rows:
        a2.annotate(f"dp {r['dp']:g}", (r["wall_s"], 100 * r["err_koshizuka_oka"]), fontsize=8)
    a2.set_xlabel("wall time [s]")
    a2.set_ylabel("mean relative front error, 0.4 <= T <= 2.5 [%]")
    a2.legend(fontsize=8)
    a2.set_title("error against run time")
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)
