"""Material spec classes, one per constitutive law (engine.materials holds each law's numerics).

SI units everywhere. The `model` tag picks the law: 'fluid' (Tait water), 'mie_gruneisen' (water for
shocks), 'elastic' (linear elastic solid).
"""
from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from engine.spec.base import Frozen, _tagged


class WaterBase(Frozen):
    """Fields every water law shares: density, viscosity, artificial viscosity, cavitation."""

    density: float = Field(1000.0, gt=0, description="Reference density rho0 [kg/m^3].")
    viscosity: float = Field(1.0e-3, ge=0, description="Dynamic viscosity mu [Pa s] (laminar term, "
                             "paper 004 eq. 32; water 1.0e-3).")
    av_alpha: float = Field(0.01, ge=0, description="Monaghan artificial viscosity alpha [-] "
                            "(paper 000 eqs. 16–18: 0.01 for water).")
    av_beta: float = Field(0.0, ge=0, description="Monaghan artificial viscosity beta [-] (paper 000: 0).")
    cavitation_pressure: float | None = Field(
        -1.0e5, le=0, description="Pressure floor [Pa, gauge]: water cannot hold tension beyond it, it "
        "cavitates. Default -1.0e5: the vapour pressure of water at 20 °C (2.3 kPa absolute) less one "
        "atmosphere (101.3 kPa), rounded; null: no floor (the EOS may reach any tension).")


class FluidMaterial(WaterBase):
    """Water with the Tait EOS (paper 000 eqs. 7–12, eq. 9)."""

    model: Literal["fluid"] = "fluid"
    sound_speed: float | None = Field(
        None, gt=0,
        description="Sound speed c0 [m/s] setting the Tait stiffness B = rho0 c0^2 / gamma. "
        "None: 10 x the scenario's reference velocity (weakly compressible rule); 1480 is physical water "
        "(with gamma = 7, B = 313 MPa: Cole's 1948 fit of real water has 305 MPa and 7.15).")
    tait_gamma: float = Field(7.0, gt=1, description="Tait exponent gamma [-] (paper 000 eq. 9: 7).")


class MieGruneisenWater(WaterBase):
    """Water with the Mie–Gruneisen EOS on a cubic Us–up Hugoniot (paper 003 eq. 5, Table 2; LS-DYNA's
    *EOS_GRUNEISEN form) and the internal energy it needs (integrated from the pressure and viscous work).

    Defaults are paper 003 Table 2 with S3 corrected from the printed 0.2286 to 0.2268, the value of the
    widely used LS-DYNA water set (../shared/README.md; shared/data/material_parameters.csv flags it X/L).
    """

    model: Literal["mie_gruneisen"] = "mie_gruneisen"
    sound_speed: float = Field(1480.0, gt=0, description="C: intercept of the Us–up curve [m/s] "
                               "(paper 003 Table 2: 1480).")
    s1: float = Field(2.56, description="S1: first slope coefficient of the Us–up curve [-] (Table 2: 2.56).")
    s2: float = Field(-1.986, description="S2: second slope coefficient [-] (Table 2: -1.986).")
    s3: float = Field(0.2268, description="S3: third slope coefficient [-] (Table 2 prints 0.2286, a "
                      "misprint of 0.2268).")
    gruneisen_gamma: float = Field(0.49, ge=0, description="gamma0: Gruneisen coefficient [-] (Table 2: 0.49).")
    volume_correction: float = Field(1.397, ge=0, description="a: first-order volume correction to gamma0 [-] "
                                     "(Table 2: 1.397).")


HOURGLASS_DAMPING = 0.1  # [-] ElasticMaterial.hourglass_damping: a numerical choice, see engine.sph.hourglass
DEBRIS_FRICTION_ANGLE = 0.0  # [deg] flooded debris (see FailureSpec.debris_friction_angle); dry rock 25-35 deg
MAX_ELASTIC_STRAIN = 0.05  # current equivalent strain sigma_vM / 3G = 0.05 means sigma_vM = 0.06 E (nu 0.25) [-]


