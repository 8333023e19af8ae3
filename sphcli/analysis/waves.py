"""Wave statistics from surface-elevation series and linear wave theory (closed forms used by the checks).

* Zero-crossing waves: a wave runs from one zero up-crossing of eta - mean(eta) to the next; its height H is
  max - min inside it. Along a gauge line this gives the mean wave height H(x) with its standard deviation (as in
  Altomare et al. 2023, Coastal Eng. 104362, Fig. 3b/3d) and the crest and trough envelopes (max / min of eta).
* Linear theory (dispersion sigma^2 = g k tanh(k h) and n = (1 + 2kh/sinh 2kh)/2 from :mod:`solver.waves.theory`):
  energy density E = rho g H^2 / 8; radiation stress (Longuet-Higgins & Stewart 1964, the paper's Eq. 10)
  S_xx = E (1/2 + 2kh/sinh 2kh) = E (2n - 1/2); Eulerian onshore mass transport (volume flux above the trough)
  MT = E/(rho c) = g H^2 T / (8 L).
* Harmonic fits along a line of gauges (the piston-flume checks, the AWAS check, the CIEM figures): complex
  amplitudes of the first and second harmonic by least squares (:func:`harmonics`); the first harmonics A1(x) split
  into an incident and a reflected wave a_i e^{-ikx} + a_r e^{ikx} (:func:`incident_reflected`), k by a 1-D search
  of the least residual (:func:`fit_wavenumber`) or from linear theory (:func:`standing_pattern`, against a wall);
  the wave energy left in a record as the variance of eta (:func:`wave_energy`).
"""
from __future__ import annotations

import math

import numpy as np

from solver.waves import theory

G = theory.G


def wavenumber(T: float, h: float, g: float = G) -> float:
    """k from sigma^2 = g k tanh(k h): :func:`solver.waves.theory.wave_number` (the one dispersion solver)."""
    return theory.wave_number(T, h, g)


def energy(H, rho=1000.0, g=G):
    return rho * g * np.asarray(H) ** 2 / 8.0


def sxx_linear(H, k, h, rho=1000.0, g=G):
    """Eq. (10): S_xx = E (1/2 + 2kh / sinh 2kh)."""
    return energy(H, rho, g) * (0.5 + 2 * k * h / np.sinh(2 * k * h))


def mass_transport_linear(H, T, k, rho=1000.0, g=G):
    """E / (rho c) = g H^2 T / (8 L), m^3/(s m)."""
    c = (2 * math.pi / T) / k
    return energy(H, rho, g) / (rho * c)


def _window(t, t0, t1):
    """Mask of t0 <= t <= t1 (an open end where None)."""
    sel = np.ones(len(t), bool)
    if t0 is not None:
        sel &= t >= t0
    if t1 is not None:
        sel &= t <= t1
    return sel


def zero_crossing_waves(t, eta, t0: float | None = None, t1: float | None = None, kind: str = "up"):
    """Individual waves between successive zero up- (or down-) crossings of eta - mean.

    Returns (heights, periods, crests, troughs) arrays (crest/trough relative to the mean level, plus the mean).
    """
    t = np.asarray(t, float)
    eta = np.asarray(eta, float)
    sel = _window(t, t0, t1)
    t, eta = t[sel], eta[sel]
    if len(t) < 3:
        return (np.zeros(0),) * 4
    mean = eta.mean()
    e = eta - mean
    if kind == "up":
        idx = np.nonzero((e[:-1] < 0) & (e[1:] >= 0))[0]
    else:
        idx = np.nonzero((e[:-1] > 0) & (e[1:] <= 0))[0]
    tc = t[idx] - e[idx] * (t[idx + 1] - t[idx]) / (e[idx + 1] - e[idx])
    H, P, C, Tr = [], [], [], []
    for a, b, ta, tb in zip(idx[:-1], idx[1:], tc[:-1], tc[1:]):
        seg = eta[a + 1:b + 1]
        if len(seg) < 2:
            continue
        H.append(seg.max() - seg.min())
        P.append(tb - ta)
        C.append(seg.max())
        Tr.append(seg.min())
    return np.array(H), np.array(P), np.array(C), np.array(Tr)


