"""Pairwise rates of every dynamic particle: continuity, momentum, energy, stress rate, XSPH.

One fused gather loop over neighbours serves water and solids (paper 000: "the same pairwise sums"): each
pair is classified (engine.sph.pairs.pair_class) and its class's function returns its share; the loop
sums them and turns the velocity gradient of solids (an intact one's from its intact solid and wall
neighbours, a failed one's from every solid and wall neighbour), with the kernel-gradient correction where
no water touches them (engine.sph.velocity_gradient), into the Jaumann stress rate (paper 000 eq. 15), and
adds the hourglass control of intact solids on what that gradient does not see (engine.sph.hourglass). Each
particle of a two-phase solid (engine.sph.pairs.two_phase) gets its pore pressure (Shepard mean of its water
neighbours) in pore_pressure, and its degree of saturation S_r = min(sum_a V_a W_ia / sum_j V_j W_ij, 1) (water
over solid volume, i itself among the solids: a water particle of volume V stands for the pore water of the
solid volume V) in saturation_degree: 1 in full pores (a soil, a bcc rock), ~0.5 where half of them are filled
(a checkered rock); it weighs the pore pressure's push on the grains (Bishop's 1959 chi).
Wall particles carry an extrapolated pressure and the density and mass it gives in their neighbours'
law (engine.boundaries.walls); a wall neighbour j of particle i takes i's material parameters.
The pair functions read the material table as table[mat, column], never through a row view table[mat]: Numba
counts a view's references with atomic increments on the table's one header, which every thread then
contends for at every pair (measured, 2 threads, on saved 20-step states: the dam break's pair loop 97-99 ->
70-72 ms, the waterjet's 39-40 -> 34 ms, with bit-identical and round-off-identical rates).
"""
from __future__ import annotations

import math

import numpy as np

from engine._jit import inline, pair_kernel, prange
from engine.boundaries import walls
from engine.materials import failure
from engine.materials.elastic import jaumann_rate, stress_power
from engine.materials.table import DARCY, HOURGLASS, IS_SOLID, POROSITY, RHO0, SHEAR, SOUND
from engine.materials.tensor import full_tensor
from engine.particles.fields import (
    ACC,
    APPLIED_ACC,
    COMPRESSION_NEXT,
    DENERGY,
    DISP_GRAD_NEXT,
    DRHO,
    DSDEV,
    DSTRAIN,
    DYNAMIC,
    GPLANE,
    KIND,
    MAT,
    POS,
    PPORE,
    PRES,
    RHO,
    SATDEG,
    SDEV,
    VBC,
    VEL,
    VEL_GRAD,
    WALL,
    WALL_WATER_PRES,
    WALL_WATER_RHO,
    XSPH,
)
from engine.sph import axisymmetric, hourglass, pairs, velocity_gradient
from engine.sph.kernels import kernel_dwdr, kernel_value
from engine.sph.neighbours import BLOCK, neighbour_rows
from engine.sph.pair_terms import artificial_viscosity, compression_fraction


@pair_kernel
def compute_rates_pairwise(real, ints, n, grid, table, classes, art_stress, prm):
    """Rates of every dynamic, non-ghost particle in [0, n); returns the number of pair interactions.
    `classes` is the pair-class matrix of the material table (engine.sph.pairs.pair_class_matrix)."""
    n_blocks = (n + BLOCK - 1) // BLOCK
    pairs_total = 0
    for blk in prange(n_blocks):
        ranges = np.empty((2, 25), dtype=np.int64)
        s_i = np.empty(6)
        grad_v = np.empty((3, 3))
        moment = np.empty((3, 3))
        hg = np.empty(hourglass.N_SUMS)
        hg_mats = np.empty((3, 3, 3))
        s_full = np.empty((3, 3))
        ds = np.empty(6)
        sums = np.empty(pairs.N_SUMS)
        block_pairs = 0
        for i in range(blk * BLOCK, min(n, (blk + 1) * BLOCK)):
            if ints[KIND, i] != DYNAMIC or ints[GPLANE, i] >= 0:
                continue
            block_pairs += rates_of(real, ints, i, grid, table, classes, art_stress, prm, ranges, s_i, grad_v,
                                     moment, hg, hg_mats, s_full, ds, sums)
        pairs_total += block_pairs
    return pairs_total


