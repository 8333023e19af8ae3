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