def wave_height_stats(t, eta_columns, t0=None, t1=None, dry_level=None, dry_tol=1e-6):
    """Per gauge: mean H, std H, number of waves, mean period, crest (max eta) and trough (min eta) envelopes.

    ``dry_level`` (per gauge, in eta's datum): the bottom of each gauge line, which a gauge reports while no water
    reaches it (DualSPHysics's and our swl gauges). ``dry_fraction`` is the share of samples in the window at or
    below it (+ ``dry_tol``); a gauge dry at any time gets no H, T or wave count (NaN, 0): its up-crossings would
    count the film of the swash as waves and the bed as troughs. Its envelopes stay (the trough is the bed)."""
    eta_columns = np.asarray(eta_columns, float)
    if eta_columns.ndim == 1:
        eta_columns = eta_columns[:, None]
    t = np.asarray(t, float)
    sel = _window(t, t0, t1)
    out = {k: [] for k in ("H_mean", "H_std", "n_waves", "T_mean", "crest", "trough", "eta_mean", "dry_fraction")}
    for j in range(eta_columns.shape[1]):
        e = eta_columns[sel, j]
        dry = float(np.mean(e <= dry_level[j] + dry_tol)) if dry_level is not None and len(e) else 0.0
        H, P = (np.empty(0), np.empty(0)) if dry > 0 else zero_crossing_waves(t, eta_columns[:, j], t0, t1)[:2]
        out["H_mean"].append(H.mean() if len(H) else np.nan)
        out["H_std"].append(H.std() if len(H) else np.nan)
        out["n_waves"].append(len(H))
        out["T_mean"].append(P.mean() if len(P) else np.nan)
        out["crest"].append(e.max() if len(e) else np.nan)
        out["trough"].append(e.min() if len(e) else np.nan)
        out["eta_mean"].append(e.mean() if len(e) else np.nan)
        out["dry_fraction"].append(dry)
    return {k: np.array(v) for k, v in out.items()}


