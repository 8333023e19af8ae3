"""mDBC throughput: the 3D dam break with an obstacle (cases/dambreak3d) and mDBC vs DBC on the same 2D dam break
(cases/dambreak2d with 3 wall layers). Prints particle-steps/s, pair interactions/s and state bytes per particle,
the median of 3 timed runs of a fixed number of steps after a warm-up (compilation excluded). No asserts.

Interactions per step: the pairs within 2h the loops visit at the initial state -- fluid-fluid and fluid-boundary
(fluid_forces), plus fluid-ghost pairs (mDBC) or boundary-fluid pairs (DBC's boundary continuity), counted once per
interaction; symplectic steps interact twice.

    python benchmarks/bench_mdbc_3d.py [--dp3d 0.04] [--dp2d 0.02] [--steps 100] [--threads N]
"""
from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from lxml import etree

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from sphcli.run.runner import Run  # noqa: E402
from sphcli.validation.cases import prepare  # noqa: E402


def pairs_per_interaction(sim) -> int:
    from scipy.spatial import cKDTree
    n, nb = sim.n, sim.nbound
    r = 2.0 * sim.cfg.h
    pos = sim.pos[:n].copy()
    if sim.ch.dim == 2:
        pos[:, 1] = 0.0
    tf = cKDTree(pos[nb:])
    ff = tf.count_neighbors(tf, r) - (n - nb)              # ordered fluid-fluid pairs, self excluded
    fb = tf.count_neighbors(cKDTree(pos[:nb]), r)          # fluid-boundary pairs
    if sim.feature("mdbc") is not None:
        ghost = pos[:nb] + 2.0 * sim.bound_bdist[:, None] * sim.bound_normal
        if sim.ch.dim == 2:
            ghost[:, 1] = 0.0
        extra = tf.count_neighbors(cKDTree(ghost), r)      # fluid neighbours of the ghost nodes
    else:
        extra = fb                                         # DBC boundary continuity: boundary-fluid pairs
    return int(ff + fb + extra)


def bench(out: Path, steps: int, threads, repeats=3) -> dict:
    rates, walls = [], []
    for _ in range(repeats):
        run = Run(out, threads=threads, progress=False, log=lambda *a: None)
        sim = run.sim
        for _ in range(5):                                 # warm-up: compile / load the cached loops
            sim.step()
        t0 = time.perf_counter()
        for _ in range(steps):
            sim.step()
        walls.append(time.perf_counter() - t0)
        rates.append(steps * sim.n / walls[-1])
    pairs = pairs_per_interaction(sim)
    per_step = 2 if sim.ch.step == "symplectic" else 1
    w = statistics.median(walls)
    return {"np": sim.ntotal, "nbound": sim.nbound, "boundary": sim.ch.boundary, "dim": sim.ch.dim,
            "psteps_s": statistics.median(rates), "inter_s": pairs * per_step * steps / w,
            "bytes_per_particle": sim.memory_bytes() / sim.ntotal, "wall": w}


def layers3(root):
    special = root.find("execution/special")
    if special is not None:
        special.getparent().remove(special)
    tank = root.findall("casedef/geometry/commands/mainlist/drawbox")[-1]
    etree.SubElement(tank, "layers", vdp="0,1,2")


def line(name, r):
    return (f"{name:<28} {r['np']:>8} {r['nbound']:>7} {r['psteps_s'] / 1e6:>10.3f} {r['inter_s'] / 1e6:>10.2f} "
            f"{r['bytes_per_particle']:>8.0f} {r['wall']:>8.2f}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dp3d", type=float, default=0.04)
    ap.add_argument("--dp2d", type=float, default=0.02)
    ap.add_argument("--steps", type=int, default=100)
    ap.add_argument("--threads", type=int, default=None)
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        print(f"{'case':<28} {'np':>8} {'nbound':>7} {'Mpstep/s':>10} {'Minter/s':>10} {'B/part':>8} "
              f"{'wall[s]':>8}   (median of 3, {a.steps} steps)")
        out = prepare("dambreak3d", tmp, "d3", dp=a.dp3d, parameters={"TimeMax": 10.0, "TimeOut": 10.0})
        print(line(f"dambreak3d mDBC dp {a.dp3d:g}", bench(out, a.steps, a.threads)), flush=True)
        for b in (1, 2):
            out = prepare("dambreak2d", tmp, f"d2_{b}", dp=a.dp2d, xml_edit=layers3,
                          parameters={"TimeMax": 10.0, "TimeOut": 10.0, "Boundary": b, "StepAlgorithm": 2})
            print(line(f"dambreak2d {'DBC ' if b == 1 else 'mDBC'} dp {a.dp2d:g}", bench(out, a.steps, a.threads)),
                  flush=True)


if __name__ == "__main__":
    main()
