"""Particle counts of specs from lattice sizes alone: no arrays, no Numba, so the service can cap a
request's size cheaply (a spec with a tiny spacing must not allocate anything)."""
from __future__ import annotations

import math

from engine.spec.models import BoxBody, CustomSpec, Tank, WaterjetSpec
from engine.spec.overtopping_scour import OvertoppingScourSpec
from engine.spec.particle_jet import ParticleJetSpec
from engine.spec.pulsed_jet import PulsedJetSpec


def _lattice_count(spec: CustomSpec, lower, upper) -> int:
    axes = (0, 2) if spec.space_dimension == 2 else (0, 1, 2)
    return math.prod(max(round((upper[a] - lower[a]) / spec.particle_spacing), 1) for a in axes)


def estimate_custom(spec: CustomSpec) -> int:
    """Particle count of a custom spec from lattice sizes alone (no arrays: safe for huge specs)."""
    dx, total = spec.particle_spacing, 0
    for body in spec.bodies:
        if isinstance(body, BoxBody):
            total += _lattice_count(spec, spec.vector(body.lower, "l"), spec.vector(body.upper, "u"))
        elif spec.space_dimension == 2:
            total += round(math.pi * body.radius ** 2 / dx ** 2)
        else:
            total += round(math.pi * body.radius ** 2 * max(body.length, dx) / dx ** 3)
    for wall in spec.walls:
        if isinstance(wall, Tank):
            lo, hi = spec.vector(wall.inner_lower, "l"), spec.vector(wall.inner_upper, "u")
            pad = wall.layers * dx
            outer_lo = [lo[0] - pad, lo[1] - pad, lo[2] - pad]
            outer_hi = [hi[0] + pad, hi[1] + pad, hi[2]]
            total += _lattice_count(spec, outer_lo, outer_hi) - _lattice_count(spec, lo, hi)
        else:
            total += _lattice_count(spec, spec.vector(wall.lower, "l"), spec.vector(wall.upper, "u"))
    return total


def estimate_waterjet(spec: WaterjetSpec) -> int:
    """Upper bound of the particles a waterjet run holds: rock and walls, and the jet cross-section times
    the layers of buffer (at most 4 kernel supports), column and released flow."""
    dx, dim = spec.particle_spacing, spec.space_dimension
    radius = 0.5 * spec.nozzle_diameter
    per_layer = math.ceil(radius / dx) if dim == 2 else math.ceil(math.pi * radius ** 2 / 4 / dx ** 2) + 1
    cols = round(0.5 * spec.resolved_rock_width / dx) + spec.wall_layers
    rows = round(spec.resolved_rock_depth / dx) + spec.wall_layers
    solid = cols * rows * (cols if dim == 3 else 1)
    if spec.saturation.state == "saturated":  # pore water: at most one particle per rock lattice cell
        solid *= 2
    support = 2.0 * spec.numerics.smoothing_ratio * dx  # kernel support radius 2h
    stop = min(spec.jet_duration or spec.end_time, spec.end_time)
    layers = (spec.standoff + 4.0 * support) / dx + stop * spec.resolved_jet_velocity / dx + 2
    return int(solid + layers * per_layer)


def estimate_pulsed_jet(spec: PulsedJetSpec) -> int:
    """Upper bound of the particles of a pulsed-jet run: rock and walls, and the slugs' bounding cylinders."""
    dx, dim, slug = spec.particle_spacing, spec.space_dimension, spec.slug
    cols = round(0.5 * spec.resolved_rock_width / dx) + spec.wall_layers
    rows = round(spec.resolved_rock_depth / dx) + spec.wall_layers
    radius = 0.5 * slug.diameter
    across = math.ceil(radius / dx) if dim == 2 else math.ceil(math.pi * radius ** 2 / 4 / dx ** 2) + 2 * math.ceil(radius / dx)
    return int(cols * rows * (cols if dim == 3 else 1) + slug.count * (math.ceil(slug.length / dx) + 1) * across)


def estimate_particle_jet(spec: ParticleJetSpec) -> int:
    """Upper bound of the particles of a particle-jet run: rock and walls, and the jet column's bounding box
    (the shot take the place of the water they displace)."""
    dx, dim = spec.particle_spacing, spec.space_dimension
    cols = round(0.5 * spec.resolved_rock_width / dx) + spec.wall_layers
    rows = round(spec.resolved_rock_depth / dx) + spec.wall_layers
    across = math.ceil(0.5 * spec.nozzle_diameter / dx) + 1
    column = (math.ceil(spec.column_length / dx) + 1) * across * (across if dim == 3 else 1)
    return int(cols * rows * (cols if dim == 3 else 1) + column)


def estimate_overtopping_scour(spec: OvertoppingScourSpec) -> int:
    """Upper bound of the particles of an overtopping-scour run: two per lattice cell (soil and pore water) of
    the box from the sea wall to the weir up to the crown, its walls, and the released nappe."""
    dx = spec.particle_spacing
    half_base = 0.5 * spec.mound_crest_width + spec.mound_slope * (spec.mound_height + spec.cover_thickness)
    width = 2.0 * half_base + spec.sea_length + spec.harbour_length + 6.0 * dx
    cells = math.ceil(width / dx) * math.ceil((spec.crown_level + 3.0 * dx) / dx)
    nappe = (spec.end_time - spec.overtopping_start) * spec.discharge / dx ** 2
    return int(2 * cells + nappe + 64)
