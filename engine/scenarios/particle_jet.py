"""The `particle_jet` scenario: a column of water carrying elastic steel shot onto a rock block (papers 002/003).

Layout: the rock block of the jet scenarios (engine.scenarios.rock_block) with non-reflecting layers in its
far side(s) and bottom, a half (2D) or quarter (3D) model on symmetry planes. The jet is a column of water,
the nozzle's diameter wide and jet_velocity x duration long, pre-placed in flight `standoff` above the rock;
the shot ride in it at the jet speed.

The shot are SPH bodies of the elastic steel preset, each with its own contact body id (field `body`), so
that shot and rock, and shot and shot, meet in the frictionless, tensionless contact of
engine.sph.pairs.solid_contact: a shot can push and rebound, never stick. Minimum resolution: a shot needs
at least MIN_SHOT_CELLS (6) spacings across, because every SPH contact acts from one kernel support (2h =
2.6 dx) apart, a compliant cushion about 2h thick; at 6 spacings across that cushion is already most of the
radius. At paper 003's 200 m/s an elastic (Hertz) 1 mm steel shot on granite_hjc's elastic constants
(E* = 43.5 GPa) would indent 0.12 mm with a contact radius of 0.25 mm, 2.5 dx at dx = 0.1 mm; its mean
contact pressure (~10 GPa) is far past the rock's strength, so the rock crushes (HJC) and Hertz's elastic
theory does not describe the impact. The contact's force history is not resolved at that spacing (a Hertz
test at 10 % wants a contact radius of 3-4 dx); the shot's momentum, its rebound and the rock's damage
under it are what the scenario reports.

Seeding (reproducible from shot.seed): with lead_on_axis, the first shot sits on the jet axis touching the
column's leading edge (in the half/quarter model it is cut by the symmetry planes, and its mirror images
complete it). The others are placed by random sequential addition, uniformly over the column, entirely off
the symmetry planes (a shot cut by a plane off its centre would overlap its own mirror image), at least
SHOT_CLEARANCE spacings from each other, from the planes and from the column's edge, until the shot volume
reaches concentration x column volume (or no place is left: the reached fraction is reported). Each
simulated off-plane shot stands for itself and its mirror images, so the full jet's distribution is mirror
symmetric about the planes, a modelling choice of the half/quarter model.
"""
from __future__ import annotations

import math

import numpy as np

from engine.boundaries.confinement import ambient_state
from engine.materials.build import build_material_table
from engine.particles.fields import DYNAMIC
from engine.scenarios import geometry as geo
from engine.scenarios.rock_block import absorbing_faces, rock_blocks
from engine.scenarios.state import InitialState, ParticleBlock, assemble
from engine.spec.materials import FluidMaterial, MieGruneisenWater
from engine.spec.models import PHYSICAL_WATER_SOUND_SPEED
from engine.spec.particle_jet import ParticleJetSpec
from engine.sph.kernels import SUPPORT

SHOT_CLEARANCE = 2.0  # spacings between shot surfaces, planes and the column edge at seeding [-]
MAX_ATTEMPTS = 20_000  # random placements tried before the seeding stops short of the concentration [-]


def shot_volume(radius: float, dimension: int) -> float:
    """Volume of one shot [m^3] (2D: the area of its disc, m^2 per unit thickness)."""
    return math.pi * radius ** 2 if dimension == 2 else 4.0 / 3.0 * math.pi * radius ** 3


def column_volume(spec: ParticleJetSpec) -> float:
    """Volume of the simulated part of the jet column [m^3] (2D: half the sheet, m^2; 3D: a quarter)."""
    radius = 0.5 * spec.nozzle_diameter
    section = radius if spec.space_dimension == 2 else 0.25 * math.pi * radius ** 2
    return section * spec.column_length


def shot_centres(spec: ParticleJetSpec) -> tuple[np.ndarray, np.ndarray]:
    """(centres (n, 3) [m], the part of each shot in the model (n,) [-]: 1 off the planes, 1/2 on one, 1/4 on
    the axis of a quarter model)."""
    dx, dim, shot = spec.particle_spacing, spec.space_dimension, spec.shot
    a, radius = 0.5 * shot.diameter, 0.5 * spec.nozzle_diameter
    clearance = SHOT_CLEARANCE * dx
    bottom, top = spec.standoff, spec.standoff + spec.column_length
    target = shot.concentration * column_volume(spec) / shot_volume(a, dim)  # shots (simulated share)
    centres, shares = [], []
    if shot.lead_on_axis:
        centres.append((0.0, 0.0, bottom + a))
        shares.append(0.5 if dim == 2 else 0.25)
    rng = np.random.default_rng(shot.seed)
    off = a + clearance  # a centre nearer a plane than this would cut the shot off-centre: it goes onto the plane
    for _ in range(MAX_ATTEMPTS):
        if sum(shares) > target - 0.5:
            break
        z = rng.uniform(bottom + a + clearance, top - a - clearance)
        x, y = rng.uniform(0.0, radius, size=2)
        if dim == 2:
            y = 0.0
        if math.hypot(x, y) > radius - a - clearance:
            continue
        x, y = (0.0 if x < off else x), (0.0 if y < off else y)
        if any((x - c[0]) ** 2 + (y - c[1]) ** 2 + (z - c[2]) ** 2 < (2 * a + clearance) ** 2 for c in centres):
            continue
        centres.append((x, y, z))
        shares.append(0.5 ** ((x == 0.0) + (dim == 3 and y == 0.0)))
    return np.array(centres, dtype=float).reshape(-1, 3), np.array(shares)


