"""Solitary waves from a piston (DualSPHysics's ``<piston_solitary>``): one or several waves in one series.

Each wave is a sech^2 profile travelling at celerity c over still water of depth h,

    eta(x, t) = H sech^2(theta),   theta = k (c tau - x),   tau = t - t_c,

with k and c of the chosen theory (DualSPHysics's ``theory`` numbers):

* 1, Rayleigh (Serre 1953): k = sqrt(3 H / (4 h^2 (h + H))), c = sqrt(g (h + H));
* 2, Boussinesq (Goring 1978): k = sqrt(3 H / (4 h^3)), c = sqrt(g (h + H));
* 3, KdV (first order, as in Clamond & Germain 1999): k = sqrt(3 H / (4 h^3)), c = sqrt(g h) (1 + H / (2 h)).

The paddle moves with the depth-averaged velocity of the wave at its face (Goring 1978), dX/dt = c eta / (h + eta),
which integrates in closed form (d theta/dt = k c h / (h + eta), so dX/d theta = eta / (k h)):

    X(t) = (H / (k h)) tanh(k (c tau - X(t))),

an implicit equation with one root (its right side decreases in X), solved by Newton's method. The stroke is
S = 2 H / (k h). The motion lasts ``durationcoef`` times Goring's duration T = (2 / (k c)) (3.8 + H / h), the time
in which theta sweeps +-3.8 (eta above 0.2 % of H) while the paddle moves S; the crest passes the paddle's mean
position at t_c = start + T / 2. The paddle starts where it is drawn: the displacement is X(t) - X(start), and it
stays at its end position after the motion.

Several waves (``waves`` > 1): wave i starts at start_{i-1} + startcoef_i T_{i-1} (startcoef 1 by default: one
after the other), with its own height; the paddle's displacement and velocity are the sums of the waves'. When waves
overlap in time (startcoef < 1) the sum is the linear superposition of their paddle motions, an approximation of
the nonlinear generation (as in DualSPHysics's CaseTripleSolitaryWave, startcoef 0.6).

Validity: the breaking limit of McCowan (1894), H/h <= 0.78, bounds every theory; Boussinesq and KdV are
weakly nonlinear (H/h up to about 0.3 here; beyond it use Rayleigh), see :func:`solitary_warnings`.
"""
from __future__ import annotations

import math

import numpy as np

from . import theory as _theory

THEORIES = {1: "Rayleigh (Serre 1953)", 2: "Boussinesq (Goring 1978)", 3: "KdV (Clamond & Germain 1999)"}
MCCOWAN = 0.78              # H/h at which a solitary wave breaks (McCowan 1894)
WEAK_LIMIT = 0.3            # H/h beyond which the weakly nonlinear theories (2, 3) lose accuracy


def solitary_k_c(H: float, depth: float, theory: int, g: float = _theory.G) -> tuple[float, float]:
    """Wave number k [1/m] and celerity c [m/s] of the sech^2 profile for a theory (see the module docstring)."""
    h = depth
    if theory == 1:
        return math.sqrt(3.0 * H / (4.0 * h * h * (h + H))), math.sqrt(g * (h + H))
    if theory == 2:
        return math.sqrt(3.0 * H / (4.0 * h ** 3)), math.sqrt(g * (h + H))
    if theory == 3:
        return math.sqrt(3.0 * H / (4.0 * h ** 3)), math.sqrt(g * h) * (1.0 + H / (2.0 * h))
    raise ValueError(f"solitary wave theory must be 1, 2 or 3, not {theory}")


def solitary_warnings(H: float, depth: float, theory: int) -> list[str]:
    r = H / depth
    out = []
    if theory in (2, 3) and r > WEAK_LIMIT:
        out.append(f"H/h = {r:.3g} is beyond the weakly nonlinear range of the {THEORIES[theory]} theory "
                   f"(about {WEAK_LIMIT}); the Rayleigh theory (1) is closer to the fully nonlinear wave there")
    return out


