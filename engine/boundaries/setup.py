"""The fixed geometry of the time loop: each boundary's own parameters, and the probe points."""
from __future__ import annotations

from typing import NamedTuple

import numpy as np

from engine.boundaries.absorbing import AbsorbingLayers
from engine.boundaries.inflow import Inflow
from engine.boundaries.periodic import PeriodicAxes
from engine.boundaries.symmetry import SymmetryPlanes


class Geometry(NamedTuple):
    """Symmetry planes, periodic axes, absorbing layers, the nozzle inflow and the probe points."""

    symmetry: SymmetryPlanes
    periodic: PeriodicAxes
    absorbing: AbsorbingLayers
    inflow: Inflow
    probes: np.ndarray  # (n_probes, 3) [m]
