"""Whole-system totals and probe interpolation, recorded into timeseries.csv."""
from __future__ import annotations

import numpy as np

from engine._jit import inline, parallel_kernel, prange
from engine.materials.table import IS_SOLID
from engine.materials.tensor import full_tensor, symmetric_eigen
from engine.particles.fields import DYNAMIC, ENERGY, GPLANE, KIND, MASS, MAT, POS, PRES, RHO, SDEV, VEL
from engine.sph.kernels import kernel_value
from engine.sph.neighbours import neighbour_rows

TOTAL_COLUMNS = ("total_mass", "momentum_x", "momentum_y", "momentum_z", "kinetic_energy", "internal_energy")
# pressure and velocity of all dynamic particles; then the water pressure of fluid particles only (at the
# stagnation point of a jet: the load on the rock) and, of the stress tensor sigma = -p I + s Shepard-interpolated
# over solid particles only (tension positive): sigma_zz (the rock's normal stress under a jet), the von Mises
# stress sqrt(3/2 s:s) (LS-DYNA's "effective stress", paper 001), the largest principal stress and the rock's
# pressure p (compression positive)
PROBE_QUANTITIES = ("pressure", "velocity_x", "velocity_y", "velocity_z", "water_pressure", "rock_sigma_zz",
                    "rock_von_mises", "rock_max_principal", "rock_pressure")
N_PROBE_QUANTITIES = len(PROBE_QUANTITIES)


@parallel_kernel
def reduce_totals(real, ints, n, out):
    """Mass [kg], momentum [kg m/s], kinetic and internal energy [J] of the dynamic particles."""
    mass = px = py = pz = kinetic = internal = 0.0
    for i in prange(n):
        if ints[KIND, i] != DYNAMIC or ints[GPLANE, i] >= 0:
            continue
        m = real[MASS, i]
        vx, vy, vz = real[VEL, i], real[VEL + 1, i], real[VEL + 2, i]
        mass += m
        px += m * vx
        py += m * vy
        pz += m * vz
        kinetic += 0.5 * m * (vx * vx + vy * vy + vz * vz)
        internal += m * real[ENERGY, i]
    out[0], out[1], out[2], out[3], out[4], out[5] = mass, px, py, pz, kinetic, internal


@parallel_kernel
def interpolate_probes(real, ints, grid, probes, table, prm, out):
    """PROBE_QUANTITIES at each probe: Shepard-interpolated pressure [Pa] and velocity [m/s] of dynamic
    particles, water pressure [Pa] of fluid ones, stress read-outs [Pa] of solid ones (NaN when no such
    particle is within the kernel support). out: (n_probes, N_PROBE_QUANTITIES)."""
    for k in prange(probes.shape[0]):
        ranges = np.empty((2, 25), dtype=np.int64)
        solid = np.zeros(7)  # w-weighted s (6 components) and p of solid particles
        x, y, z = probes[k, 0], probes[k, 1], probes[k, 2]
        n_ranges = neighbour_rows(x, y, z, grid, prm.search_radius, ranges)
        wsum = p = vx = vy = vz = w_fluid = p_fluid = w_solid = 0.0
        for rr in range(n_ranges):
            for j in range(ranges[0, rr], ranges[1, rr]):
                if ints[KIND, j] != DYNAMIC:
                    continue
                r2 = (x - real[POS, j]) ** 2 + (y - real[POS + 1, j]) ** 2 + (z - real[POS + 2, j]) ** 2
                if r2 >= prm.support * prm.support:
                    continue
                w = kernel_value(np.sqrt(r2) / prm.h, prm.kernel, prm.sigma) * real[prm.mass_row, j] / real[RHO, j]
                wsum += w
                p += w * real[PRES, j]
                vx += w * real[VEL, j]
                vy += w * real[VEL + 1, j]
                vz += w * real[VEL + 2, j]
                if table[ints[MAT, j], IS_SOLID] != 0.0:
                    w_solid += w
                    for c in range(6):
                        solid[c] += w * real[SDEV + c, j]
                    solid[6] += w * real[PRES, j]
                else:
                    w_fluid += w
                    p_fluid += w * real[PRES, j]
        out[k, :] = np.nan
        if wsum > 0.0:
            out[k, 0], out[k, 1], out[k, 2], out[k, 3] = p / wsum, vx / wsum, vy / wsum, vz / wsum
        if w_fluid > 0.0:
            out[k, 4] = p_fluid / w_fluid
        if w_solid > 0.0:
            _solid_readouts(solid / w_solid, out[k])


@inline
def _solid_readouts(mean, out):
    """sigma_zz, von Mises, largest principal stress and pressure [Pa] of the interpolated solid stress
    (mean: s in 6 components, then p) into out[5:9]."""
    s = mean[:6]
    sigma = np.empty((3, 3))
    values = np.empty(3)
    vectors = np.empty((3, 3))
    full_tensor(s, sigma)
    contracted = s[0] ** 2 + s[1] ** 2 + s[2] ** 2 + 2.0 * (s[3] ** 2 + s[4] ** 2 + s[5] ** 2)
    for a in range(3):
        sigma[a, a] -= mean[6]
    out[5] = sigma[2, 2]  # before symmetric_eigen diagonalises sigma
    symmetric_eigen(sigma, values, vectors)
    out[6] = np.sqrt(1.5 * contracted)
    out[7] = values.max()
    out[8] = mean[6]
