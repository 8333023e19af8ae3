#!/usr/bin/env python3
"""The CIEM figures of the paper's sec. 4.1-4.2 from a finished pipeline, against the numbers the paper gives:

    python figures.py PREFIX --t0 T0 [--period 6]     (PREFIX = OUT/ciem; writes PREFIX_Figures.csv and prints)

* offshore H: mean zero-up-crossing H over the flat part x = 5-30 m (paper/target: H = 0.55 m, within 10 %);
* the spatial oscillation of H over the flat part (x <= 32 m) from the ~20 % beach reflection (paper: amplitude
  ~0.12 m, wavelength ~15 m): least-squares fit H(x) = H0 + A cos(2 pi x / lambda + phi), lambda by a 1-D search
  over 10-20 m; the reflection coefficient estimate R = A / H0 (a partial standing wave H_i |1 + R e^{i(2kx+phi)}|
  ~ H_i (1 + R cos(2kx + phi)) for small R, so its oscillation has wavelength L/2);
* L: the first harmonic of eta (after T0) at the flat-part gauges, fitted by an incident and a reflected wave,
  wave number by a 1-D search (paper: "L = 30 m"; linear theory 29.08 m; the issue: 29-30 m);
* plunging point: x of the highest crest envelope and of the largest H, against the bar crest (55.90 m of the
  reconstructed bed) and the paper's breaking region 52.82-57.78 m;
* onshore mass transport (Fig. 10): the time-averaged volume flux above the wave trough (the trough envelope of
  ciem_WaveHeight.csv) through sections x = 40..64 m, 0.5 m wide, summed over the fluid particles of the part files
  after T0 (:func:`sphcli.analysis.depth.layer_fluxes`); the undertow below the trough is printed beside it (mass
  conservation in the closed flume: they should balance). Before breaking (x < 52.82 m) against linear theory
  g H^2 T / (8 L) (0.074 m^3/(m s) for H 0.55 m) and the paper's 0.095. This is the paper's quantity:
  PREFIX_MassTransport.csv and .png (above the trough, the undertow, their sum, linear theory with the local H).
  (ciem_MassTransportPoints.csv from ``sph analyse masstransport`` integrates the positive mean velocity at the
  in-run velocity points, which lie below the trough: once the wave train is established that is the undertow
  region, so it reads ~0 there.)

Each figure says whether this run is long enough for it (column ``settled``): the travel times come from linear
group velocity over the reconstructed bed (wavemaker -> gauges, shoreline -> back), and an average needs at least
two whole periods after the wave (or its reflection) has arrived and before T0 ends the warm-up.
"""
from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))
from solver.waves import theory  # noqa: E402
from sphcli.analysis.io import read_table  # noqa: E402
from sphcli.io.atomic import atomic_write_text  # noqa: E402
from sphcli.measure.csvio import read_measure_csv  # noqa: E402
from sphcli.analysis.waves import fit_wavenumber, harmonics, incident_reflected  # noqa: E402

DEPTH, H_TARGET, T_WAVE = 2.65, 0.55, 6.0
FLAT_END = 32.86            # end of the flat bed (reconstructed profile)
BAR_CREST = 55.90
BREAKING = (52.82, 57.78)
BED_CSV = Path(__file__).resolve().parent / "bed_xz.csv"     # the reconstructed bed profile (x, z)


PAPER_WARMUP = 60.0        # s: the paper averages after 60 s (sec. 4), when the mean flow is established


def bed_z(x):
    """z of the reconstructed bed at x [m] (the table read once per process)."""
    if not hasattr(bed_z, "table"):
        bed_z.table = read_table(BED_CSV, need=("x", "z"))
    return np.interp(x, bed_z.table["x"], bed_z.table["z"])


class TravelTimes:
    """Linear travel times of the wave energy (group velocity at the local depth of the reconstructed bed) from the
    wavemaker (x = 0) along the flume, and back from the shoreline (bed z = 0) after reflection."""

    def __init__(self, period):
        bed_z(0.0)
        self.x = np.arange(0.0, float(bed_z.table["x"].max()), 0.05)
        depth = -bed_z(self.x)
        wet = depth > 0.05
        self.shore = float(self.x[wet][-1])
        inv_cg = np.array([1.0 / theory.group_velocity(period, d) for d in depth[wet]])
        self._t = np.concatenate([[0.0], np.cumsum(0.5 * (inv_cg[1:] + inv_cg[:-1]) * np.diff(self.x[wet]))])
        self._xw = self.x[wet]

    def arrive(self, x):
        """Time for the first waves to reach x [s]."""
        return float(np.interp(min(x, self.shore), self._xw, self._t))

    def reflected(self, x):
        """Time for the wave reflected at the shoreline to come back to x [s]."""
        return 2.0 * self.arrive(self.shore) - self.arrive(x)


