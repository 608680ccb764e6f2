"""Metrics of a particle-jet run (papers 002/003): the broken rock and what each shot did (host-side NumPy).

Rock (from the final state; lengths, volumes and energies for the full jet, mirrored from the half / quarter
model; 2D volumes are areas per unit thickness [m^2] and energies per unit thickness [J/m]):
- a rock particle is BROKEN once it has failed (eroded by the rock's failure criterion) or its damage D has
  reached spec.broken_damage; its initial lattice cell (dx^dim) is broken rock;
- breaking volume: broken cells x dx^dim, mirrored;
- impact depth: the deepest bottom edge of a broken cell below the rock surface (anywhere across the block);
  impact depth on the axis: the same in the axis column (r0 < dx);
- crater diameter: 2 x the outer edge of the farthest broken cell in the top layer (0 when the surface layer is
  intact); the removed crater (failed and moved, engine.analysis.crater) is reported beside it;
- efficiency factor: breaking volume / kinetic energy delivered [m^3/J] (2D [m^2/J]): the kinetic energy
  1/2 m v^2 at t = 0 of the jet's water and shot that would have crossed the rock surface by the end time at
  the jet speed (the whole jet once end_time >= its last contact time), mirrored.

Shot (from the snapshots, so at output_interval resolution; body ids 1, 2, ... in resolved.shot_bodies):
- a shot IMPACTS the rock in a snapshot where one of its particles lies within one kernel support (2h) of a
  rock particle (the reach of the contact, engine.sph.pairs.solid_contact); `impacts` counts shots that did;
- it REBOUNDS when, after its first impact, its centre of mass moves upward (v_z > 0); rebound speed: its
  largest upward centre-of-mass speed after the impact; restitution: rebound speed / jet speed;
- two shots COLLIDE in a snapshot where particles of both lie within 2h (collisions with the mirror images
  across the symmetry planes are not counted); `collisions` counts distinct pairs;
- a snapshot interval longer than about 2h / jet speed (1.3 us at dx = 0.1 mm, 200 m/s) can miss a contact.
- shots.csv: each shot's centre of mass and velocity at every snapshot; shot_trajectories.png plots them.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
from scipy.spatial import cKDTree

from engine.analysis.crater import crater_geometry, removed_mask
from engine.io.files import write_csv
from engine.io.shot_plots import plot_trajectories
from engine.io.vtkhdf import read_step, step_times
from engine.particles.fields import DYNAMIC, OUTFLOW
from engine.sph.kernels import SUPPORT

RESULT = "result.h5"


def broken_mask(failed: np.ndarray, damage: np.ndarray, level: float) -> np.ndarray:
    """Rock particles counted as broken: failed, or damage >= level."""
    return (failed != 0) | (damage >= level)


def delivered_energy(spec, pos0: np.ndarray, mass: np.ndarray) -> float:
    """Kinetic energy [J] (2D [J/m]) of the jet particles (initial positions pos0, masses) that cross the rock
    surface by the end time at the jet speed, mirrored to the full jet."""
    v = spec.jet_velocity
    arrived = pos0[:, 2] - v * spec.end_time <= 0.0
    mirror = 2.0 if spec.space_dimension == 2 else 4.0
    return mirror * 0.5 * v * v * float(mass[arrived].sum())


def shot_histories(out_dir: Path, shot_id: int, rock_id: int, reach: float, on_planes: np.ndarray) -> dict:
    """Per snapshot: time, each shot's centre of mass and velocity (NaN once it has left), the shots in
    contact with rock, and the pairs of shots in contact. on_planes (bodies, 3) marks the coordinates of
    shots cut through their centre by a symmetry plane: the whole shot's centre and velocity are 0 there
    (its mirror image completes it), not the simulated part's."""
    path = Path(out_dir) / RESULT
    times = step_times(path)
    n_bodies = None
    rows, touching, pairs = [], [], set()
    for k in range(len(times)):
        t, points, data = read_step(path, k)
        alive = (data["kind"] == DYNAMIC)
        shot = alive & (data["material_id"] == shot_id)
        body = data["body"][shot]
        if n_bodies is None:
            n_bodies = int(data["body"].max())
        mass, pos, vel = data["mass"][shot], points[shot], data["velocity"][shot]
        centre = np.full((n_bodies, 3), np.nan)
        velocity = np.full((n_bodies, 3), np.nan)
        total = np.bincount(body - 1, weights=mass, minlength=n_bodies)
        for a in range(3):
            with np.errstate(invalid="ignore", divide="ignore"):
                centre[:, a] = np.bincount(body - 1, weights=mass * pos[:, a], minlength=n_bodies) / total
                velocity[:, a] = np.bincount(body - 1, weights=mass * vel[:, a], minlength=n_bodies) / total
        centre[on_planes[:n_bodies]] = 0.0
        velocity[on_planes[:n_bodies]] = 0.0
        rows.append((float(t), centre, velocity))
        rock = alive & (data["material_id"] == rock_id)
        in_contact = set()
        if shot.any() and rock.any():
            distance, _ = cKDTree(points[rock]).query(pos, k=1, distance_upper_bound=reach)
            in_contact = set(np.unique(body[np.isfinite(distance)]).tolist())
        touching.append(in_contact)
        if shot.any():
            for i, j in cKDTree(pos).query_pairs(reach):
                if body[i] != body[j]:
                    pairs.add((int(min(body[i], body[j])), int(max(body[i], body[j]))))
    return {"rows": rows, "touching": touching, "pairs": pairs, "bodies": n_bodies or 0}


