"""Irregular waves from a piston, first order (DualSPHysics's ``<piston_spectrum>``): a JONSWAP or Pierson-Moskowitz
spectrum made into a sum of N regular components with random phases.

Spectrum (frequency f [Hz], peak fp = 1/Tp), scaled so that its zeroth moment is m0 = Hs^2 / 16:

    S(f) ~ f^-5 exp(-1.25 (fp/f)^4) gamma^r,   r = exp(-(f - fp)^2 / (2 sigma^2 fp^2)),

sigma = 0.07 below the peak and 0.09 above (JONSWAP, Hasselmann et al. 1973, gamma = ``peakcoef``, 3.3 by
default); gamma = 1 is Pierson-Moskowitz (1964). Components cover [FMIN_COEF fp, FMAX_COEF fp] (0.5 to 3 fp:
the spectrum outside holds about 0.3 % of m0 for gamma 3.3) in N bins (``waves``), by ``discretization``:

* ``regular``: equal bins, each component at its bin's centre (the series repeats after 1/df);
* ``random``: N frequencies drawn uniformly in the range (sorted), each bin from midpoint to midpoint;
* ``stretched`` (DualSPHysics's default): equal bins, each component at a random place inside its own bin, so the
  frequencies are not multiples of df and the series does not repeat.

Each component has the deterministic amplitude a_i = sqrt(2 S(f_i) df_i) and a phase drawn uniformly in
[0, 2 pi) (``randomseed``: the same seed gives the same series; numpy's generator, so the series differs from
DualSPHysics's for the same seed). The paddle moves each component by the piston transfer function (Biesel):

    X(t) = r(t) sum_i (a_i / m1(k_i h)) sin(omega_i tau + phi_i),   tau = t - start + serieini,

r a half-cosine ramp over ``ramptime`` seconds, m1 = H/S of :func:`solver.waves.theory.piston_transfer`; the target
elevation at distance x is r(t) sum_i a_i cos(omega_i tau + phi_i - k_i x). With ``autofit`` the series start moves
on from ``serieini`` to the first instant within one peak period where the displacement is smallest, so the paddle
starts near its drawn position. Before ``start`` the paddle rests; with ``duration`` > 0 it stops there.
Second-order generation (Barthel et al. 1983, Schaffer 1996) is not implemented.
"""
from __future__ import annotations

import math
from functools import cached_property

import numpy as np

from . import theory
from .piston import ramp_factor

FMIN_COEF, FMAX_COEF = 0.5, 3.0
DISCRETIZATIONS = ("regular", "random", "stretched")
SPECTRA = ("jonswap", "pierson-moskowitz")


def spectrum_density(f, Hs: float, Tp: float, gamma: float = 3.3):
    """JONSWAP density S(f) [m^2/Hz] with m0 = Hs^2/16 over [FMIN_COEF fp, FMAX_COEF fp] (gamma 1: PM)."""
    fp = 1.0 / Tp
    f = np.asarray(f, dtype=float)

    def shape(ff):
        sigma = np.where(ff <= fp, 0.07, 0.09)
        r = np.exp(-((ff - fp) ** 2) / (2.0 * sigma ** 2 * fp ** 2))
        with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
            s = ff ** -5.0 * np.exp(-1.25 * (fp / ff) ** 4) * gamma ** r
        return np.where(ff > 0, s, 0.0)

    grid = np.linspace(FMIN_COEF * fp, FMAX_COEF * fp, 20001)
    m0 = np.trapezoid(shape(grid), grid) if hasattr(np, "trapezoid") else np.trapz(shape(grid), grid)
    return shape(f) * (Hs ** 2 / 16.0) / m0


