"""Pair interactions, one inline function per pair class, picked by `pair_class`.

The class of a pair (i, j), i a dynamic particle, comes from the pair-class matrix built with the material
table (fluid or solid on each side; any water against a two-phase soil, a Drucker–Prager soil with a
permeability) and from three particle attributes: a wall neighbour (kind WALL), solids of different contact
bodies (field `body`), and pore water (phase PORE_WATER) against its saturated rock, which is two-phase too
(engine.materials.table.two_phase_solids). Free water meets a saturated rock across a contact, as it meets dry
rock: over an impact's microseconds a jet barely enters a rock's pores (at k = 1e-7 m/s and 30 MPa across
1 mm the pore water moves about 20 um, 0.2 dx at 0.1 mm, in 15 us), and
free water given the soils' coupling there is stopped by the drag inside the rock's space instead of on its
surface (measured: a 2.2 GPa water pressure under a 245 m/s jet, six times the water hammer). Each function
returns its pair's share of i's rates,
(a_x, a_y, a_z, continuity, density diffusion, energy, XSPH_x, XSPH_y, XSPH_z), and adds the velocity
gradient of solids, its moment matrix and hourglass sums to `grad_v`, `moment` and `hg`
(engine.sph.velocity_gradient, engine.sph.hourglass), and the
pore-water and solid kernel sums of a two-phase solid to `sums` (see engine.sph.rates).

Shared by every class, and computed once per pair by the fused loop (engine.sph.rates), which passes it in:
j's mass and density, v_ij . grad W, the Monaghan artificial viscosity Pi_ij (eqs. 16-18) and the isotropic
factor iso = p_i / rho_i^2 + p_j / rho_j^2 + Pi_ij of momentum paper 000 eq. 12 with the total stress
sigma = -P I + s (eq. 14). iso also sets the energy rate
0.5 m_j iso v_ij . grad W (pressure and viscous work); continuity eq. 11, sum m_j v_ij . grad W, the form
that pairs with the sigma / rho^2 momentum so that the pressure work equals the change of EOS energy.
Water across a contact with a solid uses the volume form of both instead (`fluid_solid`).
The pressures p here are gauge pressures, p - p_a (SolverParams.ambient_pressure, 0 unless the scenario
is confined): a uniform ambient pressure has no divergence, so it only sets what a free surface stands at
(engine.boundaries.confinement); the laws see the absolute pressure.
"""
from __future__ import annotations

import math

import numpy as np

from engine._jit import inline
from engine.materials import drucker_prager, failure
from engine.materials.elastic import ART_STRESS_ACTIVE
from engine.materials.table import (
    DARCY,
    FORCHHEIMER,
    IS_SOLID,
    MODEL,
    POROSITY,
    RHO0,
    SOUND,
    VISC,
    two_phase_solids,
)
from engine.particles.fields import (
    BODY,
    COMPRESSION,
    FREE_SLIP,
    MAT,
    PHASE,
    PORE_WATER,
    SDEV,
    SURFACE_NORMAL,
    SURFACE_NORMAL_NEXT,
    VBC,
    VEL,
    WALLCOND,
)
from engine.sph import velocity_gradient
from engine.sph.kernels import kernel_value
from engine.sph.pair_terms import (
    density_diffusion,
    fracture_repulsion,
    laminar_viscosity,
)

FLUID_FLUID = 0
FLUID_SOLID = 1  # i fluid, j solid
SOLID_FLUID = 2  # i solid, j fluid
SOLID_SOLID = 3
WALL_PAIR = 4  # j a wall particle
SOLID_CONTACT = 5  # solids of different bodies (field `body`): a steel shot on rock, two shots
TWO_PHASE = 6  # water in a two-phase solid (either way round): the pore pressure gradient and Darcy's drag
# sums[] slots of a solid: of a two-phase one, pore-water Shepard sums, the solid volume of S_r, and the pore
# pressure gradient's sums (its raw estimate's two parts and the moment matrix of its water neighbours,
# row-major); of every one, -sum_j V_j grad W over its own body's neighbours (its outward normal, `fluid_solid`)
PORE_W, PORE_PW, SOLID_W, GRAD_PW, GRAD_W, GRAD_MOMENT, SURFACE = 0, 1, 2, 3, 6, 9, 18
N_SUMS = 21


