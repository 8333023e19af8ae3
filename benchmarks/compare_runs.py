"""Compare two `sph run` folders part by part: is a refactor (or a speed change) behaviour-preserving?

    python benchmarks/compare_runs.py RUN_A RUN_B [--pos-tol 1e-9] [--ulps 1]

For every Part_NNNN.h5 present in both folders, particles are matched by id and compared: positions (float64)
within ``--pos-tol`` metres, velocity and density (float32) within ``--ulps`` units in the last place; the particle
sets must be equal (same excluded particles), and so must the PartOut_NNNN.csv files and the in-run gauge / AWAS
CSVs (numbers within 1e-9 relative). Prints one row per part and exits 1 when anything differs beyond tolerance.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import h5py
import numpy as np


def _read(path: Path):
    with h5py.File(path, "r") as f:
        idp = f["idp"][()].astype(np.int64)
        order = np.argsort(idp)
        return idp[order], f["pos"][()][order], f["vel"][()][order], f["rhop"][()][order]


def _ulps(a: np.ndarray, b: np.ndarray) -> int:
    """Largest distance in float32 units in the last place between a and b (0 when bit-identical)."""
    if a.size == 0:
        return 0
    ia = np.asarray(a, np.float32).view(np.int32).astype(np.int64)
    ib = np.asarray(b, np.float32).view(np.int32).astype(np.int64)
    # map the sign-magnitude float order onto a monotonic integer line
    ia = np.where(ia < 0, -(ia & 0x7FFFFFFF), ia)
    ib = np.where(ib < 0, -(ib & 0x7FFFFFFF), ib)
    return int(np.abs(ia - ib).max())


def _csv_numbers(path: Path):
    rows = [ln.split(";") for ln in path.read_text().splitlines()[1:] if ln.strip()]
    out = []
    for r in rows:
        vals = []
        for v in r:
            try:
                vals.append(float(v))
            except ValueError:
                vals.append(v)
        out.append(vals)
    return out


def _same_csv(a: Path, b: Path, rtol=1e-9) -> str:
    ra, rb = _csv_numbers(a), _csv_numbers(b)
    if len(ra) != len(rb):
        return f"{len(ra)} vs {len(rb)} rows"
    worst = 0.0
    for x, y in zip(ra, rb):
        if len(x) != len(y):
            return "different columns"
        for u, v in zip(x, y):
            if isinstance(u, float) and isinstance(v, float):
                if np.isnan(u) and np.isnan(v):
                    continue
                worst = max(worst, abs(u - v) / max(1e-30, abs(u), abs(v)) if u != v else 0.0)
            elif u != v:
                return f"{u!r} vs {v!r}"
    return "" if worst <= rtol else f"relative difference {worst:.3g}"


def compare(a: Path, b: Path, pos_tol: float, ulps: int) -> bool:
    ok = True
    parts_a = {p.name for p in (a / "data").glob("Part_[0-9][0-9][0-9][0-9].h5")}
    parts_b = {p.name for p in (b / "data").glob("Part_[0-9][0-9][0-9][0-9].h5")}
    common = sorted(parts_a & parts_b)
    if parts_a != parts_b:
        print(f"  part sets differ: only in A {sorted(parts_a - parts_b)}, only in B {sorted(parts_b - parts_a)}")
        ok = False
    print(f"  {'part':<16}{'np':>8}{'max |dpos| [m]':>16}{'vel ulps':>10}{'rhop ulps':>10}")
    for name in common:
        ia, pa, va, ra = _read(a / "data" / name)
        ib, pb, vb, rb = _read(b / "data" / name)
        if not np.array_equal(ia, ib):
            print(f"  {name:<16} particle sets differ ({len(ia)} vs {len(ib)})")
            ok = False
            continue
        dpos = float(np.abs(pa - pb).max()) if len(pa) else 0.0
        uv, ur = _ulps(va, vb), _ulps(ra, rb)
        bad = dpos > pos_tol or uv > ulps or ur > ulps
        ok &= not bad
        print(f"  {name:<16}{len(ia):>8}{dpos:>16.3g}{uv:>10}{ur:>10}{'  <-- differs' if bad else ''}")
    others = sorted({p.relative_to(a).as_posix() for p in list(a.glob("data/PartOut_*.csv")) + list(a.glob("*.csv"))})
    for rel in others:
        if not (b / rel).exists():
            print(f"  {rel}: missing in B")
            ok = False
            continue
        why = _same_csv(a / rel, b / rel)
        if why:
            print(f"  {rel}: {why}")
            ok = False
    print(f"  {len(others)} CSV files compared")
    return ok


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run_a", type=Path)
    ap.add_argument("run_b", type=Path)
    ap.add_argument("--pos-tol", type=float, default=1e-9)
    ap.add_argument("--ulps", type=int, default=1)
    args = ap.parse_args(argv)
    print(f"{args.run_a} vs {args.run_b}")
    ok = compare(args.run_a, args.run_b, args.pos_tol, args.ulps)
    print("same" if ok else "DIFFERENT")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
