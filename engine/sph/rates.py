"""Pairwise rates of every dynamic particle: continuity, momentum, energy, stress rate, XSPH.

One gather loop over neighbours serves water and solids (paper 000: "the same pairwise sums"):
- continuity, paper 000 eq. 11, sum m_j v_ij . grad W: the form that pairs with the sigma / rho^2
  momentum of eq. 12 so that the pressure work equals the change of EOS energy (a volume-form continuity
  with this momentum does not conserve energy and feeds acoustic noise);
- momentum, paper 000 eq. 12 with the total stress sigma = -P I + s (eq. 14), Monaghan artificial
  viscosity (eqs. 16–18; mixed pairs take the mean alpha and beta of the two materials), Morris et al.
  (1997) laminar viscosity (paper 004 eq. 32), the Monaghan/Gray artificial stress between solids and the
  fracture repulsion of paper 000 eq. 19 between failed and intact solid particles;
- delta-SPH density diffusion (Molteni & Colagrossi 2009) with the hydrostatic correction of Fourtakas
  et al. (2019), between particles of the same fluid;
- the velocity gradient of solids, turned into the Jaumann stress rate (paper 000 eq. 15).
- pore water against rock (paper 000 eq. 16): rock–pore-water pairs take the pair factor
  (p_i + p_a) / (rho_i rho_a), whose pore-water half is eq. 16 and which replaces eq. 12's p_a / rho_a^2
  for those pairs, with the matching continuity rho_i sum V_j v_ij . grad W (Colagrossi & Landrini 2003);
  each rock particle's pore pressure (Shepard mean of its pore-water neighbours) goes to pore_pressure,
  and its degree of saturation S_r (pore-water volume fraction over the rock's porosity, at most 1; Bishop
  1959) to saturation_degree: 1 where the pores are full (bcc), ~0.5 where half of them are (checkered).
Wall particles carry an extrapolated pressure and the density and mass it gives in their neighbours'
EOS (engine.boundaries.walls); a wall neighbour j of particle i takes i's material parameters.
"""
from __future__ import annotations

import math

import numpy as np

from engine._jit import inline, pair_kernel, prange
from engine.particles import materials as M
from engine.particles.fields import (ACC, DENERGY, DRHO, DSDEV, DSTRAIN, DYNAMIC, FAILED, GPLANE, KIND, MASS,
                                     MAT, PHASE, PORE_WATER, POS, PPORE, PRES, RHO, SATDEG, SDEV, VBC, VEL, WALL,
                                     WALLCOND, XSPH, FREE_SLIP)
from engine.physics.elasticity import full_tensor, jaumann_rate
from engine.sph.kernels import kernel_dwdr, kernel_value
from engine.sph.neighbours import neighbour_rows
from engine.sph.pair_terms import (artificial_viscosity, density_diffusion, fracture_repulsion,
                                   laminar_viscosity)

BLOCK = 64  # particles per parallel work item (scratch arrays are per block)


@pair_kernel
def compute_rates_pairwise(real, ints, n, grid, table, art_stress, prm):
    """Rates of every dynamic, non-ghost particle in [0, n); returns the number of pair interactions."""
    n_blocks = (n + BLOCK - 1) // BLOCK
    pairs = 0
    for blk in prange(n_blocks):
        ranges = np.empty((2, 25), dtype=np.int64)
        s_i = np.empty(6)
        grad_v = np.empty((3, 3))
        s_full = np.empty((3, 3))
        ds = np.empty(6)
        block_pairs = 0
        for i in range(blk * BLOCK, min(n, (blk + 1) * BLOCK)):
            if ints[KIND, i] != DYNAMIC or ints[GPLANE, i] >= 0:
                continue
            block_pairs += _rates_of(real, ints, i, grid, table, art_stress, prm, ranges, s_i,
                                     grad_v, s_full, ds)
        pairs += block_pairs
    return pairs