def pair_class_matrix(table: np.ndarray) -> np.ndarray:
    """(n_materials, n_materials) int64 class of a pair of materials (fluid/solid on each side, a fluid with a
    two-phase soil TWO_PHASE; a saturated rock's pore water is told by its phase, `pair_class`)."""
    solid = table[:, IS_SOLID] > 0.0
    classes = np.where(solid[:, None], np.where(solid[None, :], SOLID_SOLID, SOLID_FLUID),
                       np.where(solid[None, :], FLUID_SOLID, FLUID_FLUID)).astype(np.int64)
    soil = two_phase_solids(table) & (table[:, MODEL] == drucker_prager.MODEL)
    classes[soil[:, None] & ~solid[None, :]] = TWO_PHASE
    classes[~solid[:, None] & soil[None, :]] = TWO_PHASE
    return classes


@inline
def pair_class(classes, ints, i, j, wall_j):
    """The class of pair (i, j)."""
    if wall_j:
        return WALL_PAIR
    cls = classes[ints[MAT, i], ints[MAT, j]]
    if cls == SOLID_SOLID and ints[BODY, i] != ints[BODY, j]:
        return SOLID_CONTACT
    if (cls == SOLID_FLUID and ints[PHASE, j] == PORE_WATER) or (cls == FLUID_SOLID and ints[PHASE, i] == PORE_WATER):
        return TWO_PHASE  # pore water in its saturated rock (a two-phase solid, engine.scenarios.waterjet)
    return cls


@inline
def debris_viscosity_scale(real, ints, i, j, wall_j):
    """Factor of the artificial viscosity in a pair of solid i with a solid or wall j: between two debris
    (failed) particles the mean of their Balsara compression fractions, between debris and a wall the
    debris's (engine.sph.pair_terms.compression_fraction); else 1 (paper 000 §2.4). Unswitched, the
    viscosity acts on debris sliding past a lattice as a drag that does not depend on its friction: a
    frictionless debris slab sliding on a wall at 0.05 m/s lost 3.4 m/s^2 (tests/physics/test_debris_friction.py).
    Not switched against intact rock: there, debris sliding over a lattice without it went unstable (the same
    test's intact-rock case), so that contact keeps the drag."""
    if not failure.is_failed(ints, i):
        return 1.0
    if wall_j:
        return real[COMPRESSION, i]
    if failure.is_failed(ints, j):
        return 0.5 * (real[COMPRESSION, i] + real[COMPRESSION, j])
    return 1.0


@inline
def _force(m_j, iso, dev_xx, dev_yy, dev_zz, dev_xy, dev_xz, dev_yz, gx, gy, gz):
    """m_j (-iso I + dev) . grad W: the momentum of eq. 12 for a stress factor split into its parts."""
    cxx, cyy, czz = dev_xx - iso, dev_yy - iso, dev_zz - iso
    return (m_j * (cxx * gx + dev_xy * gy + dev_xz * gz), m_j * (dev_xy * gx + cyy * gy + dev_yz * gz),
            m_j * (dev_xz * gx + dev_yz * gy + czz * gz))


@inline
def _both(real, s_i, inv_j, j, k):
    """Component k of s_i / rho_i^2 + s_j / rho_j^2, both deviatoric stresses of a pair (s_i pre-divided)."""
    return s_i[k] + inv_j * real[SDEV + k, j]


