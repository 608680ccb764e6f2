"""Scalar pair terms of the pair loop, each one formula with its source (tested through the loop)."""
from __future__ import annotations

from engine._jit import inline
from engine.materials.table import ALPHA, BETA, SOUND


@inline
def artificial_viscosity(vr, r2, h, table, mat_i, mat_j, rho_i, rho_j):
    """Monaghan Pi_ij, paper 000 eqs. 16-18 (phi = 0.1 h); mixed pairs take the mean alpha, beta, c of the
    material table's rows mat_i and mat_j.

    vr = v_ij . r_ij [m^2/s]; returns Pi_ij [m^5 / (kg s^2)], zero for separating pairs.
    """
    if vr >= 0.0:
        return 0.0
    lam = h * vr / (r2 + 0.01 * h * h)
    alpha = 0.5 * (table[mat_i, ALPHA] + table[mat_j, ALPHA])
    beta = 0.5 * (table[mat_i, BETA] + table[mat_j, BETA])
    c_bar = 0.5 * (table[mat_i, SOUND] + table[mat_j, SOUND])
    return (-alpha * c_bar * lam + beta * lam * lam) / (0.5 * (rho_i + rho_j))


@inline
def compression_fraction(grad_v, c, h):
    """Balsara (1995) switch |div v| / (|div v| + |curl v| + 1e-4 c / h) [-] from grad_v[a, b] = dv_a/dx_b, sound
    speed c [m/s] and smoothing length h [m]: about 1 in a compression, about 0 in a shear flow, so the
    artificial viscosity it scales damps shocks but does not act as a shear viscosity (a drag) on sliding."""
    div = abs(grad_v[0, 0] + grad_v[1, 1] + grad_v[2, 2])
    curl = ((grad_v[2, 1] - grad_v[1, 2]) ** 2 + (grad_v[0, 2] - grad_v[2, 0]) ** 2
            + (grad_v[1, 0] - grad_v[0, 1]) ** 2) ** 0.5
    return div / (div + curl + 1.0e-4 * c / h)


@inline
def laminar_viscosity(f, r2, h, m_j, mu_i, mu_j, rho_i, rho_j):
    """Morris, Fox & Zhu (1997) factor of v_ij in dv_i/dt (paper 004 eq. 32) [1/s]; f = (dW/dr) / r."""
    return m_j * (mu_i + mu_j) / (rho_i * rho_j) * f * r2 / (r2 + 0.01 * h * h)


@inline
def density_diffusion(delta, h, c0, rho0, gravity, dz, rho_i, rho_j, f, r2, vol_j):
    """delta-SPH term of D rho_i / Dt (Molteni & Colagrossi 2009) [kg/(m^3 s)], less the hydrostatic
    density difference of Fourtakas et al. (2019) to first order in dp / B; dz = z_i - z_j [m]."""
    rho_hydrostatic = rho0 * gravity * dz / (c0 * c0)
    return delta * h * c0 * 2.0 * (rho_j - rho_i - rho_hydrostatic) * (-f) * r2 / (r2 + 0.01 * h * h) * vol_j


@inline
def fracture_repulsion(r2, strength, r0):
    """Paper 000 eq. 19 with q1 = 4, q2 = 2: D ((r0/r)^4 - (r0/r)^2) / r^2, the factor of r_ij in the
    acceleration between a fractured and an intact particle closer than r0 [1/s^2]."""
    ratio2 = r0 * r0 / r2
    return strength * (ratio2 * ratio2 - ratio2) / r2
