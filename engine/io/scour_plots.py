"""Pictures of an overtopping-scour run (matplotlib, off-screen): the harbour-side scour profile over time with
its depth and width, and cross-sections of the last snapshot coloured by pore pressure and by plastic strain."""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from engine.io.vtkhdf import read_step
from engine.particles.fields import DYNAMIC

CM = 1e2


def _profiles(path: Path, spec, edges, times, profiles, facts) -> Path:
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(7.0, 7.0), constrained_layout=True)
    centres = 0.5 * (edges[:-1] + edges[1:]) * CM
    colours = plt.cm.viridis(np.linspace(0.0, 1.0, len(profiles)))
    for t, profile, colour in zip(times, profiles, colours):
        top.step(centres, profile * CM, where="mid", color=colour, lw=1.0)
    top.axhline(spec.harbour_level * CM, color="#1f77b4", ls=":", lw=1, label="harbour level")
    top.set_xlabel("x from the breakwater axis [cm]")
    top.set_ylabel("soil surface [cm]")
    top.set_title(f"Case {spec.case}: harbour-side soil surface, t = 0 (dark) to {times[-1]:.2f} s (light)")
    top.legend(loc="upper right", fontsize=8)
    t = np.asarray(times)
    bottom.plot(t, [f["depth_m"] * CM for f in facts], "-o", ms=3, label="scour depth")
    bottom.plot(t, [f["width_m"] * CM for f in facts], "-s", ms=3, label="scour width")
    bottom.axvline(spec.overtopping_start, color="grey", ls="--", lw=1, label="overtopping starts")
    bottom.set_xlabel("time [s]")
    bottom.set_ylabel("[cm]")
    bottom.legend(fontsize=8)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _section(path: Path, result: Path, water_id: int, soil_id: int, spec) -> Path:
    time, pos, data = read_step(result, -1)
    dynamic = data["kind"] == DYNAMIC
    water, soil = dynamic & (data["material_id"] == water_id), dynamic & (data["material_id"] == soil_id)
    walls = ~dynamic
    fig, axes = plt.subplots(2, 1, figsize=(9.0, 6.4), constrained_layout=True)
    size = max(2.0, 60.0 * spec.particle_spacing / 0.005) / 4
    for ax, values, which, label, cmap in (
            (axes[0], data["pressure"] / 1e3, water, "pore and free water pressure [kPa]", "coolwarm"),
            (axes[1], data["plastic_strain"], soil, "soil equivalent plastic strain [-]", "magma")):
        ax.scatter(pos[walls, 0] * CM, pos[walls, 2] * CM, s=size, c="#999999", marker="s", lw=0)
        if which is water:
            ax.scatter(pos[soil, 0] * CM, pos[soil, 2] * CM, s=size, c="#d9c49a", lw=0)
        shown = ax.scatter(pos[which, 0] * CM, pos[which, 2] * CM, s=size, c=values[which], cmap=cmap, lw=0)
        fig.colorbar(shown, ax=ax, label=label)
        ax.set_aspect("equal")
        ax.set_ylabel("z [cm]")
    axes[1].set_xlabel("x [cm]")
    axes[0].set_title(f"Case {spec.case} at t = {time:.2f} s")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_scour(images_dir: Path, spec, edges, times, profiles, facts, result: Path, water_id: int,
               soil_id: int) -> list[Path]:
    """images/scour_profile.png and images/scour_section.png; [] without a snapshot."""
    if not profiles:
        return []
    images_dir.mkdir(parents=True, exist_ok=True)
    return [_profiles(images_dir / "scour_profile.png", spec, edges, times, profiles, facts),
            _section(images_dir / "scour_section.png", result, water_id, soil_id, spec)]
