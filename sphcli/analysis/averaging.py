"""Phase and time averages over whole wave periods (Altomare et al. 2023, Coastal Eng. 104362, Sect. 3).

Phase average, the paper's Eq. (6):   <u>(t) = (1/N) sum_{n=1..N} u[t + (n-1) T],   0 <= t < T,
taken after a warm-up t0 (the paper drops the first 60 s of 200 s, N = 23 periods of 6 s). The series is linearly
interpolated at t0 + phase + (n-1) T, so part times need not be uniform.
Time average: the mean over N whole periods [t0, t0 + N T] (trapezoid on a uniform resampling), the same for w.
Fluctuations u' = u - <u> (phase average repeated each period) feed the spectra (:mod:`sphcli.analysis.fields`).
"""
from __future__ import annotations

import numpy as np

from sphcli.errors import UserError

# numpy's (2.0+; trapz before): scipy.integrate would cost every `sph analyse` call about a second of imports
trapezoid = getattr(np, "trapezoid", None) or np.trapz


def _whole_periods(t, T, t0, nwaves):
    t = np.asarray(t, float)
    if T <= 0:
        raise UserError("the wave period must be positive")
    avail = int(np.floor((t[-1] - t0) / T + 1e-9))
    if nwaves is None:
        nwaves = avail
    if nwaves < 1 or nwaves > avail or t0 < t[0] - 1e-9:
        raise UserError(f"the series covers {max(avail, 0)} whole periods of {T:g} s after t0 = {t0:g} s "
                        f"(t = {t[0]:g} .. {t[-1]:g} s); asked for {nwaves}")
    return nwaves


def phase_average(t, u, T, t0=0.0, nwaves=None, nphase=100):
    """Eq. (6). u: (nt,) or (nt, m). Returns (phase times in [0, T), <u> (nphase[, m]), N)."""
    t = np.asarray(t, float)
    u = np.asarray(u, float)
    N = _whole_periods(t, T, t0, nwaves)
    ph = np.arange(nphase) * T / nphase
    tt = t0 + ph[None, :] + T * np.arange(N)[:, None]         # (N, nphase)
    if u.ndim == 1:
        return ph, np.interp(tt, t, u).mean(axis=0), N
    out = np.stack([np.interp(tt, t, u[:, j]).mean(axis=0) for j in range(u.shape[1])], axis=1)
    return ph, out, N


def time_average(t, u, T, t0=0.0, nwaves=None, nsub=200):
    """Mean over N whole periods after t0 (u: (nt,) or (nt, m))."""
    t = np.asarray(t, float)
    u = np.asarray(u, float)
    N = _whole_periods(t, T, t0, nwaves)
    tt = np.linspace(t0, t0 + N * T, N * nsub + 1)
    if u.ndim == 1:
        return trapezoid(np.interp(tt, t, u), tt) / (N * T)
    return np.array([trapezoid(np.interp(tt, t, u[:, j]), tt) / (N * T) for j in range(u.shape[1])])


def fluctuation(t, u, T, t0=0.0, nwaves=None, nphase=200):
    """u' = u - <u> on the samples inside [t0, t0 + N T): returns (t', u')."""
    t = np.asarray(t, float)
    u = np.asarray(u, float)
    ph, ua, N = phase_average(t, u, T, t0, nwaves, nphase)
    sel = (t >= t0) & (t < t0 + N * T)
    phase = np.mod(t[sel] - t0, T)
    mean_at = np.interp(phase, np.append(ph, T), np.append(ua, ua[0]))
    return t[sel], u[sel] - mean_at
