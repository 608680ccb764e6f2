"""Pictures of a pulsed-jet run's stress waves (matplotlib, off-screen): the time–space diagram with the
fitted fronts, waveforms at chosen distances and test points, and a cross-section of the von Mises stress
mirrored about the jet axis into a full picture."""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from engine.io.vtkhdf import read_step, step_times
from engine.particles.fields import WALL

MPA, US, MM = 1e-6, 1e6, 1e3
FRONTS = (("peak_fraction", "w", "--", "front, peak-fraction rule"),
          ("first_motion", "#ffd000", ":", "front, first-motion rule"),
          ("peak_time", "#00e0ff", "-.", "peak, peak-time rule"),
          ("waveform", "#7dff6a", "-", "waveform rule (vertical acceleration)"))


def time_space(png: Path, t, signals: dict, lines: dict, waves: dict) -> Path:
    """Distance against time coloured by the effective stress, one panel per line, fitted fronts drawn."""
    fig, axes = plt.subplots(1, len(lines), figsize=(5.2 * len(lines), 4.4), constrained_layout=True)
    for ax, (name, line) in zip(np.atleast_1d(axes), lines.items()):
        d = np.asarray(line["distance_m"])
        s = np.nan_to_num(signals[name], nan=0.0)
        mesh = ax.pcolormesh(t * US, d * MM, s.T * MPA, shading="nearest", cmap="magma")
        fig.colorbar(mesh, ax=ax, label="von Mises (effective) stress [MPa]")
        facts = waves[name]
        for rule, colour, style, label in FRONTS:
            speed, t0 = facts[f"speed_{rule}_m_s"], facts[f"front_{rule}_intercept_s"]
            if np.isfinite(speed) and np.isfinite(t0):
                ax.plot((t0 + d / speed) * US, d * MM, color=colour, ls=style, lw=1.2,
                        label=f"{label}: {speed:.0f} m/s")
        ax.set_xlim(t[0] * US, t[-1] * US)
        ax.set_ylim(d[0] * MM, d[-1] * MM)
        ax.set_xlabel("time [µs]")
        ax.set_ylabel("distance from the impact point [mm]")
        ax.set_title(f"{name} line", fontsize=10)
        ax.legend(fontsize=7, loc="upper left")
    fig.suptitle("Stress waves in time and space", fontsize=11)
    fig.savefig(png, dpi=110)
    plt.close(fig)
    return png


def waveforms(png: Path, t, signals: dict, test_signals: dict, lines: dict, spec) -> Path:
    """The effective stress over time at four distances down the axis, and at each test point."""
    fig, (ax_line, ax_tp) = plt.subplots(1, 2, figsize=(11, 4.2), constrained_layout=True)
    d = np.asarray(lines["axis"]["distance_m"])
    s = signals["axis"]
    for k in np.linspace(0, len(d) - 1, 4).round().astype(int):
        ax_line.plot(t * US, s[:, k] * MPA, lw=1.1, label=f"d = {d[k] * MM:.2f} mm")
    ax_line.set_title("axis line", fontsize=10)
    for point in spec.waves.test_points:
        ax_tp.plot(t * US, test_signals[point.name] * MPA, lw=1.1,
                   label=f"{point.name} (r {point.radius * MM:.2f}, depth {point.depth * MM:.2f} mm)")
    ax_tp.set_title("test points", fontsize=10)
    for ax in (ax_line, ax_tp):
        ax.set_xlabel("time [µs]")
        ax.set_ylabel("von Mises (effective) stress [MPa]")
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
    fig.savefig(png, dpi=110)
    plt.close(fig)
    return png


def stress_section(png: Path, result_h5: Path, dx: float, dimension: int, wanted_time: float, water_id: int) -> Path:
    """von Mises stress on the cross-section y = 0 (3D: the first lattice slab) at the snapshot nearest to
    `wanted_time` [s], mirrored about the jet axis; walls grey, water blue."""
    times = step_times(result_h5)
    time, points, data = read_step(result_h5, int(np.argmin(np.abs(times - wanted_time))))
    keep = np.abs(points[:, 1]) <= dx if dimension == 3 else np.ones(len(points), bool)
    x, z = points[keep, 0] * MM, points[keep, 2] * MM
    kind, material = data["kind"][keep], data["material_id"][keep]
    vm = data["von_mises_stress"][keep] * MPA
    fig, ax = plt.subplots(figsize=(7.5, 5.6), constrained_layout=True)
    size = max(0.5, 6e3 * (dx * MM) ** 2)
    walls, water = kind == WALL, (material == water_id) & (kind != WALL)
    rock = ~walls & ~water
    for mask, colour in ((walls, "#c8c8c8"), (water, "#5aa0ff")):
        ax.scatter(np.concatenate([x[mask], -x[mask]]), np.concatenate([z[mask], z[mask]]), s=size, c=colour,
                   marker="s", linewidths=0)
    top = np.percentile(vm[rock], 99.5) if rock.any() else 1.0
    sc = ax.scatter(np.concatenate([x[rock], -x[rock]]), np.concatenate([z[rock], z[rock]]), s=size,
                    c=np.concatenate([vm[rock], vm[rock]]), cmap="magma", vmin=0.0, vmax=max(top, 1e-9),
                    marker="s", linewidths=0)
    fig.colorbar(sc, ax=ax, label="von Mises (effective) stress [MPa]")
    ax.set_aspect("equal")
    ax.set_xlabel("x [mm] (mirrored about the jet axis)")
    ax.set_ylabel("z [mm]")
    ax.set_title(f"Cross-section at t = {time * US:.2f} µs", fontsize=10)
    fig.savefig(png, dpi=110)
    plt.close(fig)
    return png


def plot_waves(out_dir: Path, t, signals: dict, test_signals: dict, lines: dict, waves: dict, spec,
               water_id: int) -> list[Path]:
    """Every pulsed-jet picture into out_dir/images; returns their paths. signals: (time x point) effective
    stress by line; test_signals: effective stress by test point [Pa]."""
    images = out_dir / "images"
    images.mkdir(exist_ok=True)
    resolved_speed = waves["rock_wave_speeds"]["p_wave_m_s"]
    contact = spec.slug.standoff / spec.slug.velocity
    wanted = contact + 0.5 * spec.resolved_rock_depth / resolved_speed
    return [time_space(images / "time_space.png", t, signals, lines, waves),
            waveforms(images / "waveforms.png", t, signals, test_signals, lines, spec),
            stress_section(images / "stress_section.png", out_dir / "result.h5", spec.particle_spacing,
                           spec.space_dimension, wanted, water_id)]
