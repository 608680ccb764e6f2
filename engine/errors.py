"""Error flags written by jitted kernels, raised on the host as named SimulationErrors."""
from __future__ import annotations

import numpy as np

# Index of each flag in the int64 `errors` array that kernels write (any non-zero value means raised).
NAN = 0
NEGATIVE_DENSITY = 1
ESCAPED = 2
DT_COLLAPSE = 3
CAPACITY = 4
N_FLAGS = 5

REASONS = {
    NAN: "nan: a position, velocity or density became NaN or infinite",
    NEGATIVE_DENSITY: "negative_density: a particle's density fell to zero or below",
    ESCAPED: "escaped: a particle left the simulation domain",
    DT_COLLAPSE: "dt_collapse: the stable time step fell below numerics.min_dt",
    CAPACITY: "capacity: ghost or inflow particles exceeded the allocated particle capacity",
}


class SimulationError(RuntimeError):
    """A run that became unstable; `reason` is a short name (nan, negative_density, escaped, dt_collapse)."""

    def __init__(self, reason: str, detail: str = ""):
        super().__init__(f"{reason}: {detail}" if detail else reason)
        self.reason = reason
        self.detail = detail


class BackendUnavailable(ValueError):
    """numerics.backend asked for what this machine or that backend cannot give (engine.integrate.cuda_loop)."""


def new_flags() -> np.ndarray:
    """A zeroed flag array for kernels to write into."""
    return np.zeros(N_FLAGS, dtype=np.int64)


def raise_flags(flags: np.ndarray) -> None:
    """Raise the first flag set as a SimulationError."""
    for code in range(N_FLAGS):
        if flags[code]:
            name, _, detail = REASONS[code].partition(": ")
            raise SimulationError(name, detail)