def components(Hs, Tp, gamma, n, discretization, seed):
    """(f (n,), df (n,), amplitude (n,), phase (n,)) of the synthesis (module docstring)."""
    if discretization not in DISCRETIZATIONS:
        raise ValueError(f"discretization must be one of {', '.join(DISCRETIZATIONS)}, not {discretization!r}")
    if n < 1:
        raise ValueError("at least one wave component")
    rng = np.random.default_rng(seed)
    fp = 1.0 / Tp
    fmin, fmax = FMIN_COEF * fp, FMAX_COEF * fp
    width = (fmax - fmin) / n
    if discretization == "random":
        f = np.sort(rng.uniform(fmin, fmax, n))
        edges = np.concatenate([[fmin], 0.5 * (f[1:] + f[:-1]), [fmax]])
        df = np.diff(edges)
    else:
        left = fmin + width * np.arange(n)
        f = left + (0.5 * width if discretization == "regular" else rng.uniform(0.0, width, n))
        df = np.full(n, width)
    amp = np.sqrt(2.0 * spectrum_density(f, Hs, Tp, gamma) * df)
    phase = rng.uniform(0.0, 2.0 * np.pi, n)
    return f, df, amp, phase


class SpectrumMotion:
    """A first-order irregular-wave piston (paddle interface of :mod:`sphcli.run.motion`)."""

    def __init__(self, Hs, Tp, depth, spectrum="jonswap", gamma=3.3, waves=50, discretization="stretched",
                 seed=0, serieini=0.0, autofit=False, ramptime=0.0, start=0.0, duration=0.0,
                 direction=(1.0, 0.0, 0.0), gainstroke=1.0, g=theory.G, end_time=0.0, end_ramp=0.0):
        if spectrum not in SPECTRA:
            raise ValueError(f"spectrum must be one of {', '.join(SPECTRA)}, not {spectrum!r}")
        if not (Hs > 0 and Tp > 0 and depth > 0):
            raise ValueError("waveheight, waveperiod and depth must be positive")
        d = np.asarray(direction, dtype=float).reshape(3)
        self.direction = d / np.linalg.norm(d)
        self.Hs, self.Tp, self.depth, self.g = float(Hs), float(Tp), float(depth), float(g)
        self.gamma = 1.0 if spectrum == "pierson-moskowitz" else float(gamma)
        self.spectrum = spectrum
        self.f, self.df, self.amp, self.phase = components(Hs, Tp, self.gamma, int(waves), discretization, seed)
        self.omega = 2.0 * np.pi * self.f
        self.k = np.array([theory.wave_number(1.0 / fi, depth, g) for fi in self.f])
        self.stroke_amp = gainstroke * self.amp / theory.piston_transfer(self.k * depth)
        self.start, self.ramptime = float(start), float(ramptime)
        self.t_end = self.start + duration if duration > 0 else math.inf
        # an end ramp (focused waves' fmovtime/fmovramp): the signal goes back to 0 by end_time, then rests
        self.end_time, self.end_ramp = float(end_time), float(end_ramp)
        if self.end_time > 0:
            self.t_end = min(self.t_end, self.end_time)
        self.serieini = float(serieini)
        if autofit:
            ts = self.serieini + np.linspace(0.0, self.Tp, 2001)
            self.serieini = float(ts[np.argmin(np.abs(self._series(ts)[0]))])

    def _series(self, tau):
        tau = np.atleast_1d(np.asarray(tau, dtype=float))
        th = np.outer(tau, self.omega) + self.phase
        return np.sin(th) @ self.stroke_amp, (np.cos(th) * self.omega) @ self.stroke_amp

    @cached_property
    def _start_offset(self) -> float:
        """The series' value at its start, taken off when there is no ramp so the paddle starts where drawn
        (computed once, on first use: a subclass sets its phases in its own constructor)."""
        return 0.0 if self.ramptime > 0 else float(self._series(self.serieini)[0][0])

    def _local(self, t):
        return min(float(t), self.t_end) - self.start

    def _end_factor(self, t):
        """(factor, its derivative) of the end ramp: 1 until end_time - end_ramp, half-cosine to 0 at end_time."""
        if self.end_time <= 0:
            return 1.0, 0.0
        t = min(float(t), self.end_time)
        if self.end_ramp <= 0:
            return (1.0, 0.0) if t < self.end_time else (0.0, 0.0)
        u = (t - (self.end_time - self.end_ramp)) / self.end_ramp
        if u <= 0:
            return 1.0, 0.0
        if u >= 1:
            return 0.0, 0.0
        return 0.5 * (1.0 + math.cos(math.pi * u)), -0.5 * math.pi / self.end_ramp * math.sin(math.pi * u)

    def displacement(self, t) -> float:
        s = self._local(t)
        if s <= 0:
            return 0.0
        r, _, _ = ramp_factor(s, self.ramptime)
        r = r * self._end_factor(t)[0]
        x, _ = self._series(s + self.serieini)
        return float(r * x[0] - self._start_offset)

    def velocity(self, t) -> float:
        s = self._local(t)
        if s <= 0 or float(t) >= self.t_end:
            return 0.0
        r, dr, _ = ramp_factor(s, self.ramptime)
        e, de = self._end_factor(t)
        r, dr = r * e, dr * e + r * de
        x, v = self._series(s + self.serieini)
        return float(dr * x[0] + r * v[0])

    def max_excursion(self) -> float:
        """The largest |displacement| over the first 200 peak periods, sampled (never above the sum of the
        component strokes)."""
        ts = np.linspace(0.0, 200.0 * self.Tp, 40001) + self.serieini
        x, _ = self._series(ts)
        return float(np.abs(x - self._start_offset).max())

    def target_elevation(self, x, t):
        """Linear elevation the series aims at, at distance x [m] in front of the paddle's rest face."""
        s = self._local(t)
        if s <= 0:
            return 0.0
        r, _, _ = ramp_factor(s, self.ramptime)
        th = self.omega * (s + self.serieini) + self.phase - self.k * float(x)
        # (the start ramp only: a group's end ramp acts after its waves have left the paddle)
        return float(r * (self.amp * np.cos(th)).sum())

    def density(self, f):
        return spectrum_density(f, self.Hs, self.Tp, self.gamma)


