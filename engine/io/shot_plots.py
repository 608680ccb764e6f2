"""Picture of a particle-jet run's shot (matplotlib, off-screen): each shot's centre-of-mass path in the x-z
plane (3D: distance from the axis against height), the rock surface, and where it first touched the rock."""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

MM = 1e3


def plot_trajectories(images_dir: Path, history: dict, surface_z: float, spec) -> list[Path]:
    """images/shot_trajectories.png from engine.analysis.particle_jet.shot_histories; [] without shot."""
    if history["bodies"] == 0 or not history["rows"]:
        return []
    images_dir.mkdir(parents=True, exist_ok=True)
    centres = np.array([row[1] for row in history["rows"]])  # (snapshots, bodies, 3)
    radial = centres[:, :, 0] if spec.space_dimension == 2 else np.hypot(centres[:, :, 0], centres[:, :, 1])
    fig, ax = plt.subplots(figsize=(6.4, 5.6), constrained_layout=True)
    half = 0.5 * spec.resolved_rock_width
    ax.axhline(surface_z * MM, color="#8c564b", lw=2, label="rock surface (t = 0)")
    colours = plt.cm.tab10(np.arange(history["bodies"]) % 10)
    for b in range(history["bodies"]):
        ok = np.isfinite(radial[:, b])
        ax.plot(radial[ok, b] * MM, centres[ok, b, 2] * MM, "-o", ms=2.5, color=colours[b], lw=1.2)
        first = next((k for k, ids in enumerate(history["touching"]) if b + 1 in ids), None)
        if first is not None and ok[first]:
            ax.plot(radial[first, b] * MM, centres[first, b, 2] * MM, "x", ms=9, mew=2, color=colours[b])
    ax.plot([], [], "kx", ms=9, mew=2, label="first contact with rock")
    ax.set_xlim(0.0, half * MM)
    ax.set_xlabel("distance from the jet axis [mm]" if spec.space_dimension == 3 else "x [mm]")
    ax.set_ylabel("z [mm]")
    ax.set_title(f"Shot centre-of-mass paths ({history['bodies']} shot, {spec.jet_velocity:g} m/s, "
                 f"d = {spec.shot.diameter * MM:g} mm)")
    ax.legend(loc="upper right", fontsize=8)
    png = images_dir / "shot_trajectories.png"
    fig.savefig(png, dpi=110)
    plt.close(fig)
    return [png]
