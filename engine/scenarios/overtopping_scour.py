"""The `overtopping_scour` scenario: a caisson breakwater on a saturated two-phase mound, the sea higher than the
harbour by the head difference, the overtopping nappe falling on the harbour side (paper 004; the geometry and
time line are in engine.spec.overtopping_scour).

Particles: the mound (two-phase Drucker–Prager soil) with pore water on the same lattice below the local water
level (engine.sph.pairs.two_phase); free water of the sea and the harbour; walls for the floor, the sea's end
wall (up to the crown), the harbour's weir (up to the harbour level), the caisson (a solid block) and, in
case D, the sheet pile. The nappe is a nozzle (engine.boundaries.inflow) at the crown's harbour edge, shut
until overtopping_start.
"""
from __future__ import annotations

import math

import numpy as np

from engine.boundaries.inflow import nozzle
from engine.materials.build import build_material_table
from engine.materials.dispatch import densities_at_pressures
from engine.materials.table import RHO0
from engine.particles.fields import DYNAMIC, INFLOW, NO_SLIP, WALL
from engine.scenarios import geometry as geo
from engine.scenarios.state import InitialState, ParticleBlock, assemble
from engine.spec.materials import FluidMaterial
from engine.spec.overtopping_scour import OvertoppingScourSpec
from engine.sph.kernels import SUPPORT

WALL_LAYERS = 3  # boundary particles across the floor and end walls (paper 004: three layers)
BUFFER_SUPPORTS = 2  # nozzle buffer length in kernel supports


def mound_surface(spec: OvertoppingScourSpec, x: np.ndarray) -> np.ndarray:
    """Height [m] of the mound's surface above the floor at x (0 beyond the toes); cases C and D raise the
    harbour side (x beyond the caisson's harbour face) by cover_thickness, which also widens it."""
    half_crest = 0.5 * spec.mound_crest_width
    surface = np.clip(spec.mound_height - (np.abs(x) - half_crest) / spec.mound_slope, 0.0, spec.mound_height)
    if spec.widened:
        raised = np.clip(spec.mound_height + spec.cover_thickness - (x - half_crest) / spec.mound_slope, 0.0,
                         spec.mound_height + spec.cover_thickness)
        surface = np.where(x > 0.5 * spec.caisson_width, raised, surface)
    return surface


def layout(spec: OvertoppingScourSpec) -> dict:
    """x [m] of the caisson faces, the mound toes, the sea's end wall and the weir."""
    half_base = 0.5 * spec.mound_crest_width + spec.mound_slope * spec.mound_height
    harbour_toe = half_base + (spec.mound_slope * spec.cover_thickness if spec.widened else 0.0)
    return {"caisson_sea": -0.5 * spec.caisson_width, "caisson_harbour": 0.5 * spec.caisson_width,
            "sea_toe": -half_base, "harbour_toe": harbour_toe, "sea_wall": -half_base - spec.sea_length,
            "weir": harbour_toe + spec.harbour_length}


def water_head(spec: OvertoppingScourSpec, x: np.ndarray) -> np.ndarray:
    """Initial piezometric head [m above the floor]: the sea level on the sea side of the caisson, the harbour
    level on its harbour side, linear under it (the seepage phase then finds the mound's own head field)."""
    lay = layout(spec)
    share = np.clip((x - lay["caisson_sea"]) / spec.caisson_width, 0.0, 1.0)
    return spec.sea_level + share * (spec.harbour_level - spec.sea_level)


def _walls(spec: OvertoppingScourSpec, lay: dict) -> list[np.ndarray]:
    dx, layers = spec.particle_spacing, WALL_LAYERS
    pad = layers * dx
    top = spec.crown_level + 0.5 * spec.caisson_height
    floor = geo.lattice_box((lay["sea_wall"] - pad, 0.0, -pad), (lay["weir"] + pad, 0.0, 0.0), dx, 2)
    sea_wall = geo.lattice_box((lay["sea_wall"] - pad, 0.0, 0.0), (lay["sea_wall"], 0.0, top), dx, 2)
    weir = geo.lattice_box((lay["weir"], 0.0, 0.0), (lay["weir"] + pad, 0.0, spec.harbour_level), dx, 2)
    caisson = geo.lattice_box((lay["caisson_sea"], 0.0, spec.mound_height),
                              (lay["caisson_harbour"], 0.0, spec.crown_level), dx, 2)
    parts = [floor, sea_wall, weir, caisson]
    if spec.sheet_pile:
        parts.append(geo.lattice_box((lay["caisson_harbour"] - 2.0 * dx, 0.0, spec.mound_height - spec.sheet_pile_depth),
                                     (lay["caisson_harbour"], 0.0, spec.mound_height), dx, 2))
    return parts


