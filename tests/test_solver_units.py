"""Unit checks of the solver's building blocks against closed forms."""
import math

import numpy as np
import pytest

from solver.config import Choices
from solver.backends.cpu.interaction import build_interaction
from solver.kernels import cubic_f, cubic_w, kernel_constants, wendland_f, wendland_w
from solver.terms.density_diffusion import hydrostatic_density_difference


def _lattice(dim, dp, reach):
    r = np.arange(-reach, reach + 1) * dp
    grids = np.meshgrid(*([r] * dim), indexing="ij")
    return np.stack([g.ravel() for g in grids], axis=1)


@pytest.mark.parametrize("kind,w,f", [("wendland", wendland_w, wendland_f), ("cubic", cubic_w, cubic_f)])
@pytest.mark.parametrize("dim", [2, 3])
def test_kernel_normalised_and_gradient_consistent(kind, w, f, dim):
    # the kernel integrates to 1: a fine lattice sum (dp = h/20) reproduces it to 1e-4 (quadrature error)
    h = 1.0
    dp = h / 20
    x = _lattice(dim, dp, 41)
    r2 = (x ** 2).sum(axis=1)
    inside = r2 < 4 * h * h
    kw, kg = kernel_constants(kind, dim, h)
    total = sum(w(v, h, kw) for v in r2[inside]) * dp ** dim
    assert abs(total - 1.0) < 1e-4
    # the gradient factor F = (dW/dr)/r matches a central difference of W to 1e-6 relative
    for q in (0.3, 0.9, 1.1, 1.7):
        r = q * h
        e = 1e-6
        dwdr = (w((r + e) ** 2, h, kw) - w((r - e) ** 2, h, kw)) / (2 * e)
        assert f(r * r, h, kg) * r == pytest.approx(dwdr, rel=1e-6)


def test_wendland_2d_constant_matches_dualsphysics():
    # a = 7/(4 pi h^2) in 2D, 21/(16 pi h^3) in 3D (conventions file)
    assert kernel_constants("wendland", 2, 0.5)[0] == pytest.approx(7 / (4 * math.pi * 0.25))
    assert kernel_constants("wendland", 3, 0.5)[0] == pytest.approx(21 / (16 * math.pi * 0.125))


@pytest.mark.parametrize("x", [-1e-2, -1e-3, 2.5e-4, 1e-3, 1e-2])
def test_fourtakas_hydrostatic_series_matches_power(x):
    # Taylor series to x^3 of rho0((1+x)^(1/gamma)-1): the neglected term is below x^4 ~ 1e-8 relative
    exact = 1000.0 * ((1 + x) ** (1 / 7) - 1)
    assert hydrostatic_density_difference(x, 1000.0, 1 / 7) == pytest.approx(exact, rel=1e-6, abs=1e-12)


def test_pair_loop_is_built_once_per_choice_set():
    a = build_interaction(Choices(ddt="none"))
    b = build_interaction(Choices(ddt="fourtakas"))
    assert a is build_interaction(Choices(ddt="none"))      # cached per choice set
    assert a[0] is not b[0]                                 # a different compiled loop per choice set


def test_counting_sort_is_stable_and_counts_in_its_cell_table():
    """The cell sort (solver.neighbours.counting_sort) uses the cell table itself as its counter (no count table of
    the domain's size): the order it gives is numpy's stable argsort of the cells within the block, the table holds
    each cell's first index, and particles marked out of the domain (cell == ncells) go last, past
    cellstart[ncells]. Random blocks, empty cells, a block that does not start at 0, and int32 tables as the
    simulation's."""
    from solver.neighbours import counting_sort
    rng = np.random.default_rng(3)
    for trial in range(50):
        ncells = int(rng.integers(1, 40))
        start = int(rng.integers(0, 5))
        end = start + int(rng.integers(0, 60))
        cell = rng.integers(0, ncells + 1, size=end + 3).astype(np.int32)    # ncells: out of the domain
        cellstart = np.full(ncells + 2, -7, np.int32)
        order = np.full(end + 3, -1, np.int32)
        valid_end = counting_sort(cell, start, end, ncells, cellstart, order)
        block = cell[start:end]
        assert np.array_equal(order[start:end], start + np.argsort(block, kind="stable"))
        assert valid_end == start + np.sum(block < ncells)
        for c in range(ncells + 1):
            assert cellstart[c] == start + np.sum(block < c)