@inline
def fluid_fluid(table, mat_i, mat_j, prm, r, r2, f, dz, gx, gy, gz, vx, vy, vz, rho_i, rho_j, m_j, vdotg,
                iso):
    """Water on water: eq. 12 pressure and viscosity, Morris et al. (1997) laminar viscosity (paper 004
    eq. 32); within one fluid, delta-SPH density diffusion (Molteni & Colagrossi 2009, hydrostatic
    correction of Fourtakas et al. 2019) and XSPH."""
    h = prm.h
    ax, ay, az = _force(m_j, iso, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, gx, gy, gz)
    if table[mat_i, VISC] > 0.0:
        visc = laminar_viscosity(f, r2, h, m_j, table[mat_i, VISC], table[mat_j, VISC], rho_i, rho_j)
        ax += visc * vx
        ay += visc * vy
        az += visc * vz
    drho = sx = sy = sz = 0.0
    if mat_j == mat_i:
        if prm.density_diffusion > 0.0:
            drho = density_diffusion(prm.density_diffusion, h, table[mat_i, SOUND], table[mat_i, RHO0],
                                     prm.gravity, dz, rho_i, rho_j, f, r2, m_j / rho_j)
        if prm.xsph_epsilon > 0.0:
            w = kernel_value(r / h, prm.kernel, prm.sigma) * m_j / (0.5 * (rho_i + rho_j))
            sx, sy, sz = -w * vx, -w * vy, -w * vz
    return ax, ay, az, m_j * vdotg, drho, 0.5 * m_j * iso * vdotg, sx, sy, sz


@inline
def wall(real, ints, i, j, table, mat_i, solid_i, prm, r2, f, dx, dy, dz, gx, gy, gz, vx, vy, vz, rho_i,
         rho_j, m_j, vdotg, iso, s_i, grad_v, moment, hg, hourglass_i):
    """A wall neighbour (engine.boundaries.walls: extrapolated pressure, the density and mass it gives in i's
    law, i's material parameters): eq. 12 pressure; for water, the no-slip viscous term against the wall's
    extrapolated velocity; for a solid, both deviatoric stresses (the wall's mirrors the solid's) and the wall
    in its velocity gradient."""
    h = prm.h
    if solid_i:  # the wall's mirrored deviatoric stress (engine.boundaries.walls)
        inv_j = 1.0 / (rho_j * rho_j)
        ax, ay, az = _force(m_j, iso, _both(real, s_i, inv_j, j, 0), _both(real, s_i, inv_j, j, 1),
                            _both(real, s_i, inv_j, j, 2), _both(real, s_i, inv_j, j, 3),
                            _both(real, s_i, inv_j, j, 4), _both(real, s_i, inv_j, j, 5), gx, gy, gz)
        velocity_gradient.add_pair(grad_v, moment, hg, hourglass_i, real, i, j, True, m_j / rho_j, r2, h, vx, vy, vz,
                                   dx, dy, dz, gx, gy, gz)
    else:
        ax, ay, az = _force(m_j, iso, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, gx, gy, gz)
        mu = table[mat_i, VISC]
        if mu > 0.0 and ints[WALLCOND, j] != FREE_SLIP:
            visc = laminar_viscosity(f, r2, h, m_j, mu, mu, rho_i, rho_j)
            ax += visc * (real[VEL, i] - real[VBC, j])
            ay += visc * (real[VEL + 1, i] - real[VBC + 1, j])
            az += visc * (real[VEL + 2, i] - real[VBC + 2, j])
    return ax, ay, az, m_j * vdotg, 0.0, 0.5 * m_j * iso * vdotg, 0.0, 0.0, 0.0


@inline
def _voigt_work(t_xx, t_yy, t_zz, t_xy, t_xz, t_yz, vx, vy, vz, gx, gy, gz):
    """v . T . grad W for a symmetric tensor T given by its six components."""
    return (vx * (t_xx * gx + t_xy * gy + t_xz * gz) + vy * (t_xy * gx + t_yy * gy + t_yz * gz)
            + vz * (t_xz * gx + t_yz * gy + t_zz * gz))