@inline
def _hourglass_control(real, i, row, grad_v, hg, inverse, invertible, grad_u):
    """Add the hourglass control (engine.sph.hourglass) to i's acceleration, and write i's corrected
    displacement and velocity gradients for the next step's pair loop (the velocity gradient corrected even
    where the stress rate does not take it, a wetted particle). `inverse` is L^-1 where `invertible`
    (engine.sph.velocity_gradient.invert_moment); `grad_u` is (3, 3) scratch."""
    for a in range(3):
        for b in range(3):
            grad_u[a, b] = hg[hourglass.GRAD_U + 3 * a + b]
    if invertible:
        velocity_gradient.apply_inverse(grad_u, inverse)
    for a in range(3):
        for b in range(3):
            real[DISP_GRAD_NEXT + 3 * a + b, i] = grad_u[a, b]
            grad_u[a, b] = grad_v[a, b]
    if invertible:
        velocity_gradient.apply_inverse(grad_u, inverse)
    for a in range(3):
        for b in range(3):
            real[VEL_GRAD + 3 * a + b, i] = grad_u[a, b]
    stiffness = row[HOURGLASS] * row[SHEAR] / real[RHO, i]
    for a in range(3):
        real[ACC + a, i] += stiffness * hourglass.force(hg, real, i, a)


@inline
def _pore_pressure_push(real, i, row, sums, mats):
    """Add the pore pressure gradient's push on the grains of two-phase particle i, -(1 - n) S_r grad p / rho_i,
    grad p corrected by its water neighbours' moment matrix (engine.sph.pairs.two_phase); `mats` (3, 3, 3) scratch."""
    grad, moment = mats[0], mats[1]
    grad[:, :] = 0.0
    for b in range(3):
        grad[0, b] = sums[pairs.GRAD_PW + b] - real[PPORE, i] * sums[pairs.GRAD_W + b]
        for a in range(3):
            moment[a, b] = sums[pairs.GRAD_MOMENT + 3 * a + b]
    velocity_gradient.correct(grad, moment, mats[2])
    grains = (1.0 - row[POROSITY]) * real[SATDEG, i] / real[RHO, i]
    for a in range(3):
        real[ACC + a, i] -= grains * grad[0, a]


