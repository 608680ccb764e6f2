"""Sweeps on the embedded queue: expansion (product, zip, cap), validation of every point before any job
is queued, the metrics table (JSON and CSV), cancelling the rest, and `jetsph sweep` end to end."""
from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest

from engine.cli import main as jetsph
from jobs.models import JobState
from jobs.queue import JobQueue
from jobs.store import JobStore
from jobs.sweeps import (
    Parameter,
    SweepError,
    SweepTable,
    cancel_sweep,
    create_sweep,
    expand,
    metric_value,
    parse_vary,
    point_name,
    sweep_status,
    table_csv,
)
from tests.conftest import ROOT

EXAMPLES = ROOT / "engine" / "spec" / "examples"


def test_product_and_zip_expansion():
    a, b = Parameter("jet_velocity", [100, 200]), Parameter("standoff", [0.002, 0.004])
    assert expand([a, b], "product") == [
        {"jet_velocity": 100, "standoff": 0.002}, {"jet_velocity": 100, "standoff": 0.004},
        {"jet_velocity": 200, "standoff": 0.002}, {"jet_velocity": 200, "standoff": 0.004}]
    assert expand([a, b], "zip") == [{"jet_velocity": 100, "standoff": 0.002}, {"jet_velocity": 200, "standoff": 0.004}]
    with pytest.raises(SweepError, match="same number"):
        expand([a, Parameter("standoff", [1])], "zip")
    with pytest.raises(SweepError, match="too many"):
        expand([Parameter("a", list(range(20))), Parameter("b", list(range(20)))], "product", max_points=256)
    with pytest.raises(SweepError):
        expand([], "product")


def test_vary_strings_and_names():
    assert parse_vary(["jet.velocity=100,150,200", "flag=[true,false]", "rock=a,b"]) == [
        Parameter("jet.velocity", [100, 150, 200]), Parameter("flag", [True, False]), Parameter("rock", ["a", "b"])]
    with pytest.raises(SweepError):
        parse_vary(["novalue"])
    assert point_name(3, {"jet_velocity": 150, "rock_overrides.young_modulus": 1e9}) == \
        "p003_jet_velocity-150_young_modulus-1000000000.0"
    assert metric_value({"scenario": {"crater_depth_m": 0.001}}, "scenario.crater_depth_m") == 0.001
    assert metric_value({"scenario": {}}, "scenario.missing") is None


def test_a_bad_point_queues_nothing(tmp_path: Path, tiny_spec):
    queue = JobQueue(tmp_path / "jobs.db")
    with pytest.raises(SweepError) as err:
        create_sweep(queue, tiny_spec(), [Parameter("particle_spacing", [0.01, -1.0])])
    assert any(e["field"].startswith("points.1.") for e in err.value.errors)
    assert sum(queue.counts().values()) == 0 and SweepTable(queue.path).page() == []


def test_sweep_table_and_cancel_the_rest(tmp_path: Path, tiny_spec):
    queue, store = JobQueue(tmp_path / "jobs.db"), JobStore(tmp_path / "jobs")
    sweep = create_sweep(queue, tiny_spec(), [Parameter("end_time", [0.02, 0.03, 0.04])], metrics=["run.steps"])
    first = queue.claim("test-owner", 30)  # point 0 "runs" and finishes with a metrics.json
    store.prepare(first.id, first.spec)
    (store.folder(first.id) / "metrics.json").write_text(json.dumps({"run": {"steps": 88}}))
    from jobs.models import Lease
    assert queue.finish(Lease(first.id, "test-owner", 1), JobState.SUCCEEDED)
    cancel_sweep(queue, sweep)
    status = sweep_status(queue, SweepTable(queue.path).get(sweep.id), store.folder)
    assert [p["state"] for p in status["points"]] == ["succeeded", "cancelled", "cancelled"]
    assert status["state"] == "finished" and status["cancelled_at"] is not None
    assert status["table"]["columns"] == ["index", "end_time", "state", "run.steps"]
    assert status["table"]["rows"][0] == [0, 0.02, "succeeded", 88]
    rows = list(csv.reader(table_csv(status).splitlines()))
    assert rows[0] == ["index", "end_time", "state", "run.steps"] and rows[1] == ["0", "0.02", "succeeded", "88"]


def test_jetsph_sweep_cli_on_the_embedded_queue(warm_engine, tmp_path: Path, capsys):
    out = tmp_path / "sweep"
    code = jetsph(["sweep", str(EXAMPLES / "tiny_tank_2d.toml"), "--vary", "end_time=0.02,0.03",
                   "--set", "output_interval=0.01", "--metric", "run.steps", "--metric", "run.simulated_time_s",
                   "--out", str(out), "--workers", "2"])
    assert code == 0
    table = list(csv.DictReader((out / "sweep.csv").read_text().splitlines()))
    assert [r["end_time"] for r in table] == ["0.02", "0.03"] and all(r["state"] == "succeeded" for r in table)
    assert int(table[0]["run.steps"]) < int(table[1]["run.steps"])
    data = json.loads((out / "sweep.json").read_text())
    assert data["executor"] == "embedded" and data["counts"]["succeeded"] == 2
    for point in data["points"]:  # each point's run folder sits beside the table
        assert (out / point["name"] / "metrics.json").is_file() and (out / point["name"] / "result.h5").is_file()
    assert "run.steps" in capsys.readouterr().out


def test_jetsph_sweep_cli_rejects_a_bad_sweep(tmp_path: Path):
    assert jetsph(["sweep", str(EXAMPLES / "tiny_tank_2d.toml"), "--vary", "end_time", "--out", str(tmp_path)]) == 2
    assert jetsph(["sweep", str(EXAMPLES / "tiny_tank_2d.toml"), "--vary", "end_time=0.1,0.2", "--vary",
                   "particle_spacing=0.01,0.02", "--max-points", "3", "--out", str(tmp_path)]) == 2
    assert jetsph(["sweep", str(EXAMPLES / "tiny_tank_2d.toml"), "--vary", "particle_spacing=-1",
                   "--out", str(tmp_path)]) == 2


@pytest.mark.parametrize("name", sorted(p.stem for p in (EXAMPLES / "sweeps").glob("*.toml")))
def test_shipped_sweeps_expand_to_valid_points(name: str):
    from engine.spec import apply_overrides, parse_spec
    from jobs.sweep_cli import _base_and_section

    base, section = _base_and_section(EXAMPLES / "sweeps" / f"{name}.toml", [])
    points = expand(parse_vary(section["vary"]), section.get("mode", "product"))
    assert len(points) >= 3
    for values in points:
        spec = parse_spec(apply_overrides(base, [f"{k}={json.dumps(v)}" for k, v in values.items()]))
        assert spec.scenario == "waterjet"
    if name.startswith("waterjet_velocity"):
        speeds = [parse_spec(apply_overrides(base, [f"jet_velocity={p['jet_velocity']}"])).resolved_jet_velocity
                  for p in points]
        assert min(speeds) == 100 and max(speeds) == 240
