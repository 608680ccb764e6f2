"""Symmetry planes by mirror ghosts: every particle within the kernel support of a plane gets a mirror
image (position reflected, normal velocity and the shear stresses with one normal index negated).

Ghosts are rebuilt every step after the sort; a ghost keeps its source's kind and carries the plane's
index in ghost_plane. Planes are applied in order over particles and earlier ghosts, so two planes
(quarter models) also produce the corner images.
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np

from engine import errors
from engine._jit import inline, serial
from engine.particles.fields import DISP_GRAD, GPLANE, KIND, OUTFLOW, POS, POS0, SDEV, VBC, VEL, XSPH

# shear components (xy, xz, yz -> 3, 4, 5) whose sign flips for a plane normal to x, y, z
_FLIP_A = (3, 3, 4)
_FLIP_B = (4, 5, 5)


class SymmetryPlanes(NamedTuple):
    """Mirror planes normal to coordinate axes."""

    axis: np.ndarray  # (n_planes,) int64 axis index 0..2
    position: np.ndarray  # (n_planes,) plane coordinate [m]


def symmetry_planes(planes: list[tuple[int, float]]) -> SymmetryPlanes:
    """SymmetryPlanes from (axis index, position [m]) pairs."""
    return SymmetryPlanes(axis=np.array([a for a, _ in planes], dtype=np.int64),
                          position=np.array([p for _, p in planes], dtype=np.float64))


@inline
def append_copy(real, ints, src, dst, ghost_index, flags):
    """Copy particle src into slot dst as a ghost of index ghost_index; False (and the capacity flag) when
    the buffers are full."""
    if dst >= real.shape[1]:
        flags[errors.CAPACITY] = 1
        return False
    real[:, dst] = real[:, src]
    ints[:, dst] = ints[:, src]
    ints[GPLANE, dst] = ghost_index
    return True


@serial
def add_symmetry_ghosts(real, ints, n, planes, support, flags):
    """Append ghosts after the n particles; returns the new particle count."""
    total = n
    for k in range(planes.axis.size):
        a = planes.axis[k]
        c = planes.position[k]
        upto = total
        for i in range(upto):
            d = real[POS + a, i] - c
            if d < -1e-9 * support or d >= support:  # a particle ON the plane (pore water, paper 000
                continue  # §3.2) keeps its image when round-off moves it just below
            if ints[KIND, i] == OUTFLOW:
                continue
            if not append_copy(real, ints, i, total, k, flags):
                return total
            g = total
            real[POS + a, g] = 2.0 * c - real[POS + a, i]
            real[POS0 + a, g] = 2.0 * c - real[POS0 + a, i]
            for row in (VEL, VBC, XSPH):
                real[row + a, g] = -real[row + a, i]
            real[SDEV + _FLIP_A[a], g] = -real[SDEV + _FLIP_A[a], i]
            real[SDEV + _FLIP_B[a], g] = -real[SDEV + _FLIP_B[a], i]
            for b in range(3):  # the displacement gradient's row a and column a change sign (a, a: twice)
                if b != a:
                    real[DISP_GRAD + 3 * a + b, g] = -real[DISP_GRAD + 3 * a + b, i]
                    real[DISP_GRAD + 3 * b + a, g] = -real[DISP_GRAD + 3 * b + a, i]
            total += 1
    return total
