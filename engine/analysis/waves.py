"""Stress-wave analytics of a pulsed-jet run (paper 001), from the probe time series (host-side NumPy).

Definitions (distance d: from the impact point (0, 0, 0) along a probe line; signal: the effective stress,
i.e. the von Mises stress sqrt(3/2 s:s) of the rock, Shepard-interpolated over rock particles at a probe;
LS-DYNA, which paper 001 uses, calls it "effective stress"):
- arrival, peak-fraction rule: the first time a point's signal reaches `arrival_fraction` of that point's own
  peak (linear interpolation between samples). It follows the front at a fixed share of its amplitude, so
  it does not depend on how strong the wave is;
- arrival, first-motion rule: the first time the signal exceeds the absolute level `first_motion_level`.
  A stronger wave crosses a fixed level earlier in its rise, so this rule's "speed" grows with the load:
  a threshold artefact, not a property of the rock;
- arrival, peak-time rule: the time of the point's peak (parabolic interpolation). Meant to follow the
  Rayleigh wave, the largest surface motion, on the surface line; a steady load can hold a point at its
  peak, and then the line shows no front;
- arrival, waveform rule: the time of the reference point's largest vertical particle acceleration plus
  the delay that best aligns the point's vertical acceleration with the reference's (the maximum of their
  cross-correlation, resolved to a twentieth of a sample); the reference is the line's first point at
  `fit_from` or beyond. It compares whole waveforms, so it neither reads a level (the threshold rules) nor
  one sample that a slowly varying load can hold (the peak-time rule), and the rate drops the quasi-static
  part of the load. It is exact for a shape that travels unchanged. The rock's artificial viscosity spreads
  the compressive front ahead of the wave as it travels, which moves the threshold crossings forward; a
  delay between whole waveforms moves about a fifth as much (tests/unit/test_waves.py: +5.6 % against +27 %);
- propagation speed: 1 / slope of the least-squares line of arrival time against distance, with its R^2,
  over the points at least `fit_from` from the impact point; null where R^2 < MIN_SPEED_R2 (no front
  crosses the line: e.g. the wave has not arrived, or a steady load holds the points at their peak);
- attenuation of the peak signal with distance: power law peak = A d^-n (fit of log peak on log d) and
  exponential peak = A exp(-alpha d) (fit of log peak on d), each with its R^2;
- influence area and volume: the rock (in its initial lattice cells) whose largest von Mises stress over the
  run (field peak_von_mises_stress) exceeded `influence_level`: top-layer cells x dx^(dim-1) and all cells x
  dx^dim, mirrored to the full jet (3D x 4: m^2 and m^3; 2D x 2: a width in m and an area in m^2, per metre
  of thickness);
- mean effective stress of a test point: the mean of its signal over the loading window, from its arrival
  (peak-fraction rule) for the slug's loading time length / velocity;
- water hammer: the peak water pressure at the impact point (water particles only) against the first-contact
  pressure of the two impedances (engine.scenarios.pulsed_jet.water_hammer); the load duration is the time
  that pressure stays above half its peak (full width at half maximum).
"""
from __future__ import annotations

import os
from pathlib import Path

import h5py
import numpy as np

from engine.io.files import write_csv
from engine.io.wave_plots import plot_waves
from engine.particles.fields import DYNAMIC
from engine.sph.axisymmetric import ring_volumes

SIGNAL = "rock_von_mises"
WAVEFORM = "velocity_z"  # the waveform rule correlates the rate of this quantity (vertical acceleration)
UPSAMPLE = 20  # the waveform rule's delay resolution: a twentieth of the sample interval
MIN_SPEED_R2 = 0.5  # a line explaining less than half the arrival times' variance is no travelling front
LINE_QUANTITIES = ("rock_von_mises", "rock_max_principal", "rock_pressure", "rock_sigma_zz", "velocity_x",
                   "velocity_z")


# --------------------------------------------------------------------------------------------- rules
def _first_crossing(t: np.ndarray, signal: np.ndarray, level: float) -> float:
    above = np.flatnonzero(signal >= level)
    if len(above) == 0 or not np.isfinite(level):
        return float("nan")
    k = above[0]
    if k == 0:
        return float(t[0])
    s0, s1 = signal[k - 1], signal[k]
    return float(t[k - 1] + (level - s0) / (s1 - s0) * (t[k] - t[k - 1]))


