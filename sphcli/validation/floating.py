"""The floating box (``cases/floating_box``): a 2D box released at the still-water line settles where its weight is
the buoyancy (Archimedes), for several relative weights and dp.

The body is N particles of volume dp^2 each, so its particle box is (W + dp) x (H + dp) (H the height of its
particle rows, from the first part) and its draft at equilibrium is d = relativeweight (H + dp); its centre then
sits at z_s - d + (H + dp)/2. The still-water level z_s follows from the volumes, not from the free surface at one
instant (the body's heave excites the tank's symmetric sloshing mode, of about the same period, which moves the
free surface far from the body by several mm): the fluid's particle area N_f dp^2, less its hydrostatic compression
(a fraction g h / (2 c0^2), 0.13 % at dp 0.02), plus the displaced area relativeweight N dp^2, spread over the
fluid's width, above the fluid's bottom (the lowest fluid row - dp/2, the width the columns span + dp, both at the
start). The SPH centre is the mean over the last heave period (t >= TimeMax - 0.95 s). Error: |z_sph -
z_archimedes| / (H + dp), reported with the wall time of each run. DBC's fluid-boundary gap under the body lifts
it by a fraction of dp; mDBC (Boundary 2, SlipMode 1) puts the interface dp/2 beyond the boundary particles and
comes closer.
"""
from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from sphcli.io.partio import TYPE_FLOATING, TYPE_FLUID, list_parts, read_particles
from sphcli.run.runner import Run
from sphcli.validation.cases import prepare

X_BODY = 0.6            # its centre line [m]
PERIOD = 0.95           # its heave period (measured at dp 0.02) [s]


def still_water_level(part_path, dp: float) -> float:
    """The free surface far from the body at one part: the top fluid particle + dp/2, averaged over the columns
    more than 0.3 m from the body (for comparison: it moves with the sloshing)."""
    p = read_particles(part_path)
    fluid = p.type == TYPE_FLUID
    x, z = p.pos[fluid, 0], p.pos[fluid, 2]
    far = np.abs(x - X_BODY) > 0.3
    cols = np.round(x[far] / dp).astype(int)
    return float(np.mean([z[far][cols == c].max() for c in np.unique(cols)]) + 0.5 * dp)


def equilibrium(run_dir) -> dict:
    """The equilibrium check of a finished floating-box run: z_sph (the centre's mean over the last heave period),
    z_archimedes, err_over_height and offset_over_dp (module docstring); the relative weight is the body's mass
    over rhop0 N dp^2."""
    from sphcli.casedef import load_resolved_case
    out = Path(run_dir)
    case = load_resolved_case(out)
    (body,) = case.floatings
    dp, rhop0 = float(case.constants["dp"]), float(case.constants["rhop0"])
    dim = 2 if case.constants["data2d"] else 3
    relw = round(body.massbody / (rhop0 * body.count * dp ** dim), 9)
    rows = np.array([[float(v) for v in r.split(";")]
                     for r in (out / "data" / "FloatingMotion.csv").read_text().splitlines()[1:]])
    t, zc = rows[:, 1], rows[:, 5]
    z_sph = float(zc[t >= t[-1] - PERIOD].mean())
    parts = list_parts(out)
    first = read_particles(parts[0][1])
    zb = first.pos[first.type == TYPE_FLOATING, 2]
    height = float(zb.max() - zb.min()) + dp        # the particle box: (rows - 1) dp + dp (H + dp when H/dp is whole)
    fluid = first.pos[first.type == TYPE_FLUID]
    width = float(fluid[:, 0].max() - fluid[:, 0].min()) + dp
    bottom = float(fluid[:, 2].min()) - 0.5 * dp
    g = float(abs(case.constants["gravity"][2]))
    c0 = float(case.constants["cs0"])
    area = len(fluid) * dp * dp
    depth = area / width
    area *= 1.0 - g * depth / (2.0 * c0 * c0)       # the mean hydrostatic compression of the column
    level = bottom + (area + relw * body.count * dp * dp) / width
    z_exact = level - relw * height + 0.5 * height
    return {"relativeweight": relw, "z_sph": z_sph, "z_archimedes": z_exact, "level": level,
            "level_surface": still_water_level(parts[-1][1], dp),
            "err_over_height": abs(z_sph - z_exact) / height, "offset_over_dp": (z_sph - z_exact) / dp,
            "series": (t, zc)}


def run_case(dp: float, relw: float, workdir: Path, threads=None, tmax=2.0, boundary: int = 1, progress=False,
             log=lambda *a: None) -> dict:
    """One run: ``boundary`` 1 (DBC) or 2 (mDBC, SlipMode 1)."""
    def weight(root):
        root.find("casedef/floatings/floating").set("relativeweight", f"{relw:g}")
    name = "dbc" if boundary == 1 else "mdbc"
    out = prepare("floating_box", workdir, f"floating_{name}_dp{dp:g}_rw{relw:g}", dp=dp,
                  parameters={"TimeMax": tmax, "TimeOut": 0.05, "Boundary": boundary}, xml_edit=weight)
    run = Run(out, threads=threads, progress=progress, log=log)
    t0 = time.perf_counter()
    summary = run.run()
    wall = time.perf_counter() - t0
    return {"case": "floating_box", "boundary": name, "dp": dp, "particles": run.sim.ntotal, "steps": summary["steps"],
            "wall_s": wall, "Mpsteps_per_s": summary["particle_steps_per_s"] / 1e6,
            "excluded": run.sim.ntotal - run.sim.n, "outdir": str(out), **equilibrium(out)}


def plot(rows, png: Path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4))
    for r in rows:
        t, zc = r["series"]
        a1.plot(t, zc - r["z_archimedes"], label=f"{r['boundary']} dp {r['dp']:g}, rw {r['relativeweight']:g}")
    a1.axhline(0.0, color="k", lw=0.8)
    a1.set_xlabel("t [s]")
    a1.set_ylabel("centre - Archimedes' equilibrium [m]")
    a1.legend(fontsize=7)
    for key in sorted({(r["boundary"], r["relativeweight"]) for r in rows}):
        sel = [r for r in rows if (r["boundary"], r["relativeweight"]) == key]
        a2.loglog([r["wall_s"] for r in sel], [r["err_over_height"] for r in sel], "o-",
                  label=f"{key[0]}, rw {key[1]:g}")
        for r in sel:
            a2.annotate(f"dp {r['dp']:g}", (r["wall_s"], r["err_over_height"]), fontsize=7)
    a2.set_xlabel("wall time [s]")
    a2.set_ylabel("|z - z_Archimedes| / (H + dp)")
    a2.legend(fontsize=8)
    a2.set_title("floating box: equilibrium error against run time")
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)
