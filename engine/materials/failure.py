"""Failure of solids: each criterion one pointwise function, and the one place that says what a failed
particle does (paper 000 §3.3; paper 003 §3.1).

- CRITICAL_STRAIN: the CURRENT equivalent (von Mises) strain reaches the critical strain. It is read off the
  particle's state, its elastic deviatoric strain e = s / 2G: eps_eq = sqrt(2/3 e:e) = sigma_vM / (3 G)
  (`equivalent_strain`). Chosen over a strain from the neighbours' initial positions because it needs no
  reference neighbour list, is objective (the stress is), and is what the elastic law holds: a particle
  whose stress has relaxed (a passing reverberation, debris that slid by) is back below the threshold.
  In uniaxial stress it reaches UCS at eps_eq = UCS / (3 G) = 2 (1 + nu) UCS / (3 E);
- ACCUMULATED_STRAIN: the running total of the strain-rate magnitude (field `strain`, integrated in
  engine.integrate.scheme) reaches the threshold. It only grows, so reverberations and sliding debris
  raise it without deformation: a numerical history, kept as its own criterion for the calibrated preset
  (named critical_strain before issue 13);
- TRAVEL_DISTANCE: the distance from the initial position reaches the critical travel distance;
- MAX_PRINCIPAL: the largest principal stress sigma = -P I + s of the particle (tension positive) reaches the
  tensile strength (first strength theory). It is the EFFECTIVE stress: a solid's own stress is the
  skeleton's, and the pore water of a saturated rock acts on it only as the two-phase coupling's push and drag
  (engine.sph.pairs.two_phase, Bishop's chi = S_r weighing the push), so the pore pressure is counted once
  and is not added here. Pore pressure that pushes the grains apart raises it (paper 000 §4.2).
- PLASTIC_STRAIN: the equivalent plastic strain of a law with plastic flow (field plastic_strain) reaches the
  threshold: erosion, as paper 003 sets LS-DYNA (0.004; not part of the HJC law itself);
- DAMAGE: the damage D of a damage law (field damage, engine.materials.hjc) reaches the threshold (1: fully
  damaged).
The strain and travel criteria read the same state: the pore pressure reaches them through the two-phase
push in the rock momentum equation. Every intact solid's largest principal (effective) stress is stored in
the field effective_principal_stress (written to result.h5).
A failed particle (field `failed`, read by the pair loop and the crater analysis) keeps its mass and is
debris: a cohesionless frictional material (`relieve`). It carries no tension, and its deviatoric stress,
integrated from its velocity gradient against every solid and wall neighbour (failed and intact: debris
rubs on debris and on intact rock), is held on the Drucker–Prager cone of its friction angle
(engine.materials.drucker_prager; the material's failure.debris_friction_angle), so its shear strength is
Coulomb's: proportional to its pressure. A friction angle of 0 is the frictionless fluid of paper 000.
Its failure time is recorded; failure is irreversible.
"""
from __future__ import annotations

import math

from engine._jit import inline
from engine.materials import drucker_prager
from engine.materials.table import DEBRIS_CONE, FAILURE, FAILURE_THRESHOLD, SHEAR
from engine.materials.tensor import full_tensor, largest_eigenvalue
from engine.particles.fields import (
    DAMAGE,
    FAILED,
    PLASTIC_STRAIN,
    POS,
    POS0,
    PRES,
    SDEV,
    SEFF,
    STRAIN,
    TFAIL,
)

NONE = 0
CRITICAL_STRAIN = 1
TRAVEL_DISTANCE = 2
MAX_PRINCIPAL = 3
ACCUMULATED_STRAIN = 4
PLASTIC_STRAIN_REACHED = 5
DAMAGE_REACHED = 6
CRITERIA = {"none": NONE, "critical_strain": CRITICAL_STRAIN, "accumulated_strain": ACCUMULATED_STRAIN,
            "travel_distance": TRAVEL_DISTANCE, "max_principal_stress": MAX_PRINCIPAL,
            "plastic_strain": PLASTIC_STRAIN_REACHED, "damage": DAMAGE_REACHED}


@inline
def effective_principal_stress(real, i, mats):
    """Largest principal (effective) stress of particle i, of sigma = -P I + s [Pa], in closed form
    (engine.materials.tensor.largest_eigenvalue); `mats` (3, 3, 3) scratch."""
    sigma = mats[0]
    full_tensor(real[SDEV:SDEV + 6, i], sigma)
    for a in range(3):
        sigma[a, a] -= real[PRES, i]
    return largest_eigenvalue(sigma)


@inline
def travel(real, i):
    """Distance of particle i from its initial position [m]."""
    d2 = 0.0
    for a in range(3):
        d2 += (real[POS + a, i] - real[POS0 + a, i]) ** 2
    return math.sqrt(d2)


@inline
def von_mises_stress(real, i):
    """von Mises stress sqrt(3/2 s:s) of particle i [Pa] (LS-DYNA's "effective stress")."""
    s = real[SDEV:SDEV + 6, i]
    contracted = s[0] ** 2 + s[1] ** 2 + s[2] ** 2 + 2.0 * (s[3] ** 2 + s[4] ** 2 + s[5] ** 2)
    return math.sqrt(1.5 * contracted)


@inline
def equivalent_strain(real, i, shear_modulus):
    """Current von Mises equivalent strain of particle i, sigma_vM / (3 G) = sqrt(s:s / 6) / G [-]."""
    return von_mises_stress(real, i) / (3.0 * shear_modulus)


@inline
def reached(row, real, i):
    """Whether particle i meets its material's (table row's) criterion (`value >= threshold`)."""
    criterion, threshold = int(row[FAILURE]), row[FAILURE_THRESHOLD]
    if criterion == CRITICAL_STRAIN:
        return equivalent_strain(real, i, row[SHEAR]) >= threshold
    if criterion == ACCUMULATED_STRAIN:
        return real[STRAIN, i] >= threshold
    if criterion == TRAVEL_DISTANCE:
        return travel(real, i) >= threshold
    if criterion == MAX_PRINCIPAL:
        return real[SEFF, i] >= threshold
    if criterion == PLASTIC_STRAIN_REACHED:
        return real[PLASTIC_STRAIN, i] >= threshold
    if criterion == DAMAGE_REACHED:
        return real[DAMAGE, i] >= threshold
    return False


@inline
def is_failed(ints, i):
    """Whether particle i has failed."""
    return ints[FAILED, i] != 0


@inline
def fail(real, ints, i, time):
    """Flag particle i failed at `time` [s]; its stress goes onto the debris cone at the next pressure pass."""
    ints[FAILED, i] = 1
    real[TFAIL, i] = time


@inline
def relieve(real, i, p, row):
    """What a failed solid carries: pressure p [Pa] without tension, returned, and its deviatoric stress
    brought onto the cohesionless Drucker–Prager cone at that pressure (row: its material's table row)."""
    p = max(p, 0.0)
    drucker_prager.return_to_cone(real, i, row[DEBRIS_CONE], p)
    return p
