"""The closed-form largest eigenvalue, and the artificial stress that skips the Jacobi rotations for a stress
without a tensile principal value, against LAPACK."""
import numpy as np
import pytest

from engine.materials.elastic import artificial_stress
from engine.materials.tensor import (
    LARGEST_EIGENVALUE_TOLERANCE,
    VOIGT_A,
    VOIGT_B,
    largest_eigenvalue,
)


def _rotated(values, rng):
    """R diag(values) R^T for a random rotation R."""
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    return q @ np.diag(values) @ q.T


def _hard_cases(rng, count=400):
    """Tensors with a double or triple largest (or smallest) eigenvalue, nearly so, and general ones, rotated;
    scales from 1 Pa to 1 GPa."""
    cases = []
    for k in range(count):
        scale = 10.0 ** rng.uniform(0, 9)
        a, b = rng.normal(size=2)
        spread = [0.0, 1e-12, 1e-8, 1e-4, 1.0][k % 5]
        values = [[a, a + spread, b], [b, a, a + spread], [a, a, a + spread], rng.normal(size=3)][k % 4]
        cases.append(_rotated(np.asarray(values) * scale, rng))
    return cases


def test_largest_eigenvalue_matches_lapack_within_its_stated_tolerance():
    # LAPACK's eigvalsh is accurate to ~1e-16 of the largest component; the closed form loses up to
    # sqrt(eps) of the spread where the two largest coincide (Smith 1961's acos of the cubic's ~ -1 argument)
    rng = np.random.default_rng(7)
    worst = 0.0
    for a in _hard_cases(rng):
        exact = np.linalg.eigvalsh(a)[-1]
        worst = max(worst, abs(largest_eigenvalue(a.copy()) - exact) / np.abs(a).max())
    assert worst < LARGEST_EIGENVALUE_TOLERANCE / 2, worst


@pytest.mark.parametrize("scale", [1e-200, 1e-110, 1e150, 1e250])
def test_largest_eigenvalue_holds_at_extreme_magnitudes(scale):
    # the stress ahead of a wave front decays to tiny values; p^3 of the unscaled formula under- or overflows
    # there (a division by zero at 1e-110, measured before the matrix was scaled by its largest component)
    rng = np.random.default_rng(3)
    for values in ([1.0, 2.0, -3.0], [2.0, 2.0, -1.0], [-1.0, -1.0, 4.0]):
        a = _rotated(np.asarray(values), rng) * scale
        exact = np.linalg.eigvalsh(a)[-1]
        assert abs(largest_eigenvalue(a) - exact) <= LARGEST_EIGENVALUE_TOLERANCE * np.abs(a).max()


def test_largest_eigenvalue_is_exact_for_diagonal_and_zero_tensors():
    assert largest_eigenvalue(np.diag([-3.0, 2.5, 1.0])) == 2.5
    # an isotropic stress with a shear whose square is subnormal once scaled: p ~ 6e-161, whose cube is 0
    nearly_isotropic = -2.0e6 * np.eye(3)
    nearly_isotropic[0, 1] = nearly_isotropic[1, 0] = 2e-154  # 1e-160 of the largest: its square is subnormal
    assert largest_eigenvalue(nearly_isotropic) == pytest.approx(-2.0e6, rel=1e-15)
    assert largest_eigenvalue(np.zeros((3, 3))) == 0.0


def _artificial_stress_by_lapack(sigma, density, epsilon):
    """Monaghan/Gray R in Voigt order from LAPACK's eigenpairs: -epsilon lambda / rho^2 v v^T over tensile lambda."""
    values, vectors = np.linalg.eigh(sigma)
    r = sum(-epsilon * lam / density ** 2 * np.outer(v, v) for lam, v in zip(values, vectors.T) if lam > 0.0)
    return np.array([np.asarray(r)[a, b] if np.ndim(r) else 0.0 for a, b in zip(VOIGT_A, VOIGT_B)])


@pytest.mark.parametrize("shift", [-1.0, -1e-6, 0.0, 1e-9, 1.0])
def test_artificial_stress_skips_only_stresses_without_tension(shift):
    # shift puts the largest principal stress at shift x the tensor's scale: below zero the skip must give
    # exactly zero (LAPACK finds no tensile value either); at and above zero the rotations run and must agree
    # with LAPACK's eigenpairs to round-off of epsilon |sigma| / rho^2
    rng = np.random.default_rng(11)
    density, epsilon = 2650.0, 0.3
    for a in _hard_cases(rng, 200):
        scale = np.abs(a).max()
        sigma = a - (np.linalg.eigvalsh(a)[-1] - shift * scale) * np.eye(3)
        sigma = 0.5 * (sigma + sigma.T)  # symmetric to the last bit, as full_tensor makes it
        got = np.full(6, np.nan)
        artificial_stress(sigma.copy(), density, epsilon, got, np.empty(3), np.empty((3, 3)))
        want = _artificial_stress_by_lapack(sigma, density, epsilon)
        if shift < 0.0:
            assert np.array_equal(got, np.zeros(6)) and np.array_equal(want, np.zeros(6))
        else:
            assert np.abs(got - want).max() <= 1e-12 * epsilon * np.abs(sigma).max() / density ** 2
