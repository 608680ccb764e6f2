"""Whole-system totals and probe interpolation, recorded into timeseries.csv."""
from __future__ import annotations

import numpy as np

from engine._jit import parallel_kernel, prange
from engine.particles.fields import DYNAMIC, ENERGY, GPLANE, KIND, MASS, POS, PRES, RHO, VEL
from engine.sph.kernels import kernel_value
from engine.sph.neighbours import neighbour_rows

TOTAL_COLUMNS = ("total_mass", "momentum_x", "momentum_y", "momentum_z", "kinetic_energy", "internal_energy")
PROBE_QUANTITIES = ("pressure", "velocity_x", "velocity_y", "velocity_z")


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
def interpolate_probes(real, ints, grid, probes, prm, out):
    """Shepard-interpolated pressure [Pa] and velocity [m/s] of dynamic particles at each probe (NaN when
    no particle is within the kernel support). out: (n_probes, 4)."""
    for k in prange(probes.shape[0]):
        ranges = np.empty((2, 25), dtype=np.int64)
        x, y, z = probes[k, 0], probes[k, 1], probes[k, 2]
        n_ranges = neighbour_rows(x, y, z, grid, prm.support, ranges)
        wsum = p = vx = vy = vz = 0.0
        for rr in range(n_ranges):
            for j in range(ranges[0, rr], ranges[1, rr]):
                if ints[KIND, j] != DYNAMIC:
                    continue
                r2 = (x - real[POS, j]) ** 2 + (y - real[POS + 1, j]) ** 2 + (z - real[POS + 2, j]) ** 2
                if r2 >= prm.support * prm.support:
                    continue
                w = kernel_value(np.sqrt(r2) / prm.h, prm.kernel, prm.sigma) * real[MASS, j] / real[RHO, j]
                wsum += w
                p += w * real[PRES, j]
                vx += w * real[VEL, j]
                vy += w * real[VEL + 1, j]
                vz += w * real[VEL + 2, j]
        if wsum > 0.0:
            out[k, 0], out[k, 1], out[k, 2], out[k, 3] = p / wsum, vx / wsum, vy / wsum, vz / wsum
        else:
            out[k, :] = np.nan
