"""The material table: per-material parameters as one float64 row per material id, built from specs.

Jitted loops read `table[material_id, COLUMN]`; columns are module constants.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from engine.physics import eos
from engine.spec.models import ElasticMaterial, FluidMaterial

RHO0 = 0  # reference density [kg/m^3]
SOUND = 1  # sound speed used by the EOS stiffness, artificial viscosity and CFL [m/s]
EOS = 2  # eos.TAIT or eos.HOOKE
STIFF = 3  # Tait B [Pa] or Hooke bulk modulus K [Pa]
GAMMA = 4  # Tait exponent [-]
SHEAR = 5  # shear modulus G [Pa] (0 for fluids)
VISC = 6  # dynamic viscosity mu [Pa s]
ALPHA = 7  # artificial viscosity alpha [-]
BETA = 8  # artificial viscosity beta [-]
ART_STRESS = 9  # Monaghan/Gray artificial stress epsilon [-]
IS_SOLID = 10  # 1 for solids (deviatoric stress integrated), 0 for fluids
FAILURE = 11  # engine.physics.failure criterion code (NONE, CRITICAL_STRAIN, TRAVEL_DISTANCE, MAX_PRINCIPAL)
FAILURE_THRESHOLD = 12  # critical strain [-], travel distance [m] or tensile strength [Pa]
POROSITY = 13  # pore volume fraction n of a saturated solid [-] (0: dry), set by the scenario that adds pore water
N_COLUMNS = 14


@dataclass(frozen=True)
class MaterialTable:
    """Material names in id order and their parameter rows."""

    names: tuple[str, ...]
    table: np.ndarray  # (n_materials, N_COLUMNS) float64

    def id_of(self, name: str) -> int:
        """Material id of a name."""
        return self.names.index(name)

    @property
    def max_sound_speed(self) -> float:
        """Largest sound speed [m/s] (sets the CFL limit)."""
        return float(self.table[:, SOUND].max())


def _row(material, reference_velocity: float) -> np.ndarray:
    row = np.zeros(N_COLUMNS)
    row[RHO0] = material.density
    row[ALPHA], row[BETA] = material.av_alpha, material.av_beta
    if isinstance(material, FluidMaterial):
        c0 = material.sound_speed or 10.0 * reference_velocity
        row[SOUND], row[EOS], row[GAMMA] = c0, eos.TAIT, material.tait_gamma
        row[STIFF] = material.density * c0 * c0 / material.tait_gamma
        row[VISC] = material.viscosity
    elif isinstance(material, ElasticMaterial):
        k, g = material.bulk_modulus, material.shear_modulus
        row[SOUND] = math.sqrt((k + 4.0 * g / 3.0) / material.density)  # P-wave speed
        row[EOS], row[STIFF], row[SHEAR], row[IS_SOLID] = eos.HOOKE, k, g, 1.0
        row[ART_STRESS] = material.artificial_stress
        from engine.physics.failure import CRITERIA  # local: failure.py imports this module
        row[FAILURE] = CRITERIA[material.failure.criterion]
        row[FAILURE_THRESHOLD] = material.failure.threshold
    else:
        raise TypeError(f"unsupported material {type(material).__name__}")
    return row


def build_material_table(materials: dict, reference_velocity: float) -> MaterialTable:
    """Rows for every named material; `reference_velocity` [m/s] sets unspecified fluid sound speeds."""
    names = tuple(materials)
    return MaterialTable(names=names, table=np.array([_row(materials[n], reference_velocity) for n in names]))
