"""Material-table rows from the spec classes: shared columns here, each law's own from its `parameters`."""
from __future__ import annotations

import math

import numpy as np

from engine.materials.dispatch import LAWS
from engine.materials.table import ALPHA, BETA, MIN_PRESSURE, MODEL, N_COLUMNS, RHO0, VISC, MaterialTable

LAW_OF_SPEC = {law.SPEC: law for law in LAWS}


def material_row(material, reference_velocity: float) -> np.ndarray:
    """The row of one material spec; `reference_velocity` [m/s] sets unspecified sound speeds of laws
    that take the weakly compressible rule."""
    law = LAW_OF_SPEC.get(type(material))
    if law is None:
        raise TypeError(f"unsupported material {type(material).__name__}")
    row = np.zeros(N_COLUMNS)
    row[MODEL], row[RHO0] = law.MODEL, material.density
    row[ALPHA], row[BETA] = material.av_alpha, material.av_beta
    row[VISC] = getattr(material, "viscosity", 0.0)
    floor = getattr(material, "cavitation_pressure", None)
    row[MIN_PRESSURE] = -math.inf if floor is None else floor
    for column, value in law.parameters(material, reference_velocity).items():
        row[column] = value
    return row


def build_material_table(materials: dict, reference_velocity: float) -> MaterialTable:
    """Rows for every named material."""
    names = tuple(materials)
    return MaterialTable(names=names, table=np.array([material_row(materials[n], reference_velocity)
                                                      for n in names]))
