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
* onshore mass transport before breaking: the depth-integrated mean flux of ciem_MassTransport.csv at the
  velocity lines seaward of the breaking region, against linear theory E / (rho c) (0.074 m^3/(m s) for H 0.55 m)
  and the paper's 0.095.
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
from sphcli.fileutil import atomic_write_text  # noqa: E402
from sphcli.measure.csvio import read_measure_csv  # noqa: E402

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
    """Incident wave length from the first harmonics at xs (incident + reflected fit, 1-D search on k)."""
    sel = t >= t0
    n = int(np.floor((t[sel][-1] - t[sel][0]) / T))
    sel &= t < t[sel][0] + n * T                       # whole periods only
    om = 2 * math.pi / T
    A = np.array([np.linalg.lstsq(np.column_stack([np.ones(sel.sum()), np.cos(om * t[sel]), -np.sin(om * t[sel])]),
                                  e[sel], rcond=None)[0][1:] @ [1, 1j] for e in etas])
    k_lin = theory.wave_number(T, DEPTH)
    best = None
    for k in np.linspace(0.85 * k_lin, 1.15 * k_lin, 1201):
        M = np.column_stack([np.exp(-1j * k * xs), np.exp(1j * k * xs)])
        c, *_ = np.linalg.lstsq(M, A, rcond=None)
        r = float(np.linalg.norm(M @ c - A))
        if best is None or r < best[0]:
            best = (r, k, abs(c[1] / c[0]))
    return 2 * math.pi / best[1], best[2]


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
    mt = read_table(f"{P}_MassTransport.csv", need=("x", "mt", "mt_linear"))
    before = mt["x"] < BREAKING[0]
    if before.any():
        put("mass transport before breaking [m3/(m s)]", float(np.mean(mt["mt"][before])), "0.074 (lin.) - 0.095",
            f"x {mt['x'][before].min():g}-{mt['x'][before].max():g} m; linear theory at the local H "
            f"{np.mean(mt['mt_linear'][before]):.4f}")
    put("linear mass transport at H 0.55 m, h 2.65 m", H_TARGET ** 2 * theory.G / (8 * f.c), "0.074")
    atomic_write_text(f"{P}_Figures.csv", "quantity;value;paper / target;note\n"
                      + "".join(f"{r[0]};{r[1]:.6g};{r[2]};{r[3]}\n" for r in rows))
    print(f"wrote {P}_Figures.csv")


if __name__ == "__main__":
    main()