@inline
def solid_solid(real, ints, i, j, prm, r, r2, dx, dy, dz, gx, gy, gz, vx, vy, vz, rho_j, m_j, vdotg, iso, s_i,
                art_stress, grad_v, moment, hg, hourglass_i, sums, porous_i):
    """Rock on rock: eq. 12 with both deviatoric stresses, the Monaghan/Gray artificial stress, the
    velocity gradient of the Jaumann rate (eq. 15): an intact particle's from intact neighbours only, a failed
    one's from every solid neighbour (engine.materials.failure: debris friction), the fracture repulsion of eq. 19 between a failed and
    an intact particle, and the solid volume of a two-phase solid's S_r. The artificial stress f^4 (R_i + R_j) (Gray et
    al. 2001) acts like a stress, so its work enters the energy rate as the mirror of its force (else it
    injects energy in tension: +7.5 % of a pulse's energy at each free-end reflection, measured)."""
    h = prm.h
    vol_j = m_j / rho_j
    inv_j = 1.0 / (rho_j * rho_j)
    a_xx = a_yy = a_zz = a_xy = a_xz = a_yz = 0.0
    if art_stress[ART_STRESS_ACTIVE, i] + art_stress[ART_STRESS_ACTIVE, j] > 0.0:  # else neither is in tension
        fn = (kernel_value(r / h, prm.kernel, prm.sigma) / prm.w_spacing) ** 4
        a_xx, a_yy, a_zz = (fn * (art_stress[0, i] + art_stress[0, j]), fn * (art_stress[1, i] + art_stress[1, j]),
                            fn * (art_stress[2, i] + art_stress[2, j]))
        a_xy, a_xz, a_yz = (fn * (art_stress[3, i] + art_stress[3, j]), fn * (art_stress[4, i] + art_stress[4, j]),
                            fn * (art_stress[5, i] + art_stress[5, j]))
    ax, ay, az = _force(m_j, iso, _both(real, s_i, inv_j, j, 0) + a_xx, _both(real, s_i, inv_j, j, 1) + a_yy,
                        _both(real, s_i, inv_j, j, 2) + a_zz, _both(real, s_i, inv_j, j, 3) + a_xy,
                        _both(real, s_i, inv_j, j, 4) + a_xz, _both(real, s_i, inv_j, j, 5) + a_yz, gx, gy, gz)
    art_work = _voigt_work(a_xx, a_yy, a_zz, a_xy, a_xz, a_yz, vx, vy, vz, gx, gy, gz)
    failed_i, failed_j = failure.is_failed(ints, i), failure.is_failed(ints, j)
    if failed_i or not failed_j:  # debris does not shear intact rock; debris is sheared by all (its friction)
        velocity_gradient.add_pair(grad_v, moment, hg, hourglass_i, real, i, j, False, vol_j, r2, h, vx, vy, vz, dx,
                                   dy, dz, gx, gy, gz)
    if prm.repulsion_strength > 0.0 and r < prm.repulsion_range and failed_i != failed_j:
        push = fracture_repulsion(r2, prm.repulsion_strength, prm.repulsion_range)
        ax += push * dx
        ay += push * dy
        az += push * dz
    if porous_i:
        sums[SOLID_W] += kernel_value(r / h, prm.kernel, prm.sigma) * vol_j
    sums[SURFACE] -= vol_j * gx
    sums[SURFACE + 1] -= vol_j * gy
    sums[SURFACE + 2] -= vol_j * gz
    return ax, ay, az, m_j * vdotg, 0.0, 0.5 * m_j * (iso * vdotg - art_work), 0.0, 0.0, 0.0


