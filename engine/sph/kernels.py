"""Smoothing kernels with support radius 2h: cubic spline (Monaghan 1992; paper 004 eq. 4) and Wendland C2.

`kernel_value(q, kind, sigma)` is W and `kernel_dwdr(q, kind, sigma, h)` is dW/dr, with q = r / h and
sigma the dimension-dependent normalisation from `normalisation(kind, dim, h)`.
"""
from __future__ import annotations

import math

from engine._jit import inline

CUBIC_SPLINE = 0
WENDLAND_C2 = 1
KERNELS = {"cubic_spline": CUBIC_SPLINE, "wendland_c2": WENDLAND_C2}
SUPPORT = 2.0  # support radius in units of h, for both kernels


def normalisation(kind: int, dim: int, h: float) -> float:
    """sigma such that the kernel integrates to 1 in `dim` dimensions [1/m^dim]."""
    if kind == CUBIC_SPLINE:  # paper 004 eq. 4: 10/(7 pi h^2) in 2D, 1/(pi h^3) in 3D
        return 10.0 / (7.0 * math.pi * h * h) if dim == 2 else 1.0 / (math.pi * h ** 3)
    return 7.0 / (4.0 * math.pi * h * h) if dim == 2 else 21.0 / (16.0 * math.pi * h ** 3)


@inline
def kernel_value(q, kind, sigma):
    """W(q) [1/m^dim]."""
    if q >= 2.0:
        return 0.0
    if kind == CUBIC_SPLINE:
        if q < 1.0:
            return sigma * (1.0 - 1.5 * q * q + 0.75 * q * q * q)
        t = 2.0 - q
        return sigma * 0.25 * t * t * t
    t = 1.0 - 0.5 * q
    return sigma * t * t * t * t * (2.0 * q + 1.0)


@inline
def kernel_dwdr(q, kind, sigma, h):
    """dW/dr [1/m^(dim+1)]; negative inside the support."""
    if q >= 2.0:
        return 0.0
    if kind == CUBIC_SPLINE:
        if q < 1.0:
            return sigma / h * (-3.0 * q + 2.25 * q * q)
        t = 2.0 - q
        return -sigma / h * 0.75 * t * t
    t = 1.0 - 0.5 * q
    return -sigma / h * 5.0 * q * t * t * t
