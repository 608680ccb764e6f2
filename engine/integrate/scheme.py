"""Pointwise updates of the kick–drift–kick scheme and the EOS pass."""
from __future__ import annotations

import numpy as np

from engine._jit import parallel_kernel, prange
from engine.particles import materials as M
from engine.particles.fields import (ACC, ACC_PREV, DENERGY, DRHO, DRHO_PREV, DSDEV, DSDEV_PREV, DSTRAIN, DYNAMIC,
                                     ENERGY, FAILED, GPLANE, HELD, KIND, MAT, POS, PRES, RHO, SDEV, STRAIN, VEL,
                                     XSPH)
from engine.physics import eos
from engine.physics.elasticity import artificial_stress, full_tensor


@parallel_kernel
def update_pressure_pointwise(real, ints, n, table, art_stress):
    """Pressure from density for every dynamic particle (ghosts included), and the artificial stress of
    intact solids. A failed solid carries no tension (pressure clipped at 0) and no deviatoric stress."""
    for i in prange(n):
        if ints[KIND, i] != DYNAMIC:
            continue
        row = table[ints[MAT, i]]
        rho = real[RHO, i]
        if row[M.EOS] == eos.TAIT:
            p = eos.tait_pressure(rho, row[M.RHO0], row[M.STIFF], row[M.GAMMA])
        else:
            p = eos.hooke_pressure(rho, row[M.RHO0], row[M.STIFF])
        if row[M.IS_SOLID] > 0.0 and ints[FAILED, i] != 0:
            p = max(p, 0.0)
            real[SDEV:SDEV + 6, i] = 0.0
        real[PRES, i] = p
        art_stress[:, i] = 0.0
        if row[M.IS_SOLID] > 0.0 and row[M.ART_STRESS] > 0.0 and ints[FAILED, i] == 0:
            sigma = np.empty((3, 3))
            full_tensor(real[SDEV:SDEV + 6, i], sigma)
            for a in range(3):
                sigma[a, a] -= p
            artificial_stress(sigma, rho, row[M.ART_STRESS], art_stress[:, i])


@parallel_kernel
def kick_drift_pointwise(real, ints, n, dt):
    """Steps 1–2: x(n+1) = x + dt (v + XSPH) + dt^2/2 a (velocity Verlet); v, density and deviatoric
    stress predicted to n+1 by Euler so the rates are evaluated at one consistent time level."""
    for i in prange(n):
        if ints[KIND, i] != DYNAMIC or ints[GPLANE, i] >= 0:
            continue
        moves = ints[HELD, i] == 0  # a held (clamped) particle keeps its position and velocity
        for a in range(3):
            real[ACC_PREV + a, i] = real[ACC + a, i]
            if moves:
                real[POS + a, i] += dt * (real[VEL + a, i] + 0.5 * dt * real[ACC + a, i] + real[XSPH + a, i])
                real[VEL + a, i] += dt * real[ACC + a, i]
        real[DRHO_PREV, i] = real[DRHO, i]
        real[RHO, i] += dt * real[DRHO, i]
        for k in range(6):
            real[DSDEV_PREV + k, i] = real[DSDEV + k, i]
            real[SDEV + k, i] += dt * real[DSDEV + k, i]
        real[STRAIN, i] += 0.5 * dt * real[DSTRAIN, i]
        real[ENERGY, i] += 0.5 * dt * real[DENERGY, i]


@parallel_kernel
def kick_pointwise(real, ints, n, dt):
    """Step 6: v, density and deviatoric stress corrected to the trapezoidal rule,
    y(n+1) = y(n) + dt/2 (f(n) + f(n+1)); second half kick of strain and energy."""
    for i in prange(n):
        if ints[KIND, i] != DYNAMIC or ints[GPLANE, i] >= 0:
            continue
        if ints[HELD, i] == 0:
            for a in range(3):
                real[VEL + a, i] += 0.5 * dt * (real[ACC + a, i] - real[ACC_PREV + a, i])
        real[RHO, i] += 0.5 * dt * (real[DRHO, i] - real[DRHO_PREV, i])
        for k in range(6):
            real[SDEV + k, i] += 0.5 * dt * (real[DSDEV + k, i] - real[DSDEV_PREV + k, i])
        real[STRAIN, i] += 0.5 * dt * real[DSTRAIN, i]
        real[ENERGY, i] += 0.5 * dt * real[DENERGY, i]