@inline
def fluid_solid(real, i, j, solid_i, gx, gy, gz, vx, vy, vz, rho_i, p_i, p_j, rho_j, m_j, vdotg, pi_ij, rho0_fluid):
    """Water against a dry solid, either way round: a central pair that carries the normal traction only,
    momentum -sum_j m_j (p_w + p_s - n.s.n) / (rho_i rho_j) (n.grad W) n + Pi, and only the water's continuity,
    rho_i sum_j V_j (n.v_ij)(n.grad W), the volume form of Colagrossi & Landrini (2003) on the normal parts. n
    is the solid particle's outward unit normal (field surface_normal, from its own body's neighbours; where it
    is 0, deep inside, the pair's own line) and s its deviatoric stress: inviscid water carries no shear, so
    across the wetted face only sigma_nn = -p_s + n.s.n meets -p_w; the water never reads the solid's shear,
    nor the solid the water's tangential motion; the artificial viscosity Pi damps the normal approach only
    (engine.sph.pairs.normal_approach). The solid's density rate sums its own body only: with the water's
    velocity in it, water arriving across a gap compressed the face rows before it touched them (a row-to-row
    zig-zag of 2.06 / 0.65 / 1.15 times the Riemann stress, 245 m/s water on rock in 1D) and a ball
    drifting at 1 mm/s in still water set the water moving at 2.35 m/s by 8 us in rings and 9 m/s by 20 us in
    3D; without it they are 1.5 and 1.6 mm/s, and the face row's continuity is one-sided like a free surface's
    (a water column at rest on rock: the face row 11.7 % under the closed form; tests/physics/
    test_interface_pressure.py). With the solid's whole stress across this pair (two forms before) the drifting
    ball's water reached 64 m/s in rings. The traction's work on the pair's relative motion is not matched in
    the solid's strain rate: that adjoint reads the water's own strain across the face as the rock's (measured:
    the round jet's 96 MPa zone in rings 0.43 -> 0.63 mm^3; tests/physics/test_axisymmetric.py), so it is left
    out and the pair's energy rate is its pressure and viscous work. Across rock (2000-2700 kg/m^3) and water
    the eq. 11-12 pair (m_j v_ij . grad W, sigma / rho^2) counts a rock neighbour's mass 2-2.7 times over in
    the water's density rate and pushes harder from the rock side at equal pressure (measured: a +-101 %
    row-to-row zig-zag in the rock under a water column at rest); the volume form balances equal stresses at
    equal volumes. Below its reference density rho0_fluid the water's pressure is already floored at
    cavitation, so the particle is partly void: in the force it counts with rho0 (its own continuity keeps its
    density). Its real density there, down to 0.06 kg/m^3 in water squeezed out from under a steel shot, made
    1 / (rho_i rho_j) blow a particle-jet run up (dt collapse)."""
    k = i if solid_i else j
    n0, n1, n2 = _surface_normal(real, k)
    if n0 != 0.0 or n1 != 0.0 or n2 != 0.0:
        g_n = n0 * gx + n1 * gy + n2 * gz
        vdotg += (n0 * vx + n1 * vy + n2 * vz) * g_n - (vx * gx + vy * gy + vz * gz)
        gx, gy, gz = g_n * n0, g_n * n1, g_n * n2
    continuity = 0.0 if solid_i else rho_i * m_j / rho_j * vdotg
    if solid_i:
        rho_j = max(rho_j, rho0_fluid)  # cavitated water: a void beside liquid at rho0 (see above)
    else:
        rho_i = max(rho_i, rho0_fluid)
    pressure = (p_i + p_j) / (rho_i * rho_j) + pi_ij
    iso = pressure - _normal_deviator(real, i if solid_i else j) / (rho_i * rho_j)
    return (-m_j * iso * gx, -m_j * iso * gy, -m_j * iso * gz, continuity, 0.0, 0.5 * m_j * pressure * vdotg, 0.0,
            0.0, 0.0)


@inline
def normal_approach(real, k, vx, vy, vz, dx, dy, dz):
    """(v_ij . n)(x_ij . n) of a water-solid pair, n solid k's outward unit normal (v_ij . x_ij where k has
    none): the approach along the wetted face's normal, which the pair's artificial viscosity damps."""
    n0, n1, n2 = _surface_normal(real, k)
    if n0 == 0.0 and n1 == 0.0 and n2 == 0.0:
        return vx * dx + vy * dy + vz * dz
    return (n0 * vx + n1 * vy + n2 * vz) * (n0 * dx + n1 * dy + n2 * dz)


