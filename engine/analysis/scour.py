"""Metrics of an overtopping-scour run (paper 004), host-side NumPy; 2D, so areas are per metre of breakwater.

- Soil surface: in each column of width dx on the harbour side (from the caisson's harbour face to the weir),
  the top of the soil that hangs together from the floor up: the column's soil particles sorted by height, cut
  at the first gap wider than GAP_SPACINGS dx (a grain in suspension above the bed is not the bed), plus dx/2.
- Scour depth: the largest drop of the surface below its initial height; scour width: the length of the
  contiguous run of columns around the deepest one whose surface dropped by more than the scour threshold
  (spec.scour_threshold, one spacing by default); eroded area: the sum of the drops (rises not counted),
  deposited area: the sum of the rises. Read from the snapshots (output_interval resolution).
- Hydraulic gradients (paper 004 Fig. 1b, sign as the paper: i_x positive towards the harbour, i_y positive
  upwards): from the heads h = p / (rho_w g) + z at the first four gauges (g1 g2 on top, g3 g4 under them),
  each the mean of the square's two pairs; max and min over the overtopping phase.
- Seepage discharge [m^2/s]: the Darcy flux n (v_w - v_s)_x of the pore water under the caisson, averaged over
  its width and summed over the mound height, in the last snapshot before the overtopping starts.
- timeseries.csv gains the columns i_x, i_y (every row) and scour_depth_m, scour_width_m, eroded_area_m2 (the
  latest snapshot's value at each row; NaN before the first); scour.csv holds the profile facts per snapshot.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from engine.io.files import write_csv
from engine.io.scour_plots import plot_scour
from engine.io.vtkhdf import read_step, step_times
from engine.particles.fields import DYNAMIC
from engine.scenarios.overtopping_scour import layout

RESULT = "result.h5"
GAP_SPACINGS = 2.0  # a vertical gap wider than this many spacings separates suspended soil from the bed


def surface_profile(x: np.ndarray, z: np.ndarray, edges: np.ndarray, dx: float) -> np.ndarray:
    """Top [m] of the connected soil in each column [edges[k], edges[k+1]) (0 for an empty column)."""
    column = np.digitize(x, edges) - 1
    top = np.zeros(len(edges) - 1)
    for k in range(len(top)):
        heights = np.sort(z[column == k])
        if not len(heights):
            continue
        gaps = np.flatnonzero(np.diff(np.concatenate([[-0.5 * dx], heights])) > GAP_SPACINGS * dx)
        bed = heights[: gaps[0]] if len(gaps) else heights
        top[k] = bed[-1] + 0.5 * dx if len(bed) else 0.0
    return top


def scour_facts(drop: np.ndarray, dx: float, threshold: float) -> dict:
    """Depth [m], width [m] and eroded / deposited areas [m^2] of one profile's drops."""
    deepest = int(np.argmax(drop))
    width = 0
    if drop[deepest] > threshold:
        scoured = drop > threshold
        lo = deepest
        while lo > 0 and scoured[lo - 1]:
            lo -= 1
        hi = deepest
        while hi < len(drop) - 1 and scoured[hi + 1]:
            hi += 1
        width = hi - lo + 1
    return {"depth_m": float(max(drop[deepest], 0.0)), "width_m": width * dx,
            "eroded_area_m2": float(np.clip(drop, 0.0, None).sum() * dx),
            "deposited_area_m2": float(np.clip(-drop, 0.0, None).sum() * dx)}


def _gradients(spec, table: np.ndarray, col: dict, gauges: dict) -> tuple[np.ndarray, np.ndarray]:
    """(i_x, i_y) per time-series row from the first four gauges' water pressure."""
    rho_g = 1000.0 * spec.gravity
    names = [g.name for g in spec.gauges[:4]]
    head = {n: table[:, col[f"{n}_water_pressure"]] / rho_g + gauges[n][1] for n in names}
    (x1, z1), (x2, _), (_, z3), _ = (gauges[n] for n in names)
    g1, g2, g3, g4 = (head[n] for n in names)
    i_x = 0.5 * ((g1 - g2) + (g3 - g4)) / (x2 - x1)
    i_y = 0.5 * ((g3 - g1) + (g4 - g2)) / (z1 - z3)
    return i_x, i_y


