"""Equations of state, pointwise: pressure from density and its inverse."""
from __future__ import annotations

from engine._jit import inline

TAIT = 0
HOOKE = 1


@inline
def tait_pressure(rho, rho0, stiffness, gamma):
    """Tait EOS, paper 000 eq. 9: P = B ((rho/rho0)^gamma - 1) [Pa]; B = rho0 c0^2 / gamma."""
    return stiffness * ((rho / rho0) ** gamma - 1.0)


@inline
def tait_density(p, rho0, stiffness, gamma):
    """Inverse of the Tait EOS [kg/m^3]; pressures below -B give the vacuum limit 0."""
    ratio = 1.0 + p / stiffness
    return rho0 * ratio ** (1.0 / gamma) if ratio > 0.0 else 0.0


@inline
def hooke_pressure(rho, rho0, bulk_modulus):
    """Hooke EOS, paper 000 eq. 13: P = K (rho/rho0 - 1) [Pa]."""
    return bulk_modulus * (rho / rho0 - 1.0)


@inline
def hooke_density(p, rho0, bulk_modulus):
    """Inverse of the Hooke EOS [kg/m^3]."""
    return rho0 * (1.0 + p / bulk_modulus)