@inline
def _surface_normal(real, k):
    """Solid particle k's outward unit normal (field surface_normal; 0 deep inside)."""
    return real[SURFACE_NORMAL, k], real[SURFACE_NORMAL + 1, k], real[SURFACE_NORMAL + 2, k]


@inline
def _normal_deviator(real, k):
    """n . s . n of solid particle k: its deviatoric stress [Pa] along its surface normal."""
    n0, n1, n2 = _surface_normal(real, k)
    return (n0 * n0 * real[SDEV, k] + n1 * n1 * real[SDEV + 1, k] + n2 * n2 * real[SDEV + 2, k]
            + 2.0 * (n0 * n1 * real[SDEV + 3, k] + n0 * n2 * real[SDEV + 4, k] + n1 * n2 * real[SDEV + 5, k]))


@inline
def store_surface_normal(real, i, sums, h):
    """Write solid i's outward unit normal from its SURFACE sum (`solid_solid`) to row surface_normal_next; 0
    where the sum is below 1 % of 1 / h (deep inside, where it cancels to round-off)."""
    cx, cy, cz = sums[SURFACE], sums[SURFACE + 1], sums[SURFACE + 2]
    norm = math.sqrt(cx * cx + cy * cy + cz * cz)
    scale = 1.0 / norm if norm * h > 0.01 else 0.0
    real[SURFACE_NORMAL_NEXT, i] = scale * cx
    real[SURFACE_NORMAL_NEXT + 1, i] = scale * cy
    real[SURFACE_NORMAL_NEXT + 2, i] = scale * cz


@inline
def solid_contact(real, i, table, mat_i, mat_j, prm, r, dx, dy, dz, gx, gy, gz, vx, vy, vz, m_j, vdotg,
                  pi_ij):
    """Solids of different bodies: a frictionless penalty contact that pushes and never pulls, the contact of
    DEM and of SPH contact algorithms. Two particles closer than one lattice spacing dx push apart along
    their line with a spring k (dx - r), k = M_ij dx^(dim - 2), M_ij = 2 M_i M_j / (M_i + M_j) the series
    P-wave modulus rho0 c^2 of the two (the spring of one lattice layer of each material, half a spacing
    each), plus the artificial viscosity of the impact. No stress crosses: no shear, no tension, and
    neither body's density or velocity gradient sees the other, so a shot rebounds instead of welding on.
    The spring's work goes to and from the pair's internal energy (half each), so kinetic plus internal
    energy is kept; the pair is symmetric, so momentum is. Continuity across the contact (the water-rock
    pair's volume form) was tried first and fails: two steel bars that part lose the density their contact
    partners gave them, sum_j V_j W(r_ij) ~ 0.3, a spurious tension of tens of GPa that blew up the parting
    ends (tests/physics/test_solid_contact.py)."""
    overlap = prm.spacing - r
    ax = ay = az = de = 0.0
    if overlap > 0.0:
        mod_i = table[mat_i, RHO0] * table[mat_i, SOUND] ** 2
        mod_j = table[mat_j, RHO0] * table[mat_j, SOUND] ** 2
        stiffness = 2.0 * mod_i * mod_j / (mod_i + mod_j) * (prm.spacing if prm.dimension == 3 else 1.0)
        push = stiffness * overlap / (real[prm.mass_row, i] * r)
        ax, ay, az = push * dx, push * dy, push * dz
        de = -0.5 * (ax * vx + ay * vy + az * vz)
    ax -= m_j * pi_ij * gx
    ay -= m_j * pi_ij * gy
    az -= m_j * pi_ij * gz
    return ax, ay, az, 0.0, 0.0, de + 0.5 * m_j * pi_ij * vdotg, 0.0, 0.0, 0.0


