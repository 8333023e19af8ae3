"""Linear (and second-order Stokes) water-wave theory and wavemaker transfer functions.

Pure numpy; everything is vectorised over its array arguments. SI units, g = 9.81 m/s^2 unless given.

Sources (facts, not code):

* Dispersion relation omega^2 = g k tanh(k h), celerity, group velocity, n = cg/c: any text, e.g.
  Dean & Dalrymple (1991), *Water Wave Mechanics for Engineers and Scientists*, ch. 3-4.
* Starting value for Newton: the explicit approximation of Fenton & McKee (1990), Coastal Eng. 14:499-513,
  kh ~= k0h * coth((k0h)^(3/4))^(2/3) with k0 = omega^2 / g (relative error < 1.5 %).
* Piston and bottom-hinged flap transfer functions (Biesel 1951; Dean & Dalrymple 1991, sec. 6.2):
  piston  H/S = 2 (cosh 2kh - 1) / (sinh 2kh + 2kh)  (= 4 sinh^2 kh / (sinh 2kh + 2kh)),
  flap    H/S = 4 sinh(kh)/(kh) * (kh sinh kh - cosh kh + 1) / (sinh 2kh + 2kh), S the stroke at the still water line.
  Shallow limits kh and kh/2; deep limit 2 for both.
* Miche (1944) breaking limit H_max = 0.142 L tanh(kh) (the 1/7 steepness limit in deep water).
* Ursell number U = H L^2 / h^3. Madsen's (1971) second-order piston theory is applied by DualSPHysics and by
  Altomare et al. (2017, Coast. Eng. 127:37-54) only when H L^2 / h^3 < 8 pi^2 / 3 (~26.3); that is the condition
  stated with Madsen's second-order generation (the second-order Stokes expansion stops being an ordered series
  near this value). DualSPHysics prints a warning, it does not stop; so do we.
* Second-order Stokes surface elevation (Dean & Dalrymple 1991, eq. 11.38), whose bound second harmonic
  :func:`stokes2_amplitude` gives: eta = H/2 cos(theta) + (pi H^2 / (8 L)) cosh(kh) (2 + cosh 2kh) / sinh^3(kh)
  cos(2 theta).
* Iribarren (surf similarity) number xi = tan(alpha) / sqrt(H / L0), L0 = g T^2 / (2 pi) (Battjes 1974).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

G = 9.81
#: Madsen (1971) limit for second-order piston generation, on H L^2 / h^3 (see module docstring).
MADSEN_URSELL_LIMIT = 8.0 * np.pi ** 2 / 3.0
#: Miche (1944) coefficient: H_max = MICHE_COEF * L * tanh(k h).
MICHE_COEF = 0.142


def wave_number(period, depth, g: float = G, tol: float = 1e-14, maxiter: int = 50):
    """Wave number k [rad/m] solving omega^2 = g k tanh(k h), vectorised over period and depth.

    Newton's method on f(kh) = kh tanh(kh) - omega^2 h / g from the Fenton & McKee (1990) start; converges in
    2-4 iterations to machine precision for any kh. Raises ValueError for non-positive period or depth.
    """
    T = np.asarray(period, dtype=float)
    h = np.asarray(depth, dtype=float)
    if np.any(~np.isfinite(T)) or np.any(T <= 0):
        raise ValueError("wave period must be positive and finite")
    if np.any(~np.isfinite(h)) or np.any(h <= 0):
        raise ValueError("water depth must be positive and finite")
    omega = 2.0 * np.pi / T
    a = omega ** 2 * h / g                      # k0 h (deep-water wave number times depth)
    x = a / np.tanh(a ** 0.75) ** (2.0 / 3.0)   # Fenton & McKee start, kh
    for _ in range(maxiter):
        th = np.tanh(x)
        f = x * th - a
        df = th + x * (1.0 - th ** 2)
        dx = f / df
        x = x - dx
        if np.all(np.abs(dx) <= tol * np.maximum(x, 1e-300)):
            break
    k = x / h
    return float(k) if np.ndim(k) == 0 else k


def angular_frequency(k, depth, g: float = G):
    """omega = sqrt(g k tanh(k h))."""
    k = np.asarray(k, dtype=float)
    return np.sqrt(g * k * np.tanh(k * np.asarray(depth, dtype=float)))


def wave_length(period, depth, g: float = G):
    """L = 2 pi / k [m]."""
    return 2.0 * np.pi / wave_number(period, depth, g)


def celerity(period, depth, g: float = G):
    """Phase speed c = L / T [m/s]."""
    return wave_length(period, depth, g) / np.asarray(period, dtype=float)


def n_factor(k, depth):
    """n = cg / c = (1 + 2kh / sinh 2kh) / 2 (-> 1 in shallow water, 1/2 in deep water)."""
    kh2 = 2.0 * np.asarray(k, dtype=float) * np.asarray(depth, dtype=float)
    # 2kh/sinh(2kh) -> 1 as kh -> 0; for large kh sinh overflows to inf and the ratio goes to 0 correctly.
    with np.errstate(over="ignore"):
        ratio = np.where(kh2 < 1e-8, 1.0, kh2 / np.sinh(np.where(kh2 < 1e-8, 1.0, kh2)))
    return 0.5 * (1.0 + ratio)


def group_velocity(period, depth, g: float = G):
    """cg = n c [m/s]."""
    k = wave_number(period, depth, g)
    return n_factor(k, depth) * 2.0 * np.pi / (k * np.asarray(period, dtype=float))


def piston_transfer(kh):
    """Biesel piston transfer function H/S = 2 (cosh 2kh - 1)/(sinh 2kh + 2kh) (written 4 sinh^2 kh / (...)
    to avoid cancellation at small kh)."""
    kh = np.asarray(kh, dtype=float)
    with np.errstate(over="ignore", invalid="ignore"):
        r = 4.0 * np.sinh(kh) ** 2 / (np.sinh(2.0 * kh) + 2.0 * kh)
    return np.where(kh > 350.0, 2.0, r)


def flap_transfer(kh):
    """Biesel flap (hinged at the bed) transfer function, S = stroke at the still water line:
    H/S = 4 sinh(kh)/kh * (kh sinh kh - cosh kh + 1)/(sinh 2kh + 2kh)."""
    kh = np.asarray(kh, dtype=float)
    with np.errstate(over="ignore", invalid="ignore"):
        r = 4.0 * np.sinh(kh) / kh * (kh * np.sinh(kh) - np.cosh(kh) + 1.0) / (np.sinh(2.0 * kh) + 2.0 * kh)
    return np.where(kh > 350.0, 2.0 - 2.0 / np.maximum(kh, 1.0), r)


def ursell_number(H, L, depth):
    """U = H L^2 / h^3 (the form used by the Madsen second-order limit)."""
    return np.asarray(H, dtype=float) * np.asarray(L, dtype=float) ** 2 / np.asarray(depth, dtype=float) ** 3


def miche_hmax(L, kh):
    """Miche breaking height H_max = 0.142 L tanh(kh) [m]."""
    return MICHE_COEF * np.asarray(L, dtype=float) * np.tanh(np.asarray(kh, dtype=float))


def stokes2_amplitude(H, k, depth):
    """Amplitude of the bound second harmonic of a second-order Stokes wave [m]:
    a2 = (k H^2 / 16) cosh(kh) (2 + cosh 2kh) / sinh^3(kh)  (= pi H^2/(8L) ...; Dean & Dalrymple eq. 11.38)."""
    k = np.asarray(k, dtype=float)
    kh = k * np.asarray(depth, dtype=float)
    return k * np.asarray(H, dtype=float) ** 2 / 16.0 * np.cosh(kh) * (2.0 + np.cosh(2.0 * kh)) / np.sinh(kh) ** 3


def iribarren(slope, H, T, g: float = G):
    """Surf similarity number xi = tan(alpha)/sqrt(H/L0), L0 = g T^2/(2 pi); slope = tan(alpha)."""
    L0 = g * np.asarray(T, dtype=float) ** 2 / (2.0 * np.pi)
    return np.asarray(slope, dtype=float) / np.sqrt(np.asarray(H, dtype=float) / L0)


def madsen_second_order_amplitude(H, k, depth):
    """Amplitude of the 2 omega term of Madsen's (1971) second-order piston motion [m] (see
    :mod:`solver.waves.piston`): S2 = H^2/(32 h) * (3 cosh kh / sinh^3 kh - 2 / m1), m1 = H/S (Biesel)."""
    h = np.asarray(depth, dtype=float)
    kh = np.asarray(k, dtype=float) * h
    m1 = piston_transfer(kh)
    return np.asarray(H, dtype=float) ** 2 / (32.0 * h) * (3.0 * np.cosh(kh) / np.sinh(kh) ** 3 - 2.0 / m1)


def check_wave(H, T, depth, order: int = 1, g: float = G) -> list[str]:
    """Warnings (plain sentences) for a regular wave a piston is asked to make: Miche breaking, depth-limited
    breaking (H/h > 0.78, McCowan 1894), the Madsen (1971) second-order limit. Empty list when all is well."""
    k = wave_number(T, depth, g)
    L = 2.0 * np.pi / k
    kh = k * depth
    warnings = []
    hmax = float(miche_hmax(L, kh))
    if H > hmax:
        warnings.append(f"wave height H = {H:g} m exceeds the Miche breaking limit 0.142 L tanh(kh) = {hmax:.4g} m "
                        f"(L = {L:.4g} m, kh = {kh:.4g}): the wave breaks at the paddle")
    if H / depth > 0.78:
        warnings.append(f"H/h = {H / depth:.3g} exceeds the depth-limited breaking ratio 0.78")
    U = float(ursell_number(H, L, depth))
    if order == 2 and U >= MADSEN_URSELL_LIMIT:
        warnings.append(f"Ursell number H L^2/h^3 = {U:.4g} is not below 8 pi^2/3 = {MADSEN_URSELL_LIMIT:.4g}: "
                        f"Madsen's (1971) second-order generation is outside its validity range")
    if order == 2:
        s2 = float(madsen_second_order_amplitude(H, k, depth))
        s1 = 0.5 * H / float(piston_transfer(kh))
        if abs(s2) > 0.5 * s1:
            warnings.append(f"second-order paddle amplitude {s2:.4g} m is more than half the first-order one "
                            f"{s1:.4g} m: second-order theory is not an ordered expansion here")
    return warnings


@dataclass
class WaveFacts:
    """Everything :func:`wave_facts` works out for a regular wave made by a piston."""
    H: float
    T: float
    depth: float
    order: int
    omega: float
    k: float
    L: float
    c: float
    cg: float
    n: float
    kh: float
    stroke: float          #: first-order piston stroke S = H / (H/S) [m] (peak to peak), before gainstroke
    stroke2: float         #: amplitude of Madsen's 2 omega paddle term [m] (0 for order 1)
    ursell: float          #: H L^2 / h^3
    miche_hmax: float
    warnings: list[str] = field(default_factory=list)


def wave_facts(H: float, T: float, depth: float, order: int = 1, g: float = G) -> WaveFacts:
    """Wave number, length, celerity, group velocity, piston stroke, Ursell number and warnings for a regular
    wave of height H [m] and period T [s] in depth [m]. Raises ValueError on non-physical input."""
    if order not in (1, 2):
        raise ValueError(f"wave order must be 1 or 2, not {order}")
    if not (np.isfinite(H) and H > 0):
        raise ValueError("wave height must be positive")
    k = wave_number(T, depth, g)
    kh = k * depth
    L = 2.0 * np.pi / k
    c = L / T
    n = float(n_factor(k, depth))
    S = H / float(piston_transfer(kh))
    S2 = float(madsen_second_order_amplitude(H, k, depth)) if order == 2 else 0.0
    return WaveFacts(H=float(H), T=float(T), depth=float(depth), order=order, omega=2 * np.pi / T, k=k, L=L, c=c,
                     cg=n * c, n=n, kh=kh, stroke=S, stroke2=S2, ursell=float(ursell_number(H, L, depth)),
                     miche_hmax=float(miche_hmax(L, kh)), warnings=check_wave(H, T, depth, order, g))
