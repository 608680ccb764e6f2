"""The `pulsed_jet` scenario: water slugs of a pulsed jet on a rock block, with probe lines for the stress
waves (paper 001).

Layout (half model in 2D on the symmetry plane x = 0, quarter model in 3D on x = 0 and y = 0, paper 001's
1/4 model): the rock block of the waterjet scenario (engine.scenarios.rock_block) with non-reflecting layers
in its far side(s) and bottom; the slugs are PRE-PLACED in flight at t = 0, the first one's leading edge at
`slug.standoff` above the rock, the next ones behind it every length + gap, all moving at -velocity. Slugs in
free flight keep their spacing, so pre-placing them is the pulsed jet of a nozzle without simulating the
nozzle or the flight (the inflow schedule could feed them too; pre-placed slugs keep their shape exact).

Probe lines (all in the plane y = 0), each `points_per_line` points at evenly spaced distances from the
impact point (0, 0, 0): 'axis' straight down, 'surface' radially at one spacing under the surface, 'oblique'
at `oblique_angle` from the axis; they stop one spacing short of the absorbing layers. Test points are
fixed points too: the rock moves less than a tenth of a spacing in a stress-wave run, so a fixed point reads
the same material as a particle would.
"""
from __future__ import annotations

import math

import numpy as np

from engine.materials.build import build_material_table
from engine.particles.fields import DYNAMIC
from engine.scenarios import geometry as geo
from engine.scenarios.rock_block import absorbing_faces, model_fraction, rock_blocks
from engine.scenarios.state import InitialState, ParticleBlock, assemble
from engine.spec.materials import FluidMaterial, MieGruneisenWater
from engine.spec.pulsed_jet import PulsedJetSpec
from engine.sph.kernels import SUPPORT

SHOCK_SLOPE = {"tait": 2.0, "mie_gruneisen": 2.56}  # s of U_s = c0 + s u_p: (gamma + 1) / 4 for Tait; S1 of paper 003


def slug_points(spec: PulsedJetSpec) -> np.ndarray:
    """Lattice points (x, y >= 0) of every slug of the train."""
    slug, dx, dim = spec.slug, spec.particle_spacing, spec.space_dimension
    radius = 0.5 * slug.diameter
    parts = []
    for k in range(slug.count):
        bottom = slug.standoff + k * (slug.length + slug.resolved_gap)
        pts = geo.lattice_box((0.0, 0.0, bottom), (radius, radius, bottom + slug.length), dx, dim)
        r2 = pts[:, 0] ** 2 + (pts[:, 1] ** 2 if dim == 3 else 0.0)
        keep = r2 <= radius * radius
        if slug.leading_edge == "hemispherical":
            keep &= (pts[:, 2] >= bottom + radius) | (r2 + (pts[:, 2] - bottom - radius) ** 2 <= radius * radius)
        parts.append(pts[keep])
    return np.concatenate(parts)


def probe_lines(spec: PulsedJetSpec) -> dict[str, dict[str, np.ndarray]]:
    """Each probe line's points [m] (n, 3) and their distances from the impact point [m] (n,)."""
    dx, n = spec.particle_spacing, spec.waves.points_per_line
    layer = spec.resolved_absorbing_thickness
    reach_x = 0.5 * spec.resolved_rock_width - layer - dx
    reach_z = spec.resolved_rock_depth - layer - dx
    sx, sz = spec.oblique_direction()
    lines = {"axis": ((0.0, -1.0), reach_z, 0.0),
             "surface": ((1.0, 0.0), reach_x, -dx),
             "oblique": ((sx, sz), min(reach_x / sx, reach_z / -sz), 0.0)}
    out = {}
    for name, ((ux, uz), reach, z_offset) in lines.items():
        distance = np.linspace(2.0 * dx, reach, n)
        points = np.zeros((n, 3))
        points[:, 0], points[:, 2] = ux * distance, uz * distance + z_offset
        out[name] = {"points": points, "distance": distance}
    return out


def water_hammer(spec: PulsedJetSpec, water_density: float, rock_density: float, p_wave_speed: float) -> dict:
    """First-contact pressure of a flat slug: acoustic v Z_w Z_r / (Z_w + Z_r) with Z = rho c, and with the
    water's shock impedance rho0 (c0 + s u_p) (the rock stays acoustic); and the load-duration scale r / c0."""
    v, rho_w, c_w = spec.slug.velocity, water_density, spec.water_sound_speed
    z_w, z_r = rho_w * c_w, rock_density * p_wave_speed
    s = SHOCK_SLOPE[spec.water_model]
    # rho_w (c_w + s u) u = z_r (v - u): the water's particle-velocity jump u [m/s]
    a, b, c = rho_w * s, z_w + z_r, -z_r * v
    u = (-b + math.sqrt(b * b - 4.0 * a * c)) / (2.0 * a)
    return {"acoustic_pa": v * z_w * z_r / (z_w + z_r), "shock_corrected_pa": z_r * (v - u),
            "water_impedance_pa_s_m": z_w, "rock_impedance_pa_s_m": z_r,
            "load_duration_scale_s": 0.5 * spec.slug.diameter / c_w}


