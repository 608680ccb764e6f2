"""Symmetric 3x3 tensors, pointwise: stored as 6 components in the order xx, yy, zz, xy, xz, yz."""
from __future__ import annotations

import math

from engine._jit import inline

# index pairs (a, b) of the 6 stored components
VOIGT_A = (0, 1, 2, 0, 0, 1)
VOIGT_B = (0, 1, 2, 1, 2, 2)


@inline
def full_tensor(v6, out):
    """Expand 6 stored components into a 3x3 array."""
    out[0, 0], out[1, 1], out[2, 2] = v6[0], v6[1], v6[2]
    out[0, 1] = out[1, 0] = v6[3]
    out[0, 2] = out[2, 0] = v6[4]
    out[1, 2] = out[2, 1] = v6[5]


# largest_eigenvalue's error bound, relative to the matrix's largest component (measured against LAPACK: at
# most 7e-9 on the stresses of elastic_block_3d after 20 steps, 1.4e-8 on 4,000 rotated tensors with double or
# nearly double eigenvalues, tests/unit/test_tensor.py)
LARGEST_EIGENVALUE_TOLERANCE = 1.0e-7


@inline
def largest_eigenvalue(a):
    """Largest eigenvalue of a symmetric 3x3 matrix in closed form (Smith 1961, Commun. ACM 4(4) 168: the
    trigonometric roots of the characteristic cubic), a quarter of `symmetric_eigen`'s cost. Where the two
    largest eigenvalues (nearly) coincide it is accurate to about sqrt(machine epsilon) of the matrix's spread,
    LARGEST_EIGENVALUE_TOLERANCE of its largest component at most; exact for a diagonal matrix. Computed on the
    matrix scaled by its largest component: the cubic's squares and cubes of stresses under- or overflow below
    about 1e-103 and above 1e102 (a division by zero at 1e-110 Pa, measured without the scaling)."""
    scale = 0.0
    for r in range(3):
        for c in range(3):
            scale = max(scale, abs(a[r, c]))
    if scale == 0.0:
        return 0.0
    m00, m11, m22 = a[0, 0] / scale, a[1, 1] / scale, a[2, 2] / scale
    m01, m02, m12 = a[0, 1] / scale, a[0, 2] / scale, a[1, 2] / scale
    off = m01 * m01 + m02 * m02 + m12 * m12
    if off == 0.0:
        return max(a[0, 0], a[1, 1], a[2, 2])
    q = (m00 + m11 + m22) / 3.0
    b00, b11, b22 = m00 - q, m11 - q, m22 - q
    p = math.sqrt((b00 * b00 + b11 * b11 + b22 * b22 + 2.0 * off) / 6.0)  # > 0: off > 0
    b00, b11, b22, b01, b02, b12 = b00 / p, b11 / p, b22 / p, m01 / p, m02 / p, m12 / p  # B = (M - q I) / p
    det = b00 * (b11 * b22 - b12 * b12) - b01 * (b01 * b22 - b12 * b02) + b02 * (b01 * b12 - b11 * b02)
    half_det = min(max(0.5 * det, -1.0), 1.0)  # det(B) / 2, in [-1, 1]
    return scale * (q + 2.0 * p * math.cos(math.acos(half_det) / 3.0))


@inline
def symmetric_eigen(a, values, vectors):
    """Eigenvalues and column eigenvectors of a symmetric 3x3 matrix by cyclic Jacobi rotations; `a` is
    diagonalised in place (no temporary: the GPU loop would take it from the device heap)."""
    m = a
    for i in range(3):
        for j in range(3):
            vectors[i, j] = 1.0 if i == j else 0.0
    for _sweep in range(12):
        off = m[0, 1] ** 2 + m[0, 2] ** 2 + m[1, 2] ** 2
        if off <= 1e-30 * (m[0, 0] ** 2 + m[1, 1] ** 2 + m[2, 2] ** 2) or off == 0.0:
            break
        for p in range(2):
            for q in range(p + 1, 3):
                if m[p, q] == 0.0:
                    continue
                theta = (m[q, q] - m[p, p]) / (2.0 * m[p, q])
                t = (1.0 if theta >= 0 else -1.0) / (abs(theta) + math.sqrt(theta * theta + 1.0))
                c = 1.0 / math.sqrt(t * t + 1.0)
                s = t * c
                for k in range(3):
                    mkp, mkq = m[k, p], m[k, q]
                    m[k, p], m[k, q] = c * mkp - s * mkq, s * mkp + c * mkq
                for k in range(3):
                    mpk, mqk = m[p, k], m[q, k]
                    m[p, k], m[q, k] = c * mpk - s * mqk, s * mpk + c * mqk
                for k in range(3):
                    vkp, vkq = vectors[k, p], vectors[k, q]
                    vectors[k, p], vectors[k, q] = c * vkp - s * vkq, s * vkp + c * vkq
    for i in range(3):
        values[i] = m[i, i]
