"""Damping zones: the fluid velocity reduced towards the end of a flume, so waves are absorbed instead of reflected
(DualSPHysics's ``<special><damping><dampingzone>``; Altomare et al. 2017, Coast. Eng. 127:37-54, Sect. 2.4).

A zone is a plane through ``limitmin`` with normal n = (limitmax - limitmin) / |limitmax - limitmin|; the reduction
starts at that plane and grows quadratically up to ``limitmax`` (distance L = |limitmax - limitmin|), then stays at
its maximum for ``overlimit`` metres more. After each full update (Verlet's step, the symplectic corrector) every
fluid particle at signed distance s = n . (x - limitmin) with 0 < s <= L + overlimit has each velocity component
multiplied by

    f_c = max(0, 1 - dt * redumax * min(s / L, 1)^2 * factor_c),    c = x, y, z,

with ``factorxyz`` = (factor_x, factor_y, factor_z) in [0, 1] (default 1). The reduction rate is redumax [1/s] in
the fully damped part: the velocity decays there as exp(-redumax t) in the absence of forces. With ``<domain>``
(zmin, zmax and four points in xy) only the particles inside that vertical prism are damped.

With Verlet (v^{n+1} = v^{n-1} + 2 dt a) the damped velocity enters the update two steps later, so without forces
the velocity decays at about half the rate redumax (each of Verlet's two interleaved sequences is damped once per
2 dt); the symplectic scheme damps at the full rate. DualSPHysics damps the same array at the same place, so a
case gives the same absorption in both codes.

DualSPHysics applies the same law, once per step with the step's dt (JDsDamping, DualSPHysics 5.x); the quadrilateral
of ``<domain>`` is taken here as the convex hull of its four points, in any order. The feature owns no per-particle
array: a scene without damping zones pays nothing.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from solver.features.base import Feature

# columns of the packed zone table the backend kernel reads (one row per zone)
ZONE_COLUMNS = ("px", "py", "pz", "nx", "ny", "nz", "dist", "over", "redumax", "fx", "fy", "fz", "usedomain",
                "zmin", "zmax") + tuple(f"l{i}{c}" for i in range(4) for c in "abc")


@dataclass(frozen=True)
class DampingZone:
    """One damping zone (DualSPHysics's names; see the module docstring). ``domain``: None, or
    (zmin, zmax, ((x1, y1), (x2, y2), (x3, y3), (x4, y4)))."""
    limitmin: tuple
    limitmax: tuple
    overlimit: float = 0.0
    redumax: float = 10.0
    factorxyz: tuple = (1.0, 1.0, 1.0)
    domain: tuple | None = None

    def __post_init__(self):
        vec = np.subtract(self.limitmax, self.limitmin, dtype=float)
        dist = float(np.linalg.norm(vec))
        if not (math.isfinite(dist) and dist > 0):
            raise ValueError("limitmax must differ from limitmin (they give the zone's direction)")
        if not (self.overlimit >= 0 and math.isfinite(self.overlimit)):
            raise ValueError(f"overlimit must be a finite number >= 0, got {self.overlimit}")
        if not (self.redumax >= 0 and math.isfinite(self.redumax)):
            raise ValueError(f"redumax must be a finite number >= 0, got {self.redumax}")
        if len(self.factorxyz) != 3 or not all(0.0 <= f <= 1.0 for f in self.factorxyz):
            raise ValueError(f"factorxyz must be three numbers in [0, 1], got {self.factorxyz}")
        if self.domain is not None:
            zmin, zmax, pts = self.domain
            if not zmin <= zmax:
                raise ValueError(f"domain zmin = {zmin} is above zmax = {zmax}")
            if len(pts) != 4:
                raise ValueError("domain needs four points")
            _hull_lines(pts)

    @property
    def length(self) -> float:
        return float(np.linalg.norm(np.subtract(self.limitmax, self.limitmin, dtype=float)))

    def row(self) -> np.ndarray:
        """The zone as one row of the backend's table (:data:`ZONE_COLUMNS`)."""
        p = np.asarray(self.limitmin, dtype=float)
        L = self.length
        nrm = (np.asarray(self.limitmax, dtype=float) - p) / L
        r = np.zeros(len(ZONE_COLUMNS))
        r[0:3], r[3:6] = p, nrm
        r[6], r[7], r[8] = L, self.overlimit, self.redumax
        r[9:12] = self.factorxyz
        if self.domain is not None:
            zmin, zmax, pts = self.domain
            r[12], r[13], r[14] = 1.0, zmin, zmax
            r[15:27] = np.ravel(_hull_lines(pts))
        return r

    def factor(self, pos, dt):
        """The per-component velocity factors (n, 3) at positions ``pos`` (n, 3) for a step dt (numpy; the
        reference the backend kernel is tested against)."""
        pos = np.atleast_2d(np.asarray(pos, dtype=float))
        p = np.asarray(self.limitmin, dtype=float)
        L = self.length
        nrm = (np.asarray(self.limitmax, dtype=float) - p) / L
        s = (pos - p) @ nrm
        inside = (s > 0) & (s <= L + self.overlimit)
        if self.domain is not None:
            zmin, zmax, pts = self.domain
            lines = _hull_lines(pts)
            inside &= (pos[:, 2] >= zmin) & (pos[:, 2] <= zmax)
            for a, b, c in lines:
                inside &= a * pos[:, 0] + b * pos[:, 1] + c >= 0
        fd = np.minimum(s / L, 1.0)
        red = dt * self.redumax * fd * fd
        f = np.clip(1.0 - red[:, None] * np.asarray(self.factorxyz)[None, :], 0.0, None)
        return np.where(inside[:, None], f, 1.0)


def _hull_lines(pts):
    """The four edges of the convex quadrilateral through ``pts`` (any order) as lines a x + b y + c >= 0 inside."""
    q = np.asarray(pts, dtype=float).reshape(4, 2)
    centre = q.mean(axis=0)
    q = q[np.argsort(np.arctan2(q[:, 1] - centre[1], q[:, 0] - centre[0]))]     # counter-clockwise
    lines = []
    for i in range(4):
        (x0, y0), (x1, y1) = q[i], q[(i + 1) % 4]
        a, b = -(y1 - y0), x1 - x0                      # left normal of a counter-clockwise edge points inside
        c = -(a * x0 + b * y0)
        if a * centre[0] + b * centre[1] + c <= 0:
            raise ValueError("the domain's four points do not form a convex quadrilateral")
        lines.append((a, b, c))
    for a, b, c in lines:                               # convex: every vertex on the inner side of every edge
        if np.any(a * q[:, 0] + b * q[:, 1] + c < -1e-12 * (abs(a) + abs(b)) * (1 + np.abs(q).max())):
            raise ValueError("the domain's four points do not form a convex quadrilateral")
    return lines


class Damping(Feature):
    name = "damping"
    order = 40          # after the boundary model and SPS: it acts on the updated fluid velocities

    def __init__(self, zones):
        self.zones = tuple(zones)
        self.table = np.ascontiguousarray(np.vstack([z.row() for z in self.zones]))

    @classmethod
    def build(cls, sim, inputs):
        zones = tuple(sim.cfg.damping)
        return cls(zones) if zones else None

    def after_update(self, sim, stage: str, dt: float, euler: bool):
        # once per step with the step's dt, after the full update (DualSPHysics: after Verlet / the corrector)
        if stage != "predictor":
            sim.backend.damping(sim.pos, sim.vel, sim.nbound, sim.n, dt, self.table)

    def diagnostics(self, sim) -> dict:
        return {"damping_zones": [dict(limitmin=z.limitmin, limitmax=z.limitmax, overlimit=z.overlimit,
                                       redumax=z.redumax, factorxyz=z.factorxyz, domain=z.domain is not None)
                                  for z in self.zones]}
