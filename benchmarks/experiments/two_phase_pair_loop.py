"""Experiment (issue 11): a two-phase, SIMD-friendly pair loop for one scene, timed against the solver's own.

Not used by the solver. It answers "what would vectorising the pair loop pay?" for DualSPHysics's 2D dam break
(dp 0.01, Wendland, artificial viscosity, Fourtakas DDT, DBC: the bench scene), so the next step can start from
numbers. Per fluid particle and side (fluid, boundary neighbours):

1. compaction: scan the candidate cells, write every candidate's index to a small buffer and advance the count
   only when r^2 < 4h^2 (no branch on the test);
2. gather the accepted neighbours' dx, dz, r^2, velocity difference, density and pressure into contiguous buffers;
3. the terms over the buffers, padded with null pairs (dx = 0) to a multiple of 8, in a loop LLVM vectorises.

What it showed (2026-12-21, 2 threads, same process, alternating blocks): outputs equal to the solver's to 2e-15,
1.25-1.33x faster. Findings that carry over:
- numba checks every float division for zero (ZeroDivisionError) unless ``error_model="numpy"``; the branch stops
  LLVM from vectorising any loop with a division;
- a max-reduction (the viscous dt term) does not vectorise in numba's LLVM; storing the per-pair value and reducing
  afterwards does;
- loops that index the particle arrays through the neighbour index (gathers) are not vectorised (cost model), hence
  step 2; copying at the scan (7 stores per candidate, not per accepted pair) lost most of the gain.

    python benchmarks/experiments/two_phase_pair_loop.py
"""
import math
import os
import re
import statistics
import tempfile
import time
from pathlib import Path
import numpy as np, numba as nb
from solver.simulation import set_threads
from sphcli.run.runner import Run
from sphcli.validation.cases import prepare
from solver.terms.viscosity import artificial as visc
from solver.terms.density_diffusion import fourtakas as ddt
from solver.backends.cpu.neighbours import cell_coords, cell_row_range, neighbour_window

BUF = 64   # neighbours per flush
FM = {"contract", "arcp", "nsz", "reassoc", "nnan", "ninf"}
EM = "numpy"

@nb.njit(inline="always", fastmath=FM, error_model=EM)
def flush_real(m, bdx, bdz, br2, bux, buz, brho, bp, bvd, rhoi, irhoi, pi, mj, coef, C, side):
    ax = 0.0; az = 0.0; ar = 0.0; dd = 0.0; vd = 0.0
    for k in range(m):
        dx = bdx[k]; dz = bdz[k]; r2 = br2[k]
        q = math.sqrt(r2) * (1.0 / C.h)
        t = 1.0 - 0.5 * q
        f = C.kg * t * t * t
        fx = f * dx; fz = f * dz
        rhoj = brho[k]
        irhoj = 1.0 / rhoj
        ux = bux[k]; uz = buz[k]
        prs = mj * (pi + bp[k]) * (irhoi * irhoj)
        vx, vy, vz = visc(dx, 0.0, dz, ux, 0.0, uz, r2, fx, 0.0, fz, rhoi, rhoj, mj, coef, C)
        ax += vx - prs * fx
        az += vz - prs * fz
        dot = ux * dx + uz * dz
        ar += mj * (ux * fx + uz * fz) * irhoj
        bvd[k] = -min(dot, 0.0) / (r2 + C.eta2)
        if side == 0:
            dd += ddt(dx, 0.0, dz, r2, f, rhoi, rhoj, mj * irhoj, C)
    for k in range(m):
        vd = max(vd, bvd[k])
    return ax, az, ar, dd, vd

@nb.njit(inline="always", error_model=EM)
def gather(m, bj, pos, vel, rho, press, xi, zi, ui, wi, bdx, bdz, br2, bux, buz, brho, bp):
    for k in range(m):
        j = bj[k]
        dx = xi - pos[j, 0]; dz = zi - pos[j, 2]
        bdx[k] = dx; bdz[k] = dz; br2[k] = dx * dx + dz * dz
        bux[k] = ui - vel[j, 0]; buz[k] = wi - vel[j, 2]
        brho[k] = rho[j]; bp[k] = press[j]
@nb.njit(inline="always", fastmath=FM, error_model=EM)
def flush_null(m, bdx, bdz, br2, bux, buz, brho, bp, bvd, rhoi, irhoi, pi, mj, coef, C, side):
    return bdx[0], bdz[0], br2[0], bux[0], float(m)
flush = flush_null if os.environ.get("NULLFLUSH") else flush_real   # NULLFLUSH=1: steps 1-2 only