@inline
def two_phase(real, j, solid_i, table, mat_soil, prm, r, dx, dy, dz, gx, gy, gz, vx, vy, vz, rho_i, p_j,
              rho_j, m_j, vdotg, sums):
    """Water and a two-phase solid (a soil, a saturated rock), which share their space (paper 004 §2; the mixture
    of Bui et al. 2007): no contact pressure, only the interaction of the two continua, the solid's stress being
    the effective stress (the failure criteria read it as it is: the pore pressure is counted once, here).
    - Darcy's drag f = gamma_w n (v_w - v_s) / k per unit volume of water (paper 004 eq. 28; C = gamma_w n / k,
      row DARCY): the water a gets -sum_i V_i W_ai C (v_a - v_i) / rho_a (eq. 32); the soil n times its
      reaction per unit volume, n sum_a V_a W_ia C (v_a - v_i) / rho_i, since a water particle of volume V stands
      for the pore water n V (so momentum is kept). In steady flow the drag balances the water's head gradient:
      n (v_w - v_s) = k i, Darcy's law. With Forchheimer's (1901) term C grows to C (1 + b k n |v_a - v_i|)
      (row FORCHHEIMER = b k), the same on both sides of the pair: in steady flow i = q / k + b q^2.
    - The pore pressure gradient on the grains, -(1 - n) S_r grad p (paper 004 eq. 29 weighs it by the grains'
      volume fraction here, so that the effective stress carries gamma' = (rho_d - (1 - n) rho_w) g at rest and
      upward seepage lifts it at i_c = gamma' / gamma_w; S_r, the degree of saturation, is Bishop's (1959)
      chi, 1 in full pores and ~0.5 in a rock whose pores are half filled, engine.sph.rates): the soil gathers sum_a V_a p_a grad W and
      sum_a V_a grad W and their moment matrix L = sum_a V_a (x_a - x_i) (x) grad W, and engine.sph.rates forms
      grad p = [sum V_a (p_a - p_i) grad W] L^-1 with p_i their Shepard pore pressure: corrected (Randles &
      Libersky 1996, engine.sph.velocity_gradient), so that it is exact for a linear pressure inside the soil and
      beside a wall, where no water lies below.
    - The water's continuity takes the grains' motion, d rho_a / dt += rho_a (1 - n) / n sum_i V_i v_ai . grad W:
      with its own pair sums that is the pore water's mass balance (1 / K_w) dp/dt = -(1/n) div(q) - ((1 - n) / n)
      div(v_s) (Biot's storage equation for incompressible grains), so a soil that compresses raises its pore
      pressure (consolidation). The porosity n is the soil's, constant: the water particles in the pores are set at
      the soil's spacing with the water's own density (their volume is the pore water's over n).
    """
    w = kernel_value(r / prm.h, prm.kernel, prm.sigma)
    n = table[mat_soil, POROSITY]
    speed = math.sqrt(vx * vx + vy * vy + vz * vz)
    c_drag = table[mat_soil, DARCY] * (1.0 + table[mat_soil, FORCHHEIMER] * n * speed)
    vol_j = m_j / rho_j
    if solid_i:
        drag = -n * vol_j * w * c_drag / rho_i
        sums[PORE_W] += vol_j * w
        sums[PORE_PW] += vol_j * w * p_j
        sums[GRAD_PW] += vol_j * p_j * gx
        sums[GRAD_PW + 1] += vol_j * p_j * gy
        sums[GRAD_PW + 2] += vol_j * p_j * gz
        sums[GRAD_W] += vol_j * gx
        sums[GRAD_W + 1] += vol_j * gy
        sums[GRAD_W + 2] += vol_j * gz
        rel_x, grad_w = (dx, dy, dz), (gx, gy, gz)
        for a in range(3):
            for b in range(3):
                sums[GRAD_MOMENT + 3 * a + b] -= vol_j * rel_x[a] * grad_w[b]
        continuity = 0.0
    else:
        drag = -vol_j * w * c_drag / rho_i
        continuity = rho_i * (1.0 - n) / n * vol_j * vdotg
    return drag * vx, drag * vy, drag * vz, continuity, 0.0, 0.0, 0.0, 0.0, 0.0
