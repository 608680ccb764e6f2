"""The rock target the jet scenarios share: a lattice block under a free surface at z = 0 on the jet axis
x = 0 (, y = 0), its wall particles, and its non-reflecting layers (engine.boundaries.absorbing)."""
from __future__ import annotations

from engine.particles.fields import DYNAMIC, NO_SLIP, WALL
from engine.scenarios import geometry as geo
from engine.scenarios.state import ParticleBlock
from engine.spec.models import AbsorbingLayer


def rock_blocks(dx: float, dimension: int, half_width: float, depth: float, wall_layers: int,
                rock_id: int) -> list[ParticleBlock]:
    """Walls (`wall_layers` thick under the block and beside its far side(s)) and the rock filling
    0 <= x (, y) <= half_width, -depth <= z <= 0; the rock block comes last."""
    rock = geo.lattice_box((0.0, 0.0, -depth), (half_width, half_width, 0.0), dx, dimension)
    pad = wall_layers * dx
    outer = geo.lattice_box((0.0, 0.0, -depth - pad), (half_width + pad, half_width + pad, 0.0), dx, dimension)
    walls = outer[~geo.inside_box(outer, (0.0, 0.0, -depth), (half_width, half_width, 0.0), dimension)]
    return [ParticleBlock(points=walls, kind=WALL, material_id=rock_id, wall_condition=NO_SLIP),
            ParticleBlock(points=rock, kind=DYNAMIC, material_id=rock_id)]


def absorbing_faces(dimension: int, half_width: float, depth: float, thickness: float) -> list[AbsorbingLayer]:
    """Non-reflecting layers of the rock at the far side(s) x (and y) = half_width and the bottom z = -depth;
    none when thickness is 0 (they release the walls behind them)."""
    if thickness <= 0.0:
        return []
    faces = [("x", "upper", half_width), ("z", "lower", -depth)]
    faces += [("y", "upper", half_width)] if dimension == 3 else []
    return [AbsorbingLayer(axis=a, side=side, face=face, thickness=thickness, materials=["rock"])
            for a, side, face in faces]


def model_fraction(spec) -> str:
    """What part of the full jet and block the model holds."""
    if spec.axisymmetric:
        return "(r, z) half-plane of rings about the jet axis (axisymmetric)"
    return "half (symmetry plane x=0)" if spec.space_dimension == 2 else "quarter (planes x=0, y=0)"
