"""GenCase's particle lattice: ``<definition dp><pointref/><pointmin/><pointmax/>`` and the index arithmetic of its
nodes, the one lattice that the draw commands (:mod:`sphcli.gencase.draw`) and the mesh selections
(:mod:`sphcli.gencase.lattice`) share.

Nodes sit at pointref + dp (i, j, k) for integers lo <= (i, j, k) <= hi. These are GenCase 5.0's rules, measured
with probe cases through GenCase 5.0 (issue 10) and checked against its particle counts for DualSPHysics's
tutorial cases (``tests/data/gencase_counts``):

1. without ``<pointref>`` the lattice is anchored at pointmin (not at the origin);
2. the first node is lo = ceil((pointmin - pointref)/dp) (a node within 1e-6 dp of pointmin counts);
3. the last node is hi = lo + floor((pointmax - first node)/dp) - 1, in plain double arithmetic with no tolerance:
   a node exactly at pointmax is outside, and 0.118/0.002 = 58.99999999999999 gives 58 (:func:`last_index`).

Box limits (``drawbox``, its faces and layers) snap to the nearest node, ties rounding up: index
floor((x - pointref)/dp + 1/2) (:meth:`Lattice.index_range`); ``fillbox`` works in the nodes whose whole dp cell
lies inside its box (:meth:`Lattice.cell_range`). The case is 2D when pointmin.y == pointmax.y; the lattice then
has the single plane j = 0 at y = pointmin.y (DualSPHysics's ``data2dposy``), whether or not that y is a lattice
plane.

A node key packs its indices relative to ``lo``: key = ((i - lo_i) ny + (j - lo_j)) nz + (k - lo_k), so sorting by
key orders nodes x-slowest, z-fastest, which is also the order GenCase numbers particles inside an mk block.
"""
from __future__ import annotations

import math
import os
from dataclasses import dataclass

import numpy as np

from sphcli.gencase.mesh import GeometryError

EPS = 1e-6          # tolerance in lattice units: a node within 1e-6 dp of a shape's limit is inside it
MAX_NODES = 2 ** 62  # node keys are int64: a lattice with more nodes cannot be numbered
#: peak gencase memory per particle (int64 keys and mk while drawing, the sort of resolve, float64 positions,
#: density, velocity, ids, the three VTK files): measured 294 and 280 bytes on the 2D dam break at dp 0.002 and 0.001
#: (0.5 M and 2 M particles, peak RSS less the start)
BYTES_PER_NODE = 300


def memory_bytes() -> int:
    """The memory this process may use: physical memory, or the container's limit when lower."""
    try:
        total = os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError, AttributeError):
        total = 16 * 2 ** 30
    for f in ("/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes"):
        try:
            text = open(f).read().strip()
        except OSError:
            continue
        if text.isdigit():
            total = min(total, int(text))
    return int(total)


def check_node_budget(n_new: int, n_drawn: int = 0) -> None:
    """Refuse, before anything is allocated, a draw command whose ``n_new`` lattice nodes (with the ``n_drawn``
    already painted) would need more memory than the machine has; the message gives the estimate."""
    total = int(n_new) + int(n_drawn)
    need = total * BYTES_PER_NODE
    have = memory_bytes()
    if need > have:
        raise GeometryError(f"this command covers {int(n_new):.3g} lattice nodes ({total:.3g} with what is drawn "
                            f"before): gencase would need about {need / 1e9:.3g} GB at {BYTES_PER_NODE} bytes per "
                            f"particle, more than this machine's {have / 1e9:.3g} GB of memory; use a larger dp")


def first_index(pointmin: float, pointref: float, dp: float) -> int:
    """GenCase's first lattice index along an axis: the first node at or above pointmin (within 1e-6 dp)."""
    return math.ceil((pointmin - pointref) / dp - EPS)


def last_index(pointmax: float, pointref: float, dp: float, first: int) -> int:
    """GenCase's last lattice index: floor((pointmax - first node)/dp) - 1 nodes after the first, in plain double
    arithmetic (GenCase 5.0 probes: a node on pointmax is outside, and no tolerance rescues 58.99999999999999)."""
    return first + math.floor((pointmax - (pointref + first * dp)) / dp) - 1