def settled(t0, t_end, period, need_t0, what):
    """'yes', or why not: the average must start after ``need_t0`` (the wave ``what`` has arrived) and span at least
    two whole periods."""
    why = []
    if t0 < need_t0 - 1e-9:
        why.append(f"T0 {t0:g} s is before {what} ({need_t0:.0f} s)")
    if t_end - t0 < 2 * period - 1e-9:
        why.append(f"{t_end - t0:.1f} s after T0 is under two periods")
    return "yes" if not why else "no: " + "; ".join(why)


def spatial_oscillation(x, H):
    """Best fit H0 + A cos(2 pi x / lam + phi) over lam in 10-20 m: (H0, A, lam)."""
    best = None
    for lam in np.linspace(10.0, 20.0, 401):
        w = 2 * math.pi / lam
        M = np.column_stack([np.ones_like(x), np.cos(w * x), np.sin(w * x)])
        c, *_ = np.linalg.lstsq(M, H, rcond=None)
        r = float(np.linalg.norm(M @ c - H))
        if best is None or r < best[0]:
            best = (r, float(c[0]), float(math.hypot(c[1], c[2])), float(lam))
    return best[1:]


def wave_length(t, etas, xs, T, t0):
    """Incident wave length and reflection from the first harmonics at xs over the whole periods after t0
    (:func:`sphcli.analysis.waves.fit_wavenumber` around linear theory)."""
    sel = t >= t0
    n = int(np.floor((t[sel][-1] - t[sel][0]) / T))
    sel &= t < t[sel][0] + n * T                       # whole periods only
    om = 2 * math.pi / T
    A = np.array([harmonics(t[sel], e[sel], om)[1] for e in etas])
    k = fit_wavenumber(xs, A, theory.wave_number(T, DEPTH))
    _, ai, ar = incident_reflected(xs, A, k)
    return 2 * math.pi / k, abs(ar / ai)


def particle_mass_transport(outdir, x_wh, trough, t0, T, xs=np.arange(40.0, 64.01, 1.0), dx=0.5):
    """Time-averaged layer fluxes above / below the trough from the part files in [t0, t0 + N T]."""
    import h5py

    from sphcli.analysis.depth import layer_fluxes
    from sphcli.io.partio import TYPE_FLUID, list_parts, read_particles
    parts = list_parts(outdir)
    z_split = np.interp(xs, x_wh, trough)
    times = []
    for _, p in parts:
        with h5py.File(p, "r") as f:
            times.append(float(f.attrs["time"]))
    times = np.array(times)
    if len(times) == 0 or times[-1] - t0 < T:
        return xs, np.zeros(len(xs)), np.zeros(len(xs)), 0
    n = int(np.floor((times[-1] - t0) / T + 1e-6))
    use = [k for k, t in enumerate(times) if t0 - 1e-6 <= t < t0 + n * T - 1e-6]
    qa, qb = np.zeros(len(xs)), np.zeros(len(xs))
    for k in use:
        d = read_particles(parts[k][1])
        fl = d.type == TYPE_FLUID
        vol = d.constants["massfluid"] / d.rhop[fl].astype(float)
        a_, b_ = layer_fluxes(d.pos[fl], d.vel[fl].astype(float), vol, xs, dx, z_split)
        qa += a_
        qb += b_
    return xs, qa / len(use), qb / len(use), len(use)


