"""Mie–Gruneisen water on a cubic Us–up Hugoniot: paper 003 eq. 5 in LS-DYNA's *EOS_GRUNEISEN form.

With mu = rho/rho0 - 1 and E = rho0 e the internal energy per reference volume (e: field internal_energy,
J/kg), in compression (mu > 0)
    P = rho0 C^2 mu [1 + (1 - gamma0/2) mu - a/2 mu^2] / D^2 + (gamma0 + a mu) E,
    D = 1 - (S1 - 1) mu - S2 mu^2 / (mu + 1) - S3 mu^3 / (mu + 1)^2,
and in tension P = rho0 C^2 mu + (gamma0 + a mu) E. (Paper 003 prints eq. 5 without the factor mu in the
numerator and the square on D; LS-DYNA's manual and the Hugoniot need both.) The sound speed is the
isentropic c^2 = dP/drho|_e + P / rho^2 dP/de|_rho.
"""
from __future__ import annotations

import math

from engine._jit import inline
from engine.materials.table import LAW, RHO0, SOUND
from engine.spec.materials import MieGruneisenWater

MODEL = 2
SPEC = MieGruneisenWater
S1, S2, S3 = LAW, LAW + 1, LAW + 2  # Us–up slope coefficients [-]
GAMMA0 = LAW + 3  # Gruneisen coefficient [-]
A = LAW + 4  # volume correction a [-]


def parameters(spec: MieGruneisenWater, reference_velocity: float) -> dict[int, float]:
    """Law columns (the reference velocity is not used: the sound speed is the material's)."""
    return {SOUND: spec.sound_speed, S1: spec.s1, S2: spec.s2, S3: spec.s3, GAMMA0: spec.gruneisen_gamma,
            A: spec.volume_correction}


@inline
def state(rho, energy, row):
    """Pressure [Pa] and sound speed [m/s] at density rho [kg/m^3] and internal energy [J/kg]."""
    rho0, c0, gamma0, a = row[RHO0], row[SOUND], row[GAMMA0], row[A]
    mu = rho / rho0 - 1.0
    big_e = rho0 * energy
    k0 = rho0 * c0 * c0
    if mu > 0.0:
        s1, s2, s3 = row[S1], row[S2], row[S3]
        m1 = mu + 1.0
        num = k0 * mu * (1.0 + (1.0 - 0.5 * gamma0) * mu - 0.5 * a * mu * mu)
        dnum = k0 * (1.0 + 2.0 * (1.0 - 0.5 * gamma0) * mu - 1.5 * a * mu * mu)
        den = 1.0 - (s1 - 1.0) * mu - s2 * mu * mu / m1 - s3 * mu ** 3 / (m1 * m1)
        dden = -(s1 - 1.0) - s2 * mu * (mu + 2.0) / (m1 * m1) - s3 * mu * mu * (mu + 3.0) / m1 ** 3
        cold = num / (den * den)
        dcold = dnum / (den * den) - 2.0 * num * dden / den ** 3
    else:
        cold = k0 * mu
        dcold = k0
    p = cold + (gamma0 + a * mu) * big_e
    dp_drho = dcold / rho0 + a * energy  # at constant e: d/drho = (1/rho0) d/dmu
    dp_de = (gamma0 + a * mu) * rho0  # at constant rho
    return p, math.sqrt(max(dp_drho + p / (rho * rho) * dp_de, 0.0))
