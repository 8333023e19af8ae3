"""Old import path, kept for sphcli's measure tools: the grid is :mod:`solver.grid`, the CPU neighbour search
:mod:`solver.backends.cpu.neighbours` (new code should take the solver's through a backend)."""
from solver.backends.cpu.neighbours import cell_of, compute_cells, counting_sort, permute_1d, permute_rows  # noqa: F401
from solver.grid import Grid  # noqa: F401
