"""The uniform grid of the cell-linked neighbour search: cells of size 2h (or h), boundary and fluid each sorted by
cell into one contiguous block of the state arrays (boundary first, as in DualSPHysics), each block with its own
table of cell starts. The pair loop then visits, for each neighbouring row of cells, one contiguous range of
particles: no linked lists, no per-pair index lookups. A particle whose cell is ``ncells`` (the sentinel: outside
the domain or excluded) sorts to the end of its block and drops out of the run. The search itself (cells, counting
sort) is the backend's (:mod:`solver.backends`); this is the geometry every backend shares.
"""
from __future__ import annotations

import math
from dataclasses import dataclass


def periodic_cells_needed(cell_div: int) -> int:
    """Cells a periodic axis needs so that the wrapped neighbour windows never overlap a particle's own
    (:func:`solver.backends.cpu.neighbours.periodic_windows`)."""
    return 3 * cell_div + 4


@dataclass
class Grid:
    xmin: float
    ymin: float
    zmin: float
    cell_size: float
    ncx: int
    ncy: int
    ncz: int
    cell_div: int      # neighbour reach in cells: 1 for 2h cells, 2 for h cells
    dim: int
    period: tuple = (0.0, 0.0, 0.0)   # periodic length per axis (0: not periodic); the domain is [min, min + L)
    period_incz: tuple = (0.0, 0.0)   # z offset across the x and y periodic sides (XPeriodicIncZ, YPeriodicIncZ)

    @classmethod
    def build(cls, domain_min, domain_max, cell_size: float, cell_div: int, dim: int,
              period=(0.0, 0.0, 0.0), period_incz=(0.0, 0.0)) -> "Grid":
        n = [max(1, int(math.floor((domain_max[a] - domain_min[a]) / cell_size)) + 1) for a in range(3)]
        if dim == 2:
            n[1] = 1
        return cls(float(domain_min[0]), float(domain_min[1]), float(domain_min[2]), float(cell_size),
                   n[0], n[1], n[2], cell_div, dim, tuple(float(p) for p in period),
                   tuple(float(p) for p in period_incz))

    @property
    def ncells(self) -> int:
        return self.ncx * self.ncy * self.ncz

    def args(self):
        """The grid as the tuple the compiled loops take: (xmin, ymin, zmin, 1/cell size, ncx, ncy, ncz, Lx, Ly, Lz,
        IncZ across x, IncZ across y), L the periodic lengths (0: not periodic)."""
        return (self.xmin, self.ymin, self.zmin, 1.0 / self.cell_size, self.ncx, self.ncy, self.ncz,
                self.period[0], self.period[1], self.period[2], self.period_incz[0], self.period_incz[1])