def nappe_geometry(spec: OvertoppingScourSpec) -> dict:
    """The nozzle of the overtopping nappe: layers across its critical depth (at least 2), the speed that
    carries the discharge through them exactly, and its buffer length."""
    dx = spec.particle_spacing
    nappe = spec.nappe()
    layers = max(round(nappe["critical_depth_m"] / dx), 2)
    thickness = layers * dx
    support = SUPPORT * spec.numerics.smoothing_ratio * dx
    return {"layers": layers, "thickness_m": thickness, "speed_m_s": spec.discharge / thickness,
            "buffer_m": math.ceil(BUFFER_SUPPORTS * support / dx) * dx, **nappe}


def build_overtopping_scour(spec: OvertoppingScourSpec) -> InitialState:
    """Particle set of an overtopping-scour spec."""
    dx = spec.particle_spacing
    lay = layout(spec)
    soil = spec.soil_material()
    water = FluidMaterial(sound_speed=spec.water_sound_speed)
    materials = build_material_table({"water": water, "soil": soil}, 1.0)
    w_id, s_id = materials.id_of("water"), materials.id_of("soil")
    walls = np.concatenate(_walls(spec, lay))
    top = spec.crown_level + spec.caisson_height
    cells = geo.lattice_box((lay["sea_wall"], 0.0, 0.0), (lay["weir"], 0.0, top), dx, 2)
    cells = geo.drop_overlaps(walls, cells, dx)
    x, z = cells[:, 0], cells[:, 2]
    in_soil = z < mound_surface(spec, x)
    head = water_head(spec, x)
    wet = z < head
    soil_pts, water_pts = cells[in_soil], cells[wet]
    row = materials.table[w_id]  # each column at rest under its own head
    water_rho = densities_at_pressures(row[RHO0] * spec.gravity * (head[wet] - water_pts[:, 2]), row)
    nappe = nappe_geometry(spec)
    exit_x, bottom = lay["caisson_harbour"], spec.crown_level
    buffer_pts = geo.lattice_box((exit_x - nappe["buffer_m"], 0.0, bottom),
                                 (exit_x, 0.0, bottom + nappe["thickness_m"]), dx, 2)
    blocks = [ParticleBlock(points=walls, kind=WALL, material_id=0, wall_condition=NO_SLIP),
              ParticleBlock(points=soil_pts, kind=DYNAMIC, material_id=s_id),
              ParticleBlock(points=water_pts, kind=DYNAMIC, material_id=w_id, density=water_rho),
              ParticleBlock(points=buffer_pts, kind=INFLOW, material_id=w_id, velocity=(nappe["speed_m_s"], 0, 0))]
    overtopping = spec.end_time - spec.overtopping_start
    released = int(math.ceil(overtopping * nappe["speed_m_s"] / dx) + 2) * nappe["layers"]
    inflow = nozzle((exit_x, 0.0, bottom), (1.0, 0.0, 0.0), nappe["buffer_m"],
                    [(spec.overtopping_start, spec.end_time, nappe["speed_m_s"])])
    support = SUPPORT * spec.numerics.smoothing_ratio * dx
    lo = np.array([lay["sea_wall"] - (WALL_LAYERS + 2) * dx, -support, -(WALL_LAYERS + 2) * dx])
    hi = np.array([lay["weir"] + WALL_LAYERS * dx + support, support, top + 2.0 * nappe["thickness_m"]])
    probes = np.array([(lay["caisson_harbour"] + g.offset, 0.0, spec.mound_height - g.depth) for g in spec.gauges])
    resolved = {
        "case": spec.case, "head_difference_m": spec.resolved_head_difference, "harbour_level_m": spec.harbour_level,
        "sea_level_m": spec.sea_level, "crown_level_m": spec.crown_level, "layout_m": lay,
        "widened": spec.widened, "sheet_pile": spec.sheet_pile,
        "nappe": dict(nappe),
        "soil_particles": len(soil_pts), "water_particles": len(water_pts),
        "pore_water_particles": int(np.count_nonzero(in_soil & wet)), "wall_particles_built": len(walls),
        "soil_hydraulic_conductivity_m_s": soil.hydraulic_conductivity,
        "gravity_loading": {"until_s": spec.gravity_loading_time, "damping_rate_1_s": spec.gravity_loading_damping},
        "gauges_m": {g.name: list(p[[0, 2]]) for g, p in zip(spec.gauges, probes)},
    }
    state = assemble(spec, blocks, materials, planes=[], domain=(lo, hi), extra_capacity=released,
                     resolved=resolved, inflow=inflow)
    state.params = state.params._replace(damping_rate=spec.gravity_loading_damping)
    state.relaxation_until = spec.gravity_loading_time
    state.geometry = state.geometry._replace(probes=np.concatenate([state.geometry.probes, probes]))
    state.probe_names = [*state.probe_names, *(g.name for g in spec.gauges)]
    return state
