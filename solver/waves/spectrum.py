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
  frequencies are not multiples of df and the series does not repeat;
* ``cosstretched``: as stretched, but the bin edges are equal steps of a quarter cosine, f_k = fmin + (fmax - fmin)
  (1 - cos(pi k / 2N)), k = 0..N: narrow bins at the low end, where the peak (at 0.2 of the range) holds the
  energy, widening towards fmax. **Our reading**: DualSPHysics names the option (19_FocusedWaves uses it) but
  publishes no definition, so its component frequencies differ from ours; the spectrum is the same.

Each component has the deterministic amplitude a_i = sqrt(2 S(f_i) df_i) (or, with ``random_amplitude``, that
times a Rayleigh variable: Tucker et al. 1984, a Gaussian sea whose spectrum varies from record to record as a real
sea's does) and a phase drawn uniformly in [0, 2 pi) (``randomseed``: the same seed gives the same series; numpy's generator, so the series differs from
DualSPHysics's for the same seed). The paddle moves each component by the piston transfer function (Biesel):

    X(t) = r(t) sum_i (a_i / m1(k_i h)) sin(omega_i tau + phi_i),   tau = t - start + serieini,

r a half-cosine ramp over ``ramptime`` seconds, m1 = H/S of :func:`solver.waves.theory.piston_transfer`; the target
elevation at distance x is r(t) sum_i a_i cos(omega_i tau + phi_i - k_i x). With ``autofit`` the series start moves
on from ``serieini`` to the first instant within one peak period where the displacement is smallest, so the paddle
starts near its drawn position. Before ``start`` the paddle rests; with ``duration`` > 0 it stops there.

With ``hinge`` (a flap's hinge height above the bed, DualSPHysics's ``<flap_spectrum>``) X is the still-water-level
displacement of a flap and m1 the flap's transfer function (:func:`solver.waves.flap.flap_transfer`).

Order 2 (``waveorder 2``) adds the subharmonic correction: every pair of components (n, m) has a bound long wave at
the difference frequency (Hasselmann 1962) and the paddle moves X2 = Re sum xi2_nm e^{i(w_n - w_m) tau} so that no
free long wave goes with it (Barthel et al. 1983; Schaffer 1996), xi2 from :mod:`solver.waves.second_order` for the
paddle's profile, with the first-order evanescent modes (they change xi2 by 15-70 % for a piston and 35-50 % for a
flap at kh ~ 1), through a transfer function interpolated over the pairs' frequencies. Superharmonics (sum frequencies) are not corrected. Difference frequencies below
SUBHARMONIC_FMIN_COEF fp (periods over 20 Tp) are left out: the paddle displacement they ask for grows as
1/(w_n - w_m), a drift of the paddle over the run, for waves longer than any flume's record. Pairs are kept largest first until they hold
SECOND_ORDER_KEEP of the summed |xi2|^2; X2 is evaluated on a time grid fine enough for its highest kept frequency
(dt = 0.2 / W_max), filled as the run reaches it, and interpolated by cubic Hermite from exact values and slopes.
"""
from __future__ import annotations

import math
from functools import cached_property

import numpy as np

from . import theory
from .piston import ramp_factor

FMIN_COEF, FMAX_COEF = 0.5, 3.0
#: share of the summed |xi2|^2 of all pairs that the kept second-order pairs hold
SECOND_ORDER_KEEP = 0.9999
#: difference frequencies below this times fp are left out of the subharmonic correction
SUBHARMONIC_FMIN_COEF = 0.05
DISCRETIZATIONS = ("regular", "random", "stretched", "cosstretched")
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


def components(Hs, Tp, gamma, n, discretization, seed, random_amplitude=False):
    """(f (n,), df (n,), amplitude (n,), phase (n,)) of the synthesis (module docstring). With
    ``random_amplitude`` each amplitude is also drawn: a_i = sqrt(2 S df) * R_i, R_i Rayleigh with E[R^2] = 1 (the
    complex coefficient of each component a Gaussian variable: Tucker, Challenor & Carter 1984), after the phases,
    so the frequencies and phases of a seed are those of the deterministic series."""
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
    elif discretization == "cosstretched":
        edges = fmin + (fmax - fmin) * (1.0 - np.cos(0.5 * np.pi * np.arange(n + 1) / n))
        df = np.diff(edges)
        f = edges[:-1] + rng.uniform(0.0, 1.0, n) * df
    else:
        left = fmin + width * np.arange(n)
        f = left + (0.5 * width if discretization == "regular" else rng.uniform(0.0, width, n))
        df = np.full(n, width)
    amp = np.sqrt(2.0 * spectrum_density(f, Hs, Tp, gamma) * df)
    phase = rng.uniform(0.0, 2.0 * np.pi, n)
    if random_amplitude:
        amp = amp * np.sqrt(-np.log(1.0 - rng.uniform(0.0, 1.0, n)))    # Rayleigh, mean square 1
    return f, df, amp, phase


class SpectrumMotion:
    """A first-order irregular-wave piston (paddle interface of :mod:`sphcli.run.motion`)."""

    def __init__(self, Hs, Tp, depth, spectrum="jonswap", gamma=3.3, waves=50, discretization="stretched",
                 seed=0, serieini=0.0, autofit=False, ramptime=0.0, start=0.0, duration=0.0,
                 direction=(1.0, 0.0, 0.0), gainstroke=1.0, g=theory.G, end_time=0.0, end_ramp=0.0,
                 order=1, hinge=None, random_amplitude=False):
        if order not in (1, 2):
            raise ValueError(f"wave order must be 1 or 2, not {order}")
        if spectrum not in SPECTRA:
            raise ValueError(f"spectrum must be one of {', '.join(SPECTRA)}, not {spectrum!r}")
        if not (Hs > 0 and Tp > 0 and depth > 0):
            raise ValueError("waveheight, waveperiod and depth must be positive")
        d = np.asarray(direction, dtype=float).reshape(3)
        self.direction = d / np.linalg.norm(d)
        self.Hs, self.Tp, self.depth, self.g = float(Hs), float(Tp), float(depth), float(g)
        self.gamma = 1.0 if spectrum == "pierson-moskowitz" else float(gamma)
        self.spectrum = spectrum
        self.f, self.df, self.amp, self.phase = components(Hs, Tp, self.gamma, int(waves), discretization, seed,
                                                           random_amplitude)
        self.omega = 2.0 * np.pi * self.f
        self.k = np.array([theory.wave_number(1.0 / fi, depth, g) for fi in self.f])
        self.order, self.hinge, self.gainstroke = int(order), hinge, float(gainstroke)
        self.stroke_amp = gainstroke * self.amp / self.transfer(self.k * depth)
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

    def transfer(self, kh):
        """H/S of the paddle: the piston's, or the flap's for a hinge."""
        if self.hinge is None:
            return theory.piston_transfer(kh)
        from .flap import flap_transfer
        return flap_transfer(kh, self.hinge / self.depth)

    def _first(self, tau):
        """First-order displacement and velocity at the times tau, in batches of ~2 M phases (bounded memory)."""
        tau = np.atleast_1d(np.asarray(tau, dtype=float))
        x, v = np.empty_like(tau), np.empty_like(tau)
        rows = max(1, 2_000_000 // len(self.omega))
        va = self.omega * self.stroke_amp
        for lo in range(0, len(tau), rows):
            th = np.outer(tau[lo:lo + rows], self.omega) + self.phase
            x[lo:lo + rows], v[lo:lo + rows] = np.sin(th) @ self.stroke_amp, np.cos(th) @ va
        return x, v

    def _series(self, tau):
        x, v = self._first(tau)
        if self.order == 2:
            x2, v2 = self.second_order.value(tau)
            x, v = x + self.gainstroke * x2, v + self.gainstroke * v2
        return x, v

    @cached_property
    def second_order(self) -> "SubharmonicSeries":
        """The subharmonic series of the components as they are now (built on first use: a focused group sets its
        phases after the base constructor)."""
        from .second_order import PaddleShape
        return SubharmonicSeries(self.amp * np.exp(1j * self.phase), self.omega, self.k,
                                 PaddleShape(self.depth, self.hinge), self.g,
                                 w_min=2.0 * np.pi * SUBHARMONIC_FMIN_COEF / self.Tp)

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
        component strokes); at order 2 plus an estimate of the largest subharmonic displacement."""
        ts = np.linspace(0.0, 200.0 * self.Tp, 40001) + self.serieini
        x, _ = self._first(ts)
        out = float(np.abs(x - self._start_offset).max())
        if self.order == 2:
            out += self.gainstroke * self.second_order.max_estimate(200.0 * self.Tp)
        return out

    # -- what AWAS asks of a paddle signal (solver.waves.awas) -------------------------------------------------------
    @property
    def t_ramp(self) -> float:
        return self.ramptime

    @property
    def T(self) -> float:
        """The peak period: AWAS's drift correction counts its duration in periods (coefperiod)."""
        return self.Tp

    @cached_property
    def amp1(self) -> float:
        """A first-order paddle amplitude for AWAS's drift limit (coefstroke times it): 2 x the rms displacement of
        the first-order series (the significant amplitude of a narrow-band signal), sampled over 200 Tp."""
        ts = np.linspace(0.0, 200.0 * self.Tp, 20001) + self.serieini
        return float(2.0 * self._first(ts)[0].std())

    def peak_velocity(self) -> float:
        """The largest |paddle velocity| of the first-order series over 200 Tp, sampled at Tp/100."""
        ts = np.arange(0.0, 200.0 * self.Tp, self.Tp / 100.0) + self.serieini
        return float(np.abs(self._first(ts)[1]).max())

    def peak_acceleration(self) -> float:
        """The largest |paddle acceleration| of the first-order series over 200 Tp (AWAS's reference for limitace),
        sampled at Tp/100."""
        ts = np.arange(0.0, 200.0 * self.Tp, self.Tp / 100.0) + self.serieini
        acc = np.empty_like(ts)
        rows = max(1, 2_000_000 // len(self.omega))
        aa = self.omega ** 2 * self.stroke_amp
        for lo in range(0, len(ts), rows):
            acc[lo:lo + rows] = -np.sin(np.outer(ts[lo:lo + rows], self.omega) + self.phase) @ aa
        return float(np.abs(acc).max())

    def target_elevation(self, x, t, order=None):
        """Linear elevation the series aims at, at distance x [m] in front of the paddle's rest face; ``order`` 2
        (default the motion's order) adds the bound long waves of the subharmonic correction."""
        s = self._local(t)
        if s <= 0:
            return 0.0
        r, _, _ = ramp_factor(s, self.ramptime)
        th = self.omega * (s + self.serieini) + self.phase - self.k * float(x)
        eta = (self.amp * np.cos(th)).sum()
        if (self.order if order is None else int(order)) == 2 and self.order == 2:
            eta += self.second_order.bound_elevation(float(x), s + self.serieini)
        # (the start ramp only: a group's end ramp acts after its waves have left the paddle)
        return float(r * eta)

    def target_velocity(self, x, z, t):
        """(u, w) [m/s] of the linear series at distance x and height z above the still-water level (ramped);
        the bound long waves' velocities are not included. DualSPHysics's savemotion zpos."""
        s = self._local(t)
        if s <= 0:
            return 0.0, 0.0
        r, _, _ = ramp_factor(s, self.ramptime)
        th = self.omega * (s + self.serieini) + self.phase - self.k * float(x)
        kh = self.k * self.depth
        zz = self.k * (float(z) + self.depth)
        # cosh(k(z+h))/sinh(kh) without overflow for the short components
        ch = (np.exp(zz - kh) + np.exp(-zz - kh)) / (1.0 - np.exp(-2.0 * kh))
        sh = (np.exp(zz - kh) - np.exp(-zz - kh)) / (1.0 - np.exp(-2.0 * kh))
        aw = self.amp * self.omega
        return float(r * (aw * ch * np.cos(th)).sum()), float(r * (aw * sh * np.sin(th)).sum())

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
        self.stroke_amp = self.gainstroke * self.amp / self.transfer(self.k * depth)

    def max_excursion(self) -> float:
        """The largest |displacement| of the whole motion (sampled to the end of the paddle's motion or 3 t_f)."""
        t1 = self.t_end if math.isfinite(self.t_end) else 3.0 * self.t_focus
        ts = np.linspace(self.start, t1, 20001)
        return float(max(abs(self.displacement(t)) for t in ts))


class SubharmonicSeries:
    """X2(tau) = Re sum_p xi_p e^{i W_p tau} over the kept difference-frequency pairs of components with complex
    amplitudes ``a`` (module docstring), and the bound long waves Re sum_p eta_p e^{i(W_p tau - K_p x)}."""

    def __init__(self, a, omega, k, shape, g=theory.G, keep=SECOND_ORDER_KEEP, w_min=0.0):
        from .second_order import SubharmonicTransfer, bound_waves
        a, omega, k = np.asarray(a), np.asarray(omega, dtype=float), np.asarray(k, dtype=float)
        amag = np.abs(a)
        floor = 1e-4 * amag.max() ** 2             # pairs below it hold < 1e-8 of the largest pair's power
        I, J = [], []
        for i in range(1, len(a)):                 # pairs (i, j), j < i: w_i > w_j (frequencies are sorted)
            j = np.nonzero((amag[:i] * amag[i] >= floor) & (omega[i] - omega[:i] >= w_min))[0]
            I.append(np.full(len(j), i)), J.append(j)
        I = np.concatenate(I) if I else np.zeros(0, dtype=int)
        J = np.concatenate(J) if J else np.zeros(0, dtype=int)
        self.pairs_total = self.pairs_kept = 0
        self.kept_share, self.dt = 1.0, 1.0
        self.W = self.K = np.zeros(0)
        self.xi = self.eta = np.zeros(0, dtype=complex)
        if len(I) == 0:
            return
        self.transfer = SubharmonicTransfer(shape, omega.min(), omega.max(), max(w_min, 1e-3 * omega.min()),
                                            omega.max() - omega.min(), g=g, pairs=len(I))
        W, K = omega[I] - omega[J], k[I] - k[J]
        eta, xi = np.empty(len(I), dtype=complex), np.empty(len(I), dtype=complex)
        for lo in range(0, len(I), 65536):         # batches: bounded temporaries for 10^5-10^6 pairs
            i, j = I[lo:lo + 65536], J[lo:lo + 65536]
            eta[lo:lo + 65536] = bound_waves(a[i], omega[i], k[i], a[j], omega[j], k[j], shape.depth, "diff", g)[2]
        for lo in range(0, len(I), 65536):         # the transfer's grid (or each pair, when few)
            s = slice(lo, lo + 65536)
            xi[s] = self.transfer(omega[J[s]], W[s]) / (1j * W[s]) * a[I[s]] * np.conj(a[J[s]])
        order = np.argsort(-np.abs(xi))
        power = np.abs(xi[order]) ** 2
        cum = np.cumsum(power)
        nkeep = int(np.searchsorted(cum, keep * cum[-1]) + 1)
        sel = order[:nkeep]
        self.W, self.K, self.xi, self.eta = W[sel], K[sel], xi[sel], eta[sel]
        self.pairs_total, self.pairs_kept = len(W), nkeep
        self.kept_share = float(cum[nkeep - 1] / cum[-1])
        self.dt = 0.2 / float(self.W.max())
        self._paddle = GridSum(self.W, self.xi, self.dt)
        self._bound = {}                           # GridSum of the bound elevation, by x

    def _exact(self, tau):
        """(X2, dX2/dtau) summed pair by pair at the times tau, in batches that bound the memory (~64 MB)."""
        tau = np.atleast_1d(np.asarray(tau, dtype=float))
        x, v = np.empty_like(tau), np.empty_like(tau)
        rows = max(1, 4_000_000 // max(1, len(self.W)))
        wxi = 1j * self.W * self.xi
        for lo in range(0, len(tau), rows):
            e = np.exp(1j * np.multiply.outer(tau[lo:lo + rows], self.W))
            x[lo:lo + rows], v[lo:lo + rows] = (e @ self.xi).real, (e @ wxi).real
        return x, v

    def value(self, tau):
        """(X2, dX2/dtau) at the times tau >= 0 (cubic Hermite on the grid, see :class:`GridSum`)."""
        tau = np.atleast_1d(np.asarray(tau, dtype=float))
        if len(self.W) == 0:
            return np.zeros_like(tau), np.zeros_like(tau)
        return self._paddle.value(tau)

    def max_estimate(self, duration: float, share: float = 0.99, samples: int = 2000) -> float:
        """An estimate of max |X2| over [0, duration]: the largest pairs holding ``share`` of the power, summed
        exactly at ``samples`` instants (cheap enough for the facts at gencase)."""
        if len(self.W) == 0:
            return 0.0
        key = (float(duration), float(share), int(samples))
        cache = self.__dict__.setdefault("_max_cache", {})
        if key in cache:
            return cache[key]
        p = np.abs(self.xi) ** 2                  # already sorted, largest first
        n = int(np.searchsorted(np.cumsum(p), share * p.sum()) + 1)
        e, step = self.xi[:n].copy(), np.exp(1j * self.W[:n] * duration / samples)
        best = 0.0
        for _ in range(samples + 1):
            best = max(best, abs(e.real.sum()))
            e *= step
        cache[key] = best
        return best

    def bound_elevation(self, x: float, tau: float) -> float:
        """Bound long-wave elevation at distance x in front of the paddle."""
        if len(self.W) == 0:
            return 0.0
        if x not in self._bound:
            self._bound[x] = GridSum(self.W, self.eta * np.exp(-1j * self.K * x), self.dt)
        return float(self._bound[x].value(np.atleast_1d(float(tau)))[0][0])


class GridSum:
    """f(tau) = Re sum_p c_p e^{i W_p tau} and its derivative on a grid of step dt, filled CHUNK samples at a time
    on first use (so the cost follows the simulated time), cubic Hermite in between from exact values and slopes
    (relative error ~ (W dt)^4 / 384: below 1e-5 for dt = 0.2 / W_max)."""

    CHUNK = 512

    def __init__(self, W, c, dt: float):
        self.W, self.c, self.dt = W, c, float(dt)
        self._grid = {}

    def _chunk(self, n: int):
        """Samples n*CHUNK .. (n+1)*CHUNK: one complex exponential per term, then the phase advanced by a
        multiplication per sample (exact to round-off over a chunk, ~20x cheaper than an exp per sample)."""
        if n not in self._grid:
            m = self.CHUNK + 1
            e = np.exp(1j * self.W * (n * self.CHUNK * self.dt)) * self.c
            step = np.exp(1j * self.W * self.dt)
            iw = 1j * self.W
            x, v = np.empty(m), np.empty(m)
            for q in range(m):
                x[q] = e.real.sum()
                v[q] = (iw * e).real.sum()
                e *= step
            self._grid[n] = (x, v)
        return self._grid[n]

    def value(self, tau):
        """(f, df/dtau) at the times tau >= 0 (array)."""
        dt = self.dt
        s = np.maximum(tau, 0.0) / dt
        i = np.floor(s).astype(np.int64)
        u = s - i
        x0, x1, v0, v1 = (np.empty_like(s) for _ in range(4))
        for n in np.unique(i // self.CHUNK):
            sel = (i // self.CHUNK) == n
            r = i[sel] - n * self.CHUNK
            gx, gv = self._chunk(int(n))
            x0[sel], x1[sel], v0[sel], v1[sel] = gx[r], gx[r + 1], gv[r] * dt, gv[r + 1] * dt
        h00, h10, h01, h11 = 2*u**3 - 3*u**2 + 1, u**3 - 2*u**2 + u, -2*u**3 + 3*u**2, u**3 - u**2
        d00, d10, d01, d11 = 6*u**2 - 6*u, 3*u**2 - 4*u + 1, -6*u**2 + 6*u, 3*u**2 - 2*u
        return (h00 * x0 + h10 * v0 + h01 * x1 + h11 * v1,
                (d00 * x0 + d10 * v0 + d01 * x1 + d11 * v1) / dt)
