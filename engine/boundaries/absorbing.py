"""Non-reflecting boundaries: absorbing layers that let stress waves out through a face of the model.

A semi-infinite rock (paper 000's block is far larger than its hole; paper 001's stress waves must leave
the model) is cut to a finite block; its cut faces must not reflect. Behind a face, inside a layer of
thickness L, the velocity component normal to the face decays at the rate
    zeta_n(d) = k c_P / L (1 - d / L)^2,   0 <= d <= L the distance from the face into the model,
and the tangential ones at the same rate with the shear-wave speed c_S = sqrt(G / rho) (zero for fluids),
applied exactly as v *= exp(-zeta dt) after each step (stable for any dt). The layer is a dashpot spread
over L: its damping per unit face area, rho int zeta dd = k rho c / 3, equals the Lysmer & Kuhlemeyer
(1969, J. Eng. Mech. Div. ASCE 95) viscous boundary rho c_P (normal), rho c_S (tangential), which absorbs a
normally incident plane wave exactly, when k = 3; the quadratic ramp keeps the impedance change smooth.
Much stiffer layers (k >> 3) act as a clamped end and reflect again.

The layer must end in a free face: a fixed wall behind it clamps the particles next to it, where damping
velocity cannot take a wave out (measured on the bar of tests/physics/test_absorbing.py: a 1 mm layer in
front of a wall returned 47 % of a 1 mm pulse's energy and 95 % of a 4 mm one's). So a layer that damps
only solids releases the wall particles behind its face (walls_behind_solid_layers, applied when the
state is assembled): the layer's dashpot holds the block statically instead, as a semi-infinite medium does
(under a steady traction sigma its face creeps at sigma / (rho c_P), e.g. 1 m/s under 7 MPa in sandstone).
A layer that also damps a fluid keeps its walls (they contain the fluid).

A solid inside its layer stands for the distant rock the waves leave into: it stays intact (no return map,
no failure; engine.materials.update). The layer's damping holds its particles against the wave's motion and
so strains them where free rock would not be strained: an HJC sandstone under a jet was damaged in a band
2-4 particles inside the layer's start, and not in the rock before it (2D waterjet, 3 us).
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from engine._jit import inline, parallel_kernel, prange
from engine.materials.table import IS_SOLID, RHO0, SHEAR, SOUND
from engine.particles.fields import DYNAMIC, GPLANE, KIND, MAT, POS, VEL

AXES = {"x": 0, "y": 1, "z": 2}


class AbsorbingLayers(NamedTuple):
    """Sponge layers inside faces of the model."""

    axis: np.ndarray  # (n_layers,) int64 axis index of each layer's face normal
    face: np.ndarray  # (n_layers,) face coordinate [m]
    inward: np.ndarray  # (n_layers,) +1: the model lies at larger coordinates than the face, else -1
    thickness: np.ndarray  # (n_layers,) [m]
    strength: np.ndarray  # (n_layers,) k [-]
    mask: np.ndarray  # (n_layers, n_materials) int64: 1 where the layer damps that material


def absorbing_layers(layers, material_names: tuple[str, ...]) -> AbsorbingLayers:
    """AbsorbingLayers of a list of spec AbsorbingLayer (material names -> mask)."""
    mask = np.zeros((len(layers), max(len(material_names), 1)), dtype=np.int64)
    for k, layer in enumerate(layers):
        for m, name in enumerate(material_names):
            mask[k, m] = 1 if (not layer.materials or name in layer.materials) else 0
    return AbsorbingLayers(axis=np.array([AXES[l.axis] for l in layers], dtype=np.int64),
                           face=np.array([l.face for l in layers], dtype=np.float64),
                           inward=np.array([1.0 if l.side == "lower" else -1.0 for l in layers], dtype=np.float64),
                           thickness=np.array([l.thickness for l in layers], dtype=np.float64),
                           strength=np.array([l.strength for l in layers], dtype=np.float64), mask=mask)


def walls_behind_solid_layers(points: np.ndarray, layers: AbsorbingLayers, table: np.ndarray) -> np.ndarray:
    """Mask of wall points beyond the face of a layer that damps solid materials only (they are not built)."""
    behind = np.zeros(len(points), dtype=bool)
    for k in range(layers.axis.size):
        damped = layers.mask[k, : len(table)] != 0
        if not damped.any() or not (table[damped, IS_SOLID] != 0.0).all():
            continue
        behind |= layers.inward[k] * (points[:, layers.axis[k]] - layers.face[k]) < 0.0
    return behind


@inline
def inside_layer(real, i, mat, layers):
    """Whether particle i (material mat) lies inside a layer that damps its material."""
    for k in range(layers.axis.size):
        depth = layers.inward[k] * (real[POS + layers.axis[k], i] - layers.face[k])
        if layers.mask[k, mat] != 0 and depth < layers.thickness[k]:
            return True
    return False


@parallel_kernel
def damp_absorbing_layers(real, ints, n, table, layers, dt):
    """Damp the velocity of every dynamic, non-ghost particle inside an absorbing layer."""
    n_layers = layers.axis.size
    if n_layers == 0:
        return
    for i in prange(n):
        if ints[KIND, i] == DYNAMIC and ints[GPLANE, i] < 0:
            damp_in_layers(real, ints, i, table, layers, dt)


@inline
def damp_in_layers(real, ints, i, table, layers, dt):
    """Damp the velocity of dynamic, non-ghost particle i in every layer it is inside."""
    mat = ints[MAT, i]
    row = table[mat]
    c_shear = math.sqrt(row[SHEAR] / row[RHO0])
    for k in range(layers.axis.size):
        thickness = layers.thickness[k]
        axis = layers.axis[k]
        depth = layers.inward[k] * (real[POS + axis, i] - layers.face[k])
        if layers.mask[k, mat] == 0 or depth >= thickness:
            continue
        ramp = 1.0 - max(depth, 0.0) / thickness
        rate = layers.strength[k] / thickness * ramp * ramp * dt
        normal = math.exp(-rate * row[SOUND])
        tangential = math.exp(-rate * c_shear)
        for a in range(3):
            real[VEL + a, i] *= normal if a == axis else tangential
