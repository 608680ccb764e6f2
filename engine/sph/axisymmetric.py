"""Axisymmetric (r, z) SPH: a body of revolution about the z axis at the cost of a plane model.

A particle of the half-plane x = r >= 0 is a ring. Its mass m (field `mass`) is the whole ring's,
m = 2 pi r rho dx^2: exact for the ring swept by its cell [r - dx/2, r + dx/2] x [z - dx/2, z + dx/2]; a site
on the axis (pore water), whose cell in the model is [0, dx/2], gets 2 pi (dx/4) rho (dx/2) dx, so the
radius it counts with is never under AXIS_FLOOR_CELLS dx. The mass never changes, so every ring's mass and
the body's are conserved exactly.

The momentum sums are those of the plane model, with each particle carrying its mass per metre of ring
circumference mu = m / (2 pi r) (field `planar_mass`, set every step by `planar_masses_pointwise`): with
volume mu / rho they are the Cartesian derivatives in the (r, z) plane, and the cylindrical terms they lack
are added pointwise (the approach of Petschek & Libersky 1993, J. Comput. Phys. 109: (r, z) derivatives
by SPH, geometric terms by hand):
  momentum       a_r += (s_rr - s_tt) / (rho r),   a_z += s_rz / (rho r): the pressure cancels in
                 sigma_rr - sigma_tt, so water has no ring force and a uniform pressure balances exactly,
                 at the axis too (the form with a hoop pressure force p / (rho r) leaves the lattice's
                 error of that force, ~p / (rho r) x 1e-3, unbalanced: 10^6 m/s^2 under a water hammer)
  stress rate    L_tt = v_r / r: the hoop strain rate in the Jaumann rate (theta is the plane model's y)
Continuity and the pressure work take the pair sums' own cylindrical form (shown for the eq. 11 pair; the
water-rock pair's volume form alike), d rho_i/dt = sum_j mu_j
(v_i - (r_j / r_i) v_j) . grad W_ij (-> -rho (div v + v_r / r)), with v_j,z - v_i,z for v_j,z in the ring part
so that a uniform motion along z (a jet) compresses nothing: without the latter it is the adjoint of that
momentum under the rings' masses, whose pressure work is exactly the change of internal energy. The form with
the particle's own -rho v_r / r let a hydrostatic column go unstable at the axis within 0.3 s (tests/physics/
test_axisymmetric.py's cylinder at dx = 5 mm); the exact adjoint let a jet's front, 245 m/s along the axis,
compress or stretch the rings beside it by (x_ij / r_i) v_z . grad W, a factor of -4 at r = dx / 2, until a
density went negative (waterjet_axisymmetric, 29 us).
The axis r = 0 is a mirror (the symmetry plane x = 0: ghosts with v_r and s_rz negated, and r_j = -r, so
r v_r and r v_z are smooth across it; a particle that drifts across it is reflected, `reflect_at_axis`);
r is floored at AXIS_FLOOR_CELLS dx, where v_r, s_rr - s_tt and s_rz vanish by symmetry. The momentum's pair forces m_i mu_j and m_j mu_i differ off equal radii, so
momentum along z is conserved to the sums' accuracy, not to round-off as in the plane and 3D models.
"""
from __future__ import annotations

import math

import numpy as np

from engine._jit import inline, parallel_kernel, prange
from engine.particles.fields import DYNAMIC, GPLANE, INFLOW, KIND, MASS, PLANAR_MASS, POS, RHO, SDEV, VEL

AXIS_FLOOR_CELLS = 0.25  # the radius of an axis site's half cell's centroid ring [dx]


def ring_factors(points: np.ndarray, dx: float) -> np.ndarray:
    """2 pi r [m] of lattice sites (r = x, at least AXIS_FLOOR_CELLS dx): a ring's mass over its planar mass."""
    return 2.0 * math.pi * np.maximum(np.abs(points[:, 0]), AXIS_FLOOR_CELLS * dx)


@parallel_kernel
def planar_masses_pointwise(real, ints, n, floor):
    """mu = m / (2 pi max(|x|, floor)) [kg/m] of every dynamic and nozzle particle, ghosts included (a mirror
    ghost at -r is its source's ring)."""
    for i in prange(n):
        planar_mass_at(real, ints, i, floor)


@inline
def planar_mass_at(real, ints, i, floor):
    """planar_masses_pointwise of particle i."""
    kind = ints[KIND, i]
    if kind == DYNAMIC or kind == INFLOW:
        real[PLANAR_MASS, i] = real[MASS, i] / (2.0 * math.pi * max(abs(real[POS, i]), floor))


@parallel_kernel
def reflect_at_axis(real, ints, n):
    """A dynamic particle that drifted across the axis (x < 0) is put back at -x with its v_r reversed: the
    mirror's specular reflection (a ring cannot have a negative radius)."""
    for i in prange(n):
        reflect_at(real, ints, i)


@inline
def reflect_at(real, ints, i):
    """reflect_at_axis of particle i."""
    if ints[KIND, i] == DYNAMIC and ints[GPLANE, i] < 0 and real[POS, i] < 0.0:
        real[POS, i] = -real[POS, i]
        real[VEL, i] = -real[VEL, i]


@inline
def ring_velocity_dot_gradient(real, j, vxi, vzi, vx, vz, gx, gz, radius_i, floor):
    """Continuity's and the pressure work's velocity term v_ij . grad W + (x_ij / r_i) (v_j,r g_r + v_ji,z g_z)
    in place of v_ij . grad W (vx, vz: v_ij); r_j signed (a mirror ghost's is -r) and floored as in the
    planar masses, x_ij = r_i - r_j."""
    x_j = real[POS, j]
    r_j = max(abs(x_j), floor) if x_j >= 0.0 else -max(-x_j, floor)
    return vx * gx + vz * gz + (radius_i - r_j) / radius_i * ((vxi - vx) * gx - vz * gz)


@inline
def ring_terms(real, i, radius):
    """Solid particle i's ring force (a_r, a_z) [m/s^2] and its hoop strain rate v_r / r [1/s] at radius r
    (its x, floored)."""
    rho = real[RHO, i]
    a_r = (real[SDEV, i] - real[SDEV + 1, i]) / (rho * radius)  # (s_rr - s_tt) / (rho r)
    a_z = real[SDEV + 4, i] / (rho * radius)  # s_rz / (rho r)
    return a_r, a_z, real[VEL, i] / radius


def ring_volumes(points: np.ndarray, dx: float) -> np.ndarray:
    """Volume [m^3] of the rings swept by lattice cells dx^2 at the given (r, z) sites."""
    return ring_factors(points, dx) * dx * dx
