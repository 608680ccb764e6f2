"""Elastic solid laws, pointwise: Jaumann deviatoric stress rate and the tensile-instability stress.

Symmetric tensors are stored as 6 components in the order xx, yy, zz, xy, xz, yz.
"""
from __future__ import annotations

import math

import numpy as np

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


@inline
def jaumann_rate(s, grad_v, shear_modulus, out):
    """Deviatoric stress rate, paper 000 eq. 15 [Pa/s].

    s: (3, 3) deviatoric stress; grad_v[a, b] = dv_a/dx_b; writes 6 components into `out`, returns the
    (von Mises) equivalent strain rate sqrt(2/3 e:e) of the deviatoric strain rate e = eps - tr(eps)/3 I
    [1/s]: distortion only, so uniform compression (the impact's pressure wave) accumulates no
    equivalent strain (the plasticity convention; the failure criterion reads its time integral).
    """
    trace = grad_v[0, 0] + grad_v[1, 1] + grad_v[2, 2]
    norm2 = 0.0
    for k in range(6):
        a, b = VOIGT_A[k], VOIGT_B[k]
        eps = 0.5 * (grad_v[a, b] + grad_v[b, a])
        dev = eps - (trace / 3.0 if a == b else 0.0)
        norm2 += dev * dev * (1.0 if a == b else 2.0)
        rate = 2.0 * shear_modulus * dev
        for c in range(3):  # s^{ac} w^{bc} + s^{cb} w^{ac}, w = (L - L^T) / 2
            rate += s[a, c] * 0.5 * (grad_v[b, c] - grad_v[c, b]) + s[c, b] * 0.5 * (grad_v[a, c] - grad_v[c, a])
        out[k] = rate
    return math.sqrt(2.0 / 3.0 * norm2)


@inline
def symmetric_eigen(a, values, vectors):
    """Eigenvalues and column eigenvectors of a symmetric 3x3 matrix by cyclic Jacobi rotations."""
    m = a.copy()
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


@inline
def artificial_stress(sigma, density, epsilon, out6):
    """Monaghan (2000) / Gray et al. (2001) tensile-instability stress R [Pa m^3/kg ... per rho^2].

    sigma: (3, 3) total stress (tension positive). In the principal frame R_aa = -epsilon sigma_aa / rho^2
    for tensile sigma_aa, 0 otherwise; rotated back and written as 6 components.
    """
    values = np.empty(3)
    vectors = np.empty((3, 3))
    symmetric_eigen(sigma, values, vectors)
    for k in range(6):
        a, b = VOIGT_A[k], VOIGT_B[k]
        acc = 0.0
        for e in range(3):
            if values[e] > 0.0:
                acc += -epsilon * values[e] / (density * density) * vectors[a, e] * vectors[b, e]
        out6[k] = acc