def _seepage_discharge(spec, out_dir: Path, times: np.ndarray, water_id: int, soil_id: int) -> float | None:
    before = np.flatnonzero(times <= spec.overtopping_start * (1 + 1e-9))
    if not len(before):
        return None
    _, pos, data = read_step(out_dir / RESULT, int(before[-1]))
    lay = layout(spec)
    under = (pos[:, 0] > lay["caisson_sea"]) & (pos[:, 0] < lay["caisson_harbour"]) & (pos[:, 2] < spec.mound_height)
    dynamic = data["kind"] == DYNAMIC
    water = under & dynamic & (data["material_id"] == water_id)
    soil = under & dynamic & (data["material_id"] == soil_id)
    if not water.any():
        return 0.0
    v_soil = float(data["velocity"][soil, 0].mean()) if soil.any() else 0.0
    n = spec.soil_material().porosity
    dx = spec.particle_spacing
    return float(n * (data["velocity"][water, 0] - v_soil).sum() * dx * dx / spec.caisson_width)


def overtopping_scour_metrics(spec, sim, rows: list[list[float]], columns: list[str], out_dir: Path) -> dict:
    """The `scenario` section of an overtopping-scour run's metrics.json (module docstring)."""
    dx = spec.particle_spacing
    names = sim.state.materials.names
    water_id, soil_id = names.index("water"), names.index("soil")
    lay = layout(spec)
    edges = np.arange(lay["caisson_harbour"], lay["weir"] + 0.5 * dx, dx)
    times = step_times(out_dir / RESULT)
    profiles, facts = [], []
    initial = None
    for k in range(len(times)):
        _, pos, data = read_step(out_dir / RESULT, k)
        soil = (data["material_id"] == soil_id) & (data["kind"] == DYNAMIC)
        profile = surface_profile(pos[soil, 0], pos[soil, 2], edges, dx)
        initial = profile if initial is None else initial
        profiles.append(profile)
        facts.append(scour_facts(initial - profile, dx, spec.resolved_scour_threshold))
    table = np.array(rows) if rows else np.empty((0, len(columns)))
    col = {name: j for j, name in enumerate(columns)}
    gauges = sim.state.resolved["gauges_m"]
    i_x, i_y = _gradients(spec, table, col, gauges) if len(table) else (np.empty(0), np.empty(0))
    latest = np.searchsorted(times, table[:, 0] * (1 + 1e-12), side="right") - 1 if len(table) else np.empty(0, int)
    extra = {"i_x": i_x, "i_y": i_y}
    for key, name in (("depth_m", "scour_depth_m"), ("width_m", "scour_width_m"), ("eroded_area_m2", "eroded_area_m2")):
        values = np.array([f[key] for f in facts])
        extra[name] = np.where(latest >= 0, values[np.clip(latest, 0, None)], np.nan)
    if len(table):
        write_csv(out_dir / "timeseries.csv", [*columns, *extra],
                  np.column_stack([table, *extra.values()]).tolist())
    write_csv(out_dir / "scour.csv", ["time", "depth_m", "width_m", "eroded_area_m2", "deposited_area_m2"],
              [[float(t), f["depth_m"], f["width_m"], f["eroded_area_m2"], f["deposited_area_m2"]]
               for t, f in zip(times, facts)])
    during = table[:, 0] >= spec.overtopping_start if len(table) else np.zeros(0, bool)

    def span(values: np.ndarray) -> tuple[float | None, float | None]:
        ok = values[during][np.isfinite(values[during])] if len(values) else values
        return (float(ok.max()), float(ok.min())) if len(ok) else (None, None)

    (ix_max, ix_min), (iy_max, iy_min) = span(i_x), span(i_y)
    last = facts[-1] if facts else scour_facts(np.zeros(1), dx, 1.0)
    images = plot_scour(out_dir / "images", spec, edges, times, profiles, facts, out_dir / RESULT,
                        water_id, soil_id)
    return {
        "scour": {"max_depth_m": max((f["depth_m"] for f in facts), default=0.0),
                  "max_width_m": max((f["width_m"] for f in facts), default=0.0),
                  "final_depth_m": last["depth_m"], "final_width_m": last["width_m"],
                  "eroded_area_m2": last["eroded_area_m2"], "deposited_area_m2": last["deposited_area_m2"],
                  "threshold_m": spec.resolved_scour_threshold, "unit": "areas per metre of breakwater"},
        "gradients": {"i_x_max": ix_max, "i_x_min": ix_min, "i_y_max": iy_max, "i_y_min": iy_min,
                      "paper_004_i_y_max": {"A": 0.24, "B1": 0.42, "C": 0.33, "D": 0.30}},
        "seepage": {"discharge_m2_s": _seepage_discharge(spec, out_dir, times, water_id, soil_id),
                    "at_time_s": spec.overtopping_start},
        "whirlpool_diameter_m": spec.nappe()["whirlpool_diameter_m"],
        "images": [p.name for p in images],
    }