@nb.njit(parallel=True, fastmath=FM, error_model=EM)
def fluid_forces2(pos, vel, rho, press, cell, nbound, n, fcs, bcs, g, C, ace, ar, viscdt, nchunk):
    nf = n - nbound
    for c in nb.prange(nchunk):
        bj = np.zeros(BUF, np.uint64); bdx = np.zeros(BUF); bdz = np.zeros(BUF); br2 = np.zeros(BUF)
        bux = np.zeros(BUF); buz = np.zeros(BUF); brho = np.ones(BUF); bp = np.zeros(BUF); bvd = np.zeros(BUF)
        i0 = nbound + c * nf // nchunk
        i1 = nbound + (c + 1) * nf // nchunk
        for i in range(i0, i1):
            xi = pos[i, 0]; zi = pos[i, 2]; ui = vel[i, 0]; wi = vel[i, 2]
            rhoi = rho[i]; irhoi = 1.0 / rhoi; pi = press[i]
            ix, iy, iz = cell_coords(cell[i], g)
            axi = 0.0; azi = 0.0; ari = 0.0; ddti = 0.0; vdt = 0.0; nbseen = 0
            x_lo, x_hi, y_lo, y_hi, z_lo, z_hi = neighbour_window(ix, iy, iz, 2, g)
            for side in range(2):
                if side == 0:
                    cs = fcs; mj = C.massf; coef = C.visco
                else:
                    cs = bcs; mj = C.massb; coef = C.visco_bound
                m = 0
                for cz in range(z_lo, z_hi + 1):
                    j0, j1 = cell_row_range(cs, cz, 0, x_lo, x_hi, g)
                    for jj in range(j0, j1):
                        j = nb.uint64(jj)
                        dx = xi - pos[j, 0]
                        dz = zi - pos[j, 2]
                        r2 = dx * dx + dz * dz
                        bj[m] = j
                        m += 1 if r2 < C.four_h2 else 0
                        if m == BUF:
                            gather(m, bj, pos, vel, rho, press, xi, zi, ui, wi, bdx, bdz, br2, bux, buz, brho, bp)
                            a, b, r, d, v = flush(m, bdx, bdz, br2, bux, buz, brho, bp, bvd, rhoi, irhoi, pi, mj, coef, C, side)
                            axi += a; azi += b; ari += r; ddti += d; vdt = max(vdt, v)
                            nbseen += m * side
                            m = 0
                nbseen += m * side
                gather(m, bj, pos, vel, rho, press, xi, zi, ui, wi, bdx, bdz, br2, bux, buz, brho, bp)
                # pad to a multiple of 8 with null pairs (dx = 0: no contribution)
                mp = (m + 7) & ~7
                for k in range(m, min(mp, BUF)):
                    bdx[k] = 0.0; bdz[k] = 0.0; br2[k] = 0.0; bux[k] = 0.0; buz[k] = 0.0; brho[k] = rhoi; bp[k] = 0.0
                a, b, r, d, v = flush(min(mp, BUF), bdx, bdz, br2, bux, buz, brho, bp, bvd, rhoi, irhoi, pi, mj, coef, C, side)
                axi += a; azi += b; ari += r; ddti += d; vdt = max(vdt, v)
            if nbseen > 0:
                ddti = 0.0
            ace[i, 0] = axi; ace[i, 1] = 0.0; ace[i, 2] = azi
            ar[i] = ari * rhoi + ddti
            viscdt[i] = vdt

work = Path(tempfile.mkdtemp())
def no_gauges(root):
    sp = root.find("execution/special")
    if sp is not None: sp.getparent().remove(sp)
out = prepare("dambreak2d", work, "case", dp=0.01, parameters={"TimeMax": 1.0, "TimeOut": 1.0, "DensityDT": 2}, xml_edit=no_gauges)
set_threads(2)
sim = Run(out, threads=2, progress=False, log=lambda *a: None, overwrite=True).sim
for _ in range(20): sim.step()
print(sim.cfg.choices)
be, C = sim.backend, sim.C
sim._interact()
def A():
    be.fluid_forces(sim.pos, sim.vel, sim.rho, sim.press, sim.cell, sim.nbound, sim.n, sim.fcs, sim.bcs, sim.g, C, sim.ace, sim.ar, sim.viscdt, *sim._pair_arrays)
NCH = 64
def B():
    fluid_forces2(sim.pos, sim.vel, sim.rho, sim.press, sim.cell, sim.nbound, sim.n, sim.fcs, sim.bcs, sim.g, C, sim.ace, sim.ar, sim.viscdt, NCH)
t0=time.time(); B(); print("compile", time.time()-t0)
outs = []
for fn in (A, B):
    fn(); outs.append((sim.ace.copy(), sim.ar.copy(), sim.viscdt.copy()))
for k, lab in enumerate(("ace", "ar", "vdt")):
    a, b = outs[0][k][sim.nbound:sim.n], outs[1][k][sim.nbound:sim.n]
    print(lab, np.abs(a-b).max() / np.abs(a).max())
ts = {"A": [], "B": []}
for _ in range(9):
    for name, fn in (("A", A), ("B", B)):
        t0 = time.perf_counter()
        for _ in range(20): fn()
        ts[name].append((time.perf_counter()-t0)/20)
for k, v in ts.items(): print(k, "%.3f ms" % (1e3*statistics.median(v)), "%.3f-%.3f" % (1e3*min(v), 1e3*max(v)))
r = [a/b for a, b in zip(ts["A"], ts["B"])]; print("speedup", statistics.median(r))
asm = "\n".join(fluid_forces2.inspect_asm().values())
for ins in ["vsqrtsd", "vsqrtpd", "vdivsd", "vdivpd"]:
    print(ins, len(re.findall(r"\b%s\b" % ins, asm)))
