"""A jet-velocity sweep (the shipped coarse one, via `jetsph sweep` on the embedded queue) shows the crater
growing with velocity: nothing at 100 m/s, below the threshold, and more rock removed at each higher speed."""
from __future__ import annotations

import csv
import json
from pathlib import Path

from engine.cli import main as jetsph
from tests.conftest import ROOT

SWEEP = ROOT / "engine" / "spec" / "examples" / "sweeps" / "waterjet_velocity_coarse_2d.toml"


def test_crater_grows_with_jet_velocity(warm_engine, tmp_path: Path):
    out = tmp_path / "velocity"
    assert jetsph(["sweep", str(SWEEP), "--out", str(out), "--workers", "2"]) == 0
    rows = list(csv.DictReader((out / "sweep.csv").read_text().splitlines()))
    print("\n" + (out / "sweep.csv").read_text())
    speeds = [float(r["jet_velocity"]) for r in rows]
    depth = [float(r["scenario.crater_depth_m"]) for r in rows]
    volume = [float(r["scenario.crater_volume"]) for r in rows]
    removed = [int(r["scenario.removed_particles"]) for r in rows]
    assert speeds == [100.0, 170.0, 240.0]
    assert depth == sorted(depth) and depth[-1] > depth[0]  # deeper at the highest speed, never shallower
    assert depth[-1] >= 2 * 2.0e-4 * (1.0 - 1e-9)  # at least two particle spacings at 240 m/s (round-off)
    assert volume[0] < volume[1] < volume[2] and removed[0] < removed[1] < removed[2]
    data = json.loads((out / "sweep.json").read_text())
    assert all((out / p["name"] / "crater_profile.csv").is_file() for p in data["points"])