def rock_wave_speeds(young_modulus: float, poisson_ratio: float, density: float) -> dict:
    """P-wave sqrt((K + 4G/3) / rho), S-wave sqrt(G / rho) and Rayleigh c_S (0.862 + 1.14 nu) / (1 + nu)
    (Viktorov's approximation) speeds [m/s]."""
    g = young_modulus / (2.0 * (1.0 + poisson_ratio))
    k = young_modulus / (3.0 * (1.0 - 2.0 * poisson_ratio))
    c_s = math.sqrt(g / density)
    return {"p_wave_m_s": math.sqrt((k + 4.0 * g / 3.0) / density), "s_wave_m_s": c_s,
            "rayleigh_m_s": c_s * (0.862 + 1.14 * poisson_ratio) / (1.0 + poisson_ratio)}


def build_pulsed_jet(spec: PulsedJetSpec) -> InitialState:
    """Particle set of a pulsed-jet spec."""
    dx, dim, slug = spec.particle_spacing, spec.space_dimension, spec.slug
    water = MieGruneisenWater() if spec.water_model == "mie_gruneisen" else FluidMaterial(
        sound_speed=spec.water_sound_speed)
    rock = spec.rock_material()
    materials = build_material_table({"water": water, "rock": rock}, slug.velocity)
    w_id, r_id = materials.id_of("water"), materials.id_of("rock")
    half, depth, layer = 0.5 * spec.resolved_rock_width, spec.resolved_rock_depth, spec.resolved_absorbing_thickness
    water_pts = slug_points(spec)
    blocks = [*rock_blocks(dx, dim, half, depth, spec.wall_layers, r_id),
              ParticleBlock(points=water_pts, kind=DYNAMIC, material_id=w_id, velocity=(0.0, 0.0, -slug.velocity))]
    support = SUPPORT * spec.numerics.smoothing_ratio * dx
    top = float(water_pts[:, 2].max())
    reach = 3.0 * slug.velocity * spec.end_time + 4.0 * support  # lateral jetting runs faster than the slug
    lo = np.array([-support, -support, -depth - (spec.wall_layers + 4) * dx])
    hi = np.array([half + reach, half + reach, top + reach])
    if dim == 2:
        lo[1], hi[1] = -support, support
    lines = probe_lines(spec)
    tests = {p.name: (p.radius, 0.0, -p.depth) for p in spec.waves.test_points}
    speeds = rock_wave_speeds(rock.young_modulus, rock.poisson_ratio, rock.density)
    train = slug.length + slug.resolved_gap
    resolved = {
        "slug_particles": len(water_pts), "rock_particles": len(blocks[1].points), "rock_width_m": 2 * half,
        "rock_depth_m": depth, "absorbing_thickness_m": layer, "slug_gap_m": slug.resolved_gap,
        "first_contact_time_s": slug.standoff / slug.velocity,
        "slug_contact_times_s": [(slug.standoff + k * train) / slug.velocity for k in range(slug.count)],
        "loading_duration_s": slug.length / slug.velocity,
        "water_sound_speed_m_s": water.sound_speed, "water_model": spec.water_model,
        "rock_wave_speeds": speeds, "water_hammer": water_hammer(spec, water.density, rock.density, speeds["p_wave_m_s"]),
        "rock_failure": rock.failure.model_dump(),
        "model_fraction": model_fraction(spec),
        "probe_lines": {name: {"distance_m": line["distance"].tolist(), "points_m": line["points"].tolist()}
                        for name, line in lines.items()},
        "test_points_m": {name: list(p) for name, p in tests.items()},
    }
    planes = [(0, 0.0)] + ([(1, 0.0)] if dim == 3 else [])
    state = assemble(spec, blocks, materials, planes=planes, domain=(lo, hi),
                     repulsion=(slug.velocity ** 2, dx), resolved=resolved,
                     absorbing=absorbing_faces(dim, half, depth, layer))
    names = [f"{name}_{k:03d}" for name, line in lines.items() for k in range(len(line["distance"]))]
    points = [np.zeros((1, 3)), *(line["points"] for line in lines.values()), np.array(list(tests.values())).reshape(-1, 3)]
    state.geometry = state.geometry._replace(probes=np.concatenate([state.geometry.probes, *points]))
    state.probe_names = [*state.probe_names, "impact", *names, *(f"tp_{n}" for n in tests)]
    return state
