"""Vorticity from the particle field, velocity-fluctuation spectra, FFT low-pass filtering, velocity-profile errors.

* Vorticity, Altomare et al. 2023 Eq. (7): omega = dw/dx - du/dz, from the SPH velocity gradient
  (grad v)_i = sum_j V_j (v_j - v_i) (x) grad_i W_ij, V_j = m_j/rho_j, grad W the solver's (:mod:`solver.kernels`)
  for the case's kernel (Wendland by default; support 2h). ``correct=True`` applies the first-order (Bonet-Lok)
  renormalisation L_i = [sum_j V_j (x_j - x_i) (x) grad_i W_ij]^-1, exact for linear fields; the default is the
  plain kernel gradient the paper describes.
* Spectra (Sect. 5.2, Fig. 13): u' = u - <u> (phase average, Eq. 6), Welch periodogram (scipy.signal.welch) on a
  uniform resampling, given against the angular frequency sigma = 2 pi f (S(sigma) = S(f) / 2 pi).
* Filtered pressure (Sect. 4.2, after Meringolo et al. 2017): the acoustic noise of the weakly compressible model is
  removed by zeroing Fourier components above a cut-off frequency (numpy.fft on a uniform resampling). The record
  is treated as periodic: unless it spans whole periods, expect ringing within a period or so of its ends.
* Appendix B: V(x) = vertical average of the time-averaged velocity over the z-range of the measurements;
  E_v = int |V_sph - V_exp| dx / int |V_exp| dx (dimensionless), and the dimensional error = mean_x |V_sph - V_exp|.
"""
from __future__ import annotations

import functools
import math

import numba as nb
import numpy as np

from solver.kernels import kernel_constants, kernel_functions
from solver.backends.cpu.jitcache import stable_cache

from sphcli.errors import UserError
from sphcli.measure.kernel import DEFAULT_KERNEL, CellList, cell_indices


@functools.lru_cache(maxsize=None)
def _velgrad_function(kernel: str):
    """The gradient loop compiled for one kernel (its F = (dW/dr)/r is a closure constant)."""
    _, kernel_f = kernel_functions(kernel)

    @nb.njit(cache=True)
    def velgrad(pos, vel, vol, start, lo, cell, dims, h, kg, correct, out):
        n = pos.shape[0]
        rr = 2.0 * h
        for i in range(n):
            ix, iy, iz = cell_indices(pos[i], lo, cell, dims)
            g = np.zeros((3, 3))     # g[a, b] = sum V (v_j - v_i)_a dW/dx_b
            m = np.zeros((3, 3))     # m[a, b] = sum V (x_j - x_i)_a dW/dx_b
            for cz in range(iz - 1, iz + 2):
                if cz < 0 or cz >= dims[2]:
                    continue
                for cy in range(iy - 1, iy + 2):
                    if cy < 0 or cy >= dims[1]:
                        continue
                    for cx in range(ix - 1, ix + 2):
                        if cx < 0 or cx >= dims[0]:
                            continue
                        c = (cz * dims[1] + cy) * dims[0] + cx
                        for j in range(start[c], start[c + 1]):
                            if j == i:
                                continue
                            d0 = pos[i, 0] - pos[j, 0]
                            d1 = pos[i, 1] - pos[j, 1]
                            d2 = pos[i, 2] - pos[j, 2]
                            r2 = d0 * d0 + d1 * d1 + d2 * d2
                            if r2 >= rr * rr or r2 < 1e-24:
                                continue
                            fac = kernel_f(r2, h, kg)                 # (dW/dr) / r
                            gw = (fac * d0, fac * d1, fac * d2)       # grad_i W_ij
                            for a in range(3):
                                dv = vel[j, a] - vel[i, a]
                                dx = pos[j, a] - pos[i, a]
                                for b in range(3):
                                    g[a, b] += vol[j] * dv * gw[b]
                                    m[a, b] += vol[j] * dx * gw[b]
            if correct:
                # 2D (dims[1] == 1): invert the x-z block only
                if dims[1] == 1:
                    a00, a02, a20, a22 = m[0, 0], m[0, 2], m[2, 0], m[2, 2]
                    det = a00 * a22 - a02 * a20
                    if abs(det) > 1e-6:
                        # grad v = G M^-1 (v_a = sum_b G[a,b] (M^-1)[b,c])
                        i00, i02, i20, i22 = a22 / det, -a02 / det, -a20 / det, a00 / det
                        for a in range(3):
                            gx, gz = g[a, 0], g[a, 2]
                            g[a, 0] = gx * i00 + gz * i20
                            g[a, 2] = gx * i02 + gz * i22
                else:
                    det = np.linalg.det(m)
                    if abs(det) > 1e-9:
                        g = g @ np.linalg.inv(m)
            for a in range(3):
                for b in range(3):
                    out[i, a, b] = g[a, b]
    return stable_cache(velgrad)


