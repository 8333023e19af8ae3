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
  g H^2 T / (8 L) (0.074 m^3/(m s) for H 0.55 m) and the paper's 0.095. (ciem_MassTransport.csv integrates the
  positive mean velocity at the in-run velocity points, which lie below the trough: once the wave train is
  established that is the undertow region, so it reads ~0 there.)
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

    def put(name, value, target, note=""):
        rows.append((name, value, target, note))
        print(f"{name:<44} {value:>10.4g}   {target:<22} {note}")

    ok = np.isfinite(H)                  # gauges the wave has not reached yet (short runs) have no H
    flat = (x >= 5) & (x <= 30) & ok
    Hoff = float(np.mean(H[flat])) if flat.any() else math.nan
    put("offshore H, mean x 5-30 m [m]", Hoff, "0.55 (+-10 %)",
        f"{100 * (Hoff / H_TARGET - 1):+.1f} %, {int(np.min(wh['n_waves'][flat])) if flat.any() else 0}+ waves "
        f"per gauge")
    fl = (x >= 5) & (x <= FLAT_END) & ok
    H0, A, lam = spatial_oscillation(x[fl], H[fl]) if fl.sum() >= 4 else (math.nan,) * 3
    put("H oscillation amplitude, x <= 32.9 m [m]", A, "~0.12 (paper)")
    put("H oscillation wavelength [m]", lam, "~15 (paper); L/2 = %.2f" % (f.L / 2))
    put("reflection estimate A / H0", A / H0, "~0.20 (paper)")
    el = read_measure_csv(f"{P}_Elevation.csv")
    xs_all = el.positions["x"]
    use = [k for k, xx in enumerate(xs_all) if 5 <= xx <= FLAT_END and abs(xx - round(xx)) < 1e-6]
    L, R = wave_length(el.time, [el.data[:, k] for k in use], xs_all[use], a.period, a.t0)
    put("L, flat part (incident wave) [m]", L, "29-30; linear 29.08")
    put("reflection |a_r/a_i| from the same fit", R, "~0.20 (paper)")
    seaward = x <= BREAKING[1] + 3
    i_crest = int(np.argmax(np.where(seaward & (x > 40) & np.isfinite(crest), crest, -np.inf)))
    i_H = int(np.argmax(np.where(seaward & (x > 40) & ok, H, -np.inf)))
    put("x of the highest crest envelope [m]", float(x[i_crest]), "52.82-57.78 (bar crest 55.9)")
    put("x of the largest H shoreward of 40 m [m]", float(x[i_H]), "52.82-57.78")
    xs_mt, qa, qb, nparts = particle_mass_transport(Path(P).parent, x, wh["trough"], a.t0, a.period)
    if nparts:
        before = (xs_mt >= 40) & (xs_mt < BREAKING[0])
        surf = (xs_mt >= 60) & (xs_mt <= 64)
        put("mass transport above trough, x 40-52.5 m [m3/(m s)]", float(np.mean(qa[before])),
            "0.074 (lin.) - 0.095", f"undertow below the trough {np.mean(qb[before]):.4f}; {nparts} parts")
        put("mass transport above trough, x 60-64 m [m3/(m s)]", float(np.mean(qa[surf])), "~0.12 (paper)",
            f"undertow {np.mean(qb[surf]):.4f}")
        atomic_write_text(f"{P}_MassTransportParticles.csv", "x [m];MT above trough [m3/(s m)];undertow [m3/(s m)]\n"
                          + "".join(f"{xx:g};{q1:.6g};{q2:.6g}\n" for xx, q1, q2 in zip(xs_mt, qa, qb)))
    put("linear mass transport at H 0.55 m, h 2.65 m", H_TARGET ** 2 * theory.G / (8 * f.c), "0.074")
    atomic_write_text(f"{P}_Figures.csv", "quantity;value;paper / target;note\n"
                      + "".join(f"{r[0]};{r[1]:.6g};{r[2]};{r[3]}\n" for r in rows))
    print(f"wrote {P}_Figures.csv")


if __name__ == "__main__":
    main()