def irregular_stats(t, eta, t0=None, t1=None, nperseg=None):
    """Sea-state parameters of one gauge series over [t0, t1] (the series is resampled to its median step).

    Spectral (Welch periodogram, Hann windows of ``nperseg`` samples, default a 16th of the record and at most
    4096, half overlapping): m_n = int f^n S df over f > 0, Hm0 = 4 sqrt(m0), Tp = 1/f at the peak of S (a parabola
    through the three bins at the maximum), Tm01 = m0/m1, Tm02 = sqrt(m0/m2). Zero up-crossing: H1/3 (mean of the
    highest third of the waves), Hmax, and the number of waves. Returns a dict, plus ``f`` and ``S``."""
    from scipy import signal              # here: a second of start-up that only this analysis needs
    t = np.asarray(t, float)
    eta = np.asarray(eta, float)
    sel = _window(t, t0, t1)
    t, eta = t[sel], eta[sel]
    if len(t) < 16:
        raise ValueError(f"{len(t)} samples in the window: too few for a spectrum")
    dt = float(np.median(np.diff(t)))
    tt = np.arange(t[0], t[-1] + 0.5 * dt, dt)
    e = np.interp(tt, t, eta)
    e = e - e.mean()
    n = nperseg or int(min(4096, max(16, len(e) // 16)))
    f, S = signal.welch(e, fs=1.0 / dt, nperseg=n, detrend="constant")
    trap = np.trapezoid if hasattr(np, "trapezoid") else np.trapz
    pos = f > 0
    m0, m1, m2 = (float(trap(f[pos] ** k * S[pos], f[pos])) for k in (0, 1, 2))
    i = int(np.argmax(S))
    fpk = f[i]
    if 0 < i < len(S) - 1:
        a, b, c = S[i - 1], S[i], S[i + 1]
        den = a - 2 * b + c
        if den < 0:
            fpk = f[i] + 0.5 * (a - c) / den * (f[1] - f[0])
    H, _, _, _ = zero_crossing_waves(tt, e)
    Hs = np.sort(H)[::-1]
    third = Hs[:max(1, len(Hs) // 3)] if len(Hs) else Hs
    return {"Hm0": 4.0 * math.sqrt(m0), "Tp": 1.0 / fpk if fpk > 0 else math.nan,
            "Tm01": m0 / m1 if m1 > 0 else math.nan, "Tm02": math.sqrt(m0 / m2) if m2 > 0 else math.nan,
            "H13": float(third.mean()) if len(third) else math.nan, "Hmax": float(Hs[0]) if len(Hs) else math.nan,
            "n_waves": int(len(H)), "duration": float(tt[-1] - tt[0]), "f": f, "S": S}


# ------------------------------------------------------------------------------ harmonic fits along a gauge line
def harmonics(t, eta, omega):
    """Complex amplitudes (A0, A1, A2) with eta ~ A0 + Re(A1 e^{i omega t}) + Re(A2 e^{2 i omega t})."""
    M = np.column_stack([np.ones_like(t), np.cos(omega * t), -np.sin(omega * t), np.cos(2 * omega * t),
                         -np.sin(2 * omega * t)])
    c, *_ = np.linalg.lstsq(M, eta, rcond=None)
    return c[0], c[1] + 1j * c[2], c[3] + 1j * c[4]


def incident_reflected(xs, A1, k):
    """Least-squares split of first-harmonic amplitudes A1(x) into a_i e^{-ikx} + a_r e^{ikx}:
    (residual norm, a_i, a_r)."""
    M = np.column_stack([np.exp(-1j * k * xs), np.exp(1j * k * xs)])
    (ai, ar), *_ = np.linalg.lstsq(M, A1, rcond=None)
    return float(np.linalg.norm(M @ np.array([ai, ar]) - A1)), ai, ar


def fit_wavenumber(xs, A1, k0, span=0.15, n=601):
    """The k in k0 (1 +- span) that minimises the :func:`incident_reflected` residual: a grid of n, then a
    golden-section refinement around its best point."""
    xs = np.asarray(xs, float)
    A1 = np.asarray(A1)
    resid = lambda kk: incident_reflected(xs, A1, kk)[0]  # noqa: E731
    ks = np.linspace((1 - span) * k0, (1 + span) * k0, n)
    j = int(np.argmin([resid(kk) for kk in ks]))
    lo, hi = ks[max(j - 1, 0)], ks[min(j + 1, len(ks) - 1)]
    for _ in range(40):
        m1, m2 = lo + 0.382 * (hi - lo), lo + 0.618 * (hi - lo)
        if resid(m1) < resid(m2):
            hi = m2
        else:
            lo = m1
    return 0.5 * (lo + hi)


def wave_energy(g, ta, tb):
    """Mean over gauges of the variance of eta over [ta, tb] (m^2): the wave energy per unit area / (rho g),
    without the mean-level change (a paddle that ends up displaced changes the still-water level)."""
    vals = []
    for t, eta in g.values():
        sel = (t >= ta) & (t <= tb)
        if sel.sum() > 2:
            vals.append(float(np.var(eta[sel])))
    return float(np.mean(vals))


def standing_pattern(g, T, depth, x_wall, ta, tb):
    """Fit the first harmonic over [ta, tb] at every gauge by incident + reflected waves a_i e^{-iks} +
    a_r e^{iks}, s = x - x_wall, with k of linear theory. Returns the antinode nearest the wall (x_wall -
    arg(a_r/a_i)/(2k)), the first node (a quarter wave length further), the reflection coefficient |a_r/a_i| and
    the fitted antinode height 2(|a_i| + |a_r|)."""
    omega = 2 * math.pi / T
    k = theory.wave_number(T, depth)
    xs, A1 = [], []
    for x, (t, eta) in g.items():
        sel = (t >= ta) & (t <= tb)
        if sel.sum() > 10:
            xs.append(x)
            A1.append(harmonics(t[sel], eta[sel], omega)[1])
    xs, A1 = np.array(xs), np.array(A1)
    _, ai, ar = incident_reflected(xs - x_wall, A1, k)
    phi = float(np.angle(ar / ai))
    x_anti = x_wall - phi / (2 * k)
    return {"x_antinode": x_anti, "x_node": x_anti - math.pi / (2 * k), "reflection": float(abs(ar / ai)),
            "antinode_fit": float(2 * (abs(ai) + abs(ar))), "L": 2 * math.pi / k,
            "H_amp": 2 * np.abs(A1), "x": xs}
