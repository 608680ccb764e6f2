"""Allocation of particle storage from the field registry, and named access to its rows."""
from __future__ import annotations

import numpy as np

from engine.particles.fields import BY_NAME, FIELDS, GPLANE, N_INT_ROWS, N_REAL_ROWS, ROW, TFAIL


def allocate(capacity: int) -> tuple[np.ndarray, np.ndarray]:
    """Zeroed real (float64) and int (int32) blocks for `capacity` particles, with per-field defaults."""
    real = np.zeros((N_REAL_ROWS, capacity), dtype=np.float64)
    ints = np.zeros((N_INT_ROWS, capacity), dtype=np.int32)
    real[TFAIL] = -1.0
    ints[GPLANE] = -1
    return real, ints


def field_view(real: np.ndarray, ints: np.ndarray, name: str, n: int) -> np.ndarray:
    """A field of the first n particles: (n,) for scalars, (n, k) for k-component fields (a copy)."""
    f = BY_NAME[name]
    block = real if f.dtype == np.float64 else ints
    rows = block[ROW[name]: ROW[name] + f.components, :n]
    return rows[0].copy() if f.components == 1 else rows.T.copy()


def set_field(real: np.ndarray, ints: np.ndarray, name: str, values: np.ndarray, start: int = 0) -> None:
    """Write a field for particles [start, start + len(values))."""
    f = BY_NAME[name]
    block = real if f.dtype == np.float64 else ints
    values = np.asarray(values)
    stop = start + len(values)
    if f.components == 1:
        block[ROW[name], start:stop] = values
    else:
        block[ROW[name]: ROW[name] + f.components, start:stop] = values.T


def output_fields() -> list[str]:
    """Names of the fields written to result.h5 snapshots."""
    return [f.name for f in FIELDS if f.output]


def checkpoint_fields() -> list[str]:
    """Names of the fields a restart needs."""
    return [f.name for f in FIELDS if f.checkpoint]