def velocity_gradient(pos, vel, vol, h, data2d, correct=False, *, kernel=DEFAULT_KERNEL):
    """(n, 3, 3) array G[i, a, b] = d v_a / d x_b at each particle (input order)."""
    pos = np.ascontiguousarray(pos, dtype=np.float64)
    cells = CellList(pos, 2.0 * h, data2d)
    o = cells.order
    out = np.zeros((len(pos), 3, 3))
    kg = kernel_constants(kernel, 2 if data2d else 3, h)[1]
    _velgrad_function(kernel)(cells.pos, np.ascontiguousarray(np.asarray(vel, np.float64)[o]), np.ascontiguousarray(
        np.asarray(vol, np.float64)[o]), cells.start, cells.lo, cells.cell, cells.dims, float(h), kg, bool(correct),
        out)
    res = np.empty_like(out)
    res[o] = out
    return res


def vorticity_2d(pos, vel, vol, h, data2d=True, correct=False, *, kernel=DEFAULT_KERNEL):
    """Eq. (7): omega = dw/dx - du/dz per particle (the y component of curl v with the paper's sign)."""
    g = velocity_gradient(pos, vel, vol, h, data2d, correct, kernel=kernel)
    return g[:, 2, 0] - g[:, 0, 2]


def uniform(t, u, dt=None):
    t = np.asarray(t, float)
    if len(t) < 4:
        raise UserError("need at least 4 samples for a spectrum or a filter")
    dt = dt or float(np.median(np.diff(t)))
    tt = np.arange(t[0], t[-1] + 0.5 * dt, dt)
    return tt, np.interp(tt, t, u), dt


def spectrum(t, up, nperseg=None):
    """Welch spectrum of a fluctuation series: (sigma [rad/s], S(sigma) [units^2 s/rad])."""
    tt, uu, dt = uniform(t, up)
    nper = nperseg or min(len(uu), max(16, len(uu) // 8))
    from scipy import signal    # imported here: a second of start-up that only the spectra need
    f, s = signal.welch(uu, fs=1.0 / dt, nperseg=nper, detrend="constant")
    return 2 * math.pi * f[1:], s[1:] / (2 * math.pi)


def lowpass_fft(t, p, fcut):
    """Zero the Fourier components above fcut [Hz]; returns (uniform t, filtered p)."""
    if fcut <= 0:
        raise UserError("the cut-off frequency must be positive")
    tt, pp, dt = uniform(t, p)
    mean = pp.mean()
    spec = np.fft.rfft(pp - mean)
    f = np.fft.rfftfreq(len(pp), dt)
    spec[f > fcut] = 0.0
    return tt, np.fft.irfft(spec, len(pp)) + mean


def vertical_average(x, z, u, zrange=None):
    """V(x): mean over z of u at each distinct x (optionally only zmin <= z <= zmax). Returns (xs, V)."""
    x, z, u = (np.asarray(a, float) for a in (x, z, u))
    xs = np.unique(np.round(x, 9))
    V = []
    for xv in xs:
        s = np.abs(x - xv) < 1e-8
        if zrange is not None:
            s &= (z >= zrange[0]) & (z <= zrange[1])
        V.append(np.mean(u[s]) if np.any(s) else np.nan)
    return xs, np.array(V)


def ev_metric(x_exp, V_exp, x_sph, V_sph):
    """Appendix B: (E_v, dimensional error [velocity units]); the SPH profile average is interpolated at x_exp."""
    x_exp = np.asarray(x_exp, float)
    V_exp = np.asarray(V_exp, float)
    Vs = np.interp(x_exp, np.asarray(x_sph, float), np.asarray(V_sph, float))
    diff = np.abs(Vs - V_exp)
    trap = np.trapezoid if hasattr(np, "trapezoid") else np.trapz
    if len(x_exp) >= 2:
        den = trap(np.abs(V_exp), x_exp)
        ev = trap(diff, x_exp) / den if den > 0 else np.nan
    else:
        ev = diff[0] / abs(V_exp[0]) if V_exp[0] != 0 else np.nan
    return float(ev), float(diff.mean())
