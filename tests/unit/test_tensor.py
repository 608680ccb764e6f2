"""The closed-form largest eigenvalue against LAPACK, and the artificial stress that skips the Jacobi rotations
for a stress without a tensile principal value against the one that always takes them."""
import numpy as np
import pytest
from numba import njit

from engine.materials.elastic import artificial_stress
from engine.materials.tensor import (
    LARGEST_EIGENVALUE_TOLERANCE,
    VOIGT_A,
    VOIGT_B,
    largest_eigenvalue,
    symmetric_eigen,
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


def test_largest_eigenvalue_is_exact_for_diagonal_and_zero_tensors():
    assert largest_eigenvalue(np.diag([-3.0, 2.5, 1.0])) == 2.5
    assert largest_eigenvalue(np.zeros((3, 3))) == 0.0


@njit
def _artificial_stress_always_rotated(sigma, density, epsilon, out6, values, vectors):
    """The artificial stress as it was before the skip: every stress through the Jacobi rotations."""
    symmetric_eigen(sigma, values, vectors)
    for k in range(6):
        a, b = VOIGT_A[k], VOIGT_B[k]
        acc = 0.0
        for e in range(3):
            if values[e] > 0.0:
                acc += -epsilon * values[e] / (density * density) * vectors[a, e] * vectors[b, e]
        out6[k] = acc


@pytest.mark.parametrize("shift", [-1.0, -1e-6, 0.0, 1e-9, 1.0])
def test_artificial_stress_with_the_skip_equals_the_rotated_one(shift):
    # shift moves the largest principal stress across zero (in units of the tensor's scale), where the skip
    # decides: the two must agree bit for bit on both sides of it
    rng = np.random.default_rng(11)
    for a in _hard_cases(rng, 200):
        scale = np.abs(a).max()
        sigma = a - (np.linalg.eigvalsh(a)[-1] - shift * scale) * np.eye(3)
        got, want = np.zeros(6), np.zeros(6)
        artificial_stress(sigma.copy(), 2650.0, 0.3, got, np.empty(3), np.empty((3, 3)))
        _artificial_stress_always_rotated(sigma.copy(), 2650.0, 0.3, want, np.empty(3), np.empty((3, 3)))
        assert np.array_equal(got, want)
