"""Symmetry planes by mirror ghosts: every particle near a plane gets a mirror image (position reflected,
normal velocity and the shear stresses with one normal index negated). A ghost of a wall particle is the
mirror of its source after the wall pass (engine.boundaries.walls), not a wall extrapolated on its own: the
ghosts reach only so far from the plane, so its own neighbourhood would be cut off where its source's is not
(a ghost wall's pressure differed by 2.4 % between two ghost reaches; tests/unit/test_skin.py).

Ghosts are built after each sort for every particle within the search radius of a plane (support + skin,
engine.sph.neighbours) and refreshed from their sources in place between sorts (engine.boundaries.ghosts); a
ghost keeps its source's kind and carries the plane's index in ghost_plane. Planes are applied in order over
particles and earlier ghosts, so two planes (quarter models) also produce the corner images.
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np

from engine import errors
from engine._jit import inline, serial
from engine.particles.copy import copy_particle
from engine.particles.fields import (
    BDISP,
    DISP_GRAD,
    GPLANE,
    KIND,
    OUTFLOW,
    POS,
    POS0,
    SDEV,
    SURFACE_NORMAL,
    VBC,
    VEL,
    WALL_NORMAL,
    XSPH,
)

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
def copy_as_ghost(real, ints, src, dst, ghost_index):
    """Copy particle src into slot dst as a ghost of index ghost_index."""
    copy_particle(real, ints, src, dst)
    ints[GPLANE, dst] = ghost_index


@inline
def mirror_into(real, ints, src, dst, ghost_index, a, c):
    """Write the mirror image of particle src across the plane x_a = c [m] into slot dst."""
    copy_as_ghost(real, ints, src, dst, ghost_index)
    real[POS + a, dst] = 2.0 * c - real[POS + a, src]
    real[POS0 + a, dst] = 2.0 * c - real[POS0 + a, src]
    for row in (VEL, VBC, XSPH, WALL_NORMAL, BDISP, SURFACE_NORMAL):
        real[row + a, dst] = -real[row + a, src]
    real[SDEV + _FLIP_A[a], dst] = -real[SDEV + _FLIP_A[a], src]
    real[SDEV + _FLIP_B[a], dst] = -real[SDEV + _FLIP_B[a], src]
    for b in range(3):  # the displacement gradient's row a and column a change sign (a, a: twice)
        if b != a:
            real[DISP_GRAD + 3 * a + b, dst] = -real[DISP_GRAD + 3 * a + b, src]
            real[DISP_GRAD + 3 * b + a, dst] = -real[DISP_GRAD + 3 * b + a, src]


@inline
def mirror_wanted(real, ints, i, a, c, reach):
    """Whether particle i is within `reach` [m] of the plane x_a = c and so gets a ghost there (a particle ON
    the plane, pore water of paper 000 §3.2, keeps its image when round-off moves it just below)."""
    d = real[POS + a, i] - c
    return -1e-9 * reach <= d < reach and ints[KIND, i] != OUTFLOW


@serial
def add_symmetry_ghosts(real, ints, n, planes, reach, sources, flags):
    """Append ghosts of the particles within `reach` [m] of a plane after the n particles (sources[g] <- the
    slot ghost g was copied from); returns the new particle count."""
    total = n
    for k in range(planes.axis.size):
        a = planes.axis[k]
        c = planes.position[k]
        upto = total
        for i in range(upto):
            if not mirror_wanted(real, ints, i, a, c, reach):
                continue
            if total >= real.shape[1]:
                flags[errors.CAPACITY] = 1
                return total
            mirror_into(real, ints, i, total, k, a, c)
            sources[total] = i
            total += 1
    return total