class SolitaryWave:
    """One solitary wave of a paddle series: ``displacement(t)``, ``velocity(t)`` (scalars), ``elevation(x, t)``
    (the target wave at distance x in front of the paddle's rest face)."""

    def __init__(self, H: float, depth: float, theory: int = 2, start: float = 0.0, durationcoef: float = 1.0,
                 g: float = _theory.G):
        if not (H > 0 and depth > 0):
            raise ValueError("wave height and depth must be positive")
        if H / depth > MCCOWAN:
            raise ValueError(f"H/h = {H / depth:.3g} is above McCowan's breaking limit {MCCOWAN}: the solitary wave "
                             f"would break at the paddle")
        if not durationcoef > 0:
            raise ValueError("durationcoef must be positive")
        self.H, self.depth, self.theory, self.start = float(H), float(depth), int(theory), float(start)
        self.g = float(g)
        self.k, self.c = solitary_k_c(self.H, self.depth, self.theory, self.g)
        self.amp = self.H / (self.k * self.depth)          # X = amp tanh(theta): half the stroke
        self.stroke = 2.0 * self.amp
        self.period = 2.0 / (self.k * self.c) * (3.8 + self.H / self.depth)
        self.duration = durationcoef * self.period
        self.t_crest = self.start + 0.5 * self.duration
        self.t_end = self.start + self.duration
        self.x_start = self._x(self.start)

    def _x(self, t: float) -> float:
        """Root of X = amp tanh(k (c tau - X)), tau = t - t_crest (Newton; f' >= 1, so it converges fast)."""
        tau = t - self.t_crest
        a, k, c = self.amp, self.k, self.c
        x = a * math.tanh(k * c * tau)
        for _ in range(50):
            th = math.tanh(k * (c * tau - x))
            f = x - a * th
            step = f / (1.0 + a * k * (1.0 - th * th))
            x -= step
            if abs(step) < 1e-15 * (1.0 + abs(x)):
                break
        return x

    def _state(self, t: float) -> tuple[float, float]:
        if t <= self.start:
            return 0.0, 0.0
        moving = t < self.t_end
        te = t if moving else self.t_end
        x = self._x(te)
        if not moving:
            return x - self.x_start, 0.0
        th = self.k * (self.c * (te - self.t_crest) - x)
        eta = self.H / math.cosh(th) ** 2
        return x - self.x_start, self.c * eta / (self.depth + eta)

    def elevation(self, x, t):
        """eta at distance x [m] in front of the paddle's rest face at time t (the target wave, free propagation)."""
        tau = np.asarray(t, dtype=float) - self.t_crest
        th = self.k * (self.c * tau - (np.asarray(x, dtype=float) + self.x_start))
        return self.H / np.cosh(th) ** 2

    def crest_time(self, x: float) -> float:
        """When the target crest passes distance x in front of the paddle's rest face."""
        return self.t_crest + (x + self.x_start) / self.c


class SolitaryMotion:
    """A paddle series of solitary waves along ``direction`` (the paddle interface of :mod:`sphcli.run.motion`)."""

    forward_only = True         # the displacement goes from 0 to max_excursion() along direction, never back

    def __init__(self, heights, depth: float, theory: int = 2, start: float = 0.0, durationcoef: float = 1.0,
                 startcoefs=None, direction=(1.0, 0.0, 0.0), g: float = _theory.G):
        heights = [float(h) for h in heights]
        if not heights:
            raise ValueError("at least one wave height")
        startcoefs = list(startcoefs or [1.0] * (len(heights) - 1))
        if len(startcoefs) != len(heights) - 1:
            raise ValueError("one start coefficient per wave after the first")
        d = np.asarray(direction, dtype=float).reshape(3)
        nd = float(np.linalg.norm(d))
        if not (math.isfinite(nd) and nd > 0):
            raise ValueError("piston direction must be a non-zero vector")
        self.direction = d / nd
        self.waves = []
        t0 = float(start)
        for i, H in enumerate(heights):
            if i:
                if not startcoefs[i - 1] >= 0:
                    raise ValueError(f"startcoef{i + 1} must not be negative")
                t0 = self.waves[-1].start + startcoefs[i - 1] * self.waves[-1].duration
            self.waves.append(SolitaryWave(H, depth, theory, t0, durationcoef, g))
        self.depth, self.theory = float(depth), int(theory)
        self.t_end = max(w.t_end for w in self.waves)

    def max_excursion(self) -> float:
        return sum(w.stroke for w in self.waves)

    def displacement(self, t) -> float:
        return sum(w._state(float(t))[0] for w in self.waves)

    def velocity(self, t) -> float:
        return sum(w._state(float(t))[1] for w in self.waves)

    def peak_velocity(self) -> float:
        """Largest paddle speed of the series (sampled), for the facts gencase prints."""
        ts = np.linspace(self.waves[0].start, self.t_end, 4001)
        return float(max(self.velocity(t) for t in ts))

    def elevation(self, x, t):
        """Sum of the target waves at distance x in front of the paddle's rest face (a linear sum: for separated
        waves it is each wave's profile)."""
        return sum(w.elevation(x, t) for w in self.waves)
