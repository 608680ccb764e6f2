"""Failure criteria of rock particles, pointwise (paper 000 §3.3; paper 003 §3.1).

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
Failure is irreversible: the particle keeps its mass, loses its deviatoric stress and, through the EOS
pass, its tensile strength, and its failure time is recorded.
"""
from __future__ import annotations

import math

import numpy as np

from engine._jit import parallel_kernel, prange
from engine.particles import materials as M
from engine.particles.fields import (DYNAMIC, FAILED, GPLANE, KIND, MAT, POS, POS0, PPORE, PRES, SATDEG, SDEV,
                                     SEFF, STRAIN, TFAIL)
from engine.physics.elasticity import full_tensor, symmetric_eigen

NONE = 0
CRITICAL_STRAIN = 1
TRAVEL_DISTANCE = 2
MAX_PRINCIPAL = 3
CRITERIA = {"none": NONE, "critical_strain": CRITICAL_STRAIN, "travel_distance": TRAVEL_DISTANCE,
            "max_principal_stress": MAX_PRINCIPAL}


@parallel_kernel
def apply_failure_pointwise(real, ints, n, table, time):
    """Flag newly failed solid particles; returns how many failed in this call."""
    newly = 0
    for i in prange(n):
        if ints[KIND, i] != DYNAMIC or ints[GPLANE, i] >= 0 or ints[FAILED, i] != 0:
            continue
        row = table[ints[MAT, i]]
        if row[M.IS_SOLID] == 0.0:
            continue
        sigma = np.empty((3, 3))
        values = np.empty(3)
        vectors = np.empty((3, 3))
        full_tensor(real[SDEV:SDEV + 6, i], sigma)
        for a in range(3):
            sigma[a, a] += real[SATDEG, i] * real[PPORE, i] - real[PRES, i]  # sigma' = -P I + s + S_r p_pore I
        symmetric_eigen(sigma, values, vectors)
        real[SEFF, i] = values.max()
        criterion = int(row[M.FAILURE])
        if criterion == NONE:
            continue
        threshold = row[M.FAILURE_THRESHOLD]
        failed = False
        if criterion == CRITICAL_STRAIN:
            failed = real[STRAIN, i] >= threshold
        elif criterion == TRAVEL_DISTANCE:
            d2 = 0.0
            for a in range(3):
                d2 += (real[POS + a, i] - real[POS0 + a, i]) ** 2
            failed = math.sqrt(d2) >= threshold
        else:
            failed = real[SEFF, i] >= threshold
        if failed:
            ints[FAILED, i] = 1
            real[TFAIL, i] = time
            real[SDEV:SDEV + 6, i] = 0.0
            newly += 1
    return newly