@inline
def _rates_of(real, ints, i, grid, table, art_stress, prm, ranges, s_i, grad_v, s_full, ds):
    h = prm.h
    row_i = table[ints[MAT, i]]
    solid_i = row_i[M.IS_SOLID] > 0.0
    failed_i = ints[FAILED, i] != 0
    xi, yi, zi = real[POS, i], real[POS + 1, i], real[POS + 2, i]
    vxi, vyi, vzi = real[VEL, i], real[VEL + 1, i], real[VEL + 2, i]
    rho_i, p_i = real[RHO, i], real[PRES, i]
    for k in range(6):  # s_i / rho_i^2 (zero for fluids)
        s_i[k] = real[SDEV + k, i] / (rho_i * rho_i) if solid_i else 0.0
    ax, ay, az = 0.0, 0.0, -prm.gravity
    drho = 0.0
    div_term = 0.0
    de = 0.0
    sx, sy, sz = 0.0, 0.0, 0.0
    grad_v[:, :] = 0.0
    pore_w = 0.0  # sum over pore-water neighbours of V_a W_ia and V_a p_a W_ia (pore pressure, Shepard)
    pore_pw = 0.0
    porous_i = solid_i and row_i[M.POROSITY] > 0.0
    # sum of V_j W_ij over rock neighbours and i itself: the rock volume that S_r's pore volume is measured in
    solid_w = kernel_value(0.0, prm.kernel, prm.sigma) * real[MASS, i] / rho_i if porous_i else 0.0
    pore_i = ints[PHASE, i] == PORE_WATER
    n_pairs = 0
    n_ranges = neighbour_rows(xi, yi, zi, grid, prm.support, ranges)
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
            wall_j = ints[KIND, j] == WALL
            row_j = row_i if wall_j else table[ints[MAT, j]]
            solid_j = (not wall_j) and row_j[M.IS_SOLID] > 0.0
            p_j = real[PRES, j]
            rho_j, m_j = real[RHO, j], real[MASS, j]  # walls: set from their extrapolated pressure
            vol_j = m_j / rho_j
            vx, vy, vz = vxi - real[VEL, j], vyi - real[VEL + 1, j], vzi - real[VEL + 2, j]
            vdotg = vx * gx + vy * gy + vz * gz
            pore_pair = (not wall_j and ((solid_i and not solid_j and ints[PHASE, j] == PORE_WATER)
                                         or (pore_i and solid_j)))
            if pore_pair:  # rho_i sum_j V_j v_ij . grad W: pairs with the eq. 16 momentum form below
                div_term += rho_i * vol_j * vdotg
            else:
                div_term += m_j * vdotg  # paper 000 eq. 11
            pi_ij = artificial_viscosity(vx * dx + vy * dy + vz * dz, r2, h, row_i, row_j, rho_i, rho_j)
            # momentum, paper 000 eq. 12 with sigma = -P I + s: isotropic part first, deviatoric if solid
            iso = p_i / (rho_i * rho_i) + p_j / (rho_j * rho_j) + pi_ij
            # Pore water against rock, paper 000 eq. 16: the pore-water pressure acts on rock particle i as
            # -sum_a m_a p_a / (rho_i rho_a) grad W_ia. That IS the water half of this pair term with
            # p_a / rho_a^2 replaced by p_a / (rho_i rho_a), so eq. 16 REPLACES it (no double counting); the
            # rock half becomes its mirror p_i / (rho_i rho_a) so the pair force stays antisymmetric
            # (momentum conserved; the Colagrossi & Landrini 2003 form for unequal densities). The pore water
            # sees the same pair factor. Only pore-water particles (phase PORE_WATER, released or not) take
            # it: jet water against rock keeps the eq. 12 form, so dry runs are unchanged. Its continuity
            # partner (above) is Colagrossi & Landrini's rho_i sum V_j v_ij . grad W: eq. 11's m_j form would
            # count a rock neighbour's mass 2000/1000 times over in the pore water's density, whose eq. 11
            # update (linear, not multiplicative) then reaches zero when fractured rock opens.
            if pore_pair:
                iso = (p_i + p_j) / (rho_i * rho_j) + pi_ij
                if solid_i:
                    w_ij = kernel_value(r / h, prm.kernel, prm.sigma) * vol_j
                    pore_w += w_ij
                    pore_pw += w_ij * p_j
            cxx = cyy = czz = -iso
            cxy = cxz = cyz = 0.0
            if solid_i or solid_j:
                inv_j = 1.0 / (rho_j * rho_j) if solid_j else 0.0
                cxx += s_i[0] + inv_j * real[SDEV, j]
                cyy += s_i[1] + inv_j * real[SDEV + 1, j]
                czz += s_i[2] + inv_j * real[SDEV + 2, j]
                cxy += s_i[3] + inv_j * real[SDEV + 3, j]
                cxz += s_i[4] + inv_j * real[SDEV + 4, j]
                cyz += s_i[5] + inv_j * real[SDEV + 5, j]
            if solid_i and solid_j and prm.w_spacing > 0.0:
                fn = (kernel_value(r / h, prm.kernel, prm.sigma) / prm.w_spacing) ** 4
                cxx += fn * (art_stress[0, i] + art_stress[0, j])
                cyy += fn * (art_stress[1, i] + art_stress[1, j])
                czz += fn * (art_stress[2, i] + art_stress[2, j])
                cxy += fn * (art_stress[3, i] + art_stress[3, j])
                cxz += fn * (art_stress[4, i] + art_stress[4, j])
                cyz += fn * (art_stress[5, i] + art_stress[5, j])
            ax += m_j * (cxx * gx + cxy * gy + cxz * gz)
            ay += m_j * (cxy * gx + cyy * gy + cyz * gz)
            az += m_j * (cxz * gx + cyz * gy + czz * gz)
            de += 0.5 * m_j * iso * vdotg
            fluid_pair = not solid_i and not solid_j
            no_slip_j = not (wall_j and ints[WALLCOND, j] == FREE_SLIP)
            if fluid_pair and no_slip_j and row_i[M.VISC] > 0.0:  # Morris et al. 1997, paper 004 eq. 32
                if wall_j:
                    vx, vy, vz = vxi - real[VBC, j], vyi - real[VBC + 1, j], vzi - real[VBC + 2, j]
                visc = laminar_viscosity(f, r2, h, m_j, row_i[M.VISC], row_j[M.VISC], rho_i, rho_j)
                ax += visc * vx
                ay += visc * vy
                az += visc * vz
            if fluid_pair and not wall_j and ints[MAT, j] == ints[MAT, i]:
                if prm.density_diffusion > 0.0:
                    drho += density_diffusion(prm.density_diffusion, h, row_i[M.SOUND], row_i[M.RHO0],
                                              prm.gravity, dz, rho_i, rho_j, f, r2, vol_j)
                if prm.xsph_epsilon > 0.0:
                    w = kernel_value(r / h, prm.kernel, prm.sigma) * m_j / (0.5 * (rho_i + rho_j))
                    sx -= w * vx
                    sy -= w * vy
                    sz -= w * vz
            if porous_i and solid_j:
                solid_w += kernel_value(r / h, prm.kernel, prm.sigma) * vol_j
            if solid_i and (solid_j or wall_j):
                for a in range(3):  # grad_v[a, b] = sum V_j (v_j - v_i)_a dW/dx_b
                    va = -(vx if a == 0 else (vy if a == 1 else vz))
                    grad_v[a, 0] += vol_j * va * gx
                    grad_v[a, 1] += vol_j * va * gy
                    grad_v[a, 2] += vol_j * va * gz
                if solid_j and prm.repulsion_strength > 0.0 and r < prm.repulsion_range:
                    if failed_i != (ints[FAILED, j] != 0):
                        push = fracture_repulsion(r2, prm.repulsion_strength, prm.repulsion_range)
                        ax += push * dx
                        ay += push * dy
                        az += push * dz
    real[ACC, i], real[ACC + 1, i], real[ACC + 2, i] = ax, ay, az
    real[DRHO, i] = div_term + drho
    real[XSPH, i] = prm.xsph_epsilon * sx
    real[XSPH + 1, i] = prm.xsph_epsilon * sy
    real[XSPH + 2, i] = prm.xsph_epsilon * sz
    if solid_i:
        real[PPORE, i] = pore_pw / pore_w if pore_w > 0.0 else 0.0
        real[SATDEG, i] = min(pore_w / (row_i[M.POROSITY] * solid_w), 1.0) if porous_i else 0.0
        full_tensor(real[SDEV:SDEV + 6, i], s_full)
        real[DSTRAIN, i] = jaumann_rate(s_full, grad_v, row_i[M.SHEAR], ds)
        for k in range(6):
            real[DSDEV + k, i] = ds[k] if not failed_i else 0.0
    real[DENERGY, i] = de
    return n_pairs
