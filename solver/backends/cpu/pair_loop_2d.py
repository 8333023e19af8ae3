"""The fluid pair loop of 2D scenes in three phases, so that the pair arithmetic runs in SIMD lanes.

Same equations, inputs and outputs as ``fluid_forces`` in :mod:`.interaction` (momentum with pressure and viscosity,
continuity, density diffusion, the viscous time-step term), for the scenes it is built for: 2D, not periodic,
without SPS and without shifting (:func:`applies`). Per fluid particle i and side (fluid, then boundary neighbours):

1. compaction: scan the candidate cells and write every candidate's index to a small buffer, advancing the count
   only when r^2 < 4h^2 (a select, not a branch);
2. gather the accepted neighbours' dx, dz, r^2, velocity difference, density and pressure into contiguous buffers;
3. the pair terms over the buffers, padded with null pairs (dx = dz = 0, u = 0: every term is exactly 0) to a
   multiple of 8, in a loop LLVM vectorises; the viscous dt term is stored per pair and reduced after.

Why (issue 11, measured on the 2D dam break at dp 0.01 with ``benchmarks/experiments/two_phase_pair_loop.py``): the
one-pass loop spends ~85 cycles per accepted pair on one core, scalar, because its gathers and its branch on
r^2 < 4h^2 keep LLVM from vectorising. Here the gathers are a separate scalar pass and the arithmetic a clean loop.
The pair sums are reassociated (``reassoc``): results agree with the one-pass loop to rounding (1e-15 relative).
"""
from __future__ import annotations

import numba as nb
import numpy as np

from .neighbours import cell_coords, cell_row_range, neighbour_window
from .jitcache import stable_cache

BUF = 64            # accepted neighbours per flush of the buffers (2D, coefh 1.3: ~40 within 2h)
NCHUNK = 256        # blocks of consecutive (cell-sorted) fluid particles shared out among the threads
# reassoc lets LLVM split the pair sums across lanes; nnan/ninf let it vectorise min/max
FASTMATH = {"contract", "arcp", "nsz", "reassoc", "nnan", "ninf"}


def applies(choices) -> bool:
    """The scenes this loop is built for; the others keep the one-pass loop of :mod:`.interaction`."""
    return (choices.dim == 2 and not any(choices.periodic) and choices.visco != "laminar_sps"
            and choices.shifting == "none")


