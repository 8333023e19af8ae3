"""``<geometry><definition>`` and the particle lattice that the draw commands paint.

``<definition dp="..."><pointref x y z/><pointmin .../><pointmax .../></definition>``: lattice nodes are
pointref + (i, j, k) dp, kept only inside [pointmin, pointmax]. The case is 2D when pointmin.y == pointmax.y; the
lattice then has the single plane y = pointmin.y (DualSPHysics's ``data2dposy``).

The painted state is sparse: a list of (int64 node key, mk) chunks in drawing order; the last command that touched a
node wins (:meth:`Canvas.resolve`). A key packs the node's indices relative to the lowest node of the domain, so
sorting by key orders nodes x-slowest, z-fastest, which is also the order GenCase numbers particles inside an mk
block. This keeps memory proportional to what is drawn (3D-friendly); only fillbox builds a dense grid, over its own
box.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from sphcli.casedef.xmlutil import Ctx

EPS = 1e-6          # tolerance in lattice units: a node within 1e-6 dp of a shape's limit is inside it


@dataclass
class Definition:
    dp: float
    pointref: tuple
    pointmin: tuple
    pointmax: tuple
    line: int | None = None

    @property
    def data2d(self) -> bool:
        return self.pointmin[1] == self.pointmax[1]

    @property
    def data2dposy(self) -> float:
        return self.pointmin[1]


def parse_definition(geometry_elem, ctx: Ctx) -> Definition:
    d = ctx.child(geometry_elem, "definition", required=True)
    ctx.check_children(d, {"pointref", "pointmin", "pointmax"})
    if d.get("dp") is None:
        raise ctx.error(d, "missing attribute 'dp' (the particle spacing)")
    dp = ctx.float_attr(d, "dp")
    if not dp > 0 or not math.isfinite(dp):
        raise ctx.error(d, f"dp must be a positive number, got {d.get('dp')!r}")
    ref_e = ctx.child(d, "pointref")
    pmin_e = ctx.child(d, "pointmin", required=True)
    pmax_e = ctx.child(d, "pointmax", required=True)
    ref = ctx.point(ref_e) if ref_e is not None else (0.0, 0.0, 0.0)
    pmin, pmax = ctx.point(pmin_e), ctx.point(pmax_e)
    for a, name in enumerate("xyz"):
        if pmin[a] > pmax[a]:
            raise ctx.error(pmin_e, f"pointmin.{name}={pmin[a]:g} is above pointmax.{name}={pmax[a]:g} "
                                    f"(line {pmax_e.sourceline})")
    return Definition(dp, ref, pmin, pmax, d.sourceline)


class Lattice:
    """Index arithmetic of the node lattice of a :class:`Definition`."""

    def __init__(self, d: Definition):
        self.dp = d.dp
        self.ref = np.array(d.pointref, dtype=np.float64)
        self.data2d = d.data2d
        self.posy = d.data2dposy
        lo = np.array([math.ceil((d.pointmin[a] - d.pointref[a]) / d.dp - EPS) for a in range(3)], dtype=np.int64)
        hi = np.array([math.floor((d.pointmax[a] - d.pointref[a]) / d.dp + EPS) for a in range(3)], dtype=np.int64)
        if self.data2d:
            lo[1] = hi[1] = 0
        self.lo, self.hi = lo, hi
        self.shape = np.maximum(hi - lo + 1, 0)

    # node index <-> coordinate ---------------------------------------------------------------------------------
    def index_range(self, axis: int, vmin: float, vmax: float) -> tuple[int, int]:
        """Inclusive node index range covering [vmin, vmax] on an axis, clipped to the domain (may be empty)."""
        if self.data2d and axis == 1:
            inside = vmin - EPS * self.dp <= self.posy <= vmax + EPS * self.dp
            return (0, 0) if inside else (1, 0)
        a = math.ceil((vmin - self.ref[axis]) / self.dp - EPS)
        b = math.floor((vmax - self.ref[axis]) / self.dp + EPS)
        return max(a, int(self.lo[axis])), min(b, int(self.hi[axis]))

    def plane_index(self, axis: int, v: float) -> int | None:
        """Index of the lattice plane nearest to coordinate v on an axis (None if outside the domain).

        A face of a shape that does not lie on the lattice is snapped to the nearest lattice plane."""
        if self.data2d and axis == 1:
            return 0 if abs(v - self.posy) <= EPS * self.dp else None
        i = math.floor((v - self.ref[axis]) / self.dp + 0.5)
        return i if self.lo[axis] <= i <= self.hi[axis] else None

    def node_index(self, p) -> tuple[int, int, int]:
        """Nearest node to a point (indices may fall outside the domain)."""
        out = []
        for a in range(3):
            if self.data2d and a == 1:
                out.append(0)
            else:
                out.append(math.floor((p[a] - self.ref[a]) / self.dp + 0.5))
        return tuple(out)

    def in_domain(self, ijk) -> bool:
        return all(self.lo[a] <= ijk[a] <= self.hi[a] for a in range(3))

    def keys(self, i, j, k) -> np.ndarray:
        ny, nz = int(self.shape[1]), int(self.shape[2])
        return ((np.asarray(i, np.int64) - self.lo[0]) * ny + (np.asarray(j, np.int64) - self.lo[1])) * nz \
            + (np.asarray(k, np.int64) - self.lo[2])

    def unkey(self, keys: np.ndarray):
        ny, nz = int(self.shape[1]), int(self.shape[2])
        k = keys % nz
        ij = keys // nz
        return ij // ny + self.lo[0], ij % ny + self.lo[1], k + self.lo[2]

    def positions(self, keys: np.ndarray) -> np.ndarray:
        i, j, k = self.unkey(keys)
        pos = np.empty((len(keys), 3), dtype=np.float64)
        pos[:, 0] = self.ref[0] + i * self.dp
        pos[:, 1] = self.posy if self.data2d else self.ref[1] + j * self.dp
        pos[:, 2] = self.ref[2] + k * self.dp
        return pos

    def block_keys(self, ranges) -> np.ndarray:
        """Keys of every node in a box of inclusive index ranges ((i0,i1),(j0,j1),(k0,k1)); empty if any is empty."""
        if any(b < a for a, b in ranges):
            return np.empty(0, dtype=np.int64)
        axes = [np.arange(a, b + 1, dtype=np.int64) for a, b in ranges]
        i, j, k = np.meshgrid(*axes, indexing="ij")
        return self.keys(i.ravel(), j.ravel(), k.ravel())


@dataclass
class Canvas:
    """What the mainlist has drawn so far: chunks of (node keys, mk) in drawing order; mk 0 is void (erased)."""
    lattice: Lattice
    chunks: list = field(default_factory=list)
    _clean: bool = True          # chunks is a single sorted, unique chunk (or empty)

    def paint(self, keys: np.ndarray, mk: int) -> int:
        if len(keys):
            self.chunks.append((np.asarray(keys, np.int64), np.full(len(keys), mk, dtype=np.int32)))
            self._clean = False
        return len(keys)

    def resolve(self) -> tuple[np.ndarray, np.ndarray]:
        """Sorted unique node keys with the mk of the last command that touched each (void nodes included)."""
        if not self.chunks:
            return np.empty(0, np.int64), np.empty(0, np.int32)
        if not self._clean:
            keys = np.concatenate([c[0] for c in self.chunks])[::-1]
            mks = np.concatenate([c[1] for c in self.chunks])[::-1]
            # np.unique keeps the first occurrence of each key in the reversed order = the last one drawn.
            ukeys, first = np.unique(keys, return_index=True)
            self.chunks = [(ukeys, mks[first])]
            self._clean = True
        return self.chunks[0]