def arrival_peak_fraction(t: np.ndarray, signals: np.ndarray, fraction: float) -> np.ndarray:
    """Per column of signals (n_t, n_points): first time the signal reaches fraction x its own peak [s]."""
    return np.array([_first_crossing(t, s, fraction * np.nanmax(s)) if np.nanmax(s) > 0 else np.nan
                     for s in np.nan_to_num(signals, nan=0.0).T])


def arrival_first_motion(t: np.ndarray, signals: np.ndarray, level: float) -> np.ndarray:
    """Per column: first time the signal exceeds the absolute `level` [s] (NaN where it never does)."""
    return np.array([_first_crossing(t, s, level) for s in np.nan_to_num(signals, nan=0.0).T])


def peak_times(t: np.ndarray, signals: np.ndarray) -> np.ndarray:
    """Per column: time of the peak [s], refined by a parabola through the peak sample and its neighbours."""
    out = []
    for s in np.nan_to_num(signals, nan=0.0).T:
        k = int(np.argmax(s))
        if 0 < k < len(s) - 1 and s[k - 1] - 2 * s[k] + s[k + 1] != 0.0:
            shift = 0.5 * (s[k - 1] - s[k + 1]) / (s[k - 1] - 2 * s[k] + s[k + 1])
            out.append(float(t[k] + shift * (t[k + 1] - t[k - 1]) / 2.0))
        else:
            out.append(float(t[k]))
    return np.array(out)


def waveform_arrivals(t: np.ndarray, series: np.ndarray, reference: int) -> np.ndarray:
    """Per column of series (n_t, n_points): the time [s] of column `reference`'s largest |rate| plus the
    delay maximising the cross-correlation of the column's time derivative with the reference's, on a grid
    UPSAMPLE times finer than the samples (NaN for a column that never moves)."""
    fine = np.linspace(t[0], t[-1], (len(t) - 1) * UPSAMPLE + 1)
    rates = np.gradient(np.nan_to_num(series, nan=0.0), t, axis=0)
    ref = np.interp(fine, t, rates[:, reference])
    anchor = peak_times(t, np.abs(rates[:, [reference]]))[0]
    step = fine[1] - fine[0]
    out = []
    for column in rates.T:
        correlation = np.correlate(np.interp(fine, t, column), ref, "full")
        out.append(anchor + (int(np.argmax(correlation)) - (len(fine) - 1)) * step if np.any(column) else np.nan)
    return np.array(out)


# ---------------------------------------------------------------------------------------------- fits
def linear_fit(x: np.ndarray, y: np.ndarray) -> dict:
    """Least-squares y = slope x + intercept over the finite pairs, with R^2 (NaN with under 3 pairs)."""
    ok = np.isfinite(x) & np.isfinite(y)
    if ok.sum() < 3:
        return {"slope": float("nan"), "intercept": float("nan"), "r2": float("nan"), "points": int(ok.sum())}
    slope, intercept = np.polyfit(x[ok], y[ok], 1)
    residual = y[ok] - (slope * x[ok] + intercept)
    spread = np.sum((y[ok] - y[ok].mean()) ** 2)
    r2 = 1.0 - np.sum(residual ** 2) / spread if spread > 0 else 1.0
    return {"slope": float(slope), "intercept": float(intercept), "r2": float(r2), "points": int(ok.sum())}


def speed_fit(distance: np.ndarray, arrival: np.ndarray) -> dict:
    """Propagation speed [m/s] = 1 / slope of arrival [s] against distance [m], with R^2 (NaN: no front)."""
    fit = linear_fit(distance, arrival)
    front = np.isfinite(fit["slope"]) and fit["slope"] > 0 and fit["r2"] >= MIN_SPEED_R2
    speed = 1.0 / fit["slope"] if front else float("nan")
    return {"speed_m_s": speed, "r2": fit["r2"], "intercept_s": fit["intercept"], "points": fit["points"]}


def attenuation_fits(distance: np.ndarray, peak: np.ndarray) -> dict:
    """Power-law exponent n [-] and exponential rate alpha [1/m] of peak [Pa] against distance [m]."""
    ok = (peak > 0) & (distance > 0)
    power = linear_fit(np.log(distance[ok]), np.log(peak[ok]))
    exponential = linear_fit(distance[ok], np.log(peak[ok]))
    return {"power_exponent": -power["slope"], "power_r2": power["r2"],
            "exponential_rate_per_m": -exponential["slope"], "exponential_r2": exponential["r2"]}