def test_the_state_holds_no_table_or_scratch_it_can_share():
    """Memory per particle (issue 11: <= 250 B at the run's peak): the cell ids and the sort order are int32, the
    sort needs no count table beside the two cell tables, and the permutes share one scratch buffer of the widest
    sorted row (24 B per particle: a float64 triple) instead of one per dtype. The sort still carries every array
    with its particle: after steps that move the block across cells, each particle's velocity is its own."""
    from solver.config import SolverConfig
    from solver.simulation import Simulation
    dp = 0.05
    h = 1.3 * math.sqrt(2) * dp
    cfg = SolverConfig(choices=Choices(dim=2, step="symplectic", ddt="fourtakas"), dp=dp, h=h, c0=20.0,
                       rhop0=1000.0, gamma=7.0, b=20.0 ** 2 * 1000 / 7, gravity=(0.0, 0.0, 0.0),
                       massfluid=1000 * dp ** 2, massbound=1000 * dp ** 2, domain_min=(-1.0, 0.0, -1.0),
                       domain_max=(3.0, 0.0, 2.0))
    pos = np.array([(i * dp, 0.0, k * dp) for i in range(12) for k in range(8)])
    n = len(pos)
    vel = np.tile([2.0, 0.0, 1.0], (n, 1))       # uniform translation: an exact SPH solution (tests/test_damping.py)
    sim = Simulation(cfg, pos, vel, np.full(n, 1000.0), np.arange(n), np.zeros(n, bool))
    assert sim.cell.dtype == np.int32 and sim._order.dtype == np.int32
    assert list(sim._scratch) == ["bytes"] and sim._scratch["bytes"].nbytes == 24 * n
    assert sim.fcs.dtype == np.int32 and len(sim.fcs) == sim.grid.ncells + 2
    assert not hasattr(sim, "_counts")
    for _ in range(200):
        sim.step()
    assert sim.time * 2.0 > 2 * cfg.cell_size                   # every particle crossed cells
    idp, p, v, rho = sim.snapshot()
    assert np.allclose(p, pos[idp] + sim.time * np.array([2.0, 0.0, 1.0]), atol=1e-9)
    assert np.allclose(v, [2.0, 0.0, 1.0], atol=1e-12) and np.allclose(rho, 1000.0, atol=1e-9)


def test_a_domain_of_more_cells_than_int32_tables_hold_is_refused():
    """Cell ids and cell tables are int32: a domain of more than 2^31 cells (here 1 km x 1 km at dp 1 mm) stops
    with a MemoryError (sph prints its one line: coarser dp or a smaller domain) before the tables are allocated."""
    from solver.config import SolverConfig
    from solver.simulation import Simulation
    dp = 0.001
    cfg = SolverConfig(choices=Choices(dim=2, step="symplectic", ddt="fourtakas"), dp=dp, h=1.3 * math.sqrt(2) * dp,
                       c0=20.0, rhop0=1000.0, gamma=7.0, b=20.0 ** 2 * 1000 / 7, gravity=(0.0, 0.0, -9.81),
                       massfluid=1000 * dp ** 2, massbound=1000 * dp ** 2, domain_min=(0.0, 0.0, 0.0),
                       domain_max=(1000.0, 0.0, 1000.0))
    pos = np.array([[0.5, 0.0, 0.5], [0.501, 0.0, 0.5]])
    with pytest.raises(MemoryError, match="int32 cell tables"):
        Simulation(cfg, pos, np.zeros((2, 3)), np.full(2, 1000.0), np.arange(2), np.zeros(2, bool))


def test_constants_are_floats_whatever_the_case_wrote():
    """A case's ``gravity x="0"`` reaches the config as an int: the loops' constants must still be all floats, or
    numba types the namedtuple anew and compiles every loop a second time (and caches it twice)."""
    import numba
    from solver.config import SolverConfig
    dp = 0.05
    kw = dict(choices=Choices(dim=2), dp=dp, h=1.3 * math.sqrt(2) * dp, c0=20.0, rhop0=1000.0, gamma=7.0,
              b=20.0 ** 2 * 1000 / 7, massfluid=1000 * dp ** 2, massbound=1000 * dp ** 2)
    ints = SolverConfig(gravity=(0, 0, -9.81), **kw).constants()
    floats = SolverConfig(gravity=(0.0, 0.0, -9.81), **kw).constants()
    assert ints == floats
    assert all(type(v) is float for v in ints)
    assert numba.typeof(ints) == numba.typeof(floats)