class FocusedMotion(SpectrumMotion):
    """A focused wave group from a piston, first order (DualSPHysics's ``<piston_focused>``): the spectrum's
    components all crest together at ``xf`` (distance in front of the paddle's rest face) at the focus time t_f.

    Amplitudes follow NewWave (Tromans et al. 1991): a_i = A S(f_i) df_i / sum_j S(f_j) df_j, so the linear crest
    at the focus is A, the expected largest crest of ``nwaves`` waves of the sea state, A = sqrt(2 m0 ln nwaves)
    (Rayleigh; DualSPHysics's ``maxwaveh nwaves``, default 1000: A = 0.93 Hs). Phases phi_i = fphase - omega_i t_f +
    k_i xf put every component's crest (phase ``fphase``) at (xf, t_f). t_f = start + fpretime + xf / cg(f_max):
    the slowest component, at the top of the frequency range, needs xf / cg to reach the focus (fpretime, default
    5 s, is the extra lead time). The paddle's motion ramps in over ``ramptime`` and, with ``fmovtime`` > 0, back to
    rest over the ``fmovramp`` seconds before fmovtime."""

    def __init__(self, Hs, Tp, depth, xf, fphase_deg=0.0, nwaves=1000, fpretime=5.0, fmovtime=0.0, fmovramp=0.0,
                 **kw):
        kw.setdefault("discretization", "regular")
        super().__init__(Hs, Tp, depth, end_time=fmovtime, end_ramp=fmovramp, **kw)
        if not nwaves > 1:
            raise ValueError("maxwaveh nwaves must be more than 1")
        m0 = self.Hs ** 2 / 16.0
        self.crest = math.sqrt(2.0 * m0 * math.log(nwaves))
        w = self.density(self.f) * self.df
        self.amp = self.crest * w / w.sum()
        self.xf = float(xf)
        cg_min = theory.group_velocity(1.0 / self.f[-1], depth, self.g)
        self.t_focus = self.start + float(fpretime) + self.xf / cg_min
        self.fphase = math.radians(fphase_deg)
        # tau at the focus: t_f - start + serieini (serieini 0 for a focused group)
        tau_f = self.t_focus - self.start + self.serieini
        self.phase = self.fphase - self.omega * tau_f + self.k * self.xf
        self.stroke_amp = kw.get("gainstroke", 1.0) * self.amp / theory.piston_transfer(self.k * depth)

    def max_excursion(self) -> float:
        """The largest |displacement| of the whole motion (sampled to the end of the paddle's motion or 3 t_f)."""
        t1 = self.t_end if math.isfinite(self.t_end) else 3.0 * self.t_focus
        ts = np.linspace(self.start, t1, 20001)
        return float(max(abs(self.displacement(t)) for t in ts))