def shot_statistics(history: dict, jet_velocity: float) -> dict:
    """Impacts, rebounds, rebound speeds and collisions (definitions: module docstring)."""
    rows, touching = history["rows"], history["touching"]
    impacted, rebounded, speeds = 0, 0, []
    for b in range(history["bodies"]):
        first = next((k for k, ids in enumerate(touching) if b + 1 in ids), None)
        if first is None:
            continue
        impacted += 1
        up = [row[2][b, 2] for row in rows[first:] if np.isfinite(row[2][b, 2]) and row[2][b, 2] > 0.0]
        if up:
            rebounded += 1
            speeds.append(float(max(up)))
    return {"shots": history["bodies"], "impacts": impacted, "rebounds": rebounded,
            "rebound_speed_mean_m_s": float(np.mean(speeds)) if speeds else None,
            "rebound_speed_max_m_s": float(np.max(speeds)) if speeds else None,
            "restitution_mean": float(np.mean(speeds)) / jet_velocity if speeds else None,
            "collisions": len(history["pairs"]), "collision_pairs": sorted(history["pairs"])}


def particle_jet_metrics(spec, sim, rows: list[list[float]], columns: list[str], out_dir: Path) -> dict:
    """metrics.json["scenario"] of a particle-jet run, DIR/shots.csv and DIR/images/shot_trajectories.png."""
    materials = sim.state.materials
    rock_id, shot_id, water_id = (materials.id_of(n) for n in ("rock", "shot", "water"))
    mat, kind = sim.field("material_id"), sim.field("kind")
    present = (kind == DYNAMIC) | (kind == OUTFLOW)
    rock = (mat == rock_id) & present
    jet = ((mat == water_id) | (mat == shot_id)) & present
    dx, dim = spec.particle_spacing, spec.space_dimension
    pos0 = sim.field("initial_position")
    failed, damage = sim.field("failed")[rock], sim.field("damage")[rock]
    broken = broken_mask(failed, damage, spec.broken_damage)
    geom = crater_geometry(pos0[rock], broken, dx, dim)
    removed = removed_mask(sim.field("position")[rock], pos0[rock], failed, dx)
    crater = crater_geometry(pos0[rock], removed, dx, dim)
    energy = delivered_energy(spec, pos0[jet], sim.field("mass")[jet])
    centres = np.array(sim.state.resolved["shot_centres_m"], dtype=float).reshape(-1, 3)
    on_planes = np.zeros_like(centres, dtype=bool)
    on_planes[:, 0] = centres[:, 0] == 0.0
    on_planes[:, 1] = (centres[:, 1] == 0.0) if dim == 3 else True  # 2D: no y motion
    history = shot_histories(out_dir, shot_id, rock_id, SUPPORT * spec.numerics.smoothing_ratio * dx, on_planes)
    write_csv(Path(out_dir) / "shots.csv", ["time_s", "body", "x_m", "y_m", "z_m", "vx_m_s", "vy_m_s", "vz_m_s"],
              [[t, b + 1, *centre[b], *velocity[b]] for t, centre, velocity in history["rows"]
               for b in range(history["bodies"]) if np.isfinite(centre[b, 0])])
    images = plot_trajectories(Path(out_dir) / "images", history, geom["surface_z_m"], spec)
    unit = "m^2 (area per unit thickness, plane strain)" if dim == 2 else "m^3"
    return {
        "impact_depth_m": geom["max_depth_m"],
        "impact_depth_axis_m": geom["depth_m"],
        "breaking_volume": geom["volume"],
        "breaking_volume_unit": unit,
        "crater_diameter_m": geom["entrance_diameter_m"],
        "removed_crater_depth_m": crater["max_depth_m"],
        "removed_crater_diameter_m": crater["entrance_diameter_m"],
        "removed_volume": crater["volume"],
        "kinetic_energy_delivered_j": energy,
        "efficiency_factor": geom["volume"] / energy if energy > 0 else None,
        "efficiency_factor_unit": "m^3/J (2D: m^2 per unit thickness over J/m)" if dim == 2 else "m^3/J",
        "broken_particles": int(broken.sum()), "failed_particles": int(failed.sum()),
        "damaged_particles": int((damage > 0.0).sum()), "rock_particles": int(rock.sum()),
        "mean_damage": float(damage.mean()) if len(damage) else 0.0,
        "breaking_rule": f"failed, or damage >= {spec.broken_damage:g}",
        "shots": shot_statistics(history, spec.jet_velocity),
        "images": [p.name for p in images],
        "counts_are_for": "the simulated half (2D) / quarter (3D) model; lengths, volumes and energies for the full jet",
    }