# ------------------------------------------------------------------------------------------ read-outs
def _table(rows: list[list[float]], columns: list[str]) -> tuple[np.ndarray, dict[str, int]]:
    table = np.array(rows, dtype=float) if rows else np.empty((0, len(columns)))
    return table, {name: k for k, name in enumerate(columns)}


def line_signals(table: np.ndarray, col: dict[str, int], line: str, n_points: int, quantity: str) -> np.ndarray:
    """(n_t, n_points) series of one quantity along a probe line."""
    return table[:, [col[f"{line}_{k:03d}_{quantity}"] for k in range(n_points)]]


def analyse_line(t: np.ndarray, distance: np.ndarray, signals: np.ndarray, vertical_velocity: np.ndarray,
                 spec) -> dict:
    """Arrivals by the four rules, speeds, peaks and attenuation of one line (module docstring)."""
    w = spec.waves
    fit = distance >= spec.resolved_fit_from
    reference = int(np.argmax(fit)) if fit.any() else 0
    rules = {"peak_fraction": arrival_peak_fraction(t, signals, w.arrival_fraction),
             "first_motion": arrival_first_motion(t, signals, w.first_motion_level),
             "peak_time": peak_times(t, signals),
             "waveform": waveform_arrivals(t, vertical_velocity, reference)}
    peak = np.nanmax(np.nan_to_num(signals, nan=0.0), axis=0)
    out: dict = {"distance_m": distance.tolist(), "peak_effective_stress_pa": peak.tolist()}
    for name, arrival in rules.items():
        speed = speed_fit(distance[fit], arrival[fit])
        out[f"arrival_{name}_s"] = [None if not np.isfinite(a) else float(a) for a in arrival]
        out[f"speed_{name}_m_s"] = speed["speed_m_s"]
        out[f"speed_{name}_r2"] = speed["r2"]
        out[f"front_{name}_intercept_s"] = speed["intercept_s"]
    out["attenuation"] = attenuation_fits(distance[fit], peak[fit])
    return out


def full_width_half_maximum(t: np.ndarray, signal: np.ndarray) -> float:
    """Duration [s] of the contiguous stretch around the peak where the signal is above half its peak."""
    s = np.nan_to_num(signal, nan=0.0)
    k = int(np.argmax(s))
    half = 0.5 * s[k]
    lo, hi = k, k
    while lo > 0 and s[lo - 1] >= half:
        lo -= 1
    while hi < len(s) - 1 and s[hi + 1] >= half:
        hi += 1
    return float(t[hi] - t[lo] + (t[1] - t[0] if len(t) > 1 else 0.0))


def influence(sim, spec) -> dict:
    """Influence area and volume of the peak effective stress above influence_level (module docstring)."""
    dx, dim, level = spec.particle_spacing, spec.space_dimension, spec.waves.influence_level
    rock = (sim.field("material_id") == sim.state.materials.id_of("rock")) & (sim.field("kind") == DYNAMIC)
    hit = sim.field("peak_von_mises_stress")[rock] >= level
    top = sim.field("initial_position")[rock][:, 2] > -dx
    if spec.axisymmetric:  # rings: the top layer's annuli 2 pi r dx, the cells' rings 2 pi r dx^2
        pos0 = sim.field("initial_position")[rock]
        return {"influence_level_pa": level,
                "influence_area_m2": float(ring_volumes(pos0[hit & top], dx).sum() / dx),
                "influence_volume_m3": float(ring_volumes(pos0[hit], dx).sum()),
                "influence_units": "axisymmetric: m^2 and m^3 of the revolved body"}
    mirror = 4.0 if dim == 3 else 2.0
    return {"influence_level_pa": level, "influence_area_m2": float(mirror * (hit & top).sum() * dx ** (dim - 1)),
            "influence_volume_m3": float(mirror * hit.sum() * dx ** dim),
            "influence_units": "3D: m^2 and m^3; 2D: per metre of thickness, a width in m and an area in m^2"}


