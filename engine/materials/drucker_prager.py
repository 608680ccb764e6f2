"""Cohesionless Drucker–Prager cone: the shear a frictional granular material holds at a given pressure.

Yield function f = sqrt(J2) + alpha I1 - k_c (paper 004 eq. 13), I1 = tr(sigma) = -3 P (tension positive),
J2 = s:s / 2, with the plane-strain match to Mohr–Coulomb alpha = tan(phi) / sqrt(9 + 12 tan^2 phi)
(paper 004 eq. 16; Bui et al. 2008). Without cohesion (k_c = 0) a state is admissible where
sqrt(J2) <= 3 alpha P, and nothing is carried in tension. With zero dilatancy (paper 004 eqs. 18-19,
psi = 0) the plastic flow is purely deviatoric, so the return to the cone scales s and leaves P alone.
Used for failed rock (engine.materials.failure.relieve).
"""
from __future__ import annotations

import math

from engine._jit import inline
from engine.particles.fields import SDEV


def cone_slope(friction_angle_deg: float) -> float:
    """alpha of paper 004 eq. 16 for a friction angle [deg] [-]."""
    t = math.tan(math.radians(friction_angle_deg))
    return t / math.sqrt(9.0 + 12.0 * t * t)


@inline
def return_to_cone(real, i, slope, pressure):
    """Scale particle i's deviatoric stress onto the cone sqrt(J2) <= 3 slope pressure (pressure >= 0
    [Pa]; slope = alpha [-]); inside the cone nothing changes."""
    s = real[SDEV:SDEV + 6, i]
    root_j2 = math.sqrt(0.5 * (s[0] ** 2 + s[1] ** 2 + s[2] ** 2) + s[3] ** 2 + s[4] ** 2 + s[5] ** 2)
    limit = 3.0 * slope * pressure
    if root_j2 > limit:
        factor = limit / root_j2
        for k in range(6):
            s[k] *= factor