def ball_points(centre, radius: float, dx: float, dimension: int) -> np.ndarray:
    """Lattice points of a ball (disc in 2D) of `radius` on a lattice centred on `centre`, offsets (k + 1/2) dx,
    the part with x >= 0 (, y >= 0): a ball centred on a symmetry plane keeps its half there (its mirror
    image completes it), one off the planes is whole."""
    k = math.ceil(radius / dx)
    offsets = (np.arange(-k, k) + 0.5) * dx
    oy = offsets if dimension == 3 else np.zeros(1)
    grid = np.stack(np.meshgrid(offsets, oy, offsets, indexing="ij"), axis=-1).reshape(-1, 3)
    points = grid[np.einsum("ij,ij->i", grid, grid) <= radius * radius] + np.asarray(centre)
    return points[(points[:, 0] > 0.0) & (points[:, 1] >= 0.0 if dimension == 2 else points[:, 1] > 0.0)]


def jet_water_points(spec: ParticleJetSpec, centres: np.ndarray) -> np.ndarray:
    """Lattice points of the water column (x, y >= 0) outside every shot (half a spacing of clearance)."""
    dx, dim = spec.particle_spacing, spec.space_dimension
    radius, a = 0.5 * spec.nozzle_diameter, 0.5 * spec.shot.diameter
    bottom = spec.standoff
    pts = geo.lattice_box((0.0, 0.0, bottom), (radius, radius, bottom + spec.column_length), dx, dim)
    if dim == 3:
        pts = pts[pts[:, 0] ** 2 + pts[:, 1] ** 2 <= radius * radius]
    keep = np.ones(len(pts), bool)
    for c in centres:
        keep &= np.einsum("ij,ij->i", pts - c, pts - c) > (a + 0.5 * dx) ** 2
    return pts[keep]


def build_particle_jet(spec: ParticleJetSpec) -> InitialState:
    """Particle set of a particle-jet spec."""
    dx, dim, v = spec.particle_spacing, spec.space_dimension, spec.jet_velocity
    water = MieGruneisenWater() if spec.water_model == "mie_gruneisen" else FluidMaterial(
        sound_speed=PHYSICAL_WATER_SOUND_SPEED)
    rock, steel = spec.rock_material(), spec.shot_material()
    materials = build_material_table({"water": water, "rock": rock, "shot": steel}, v)
    w_id, r_id, s_id = (materials.id_of(name) for name in ("water", "rock", "shot"))
    half, depth, layer = 0.5 * spec.resolved_rock_width, spec.resolved_rock_depth, spec.resolved_absorbing_thickness
    centres, shares = shot_centres(spec)
    a = 0.5 * spec.shot.diameter
    shots = [ball_points(c, a, dx, dim) for c in centres]
    water_pts = jet_water_points(spec, centres)
    moving = (0.0, 0.0, -v)
    blocks = [*rock_blocks(dx, dim, half, depth, spec.wall_layers, r_id),
              ParticleBlock(points=water_pts, kind=DYNAMIC, material_id=w_id, velocity=moving),
              *(ParticleBlock(points=p, kind=DYNAMIC, material_id=s_id, velocity=moving, body=k + 1)
                for k, p in enumerate(shots))]
    support = SUPPORT * spec.numerics.smoothing_ratio * dx
    top = spec.standoff + spec.column_length
    reach = 3.0 * v * spec.end_time + 4.0 * support  # lateral jetting runs faster than the jet
    lo = np.array([-support, -support, -depth - (spec.wall_layers + 4) * dx])
    hi = np.array([half + reach, half + reach, top + reach])
    if dim == 2:
        lo[1], hi[1] = -support, support
    mirror = 2.0 if dim == 2 else 4.0
    cell = dx ** dim
    rho_shot, rho_water = (float(ambient_state(1, materials.table[k], spec.ambient_pressure)[0][0])
                           for k in (s_id, w_id))  # rho0 unless confined (engine.boundaries.confinement)
    shot_mass = [float(len(p)) * rho_shot * cell for p in shots]
    water_mass = float(len(water_pts)) * rho_water * cell
    resolved = {
        "water_particles": len(water_pts), "rock_particles": len(blocks[1].points),
        "shots": len(shots), "shot_particles": [len(p) for p in shots],
        "shot_cells_across": spec.shot.diameter / dx,
        "shot_centres_m": centres.tolist(), "shot_bodies": list(range(1, len(shots) + 1)),
        "lead_shot_on_axis": spec.shot.lead_on_axis,
        "shot_concentration_reached": float(np.dot(shares, np.full(len(shares), shot_volume(a, dim)))
                                            / column_volume(spec)),
        "column_length_m": spec.column_length, "rock_width_m": 2 * half, "rock_depth_m": depth,
        "absorbing_thickness_m": layer,
        "first_contact_time_s": spec.standoff / v, "last_contact_time_s": top / v,
        "contact_cushion_m": support,
        # mirrored to the full jet; 2D per unit thickness [J/m]
        "jet_kinetic_energy_j": mirror * 0.5 * v * v * (water_mass + sum(shot_mass)),
        "shot_kinetic_energy_j": mirror * 0.5 * v * v * sum(shot_mass),
        "model_fraction": "half (symmetry plane x=0)" if dim == 2 else "quarter (planes x=0, y=0)",
        "rock_failure": rock.failure.model_dump(),
        "confining_pressure_pa": spec.confining_pressure,
    }
    planes = [(0, 0.0)] + ([(1, 0.0)] if dim == 3 else [])
    return assemble(spec, blocks, materials, planes=planes, domain=(lo, hi), repulsion=(v ** 2, dx),
                    resolved=resolved, absorbing=absorbing_faces(dim, half, depth, layer))
