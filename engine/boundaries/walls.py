"""Fixed wall particles: pressure and velocity extrapolated from the neighbouring particles.

Adami, Hu & Adams (2012), J. Comput. Phys. 231:7057, eqs. 22 and 27: a wall particle w takes
p_w = (sum_f p_f W_wf + g . sum_f rho_f r_wf W_wf) / sum_f W_wf, with r_wf = r_w - r_f, so the wall holds
the fluid up against gravity without a gap; its velocity seen by the viscous term is 2 v_w - v~ (no-slip,
v~ the Shepard-averaged neighbour velocity) or the fluid's own velocity (free-slip: no viscous shear).

A wall takes the law of its most weighted neighbour. Against water its pressure is clipped at zero (a wall
never pulls water). Against a solid it carries the solid's whole stress, tension included: the pressure
above unclipped and the Shepard mean of the neighbours' deviatoric stress, the boundary particles
"mirroring" the stress of paper 004 eq. 33 (Bui et al. 2008). The gravity term acts on the pressure only,
which gives the normal stress sigma_zz its exact lithostatic gradient rho g across the wall (the lateral
stress then takes rho g instead of K0 rho g over the wall's few layers).
"""
from __future__ import annotations

import numpy as np

from engine._jit import inline, parallel_kernel, prange
from engine.materials.dispatch import density_at_pressure
from engine.materials.table import IS_SOLID, RHO0
from engine.particles.fields import DYNAMIC, KIND, MASS, MAT, POS, PRES, RHO, SDEV, VBC, VEL, WALL
from engine.sph.kernels import kernel_value
from engine.sph.neighbours import BLOCK, neighbour_rows


@parallel_kernel
def extrapolate_walls_pairwise(real, ints, n, grid, table, prm):
    """Pressure, deviatoric stress (against solids), viscous velocity, and the density and mass (law of the
    most weighted neighbour) of every wall particle in [0, n)."""
    any_solid = table[:, IS_SOLID].max() > 0.0  # else no wall carries a deviatoric stress
    for blk in prange((n + BLOCK - 1) // BLOCK):
        ranges = np.empty((2, 25), dtype=np.int64)  # scratch per block, not per particle
        s_sum = np.empty(6)
        for w in range(blk * BLOCK, min(n, (blk + 1) * BLOCK)):
            if ints[KIND, w] == WALL:
                _extrapolate_wall(real, ints, w, grid, table, prm, ranges, s_sum, any_solid)


@inline
def _extrapolate_wall(real, ints, w, grid, table, prm, ranges, s_sum, any_solid):
    """One wall particle's pressure, deviatoric stress, viscous velocity, density and mass."""
    xw, yw, zw = real[POS, w], real[POS + 1, w], real[POS + 2, w]
    n_ranges = neighbour_rows(xw, yw, zw, grid, prm.support, ranges)
    w_sum = p_sum = w_best = 0.0
    mat = ints[MAT, w]
    vx = vy = vz = 0.0
    s_sum[:] = 0.0
    for rr in range(n_ranges):
        for f in range(ranges[0, rr], ranges[1, rr]):
            if ints[KIND, f] != DYNAMIC:
                continue
            dx, dy, dz = xw - real[POS, f], yw - real[POS + 1, f], zw - real[POS + 2, f]
            r2 = dx * dx + dy * dy + dz * dz
            if r2 >= prm.support * prm.support:
                continue
            wgt = kernel_value(np.sqrt(r2) / prm.h, prm.kernel, prm.sigma)
            w_sum += wgt
            # gravity (0, 0, -g) . r_wf
            p_sum += (real[PRES, f] - prm.gravity * dz * real[RHO, f]) * wgt
            if wgt > w_best:  # the wall takes the EOS of its most weighted neighbour
                w_best, mat = wgt, ints[MAT, f]
            vx += real[VEL, f] * wgt
            vy += real[VEL + 1, f] * wgt
            vz += real[VEL + 2, f] * wgt
            if any_solid and table[ints[MAT, f], IS_SOLID] > 0.0:
                for k in range(6):
                    s_sum[k] += real[SDEV + k, f] * wgt
    solid = table[mat, IS_SOLID] > 0.0
    for k in range(6):
        real[SDEV + k, w] = s_sum[k] / w_sum if solid and w_sum > 0.0 else 0.0
    if w_sum > 0.0:
        real[PRES, w] = p_sum / w_sum if solid else max(p_sum / w_sum, 0.0)  # never pulls water
        real[RHO, w] = density_at_pressure(real[PRES, w], 0.0, table[mat])
        real[VBC, w] = -vx / w_sum
        real[VBC + 1, w] = -vy / w_sum
        real[VBC + 2, w] = -vz / w_sum
    else:
        real[PRES, w] = 0.0
        real[RHO, w] = table[mat, RHO0]
        real[VBC, w] = real[VBC + 1, w] = real[VBC + 2, w] = 0.0
    real[MASS, w] = real[RHO, w] * prm.particle_volume
