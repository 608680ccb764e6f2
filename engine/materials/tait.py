"""Tait water (paper 000 eq. 9): P = B ((rho/rho0)^gamma - 1), B = rho0 c0^2 / gamma."""
from __future__ import annotations

import math

from engine._jit import inline
from engine.materials.table import LAW, RHO0, SOUND
from engine.spec.materials import FluidMaterial

MODEL = 0
SPEC = FluidMaterial
STIFFNESS = LAW  # Tait B [Pa]
GAMMA = LAW + 1  # Tait exponent gamma [-]


def parameters(spec: FluidMaterial, reference_velocity: float) -> dict[int, float]:
    """Law columns; an unset sound speed is 10 x `reference_velocity` [m/s] (weakly compressible rule)."""
    c0 = spec.sound_speed or 10.0 * reference_velocity
    return {SOUND: c0, STIFFNESS: spec.density * c0 * c0 / spec.tait_gamma, GAMMA: spec.tait_gamma}


@inline
def state(rho, row):
    """Pressure [Pa] and sound speed [m/s] at density rho: c^2 = dP/drho = gamma (P + B) / rho."""
    b, gamma = row[STIFFNESS], row[GAMMA]
    p = b * ((rho / row[RHO0]) ** gamma - 1.0)
    return p, math.sqrt(max(gamma * (p + b) / rho, 0.0))


@inline
def density(p, row):
    """The inverse: rho = rho0 (1 + P/B)^(1/gamma) [kg/m^3]; 0 (vacuum) below P = -B."""
    ratio = 1.0 + p / row[STIFFNESS]
    return row[RHO0] * ratio ** (1.0 / row[GAMMA]) if ratio > 0.0 else 0.0
