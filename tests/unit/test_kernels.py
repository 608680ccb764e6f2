"""Kernel normalisation and gradient sign (numerical quadrature on a fine lattice)."""
import math

import numpy as np
import pytest

from engine.sph.kernels import CUBIC_SPLINE, SUPPORT, WENDLAND_C2, kernel_dwdr, kernel_value, normalisation


def _lattice_sum(kind: int, dim: int, h: float = 1.0, dx: float = 0.02) -> float:
    axis = np.arange(-SUPPORT * h, SUPPORT * h + dx / 2, dx)
    grids = np.meshgrid(*([axis] * dim), indexing="ij")
    r = np.sqrt(sum(g ** 2 for g in grids)).ravel()
    sigma = normalisation(kind, dim, h)
    return sum(kernel_value(q, kind, sigma) for q in r / h) * dx ** dim


@pytest.mark.parametrize("kind", [CUBIC_SPLINE, WENDLAND_C2])
@pytest.mark.parametrize("dim", [2, 3])
def test_kernel_integrates_to_one(kind, dim):
    # Exact integral is 1 by construction of sigma (paper 004 eq. 4 for the cubic spline); a midpoint
    # lattice sum with dx = h/50 (2D) or h/12.5 (3D) is accurate to well under 0.5 %.
    dx = 0.02 if dim == 2 else 0.08
    assert _lattice_sum(kind, dim, dx=dx) == pytest.approx(1.0, rel=5e-3)


@pytest.mark.parametrize("kind", [CUBIC_SPLINE, WENDLAND_C2])
def test_gradient_is_negative_inside_support_and_matches_finite_difference(kind):
    sigma = normalisation(kind, 3, 1.0)
    for q in np.linspace(0.05, 1.95, 39):
        d = kernel_dwdr(q, kind, sigma, 1.0)
        assert d < 0.0
        fd = (kernel_value(q + 1e-6, kind, sigma) - kernel_value(q - 1e-6, kind, sigma)) / 2e-6
        assert d == pytest.approx(fd, rel=1e-5, abs=1e-9)
    assert kernel_value(2.0, kind, sigma) == 0.0 and kernel_dwdr(2.0, kind, sigma, 1.0) == 0.0


def test_cubic_spline_normalisation_matches_paper_004_eq4():
    h = 0.3
    assert normalisation(CUBIC_SPLINE, 2, h) == pytest.approx(10 / (7 * math.pi * h * h))
    assert normalisation(CUBIC_SPLINE, 3, h) == pytest.approx(1 / (math.pi * h ** 3))