def lattice_nodes(d: "Definition") -> tuple[int, list[int]]:
    """Number of lattice nodes in the domain (exact Python integers: no overflow) and per axis."""
    per = []
    for a in range(3):
        if a == 1 and d.data2d:
            per.append(1)
            continue
        lo = first_index(d.pointmin[a], d.pointref[a], d.dp)
        hi = last_index(d.pointmax[a], d.pointref[a], d.dp, lo)
        per.append(max(hi - lo + 1, 0))
    return per[0] * per[1] * per[2], per


@dataclass
class Definition:
    """The numbers of ``<geometry><definition>`` (``line``: where it stands in the case XML)."""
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


class Lattice:
    """The nodes of a :class:`Definition`: ``dp``, ``ref`` (pointref), index bounds ``lo``/``hi`` (int64, inclusive),
    ``data2d`` and ``posy`` (the y of a 2D lattice's plane)."""

    def __init__(self, d: Definition):
        lo = np.array([first_index(d.pointmin[a], d.pointref[a], d.dp) for a in range(3)], dtype=np.int64)
        hi = np.array([last_index(d.pointmax[a], d.pointref[a], d.dp, int(lo[a])) for a in range(3)],
                      dtype=np.int64)
        if d.data2d:
            lo[1] = hi[1] = 0
        self._set(d.dp, d.pointref, lo, hi, d.data2d, d.data2dposy)

    @classmethod
    def from_definition(cls, dp, pointref, pointmin, pointmax) -> "Lattice":
        return cls(Definition(dp, tuple(pointref), tuple(pointmin), tuple(pointmax)))

    @classmethod
    def from_indices(cls, dp, pointref, lo, hi, data2d: bool, posy: float) -> "Lattice":
        """A lattice given by its index bounds (e.g. a 2D slice of a 3D one)."""
        lat = cls.__new__(cls)
        lat._set(dp, pointref, lo, hi, data2d, posy)
        return lat

    def bcc_partner(self) -> "Lattice":
        """The second sublattice of GenCase's body-centred cubic lattice (``<lattice bound="2">``, 3D): this one's
        nodes shifted by dp/2 along x, y and z, with the same index bounds. A limit on a node of this lattice is a
        tie between two of the partner's and rounds up, also where floating point puts it a hair below (0.7/0.1 =
        6.999...): the partner snaps relative to this lattice's pointref with a tolerance of EPS lattice units.
        Measured: this reproduces GenCase's counts on every mk of CaseFloating (without the tolerance its piston
        gets a fifth row of nodes; without the common index bounds its tank loses its top row)."""
        lat = Lattice.from_indices(self.dp, tuple(self.ref + 0.5 * self.dp), self.lo, self.hi, self.data2d, self.posy)
        lat._sref = self.ref.copy()
        lat._half = EPS
        return lat

    def _set(self, dp, pointref, lo, hi, data2d, posy):
        if not (dp > 0 and math.isfinite(dp)):
            raise GeometryError(f"dp must be a positive number, got {dp}")
        self.dp = float(dp)
        self.ref = np.array(pointref, dtype=np.float64)
        self.lo = np.array(lo, dtype=np.int64)
        self.hi = np.array(hi, dtype=np.int64)
        self.data2d = bool(data2d)
        self.posy = float(posy)
        # snapping: node i is nearest to v when i = floor((v - _sref)/dp + _half); a plain lattice has _sref = ref and
        # _half = 1/2, a bcc partner (bcc_partner) its parent's ref and EPS (its ties round up)
        self._sref = self.ref
        self._half = 0.5

    @property
    def shape(self) -> np.ndarray:
        """Nodes per axis (0 where the domain holds none)."""
        return np.maximum(self.hi - self.lo + 1, 0)

    @property
    def j2d(self) -> int:
        """The j index of a 2D lattice's plane."""
        return int(self.lo[1])

    # node index <-> coordinate ---------------------------------------------------------------------------------
    def index_range(self, axis: int, vmin: float, vmax: float) -> tuple[int, int]:
        """Inclusive node index range of a box [vmin, vmax] on an axis, clipped to the domain (may be empty): each
        limit snaps to its nearest node, ties rounding up (GenCase's drawbox)."""
        if self.data2d and axis == 1:
            inside = vmin - EPS * self.dp <= self.posy <= vmax + EPS * self.dp
            return (0, 0) if inside else (1, 0)
        a = math.floor((vmin - self._sref[axis]) / self.dp + self._half)
        b = math.floor((vmax - self._sref[axis]) / self.dp + self._half)
        return max(a, int(self.lo[axis])), min(b, int(self.hi[axis]))

    def cell_range(self, axis: int, vmin: float, vmax: float) -> tuple[int, int]:
        """Inclusive index range of the nodes whose whole dp cell lies in [vmin, vmax], clipped to the domain
        (GenCase's fillbox: a node on the box's top face stays empty), in plain double arithmetic."""
        if self.data2d and axis == 1:
            return self.index_range(axis, vmin, vmax)
        umin = (vmin - self._sref[axis]) / self.dp
        umax = (vmax - self._sref[axis]) / self.dp
        if self._half == 0.5:
            a, b = math.ceil(umin + 0.5), math.floor(umax - 0.5)
        else:                       # a bcc partner: node i's cell is [i, i + 1] in the parent's units
            a, b = math.ceil(umin - EPS), math.floor(umax + EPS) - 1
        return max(a, int(self.lo[axis])), min(b, int(self.hi[axis]))

    def plane_index(self, axis: int, v: float) -> int | None:
        """Index of the lattice plane nearest to coordinate v on an axis (None if outside the domain).

        A face of a shape that does not lie on the lattice is snapped to the nearest lattice plane."""
        if self.data2d and axis == 1:
            return 0 if abs(v - self.posy) <= EPS * self.dp else None
        i = math.floor((v - self._sref[axis]) / self.dp + self._half)
        return i if self.lo[axis] <= i <= self.hi[axis] else None

    def node_index(self, p) -> tuple[int, int, int]:
        """Nearest node to a point (indices may fall outside the domain)."""
        out = []
        for a in range(3):
            if self.data2d and a == 1:
                out.append(0)
            else:
                out.append(math.floor((p[a] - self._sref[a]) / self.dp + self._half))
        return tuple(out)

    def in_domain(self, ijk) -> bool:
        return all(self.lo[a] <= ijk[a] <= self.hi[a] for a in range(3))

    def to_units(self, pts) -> np.ndarray:
        """Points in lattice units, (p - pointref) / dp (node (i, j, k) sits at (i, j, k))."""
        return (np.asarray(pts, dtype=float) - self.ref) / self.dp

    # keys ------------------------------------------------------------------------------------------------------
    def keys(self, i, j, k) -> np.ndarray:
        ny, nz = int(self.shape[1]), int(self.shape[2])
        return ((np.asarray(i, np.int64) - self.lo[0]) * ny + (np.asarray(j, np.int64) - self.lo[1])) * nz \
            + (np.asarray(k, np.int64) - self.lo[2])

    def unkey(self, keys: np.ndarray):
        ny, nz = int(self.shape[1]), int(self.shape[2])
        k = keys % nz
        ij = keys // nz
        return ij // ny + self.lo[0], ij % ny + self.lo[1], k + self.lo[2]

    def ijk_keys(self, ijk) -> np.ndarray:
        """Keys of an (n, 3) array of node indices."""
        ijk = np.asarray(ijk, dtype=np.int64).reshape(-1, 3)
        return self.keys(ijk[:, 0], ijk[:, 1], ijk[:, 2])

    def key_ijk(self, keys) -> np.ndarray:
        """(n, 3) node indices of keys."""
        return np.column_stack(self.unkey(np.asarray(keys, np.int64)))

    def positions(self, keys: np.ndarray) -> np.ndarray:
        """Coordinates of the nodes of ``keys`` (a 2D lattice's at y = posy)."""
        return self.node_positions(self.key_ijk(keys))

    def node_positions(self, ijk) -> np.ndarray:
        """Coordinates of an (n, 3) array of node indices (a 2D lattice's at y = posy)."""
        ijk = np.asarray(ijk).reshape(-1, 3)
        pos = np.empty((len(ijk), 3), dtype=np.float64)
        pos[:, 0] = self.ref[0] + ijk[:, 0] * self.dp
        pos[:, 1] = self.posy if self.data2d else self.ref[1] + ijk[:, 1] * self.dp
        pos[:, 2] = self.ref[2] + ijk[:, 2] * self.dp
        return pos

    def block_keys(self, ranges) -> np.ndarray:
        """Keys of every node in a box of inclusive index ranges ((i0,i1),(j0,j1),(k0,k1)); empty if any is empty."""
        if any(b < a for a, b in ranges):
            return np.empty(0, dtype=np.int64)
        axes = [np.arange(a, b + 1, dtype=np.int64) for a, b in ranges]
        i, j, k = np.meshgrid(*axes, indexing="ij")
        return self.keys(i.ravel(), j.ravel(), k.ravel())