@inline
def rates_of(real, ints, i, grid, table, classes, art_stress, prm, ranges, s_i, grad_v, moment, hg, hg_mats, s_full,
              ds, sums):
    h = prm.h
    mat_i = ints[MAT, i]
    row_i = table[mat_i]  # once per particle (see the module docstring)
    solid_i = row_i[IS_SOLID] > 0.0
    xi, yi, zi = real[POS, i], real[POS + 1, i], real[POS + 2, i]
    vxi, vyi, vzi = real[VEL, i], real[VEL + 1, i], real[VEL + 2, i]
    rho_i, p_i = real[RHO, i], real[PRES, i] - prm.ambient_pressure  # gauge: see SolverParams.ambient_pressure
    for k in range(6):  # s_i / rho_i^2 (zero for fluids)
        s_i[k] = real[SDEV + k, i] / (rho_i * rho_i) if solid_i else 0.0
    zeta = prm.damping_rate  # dynamic relaxation (spec numerics.damping_rate)
    ax = real[APPLIED_ACC, i] - zeta * vxi
    ay = real[APPLIED_ACC + 1, i] - zeta * vyi
    az = real[APPLIED_ACC + 2, i] - zeta * vzi - prm.gravity
    div = drho = de = sx = sy = sz = 0.0
    grad_v[:, :] = 0.0
    moment[:, :] = 0.0
    hg[:] = 0.0
    hourglass_i = solid_i and row_i[HOURGLASS] > 0.0 and not failure.is_failed(ints, i)  # debris: none
    porous_i = solid_i and row_i[DARCY] > 0.0  # a two-phase solid
    # pore-water sums (V_a W_ia, V_a p_a W_ia) and the solid volume S_r is measured in (V_j W_ij, i included)
    sums[:] = 0.0
    sums[pairs.SOLID_W] = kernel_value(0.0, prm.kernel, prm.sigma) * real[prm.mass_row, i] / rho_i if porous_i else 0.0
    radius_i = max(xi, prm.axis_floor)  # axisymmetric: the ring's radius
    n_pairs = 0
    wetted = False  # a water neighbour across a contact: the stress rate then takes the raw gradient
    n_ranges = neighbour_rows(xi, yi, zi, grid, prm.search_radius, ranges)
    for rr in range(n_ranges):
        for j in range(ranges[0, rr], ranges[1, rr]):
            dx, dy, dz = xi - real[POS, j], yi - real[POS + 1, j], zi - real[POS + 2, j]
            r2 = dx * dx + dy * dy + dz * dz
            if r2 >= prm.support * prm.support or j == i or r2 == 0.0:
                continue  # r = 0: a pore-water particle on a symmetry plane and its own ghost
            n_pairs += 1
            r = math.sqrt(r2)
            f = kernel_dwdr(r / h, prm.kernel, prm.sigma, h) / r  # grad_i W = f * (r_i - r_j)
            gx, gy, gz = f * dx, f * dy, f * dz
            vx, vy, vz = vxi - real[VEL, j], vyi - real[VEL + 1, j], vzi - real[VEL + 2, j]
            wall_j = ints[KIND, j] == WALL
            if wall_j and solid_i and walls.is_free_slip(real, j):  # the velocity it shows a solid
                vx, vy, vz = vxi - real[VBC, j], vyi - real[VBC + 1, j], vzi - real[VBC + 2, j]
            cls = pairs.pair_class(classes, ints, i, j, wall_j)
            mat_j = mat_i if wall_j else ints[MAT, j]
            rho_j, m_j = real[RHO, j], real[prm.mass_row, j]  # walls: set from their extrapolated pressure
            p_j = real[PRES, j] - prm.ambient_pressure
            if wall_j and prm.two_phase and not solid_i:  # the wall's water state (engine.boundaries.walls)
                rho_j, p_j = real[WALL_WATER_RHO, j], real[WALL_WATER_PRES, j] - prm.ambient_pressure
                m_j = rho_j * prm.particle_volume
            vdotg = vx * gx + vy * gy + vz * gz
            if prm.axisymmetric:  # continuity's cylindrical form (engine.sph.axisymmetric)
                vdotg = axisymmetric.ring_velocity_dot_gradient(real, j, vxi, vzi, vx, vz, gx, gz, radius_i,
                                                                prm.axis_floor)
            if cls == pairs.FLUID_SOLID or cls == pairs.SOLID_FLUID:  # water on a dry solid: its normal approach
                approach = pairs.normal_approach(real, i if solid_i else j, vx, vy, vz, dx, dy, dz)
            else:
                approach = vx * dx + vy * dy + vz * dz
            pi_ij = artificial_viscosity(approach, r2, h, table, mat_i, mat_j, rho_i, rho_j)
            if pi_ij != 0.0 and solid_i and (cls == pairs.SOLID_SOLID or cls == pairs.WALL_PAIR):
                pi_ij *= pairs.debris_viscosity_scale(real, ints, i, j, wall_j)
            iso = p_i / (rho_i * rho_i) + p_j / (rho_j * rho_j) + pi_ij  # eq. 12's isotropic factor
            if cls == pairs.FLUID_FLUID:
                share = pairs.fluid_fluid(table, mat_i, mat_j, prm, r, r2, f, dz, gx, gy, gz, vx, vy, vz,
                                          rho_i, rho_j, m_j, vdotg, iso)
            elif cls == pairs.WALL_PAIR:
                share = pairs.wall(real, ints, i, j, table, mat_i, solid_i, prm, r2, f, dx, dy, dz, gx, gy,
                                   gz, vx, vy, vz, rho_i, rho_j, m_j, vdotg, iso, s_i, grad_v, moment, hg,
                                   hourglass_i)
            elif cls == pairs.SOLID_SOLID:
                share = pairs.solid_solid(real, ints, i, j, prm, r, r2, dx, dy, dz, gx, gy, gz, vx, vy, vz, rho_j, m_j,
                                          vdotg, iso, s_i, art_stress, grad_v, moment, hg, hourglass_i, sums,
                                          porous_i)
            elif cls == pairs.SOLID_CONTACT:
                share = pairs.solid_contact(real, i, table, mat_i, mat_j, prm, r, dx, dy, dz, gx, gy, gz, vx,
                                            vy, vz, m_j, vdotg, pi_ij)
            elif cls == pairs.TWO_PHASE:
                mat_soil = mat_i if solid_i else mat_j
                share = pairs.two_phase(real, j, solid_i, table, mat_soil, prm, r, dx, dy, dz, gx, gy, gz, vx,
                                        vy, vz, rho_i, p_j, rho_j, m_j, vdotg, sums)
            else:
                wetted = True
                share = pairs.fluid_solid(real, i, j, solid_i, gx, gy, gz, vx, vy, vz, rho_i, p_i, p_j, rho_j, m_j,
                                          vdotg, pi_ij, table[mat_j if solid_i else mat_i, RHO0])
            ax += share[0]
            ay += share[1]
            az += share[2]
            div += share[3]
            drho += share[4]
            de += share[5]
            sx += share[6]
            sy += share[7]
            sz += share[8]
    hoop = 0.0
    if prm.axisymmetric and solid_i:  # the ring force and hoop strain rate (engine.sph.axisymmetric)
        a_r, a_z, hoop = axisymmetric.ring_terms(real, i, radius_i)
        ax += a_r
        az += a_z
    real[ACC, i], real[ACC + 1, i], real[ACC + 2, i] = ax, ay, az
    real[DRHO, i] = div + drho
    real[XSPH, i] = prm.xsph_epsilon * sx
    real[XSPH + 1, i] = prm.xsph_epsilon * sy
    real[XSPH + 2, i] = prm.xsph_epsilon * sz
    if solid_i:
        velocity_gradient.complete_moment(moment)
        pairs.store_surface_normal(real, i, sums, h)
        pore_w = sums[pairs.PORE_W]
        real[PPORE, i] = sums[pairs.PORE_PW] / pore_w if pore_w > 0.0 else 0.0
        real[SATDEG, i] = min(pore_w / sums[pairs.SOLID_W], 1.0) if porous_i else 0.0
        if porous_i and pore_w > 0.0:
            _pore_pressure_push(real, i, row_i, sums, hg_mats)
        inverse = hg_mats[2]  # L^-1, once for the three gradients it corrects (none for wetted debris)
        invertible = (hourglass_i or not wetted) and velocity_gradient.invert_moment(moment, inverse)
        if hourglass_i:
            _hourglass_control(real, i, row_i, grad_v, hg, inverse, invertible, hg_mats[0])
        if not wetted and invertible:  # engine.sph.velocity_gradient: the correction is unstable against water
            velocity_gradient.apply_inverse(grad_v, inverse)
        if prm.axisymmetric:
            grad_v[1, 1] = hoop  # theta is the plane model's y: the hoop strain rate v_r / r
        real[COMPRESSION_NEXT, i] = compression_fraction(grad_v, row_i[SOUND], h)
        full_tensor(real[SDEV:SDEV + 6, i], s_full)
        real[DSTRAIN, i] = jaumann_rate(s_full, grad_v, row_i[SHEAR], ds)
        de += stress_power(s_full, grad_v) / rho_i  # the elastic strain energy's deviatoric part
        for k in range(6):  # a failed particle's too: engine.materials.failure.relieve keeps it on its cone
            real[DSDEV + k, i] = ds[k]
    real[DENERGY, i] = de
    return n_pairs
