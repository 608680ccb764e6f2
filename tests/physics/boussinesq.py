"""Boussinesq's half-space under a uniform pressure on a disc: the closed form the half-space tests compare
with (tests/physics/test_half_space.py in 3D, tests/physics/test_axisymmetric.py in (r, z))."""
from __future__ import annotations

import math

import numpy as np


def disc_fields(x, depth, a, q, young, nu):
    """(u_x, u_z [downward], sigma_xx, sigma_yy, sigma_zz, sigma_xy, sigma_xz, sigma_yz) at points (x, 0, depth)
    under pressure q on the disc r < a of a half-space [m, Pa]."""
    gs, ws = np.polynomial.legendre.leggauss(80)
    gp, wp = np.polynomial.legendre.leggauss(160)
    s, psi = np.meshgrid(0.5 * a * (gs + 1.0), math.pi * (gp + 1.0), indexing="ij")
    force = (q * (0.5 * a * ws)[:, None] * (math.pi * wp)[None, :] * s).ravel()
    xi, eta = (s * np.cos(psi)).ravel(), (s * np.sin(psi)).ravel()
    out = np.zeros((len(x), 8))
    for k, (xk, d) in enumerate(zip(x, depth)):
        dx, dy = xk - xi, -eta
        r2 = dx * dx + dy * dy
        r, rho = np.sqrt(r2), np.sqrt(r2 + d * d)
        cos, sin = dx / np.maximum(r, 1e-300), dy / np.maximum(r, 1e-300)
        k0 = (1.0 + nu) * force / (2.0 * math.pi * young)
        u_r = k0 * (r * d / rho ** 3 - (1.0 - 2.0 * nu) * r / (rho * (rho + d)))
        u_z = k0 * (d * d / rho ** 3 + 2.0 * (1.0 - nu) / rho)
        inv_r2 = 1.0 / np.maximum(r2, 1e-300)
        s_rr = force / (2.0 * math.pi) * ((1.0 - 2.0 * nu) * inv_r2 * (1.0 - d / rho) - 3.0 * d * r2 / rho ** 5)
        s_tt = -force / (2.0 * math.pi) * (1.0 - 2.0 * nu) * ((1.0 - d / rho) * inv_r2 - d / rho ** 3)
        s_zz = -3.0 * force / (2.0 * math.pi) * d ** 3 / rho ** 5
        t_rz = -3.0 * force / (2.0 * math.pi) * r * d * d / rho ** 5
        out[k] = [np.sum(u_r * cos), np.sum(u_z), np.sum(s_rr * cos ** 2 + s_tt * sin ** 2),
                  np.sum(s_rr * sin ** 2 + s_tt * cos ** 2), np.sum(s_zz), np.sum((s_rr - s_tt) * sin * cos),
                  np.sum(t_rz * cos), np.sum(t_rz * sin)]
    return out
