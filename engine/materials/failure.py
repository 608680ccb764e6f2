"""Failure of solids: each criterion one pointwise function, and the one place that says what a failed
particle does (paper 000 §3.3; paper 003 §3.1).

- CRITICAL_STRAIN: the accumulated equivalent strain reaches the critical strain;
- TRAVEL_DISTANCE: the distance from the initial position reaches the critical travel distance;
- MAX_PRINCIPAL: the largest principal EFFECTIVE stress (tension positive) reaches the tensile strength
  (first strength theory). Effective stress of Bishop (1959) with chi = S_r, tension positive:
  sigma' = sigma + S_r p_pore I, with sigma = -P I + s the total stress of the rock particle, p_pore its
  pore pressure (field pore_pressure, Shepard mean of its pore-water neighbours) and S_r its degree of
  saturation (field saturation_degree; 1 in full pores, where this is Terzaghi's sigma + p I; 0 for dry
  rock, where sigma' = sigma). Pore pressure lowers the compressive effective stress that holds the rock
  together (paper 000 §4.2), in proportion to how much of the pore space holds water.
The strain and travel criteria are kinematic: the pore pressure reaches them through the eq. 16 force in
the rock momentum equation (engine.sph.rates). Every intact solid's largest principal effective stress is
stored in the field effective_principal_stress (written to result.h5).
A failed particle (field `failed`, read by the pair loop and the crater analysis) keeps its mass, carries
no deviatoric stress and no tension (`relieve`), and its failure time is recorded; failure is irreversible.
"""
from __future__ import annotations

import math

import numpy as np

from engine._jit import inline
from engine.materials.tensor import full_tensor, symmetric_eigen
from engine.particles.fields import FAILED, POS, POS0, PPORE, PRES, SATDEG, SDEV, SEFF, STRAIN, TFAIL

NONE = 0
CRITICAL_STRAIN = 1
TRAVEL_DISTANCE = 2
MAX_PRINCIPAL = 3
CRITERIA = {"none": NONE, "critical_strain": CRITICAL_STRAIN, "travel_distance": TRAVEL_DISTANCE,
            "max_principal_stress": MAX_PRINCIPAL}


@inline
def effective_principal_stress(real, i):
    """Largest principal effective stress sigma' = -P I + s + S_r p_pore I of particle i [Pa]."""
    sigma = np.empty((3, 3))
    values = np.empty(3)
    vectors = np.empty((3, 3))
    full_tensor(real[SDEV:SDEV + 6, i], sigma)
    for a in range(3):
        sigma[a, a] += real[SATDEG, i] * real[PPORE, i] - real[PRES, i]
    symmetric_eigen(sigma, values, vectors)
    return values.max()


@inline
def travel(real, i):
    """Distance of particle i from its initial position [m]."""
    d2 = 0.0
    for a in range(3):
        d2 += (real[POS + a, i] - real[POS0 + a, i]) ** 2
    return math.sqrt(d2)


@inline
def reached(criterion, threshold, real, i):
    """Whether particle i meets its material's criterion (`value >= threshold`)."""
    if criterion == CRITICAL_STRAIN:
        return real[STRAIN, i] >= threshold
    if criterion == TRAVEL_DISTANCE:
        return travel(real, i) >= threshold
    if criterion == MAX_PRINCIPAL:
        return real[SEFF, i] >= threshold
    return False


@inline
def is_failed(ints, i):
    """Whether particle i has failed."""
    return ints[FAILED, i] != 0


@inline
def fail(real, ints, i, time):
    """Flag particle i failed at `time` [s] and drop its deviatoric stress."""
    ints[FAILED, i] = 1
    real[TFAIL, i] = time
    real[SDEV:SDEV + 6, i] = 0.0


@inline
def relieve(real, i, p):
    """What a failed solid carries: pressure p [Pa] without tension and no deviatoric stress."""
    real[SDEV:SDEV + 6, i] = 0.0
    return max(p, 0.0)
