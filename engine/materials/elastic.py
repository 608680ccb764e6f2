"""Linear elastic solid: Hooke EOS (paper 000 eq. 13), Jaumann-rate deviatoric stress (eq. 15) and the
Monaghan/Gray tensile-instability stress."""
from __future__ import annotations

import math

from engine._jit import inline
from engine.materials import drucker_prager, failure
from engine.materials.table import (
    ART_STRESS,
    DEBRIS_CONE,
    FAILURE,
    FAILURE_THRESHOLD,
    HOURGLASS,
    IS_SOLID,
    LAW,
    MIN_PRESSURE,
    RHO0,
    SHEAR,
    SOUND,
)
from engine.materials.tensor import (
    LARGEST_EIGENVALUE_TOLERANCE,
    VOIGT_A,
    VOIGT_B,
    largest_eigenvalue,
    symmetric_eigen,
)
from engine.spec.materials import ElasticMaterial

MODEL = 1
SPEC = ElasticMaterial
BULK = LAW  # bulk modulus K [Pa]


def solid_columns(spec, sound_speed: float, shear_modulus: float) -> dict[int, float]:
    """The shared columns of every solid law (spec: a SolidBase): P-wave speed [m/s], shear modulus [Pa],
    artificial stress, hourglass damping, the failure criterion and the debris cone."""
    return {SOUND: sound_speed, SHEAR: shear_modulus, IS_SOLID: 1.0, ART_STRESS: spec.artificial_stress,
            HOURGLASS: spec.hourglass_damping, FAILURE: failure.CRITERIA[spec.failure.criterion],
            FAILURE_THRESHOLD: spec.failure.threshold, MIN_PRESSURE: -math.inf,
            DEBRIS_CONE: drucker_prager.cone_slope(spec.failure.debris_friction_angle)}


def parameters(spec: ElasticMaterial, reference_velocity: float) -> dict[int, float]:
    """Law columns: the bulk modulus and the shared solid columns."""
    k, g = spec.bulk_modulus, spec.shear_modulus
    return {**solid_columns(spec, math.sqrt((k + 4.0 * g / 3.0) / spec.density), g), BULK: k}


@inline
def state(rho, row):
    """Pressure P = K (rho/rho0 - 1) [Pa] and the P-wave speed sqrt((K + 4G/3) / rho0) [m/s]."""
    return row[BULK] * (rho / row[RHO0] - 1.0), row[SOUND]


@inline
def density(p, row):
    """The inverse: rho = rho0 (1 + P/K) [kg/m^3]."""
    return row[RHO0] * (1.0 + p / row[BULK])


@inline
def jaumann_rate(s, grad_v, shear_modulus, out):
    """Deviatoric stress rate, paper 000 eq. 15 [Pa/s].

    s: (3, 3) deviatoric stress; grad_v[a, b] = dv_a/dx_b; writes 6 components into `out`, returns the
    (von Mises) equivalent strain rate sqrt(2/3 e:e) of the deviatoric strain rate e = eps - tr(eps)/3 I
    [1/s]: distortion only, so uniform compression (the impact's pressure wave) accumulates no
    equivalent strain (the plasticity convention; the failure criterion reads its time integral).
    """
    trace = grad_v[0, 0] + grad_v[1, 1] + grad_v[2, 2]
    norm2 = 0.0
    for k in range(6):
        a, b = VOIGT_A[k], VOIGT_B[k]
        eps = 0.5 * (grad_v[a, b] + grad_v[b, a])
        dev = eps - (trace / 3.0 if a == b else 0.0)
        norm2 += dev * dev * (1.0 if a == b else 2.0)
        rate = 2.0 * shear_modulus * dev
        for c in range(3):  # s^{ac} w^{bc} + s^{cb} w^{ac}, w = (L - L^T) / 2
            rate += s[a, c] * 0.5 * (grad_v[b, c] - grad_v[c, b]) + s[c, b] * 0.5 * (grad_v[a, c] - grad_v[c, a])
        out[k] = rate
    return math.sqrt(2.0 / 3.0 * norm2)


@inline
def stress_power(s, grad_v):
    """Deviatoric stress power s : L = s : D [W/m^3] (s symmetric, so its spin part does no work): with the
    pressure work of the pair loop it makes the internal energy of a solid its elastic strain energy."""
    power = 0.0
    for a in range(3):
        for b in range(3):
            power += s[a, b] * grad_v[a, b]
    return power


# the artificial-stress array (engine.integrate.loop.Buffers.art_stress): R's 6 components and, in row
# ART_STRESS_ACTIVE, 1 where any is non-zero, so the pair loop skips the term for a pair with none (wherever
# no principal stress is tensile)
ART_STRESS_ACTIVE = 6
ART_STRESS_ROWS = 7


@inline
def artificial_stress(sigma, density, epsilon, out6, values, vectors):
    """Monaghan (2000) / Gray et al. (2001) tensile-instability stress R [Pa m^3/kg ... per rho^2].

    sigma: (3, 3) total stress (tension positive). In the principal frame R_aa = -epsilon sigma_aa / rho^2
    for tensile sigma_aa, 0 otherwise; rotated back and written as 6 components. sigma is overwritten;
    values (3,) and vectors (3, 3) are scratch. A stress whose largest principal value is below zero by more
    than the closed form's error (engine.materials.tensor.largest_eigenvalue) has no tensile one: R = 0 without
    the eigenvectors (most solid particles; the rotations were about half of elastic_block_3d's pressure pass).
    """
    magnitude = 0.0
    for a in range(3):
        for b in range(3):
            magnitude = max(magnitude, abs(sigma[a, b]))
    if largest_eigenvalue(sigma) <= -LARGEST_EIGENVALUE_TOLERANCE * magnitude:
        for k in range(6):
            out6[k] = 0.0
        return
    symmetric_eigen(sigma, values, vectors)
    for k in range(6):
        a, b = VOIGT_A[k], VOIGT_B[k]
        acc = 0.0
        for e in range(3):
            if values[e] > 0.0:
                acc += -epsilon * values[e] / (density * density) * vectors[a, e] * vectors[b, e]
        out6[k] = acc