def plot_mass_transport(P, xs, qa, qb, nparts, x_wh, H, period):
    """PREFIX_MassTransport.csv / .png: the paper's Fig. 10 quantity, the time-mean flux above the trough, with the
    undertow below it, their sum (0 in a closed flume at steady state) and linear theory g H^2 T / (8 L) with the
    local depth and the run's H."""
    from sphcli.analysis.io import plt_figure, save_png, write_table
    depth = -bed_z(xs)
    Hx = np.interp(xs, x_wh, H)
    lin = np.array([hh * hh * theory.G * period / (8 * theory.wave_length(period, d))
                    if np.isfinite(hh) and d > 0 else np.nan for hh, d in zip(Hx, depth)])
    write_table(f"{P}_MassTransport.csv", ["x [m]", "MT above trough [m3/(s m)]", "undertow [m3/(s m)]",
                                           "net [m3/(s m)]", "MT_linear [m3/(s m)]"], [xs, qa, qb, qa + qb, lin])
    plt, (fig, ax) = plt_figure(figsize=(9, 4))
    ax.axvspan(*BREAKING, color="orange", alpha=0.25, lw=0, label="breaking region (paper)")
    if nparts:
        ax.plot(xs, qa, "k-o", ms=3, label="SPH, above the trough (the paper's MT)")
        ax.plot(xs, qb, "b-", lw=1, label="SPH, undertow below the trough")
        ax.plot(xs, qa + qb, "g:", lw=1, label="sum (0 at steady state)")
    else:
        ax.text(0.5, 0.5, "no whole period after T0: no time mean", transform=ax.transAxes, ha="center")
    ax.plot(xs, lin, "r--", label="linear g H^2 T / (8 L), local H and depth")
    ax.plot([48.0], [0.095], "ms", label="paper: 0.095 before breaking")
    ax.plot([62.0], [0.12], "m^", label="paper: ~0.12 in the surf zone")
    ax.axhline(0.0, color="k", lw=0.5)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("MT [m^3/(s m)]")
    ax.set_title(f"time-mean volume flux through sections ({nparts} part files)")
    ax.legend(fontsize=7, loc="lower left")
    save_png(fig, f"{P}_MassTransport.png")