def point_facts(t: np.ndarray, table: np.ndarray, col: dict[str, int], spec, loading_s: float) -> dict:
    """Peak and loading-window mean of each test point's effective stress [Pa]."""
    out = {}
    for point in spec.waves.test_points:
        signal = np.nan_to_num(table[:, col[f"tp_{point.name}_{SIGNAL}"]], nan=0.0)
        start = arrival_peak_fraction(t, signal[:, None], spec.waves.arrival_fraction)[0]
        window = (t >= start) & (t <= start + loading_s) if np.isfinite(start) else np.zeros(len(t), bool)
        out[point.name] = {"radius_m": point.radius, "depth_m": point.depth,
                           "peak_effective_stress_pa": float(signal.max()) if len(signal) else 0.0,
                           "mean_effective_stress_pa": float(signal[window].mean()) if window.any() else 0.0,
                           "window_s": [float(start), float(start + loading_s)] if np.isfinite(start) else None}
    return out


def write_wave_tables(out_dir: Path, t: np.ndarray, table: np.ndarray, col: dict[str, int], lines: dict,
                      spec) -> None:
    """waves.h5 (group per line: distance, points, one (time x point) dataset per quantity; test points) and
    waves_<line>.csv (time x distance table of the effective stress)."""
    partial = out_dir / ".waves.h5.tmp"  # replaced into place when complete
    with h5py.File(partial, "w") as h5:
        h5["time"] = t
        h5["time"].attrs["unit"] = "s"
        for name, line in lines.items():
            group = h5.create_group(f"lines/{name}")
            group["distance"] = np.asarray(line["distance_m"])
            group["points"] = np.asarray(line["points_m"])
            for q in LINE_QUANTITIES:
                group[q] = line_signals(table, col, name, len(line["distance_m"]), q)
                group[q].attrs["unit"] = "m/s" if q.startswith("velocity") else "Pa"
        for point in spec.waves.test_points:
            group = h5.create_group(f"test_points/{point.name}")
            for q in LINE_QUANTITIES:
                group[q] = table[:, col[f"tp_{point.name}_{q}"]]
    os.replace(partial, out_dir / "waves.h5")
    for name, line in lines.items():
        signals = line_signals(table, col, name, len(line["distance_m"]), SIGNAL)
        header = ["time_s", *(f"d_{d:.6g}_m" for d in line["distance_m"])]
        write_csv(out_dir / f"waves_{name}.csv", header, np.column_stack([t, signals]).tolist())


def pulsed_jet_metrics(spec, sim, rows: list[list[float]], columns: list[str], out_dir: Path) -> dict:
    """The `scenario` section of a pulsed-jet run: `waves` (module docstring), the tables and the plots."""
    table, col = _table(rows, columns)
    resolved = sim.state.resolved
    lines = resolved["probe_lines"]
    if len(table) < 4:
        return {"waves": None, "reason": "fewer than 4 time-series rows"}
    t = table[:, col["time"]]
    waves: dict = {"signal": "von Mises stress of the rock (LS-DYNA 'effective stress')",
                   "rock_wave_speeds": resolved["rock_wave_speeds"]}
    signals = {name: line_signals(table, col, name, len(line["distance_m"]), SIGNAL) for name, line in lines.items()}
    for name, line in lines.items():
        vertical = line_signals(table, col, name, len(line["distance_m"]), WAVEFORM)
        waves[name] = analyse_line(t, np.asarray(line["distance_m"]), signals[name], vertical, spec)
    water = table[:, col["impact_water_pressure"]]
    hammer = resolved["water_hammer"]
    measured = float(np.nanmax(water)) if np.isfinite(water).any() else float("nan")
    waves["water_hammer"] = {**hammer, "measured_peak_pa": measured,
                             "measured_over_acoustic": measured / hammer["acoustic_pa"],
                             "measured_over_shock_corrected": measured / hammer["shock_corrected_pa"],
                             "load_duration_fwhm_s": full_width_half_maximum(t, water)}
    waves.update(influence(sim, spec))
    waves["test_points"] = point_facts(t, table, col, spec, resolved["loading_duration_s"])
    write_wave_tables(out_dir, t, table, col, lines, spec)
    water_id = sim.state.materials.id_of("water")
    test_signals = {p.name: table[:, col[f"tp_{p.name}_{SIGNAL}"]] for p in spec.waves.test_points}
    waves["images"] = [p.name for p in plot_waves(out_dir, t, signals, test_signals, lines, waves, spec, water_id)]
    return {"waves": waves}