def build_fluid_forces_2d(kernel_f, visc, ddt, use_ddt: bool, ddt_needs_no_boundary: bool, reach: int):
    """``fluid_forces`` with :mod:`.interaction`'s signature (its SPS and shifting arrays are unused here)."""

    @nb.njit(inline="always", error_model="numpy")
    def gather(m, bj, pos, vel, rho, press, xi, zi, ui, wi, bdx, bdz, br2, bux, buz, brho, bp):
        for k in range(m):
            j = bj[k]
            dx = xi - pos[j, 0]
            dz = zi - pos[j, 2]
            bdx[k] = dx
            bdz[k] = dz
            br2[k] = dx * dx + dz * dz
            bux[k] = ui - vel[j, 0]
            buz[k] = wi - vel[j, 2]
            brho[k] = rho[j]
            bp[k] = press[j]

    @nb.njit(inline="always", error_model="numpy")
    def terms(m, bdx, bdz, br2, bux, buz, brho, bp, bvd, rhoi, irhoi, pi, mj, coef, C, fluid_side):
        """Sums over buffer rows 0..m-1: (ace x, ace z, continuity, density diffusion, max viscous dt term)."""
        ax = 0.0
        az = 0.0
        ar = 0.0
        dd = 0.0
        for k in range(m):
            dx = bdx[k]
            dz = bdz[k]
            r2 = br2[k]
            f = kernel_f(r2, C.h, C.kg)
            fx = f * dx
            fz = f * dz
            rhoj = brho[k]
            irhoj = 1.0 / rhoj
            ux = bux[k]
            uz = buz[k]
            prs = mj * (pi + bp[k]) * (irhoi * irhoj)
            vx, vy, vz = visc(dx, 0.0, dz, ux, 0.0, uz, r2, fx, 0.0, fz, rhoi, rhoj, mj, coef, C)
            ax += vx - prs * fx
            az += vz - prs * fz
            ar += mj * (ux * fx + uz * fz) * irhoj
            bvd[k] = -min(ux * dx + uz * dz, 0.0) / (r2 + C.eta2)
            if use_ddt and fluid_side:
                dd += ddt(dx, 0.0, dz, r2, f, rhoi, rhoj, mj * irhoj, C)
        vd = 0.0
        for k in range(m):
            vd = max(vd, bvd[k])
        return ax, az, ar, dd, vd

    @nb.njit(cache=True, parallel=True, fastmath=FASTMATH, error_model="numpy")
    def fluid_forces(pos, vel, rho, press, cell, nbound, n, fcs, bcs, g, C, ace, ar, viscdt, gradvel, tau,
                     shiftgrad, shiftdet, bound_obj):
        nf = n - nbound
        nchunk = min(NCHUNK, nf)
        for c in nb.prange(nchunk):
            bj = np.zeros(BUF, np.uint64)
            bdx = np.zeros(BUF)
            bdz = np.zeros(BUF)
            br2 = np.zeros(BUF)
            bux = np.zeros(BUF)
            buz = np.zeros(BUF)
            brho = np.ones(BUF)
            bp = np.zeros(BUF)
            bvd = np.zeros(BUF)
            for i in range(nbound + c * nf // nchunk, nbound + (c + 1) * nf // nchunk):
                xi = pos[i, 0]
                zi = pos[i, 2]
                ui = vel[i, 0]
                wi = vel[i, 2]
                rhoi = rho[i]
                irhoi = 1.0 / rhoi
                pi = press[i]
                ix, iy, iz = cell_coords(cell[i], g)
                axi = 0.0
                azi = 0.0
                ari = 0.0
                ddti = 0.0
                vdt = 0.0
                nbseen = 0
                x_lo, x_hi, y_lo, y_hi, z_lo, z_hi = neighbour_window(ix, iy, iz, reach, g)
                for side in range(2):
                    # side 0: fluid neighbours; side 1: boundary neighbours (their mass, ViscoBoundFactor, no DDT)
                    if side == 0:
                        cs = fcs
                        mj = C.massf
                        coef = C.visco
                    else:
                        cs = bcs
                        mj = C.massb
                        coef = C.visco_bound
                    m = 0
                    for cz in range(z_lo, z_hi + 1):
                        for cy in range(y_lo, y_hi + 1):
                            j0, j1 = cell_row_range(cs, cz, cy, x_lo, x_hi, g)
                            for jj in range(j0, j1):
                                j = nb.uint64(jj)
                                dx = xi - pos[j, 0]
                                dz = zi - pos[j, 2]
                                bj[m] = j
                                m += 1 if dx * dx + dz * dz < C.four_h2 else 0
                                if m == BUF:
                                    gather(m, bj, pos, vel, rho, press, xi, zi, ui, wi, bdx, bdz, br2, bux, buz,
                                           brho, bp)
                                    a, b, r, d, v = terms(m, bdx, bdz, br2, bux, buz, brho, bp, bvd, rhoi, irhoi,
                                                          pi, mj, coef, C, side == 0)
                                    axi += a
                                    azi += b
                                    ari += r
                                    ddti += d
                                    vdt = max(vdt, v)
                                    nbseen += m * side
                                    m = 0
                    nbseen += m * side
                    gather(m, bj, pos, vel, rho, press, xi, zi, ui, wi, bdx, bdz, br2, bux, buz, brho, bp)
                    mp = min((m + 7) & ~7, BUF)
                    for k in range(m, mp):          # null pairs: every term of theirs is exactly 0
                        bdx[k] = 0.0
                        bdz[k] = 0.0
                        br2[k] = 0.0
                        bux[k] = 0.0
                        buz[k] = 0.0
                        brho[k] = rhoi
                        bp[k] = 0.0
                    a, b, r, d, v = terms(mp, bdx, bdz, br2, bux, buz, brho, bp, bvd, rhoi, irhoi, pi, mj, coef, C,
                                          side == 0)
                    axi += a
                    azi += b
                    ari += r
                    ddti += d
                    vdt = max(vdt, v)
                if use_ddt and ddt_needs_no_boundary and nbseen > 0:
                    ddti = 0.0
                ace[i, 0] = axi
                ace[i, 1] = 0.0
                ace[i, 2] = azi
                ar[i] = ari * rhoi + ddti
                viscdt[i] = vdt

    return stable_cache(fluid_forces)