def shoreward_volume_rate(el, xs, t0, T):
    """Growth rate of the water volume per unit width shoreward of each section x in xs [m^2/s], from the SWL gauges:
    the depth max(z_surface - z_bed, 0) averaged over the first and the last whole period after t0, integrated from
    x to the last gauge, differenced over the time between those periods. In a closed flume the net flux through a
    section (above plus below the trough) must equal it: the mass balance that tells a run losing water from a mean
    flow still filling the beach (set-up)."""
    x, t = el.positions["x"], el.time
    depth = np.maximum(el.data - bed_z(x)[None, :], 0.0)
    n = int(np.floor((t[-1] - t0) / T + 1e-6))
    if n < 2:
        return np.full(len(xs), np.nan)
    first = (t >= t0) & (t < t0 + T)
    last = (t >= t0 + (n - 1) * T) & (t < t0 + n * T)
    grow = depth[last].mean(axis=0) - depth[first].mean(axis=0)
    order = np.argsort(x)
    x, grow = x[order], grow[order]
    out = []
    for xs_ in xs:
        sel = x >= xs_
        out.append(np.trapezoid(grow[sel], x[sel]) / ((n - 1) * T) if sel.sum() > 1 else np.nan)
    return np.array(out)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("prefix")
    ap.add_argument("--t0", type=float, required=True)
    ap.add_argument("--period", type=float, default=T_WAVE)
    a = ap.parse_args(argv)
    P = a.prefix
    wh = read_table(f"{P}_WaveHeight.csv", need=("x", "h_mean", "crest", "n_waves"))
    x, H, crest = wh["x"], wh["h_mean"], wh["crest"]
    f = theory.wave_facts(H_TARGET, T_WAVE, DEPTH)
    rows = []
    el = read_measure_csv(f"{P}_Elevation.csv")
    t_end = float(el.time[-1])
    tt = TravelTimes(a.period)

    def put(name, value, target, note="", ok="yes"):
        rows.append((name, value, target, note, ok))
        print(f"{name:<44} {value:>10.4g}   {target:<22} {note}" + ("" if ok == "yes" else f"   [not settled: {ok[4:]}]"))

    ok = np.isfinite(H)                  # gauges the wave has not reached yet (short runs) have no H
    flat = (x >= 5) & (x <= 30) & ok
    Hoff = float(np.mean(H[flat])) if flat.any() else math.nan
    put("offshore H, mean x 5-30 m [m]", Hoff, "0.55 (+-10 %)",
        f"{100 * (Hoff / H_TARGET - 1):+.1f} %, {int(np.min(wh['n_waves'][flat])) if flat.any() else 0}+ waves "
        f"per gauge", settled(a.t0, t_end, a.period, tt.arrive(30.0), "the first waves reach x = 30 m"))
    refl = settled(a.t0, t_end, a.period, tt.reflected(5.0), "the beach's reflection is back at x = 5 m")
    fl = (x >= 5) & (x <= FLAT_END) & ok
    H0, A, lam = spatial_oscillation(x[fl], H[fl]) if fl.sum() >= 4 else (math.nan,) * 3
    put("H oscillation amplitude, x <= 32.9 m [m]", A, "~0.12 (paper)", ok=refl)
    put("H oscillation wavelength [m]", lam, "~15 (paper); L/2 = %.2f" % (f.L / 2), ok=refl)
    put("reflection estimate A / H0", A / H0, "~0.20 (paper)", ok=refl)
    xs_all = el.positions["x"]
    use = [k for k, xx in enumerate(xs_all) if 5 <= xx <= FLAT_END and abs(xx - round(xx)) < 1e-6]
    L, R = wave_length(el.time, [el.data[:, k] for k in use], xs_all[use], a.period, a.t0)
    put("L, flat part (incident wave) [m]", L, "29-30; linear 29.08",
        ok=settled(a.t0, t_end, a.period, tt.arrive(FLAT_END), "the first waves reach x = 32.9 m"))
    put("reflection |a_r/a_i| from the same fit", R, "~0.20 (paper)", ok=refl)
    breaking = settled(a.t0, t_end, a.period, tt.arrive(BREAKING[1] + 3), "the first waves reach x = 60.8 m")
    seaward = x <= BREAKING[1] + 3
    i_crest = int(np.argmax(np.where(seaward & (x > 40) & np.isfinite(crest), crest, -np.inf)))
    i_H = int(np.argmax(np.where(seaward & (x > 40) & ok, H, -np.inf)))
    put("x of the highest crest envelope [m]", float(x[i_crest]), "52.82-57.78 (bar crest 55.9)", ok=breaking)
    put("x of the largest H shoreward of 40 m [m]", float(x[i_H]), "52.82-57.78", ok=breaking)
    mean_flow = settled(a.t0, t_end, a.period, max(tt.reflected(40.0), PAPER_WARMUP),
                        "the mean flow is established (the reflection back at x = 40 m, and the paper's 60 s)")
    xs_mt, qa, qb, nparts = particle_mass_transport(Path(P).parent, x, wh["trough"], a.t0, a.period)
    plot_mass_transport(P, xs_mt, qa, qb, nparts, x, H, a.period)
    if nparts:
        before = (xs_mt >= 40) & (xs_mt < BREAKING[0])
        surf = (xs_mt >= 60) & (xs_mt <= 64)
        put("mass transport above trough, x 40-52.5 m [m3/(m s)]", float(np.mean(qa[before])),
            "0.074 (lin.) - 0.095", f"undertow below the trough {np.mean(qb[before]):.4f}; {nparts} parts",
            ok=mean_flow)
        put("mass transport above trough, x 60-64 m [m3/(m s)]", float(np.mean(qa[surf])), "~0.12 (paper)",
            f"undertow {np.mean(qb[surf]):.4f}", ok=mean_flow)
        grow = shoreward_volume_rate(el, xs_mt, a.t0, a.period)
        put("net flux (above + below trough), x 40-52.5 m [m3/(m s)]", float(np.mean((qa + qb)[before])),
            "0 at steady state", f"mass balance: the volume shoreward grows at {np.nanmean(grow[before]):.4f}",
            ok=mean_flow)
    put("linear mass transport at H 0.55 m, h 2.65 m", H_TARGET ** 2 * theory.G / (8 * f.c), "0.074")
    atomic_write_text(f"{P}_Figures.csv", "quantity;value;paper / target;note;settled\n"
                      + "".join(f"{r[0]};{r[1]:.6g};{r[2]};{r[3]};{r[4]}\n" for r in rows))
    loose = [r[0] for r in rows if r[4] != "yes"]
    print(f"wrote {P}_Figures.csv")
    print(f"run length {t_end:g} s, T0 {a.t0:g} s (first waves at the shoreline x = {tt.shore:.1f} m after "
          f"{tt.arrive(tt.shore):.0f} s, back at x = 5 m after {tt.reflected(5.0):.0f} s): "
          + (f"{len(loose)} of {len(rows)} figures not settled at this length: " + "; ".join(loose) if loose
             else "every figure settled"))


if __name__ == "__main__":
    main()
