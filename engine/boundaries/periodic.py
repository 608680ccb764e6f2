"""Periodic boundaries: a particle leaving through one face of a periodic axis re-enters through the other,
and every particle within the kernel support of a face gets an image shifted by the period beyond the
opposite face (same velocity and stress), so sums across the faces see the continued flow.

Images are built after each sort and refreshed between sorts like the symmetry ghosts
(engine.boundaries.symmetry, engine.boundaries.ghosts), and carry ghost_plane = first_index + k for periodic
axis k. Axes are applied in order over particles and
earlier images, so two periodic axes also produce the corner images.
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np

from engine import errors
from engine._jit import inline, parallel_kernel, prange, serial
from engine.boundaries.symmetry import copy_as_ghost
from engine.particles.fields import GPLANE, KIND, OUTFLOW, POS, POS0


class PeriodicAxes(NamedTuple):
    """Periodic axes and their faces."""

    axis: np.ndarray  # (n_periodic,) int64 axis index 0..2
    lower: np.ndarray  # (n_periodic,) lower face [m]
    upper: np.ndarray  # (n_periodic,) upper face [m]; the period is upper - lower


def periodic_axes(axes: list[tuple[int, float, float]]) -> PeriodicAxes:
    """PeriodicAxes from (axis index, lower [m], upper [m]) triples."""
    return PeriodicAxes(axis=np.array([a for a, _, _ in axes], dtype=np.int64),
                        lower=np.array([lo for _, lo, _ in axes], dtype=np.float64),
                        upper=np.array([hi for _, _, hi in axes], dtype=np.float64))


@parallel_kernel
def wrap_periodic(real, ints, n, periodic):
    """Move particles that left [lower, upper) on a periodic axis back by one period (initial position too,
    so travel distances stay continuous)."""
    for i in prange(n):
        wrap_at(real, ints, i, periodic)


@inline
def wrap_at(real, ints, i, periodic):
    """wrap_periodic of particle i (ghosts and outflow left as they are)."""
    if ints[GPLANE, i] >= 0 or ints[KIND, i] == OUTFLOW:
        return
    axis, lower, upper = periodic.axis, periodic.lower, periodic.upper
    for k in range(axis.size):
        a = axis[k]
        period = upper[k] - lower[k]
        shift = period if real[POS + a, i] < lower[k] else (-period if real[POS + a, i] >= upper[k] else 0.0)
        real[POS + a, i] += shift
        real[POS0 + a, i] += shift


@inline
def shift_into(real, ints, src, dst, ghost_index, a, shift):
    """Write the image of particle src shifted by `shift` [m] along axis a into slot dst."""
    copy_as_ghost(real, ints, src, dst, ghost_index)
    real[POS + a, dst] += shift
    real[POS0 + a, dst] += shift


@serial
def add_periodic_images(real, ints, n, periodic, reach, first_index, sources, flags):
    """Append the images of particles within `reach` [m] of a periodic face (sources[g] <- the slot image g
    was copied from); returns the new count."""
    axis, lower, upper = periodic.axis, periodic.lower, periodic.upper
    total = n
    for k in range(axis.size):
        a = axis[k]
        period = upper[k] - lower[k]
        upto = total
        for i in range(upto):
            wanted = images_wanted(real, ints, i, a, lower[k], upper[k], reach)
            for side in range(2):  # near the lower face (shifted up), near the upper one (both in a short period)
                if wanted & (1 << side):
                    if total >= real.shape[1]:
                        flags[errors.CAPACITY] = 1
                        return total
                    shift_into(real, ints, i, total, first_index + k, a, period if side == 0 else -period)
                    sources[total] = i
                    total += 1
    return total


@inline
def images_wanted(real, ints, i, a, lower, upper, reach):
    """Which images particle i gets on periodic axis a: bit 0 within `reach` [m] of the lower face (its image
    one period up), bit 1 of the upper face (one period down); 0 for outflow."""
    if ints[KIND, i] == OUTFLOW:
        return 0
    x = real[POS + a, i]
    return (1 if x - lower < reach else 0) | (2 if upper - x <= reach else 0)