class FailureSpec(Frozen):
    """Failure criterion of a rock material (paper 000 §3.3; paper 003 §3.1), checked after every step.

    A failed particle keeps its mass, loses its tensile strength (pressure clipped at 0) and is flagged;
    failure is irreversible. It is then cohesionless debris with Coulomb friction: its shear stress is held
    on the Drucker–Prager cone of debris_friction_angle (paper 004 eqs. 13, 16 with c = 0).
    """

    criterion: Literal["none", "critical_strain", "accumulated_strain", "travel_distance",
                       "max_principal_stress"] = Field(
        "none", description="'critical_strain': current equivalent strain sigma_vM / (3 G) >= threshold [-] "
        "(rock: about 2 (1 + nu) UCS / (3 E), 0.001-0.01); 'accumulated_strain': running total of the "
        "equivalent strain rate >= threshold [-] (a numerical history, the calibrated Kimachi preset); "
        "'travel_distance': distance from the initial position >= threshold [m]; 'max_principal_stress': "
        "largest principal effective stress (tension positive) >= threshold = tensile strength [Pa]; 'none'.")
    threshold: float = Field(0.0, ge=0, description="Critical strain [-], critical travel distance [m] or "
                             "tensile strength [Pa], by criterion; must be > 0 unless criterion is 'none'.")
    debris_friction_angle: float = Field(
        DEBRIS_FRICTION_ANGLE, ge=0, lt=90, description="Coulomb friction angle phi of failed rock against "
        "failed and intact rock [deg]: its shear strength at pressure P is held on the cohesionless "
        "Drucker-Prager cone sqrt(J2) <= 3 P tan(phi) / sqrt(9 + 12 tan^2 phi) (paper 004 eqs. 13, 16). "
        "Default 0, paper 000's frictionless debris: under a jet the fractures fill with jet water, which "
        "carries the pressure (Terzaghi: the effective stress, and with it the friction, is about 0); the "
        "engine does not give the jet water's pressure to the debris as a pore pressure, so a dry angle there "
        "locks the debris under the stagnation pressure. Dry broken rock: 25-35 deg, the basic friction "
        "angle of dry rock surfaces (Barton & Choubey 1977; flag L, literature value to verify).")

    @model_validator(mode="after")
    def _check(self) -> "FailureSpec":
        if self.criterion != "none" and self.threshold <= 0.0:
            raise ValueError(f"threshold: must be > 0 for criterion {self.criterion!r}")
        if self.criterion == "accumulated_strain" and self.threshold >= 1.0:
            raise ValueError("threshold: an accumulated strain >= 1 (100 %) is not a rock failure strain")
        if self.criterion == "critical_strain" and self.threshold >= MAX_ELASTIC_STRAIN:
            raise ValueError(f"threshold: a current elastic strain >= {MAX_ELASTIC_STRAIN} would need a von Mises "
                             "stress over 0.06 E (nu = 0.25), beyond any rock's strength (rock fails near 2 (1 + nu) UCS / (3 E), "
                             "0.001-0.01); the running total of earlier versions is criterion 'accumulated_strain'")
        return self


class ElasticMaterial(Frozen):
    """Linear elastic solid: Hooke EOS (paper 000 eq. 13), Jaumann-rate deviatoric stress (eq. 15)."""

    model: Literal["elastic"] = "elastic"
    density: float = Field(2000.0, gt=0, description="Reference density rho0 [kg/m^3].")
    young_modulus: float = Field(7.7e9, gt=0, description="Young's modulus E [Pa].")
    poisson_ratio: float = Field(0.2, gt=-1.0, lt=0.5, description="Poisson's ratio nu [-], -1 < nu < 0.5.")
    av_alpha: float = Field(2.5, ge=0, description="Artificial viscosity alpha [-] (paper 000: 2.5 for rock).")
    av_beta: float = Field(2.5, ge=0, description="Artificial viscosity beta [-] (paper 000: 2.5 for rock).")
    artificial_stress: float = Field(0.3, ge=0, le=1, description="Monaghan/Gray tensile-instability "
                                     "correction factor epsilon [-] (0 switches it off).")
    hourglass_damping: float = Field(HOURGLASS_DAMPING, ge=0, le=0.3, description="zeta [-]: stiffness "
                                     "zeta G on the zero-energy (zig-zag) part of the displacement, the part the "
                                     "gradient does not see (engine.sph.hourglass); 0 is off. Capped at 0.3: "
                                     "1.0 was unstable at cfl 0.25 with an earlier form of the control.")
    failure: FailureSpec = Field(default_factory=FailureSpec, description="Failure criterion and threshold.")

    @property
    def bulk_modulus(self) -> float:
        """K = E / (3 (1 - 2 nu)) [Pa]."""
        return self.young_modulus / (3.0 * (1.0 - 2.0 * self.poisson_ratio))

    @property
    def shear_modulus(self) -> float:
        """G = E / (2 (1 + nu)) [Pa]."""
        return self.young_modulus / (2.0 * (1.0 + self.poisson_ratio))


Material = _tagged("fluid", "model", FluidMaterial, MieGruneisenWater, ElasticMaterial)
