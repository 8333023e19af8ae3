#!/usr/bin/env python3
"""Bed profile with H(x), crest/trough envelopes and the breaking region (PREFIX_WaveHeight.csv from
``sph analyse waveheight``): writes PREFIX_BedWaveHeight.png and .csv.

    python plot_summary.py PREFIX      (reads PREFIX_WaveHeight.csv, writes PREFIX_BedWaveHeight.{csv,png})
"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))
from sphcli.analysis.io import plt_figure, read_table, save_png, write_table  # noqa: E402

HERE = Path(__file__).resolve().parent
BREAKING = (52.82, 57.78)       # breaking / splash region, sec. 4.1


def main(prefix):
    wh = read_table(f"{prefix}_WaveHeight.csv", need=("x", "h_mean", "crest", "trough"))
    bed = read_table(HERE / "bed_xz.csv", need=("x", "z"))
    x = wh["x"]
    zb = np.interp(x, bed["x"], bed["z"])
    write_table(f"{prefix}_BedWaveHeight.csv", ["x [m]", "bed z [m]", "H_mean [m]", "crest [m]", "trough [m]",
                                                 "dry_fraction"],
                [x, zb, wh["h_mean"], wh["crest"], wh["trough"], wh.get("dry_fraction", np.zeros(len(x)))])
    plt, (fig, ax) = plt_figure(2, 1, figsize=(11, 6.5), sharex=True)
    for a in ax:
        a.axvspan(*BREAKING, color="orange", alpha=0.25, lw=0)
    ax[0].plot(x, wh["h_mean"], "k.-", label="H (zero up-crossing, mean)")
    dry = wh.get("dry_fraction", np.zeros(len(x))) > 0      # gauges in the swash: no H (sph analyse waveheight)
    if dry.any():
        ax[0].plot(x[dry], np.zeros(dry.sum()), "x", color="0.5", label="gauge dry at times: no H")
    ax[0].set_ylabel("H [m]")
    ax[0].legend(loc="upper left")
    ax[0].set_title("CIEM barred beach (reconstructed bed); shaded: breaking region x = 52.82-57.78 m (paper)")
    ax[1].fill_between(bed["x"], bed["z"], bed["z"].min() - 0.2, color="0.7", label="bed (reconstructed)")
    ax[1].plot(x, wh["crest"], "r-", label="crest envelope")
    ax[1].plot(x, wh["trough"], "b-", label="trough envelope")
    ax[1].axhline(0.0, color="k", lw=0.5, ls="--")
    ax[1].set_xlim(min(x.min(), 0), max(x.max(), 90))
    ax[1].set_xlabel("x [m]")
    ax[1].set_ylabel("z [m]")
    ax[1].legend(loc="lower left", fontsize=8)
    save_png(fig, f"{prefix}_BedWaveHeight.png")
    print(f"wrote {prefix}_BedWaveHeight.csv, {prefix}_BedWaveHeight.png")


if __name__ == "__main__":
    main(sys.argv[1])
