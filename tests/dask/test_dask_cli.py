"""`jetsph sweep --dask` against the LocalCluster, and `jetsph serve --dask` wiring (settings -> executor)."""
from __future__ import annotations

import csv
import json
from pathlib import Path

from engine.cli import main as jetsph
from jobs.config import WorkerSettings
from jobs.dask_executor import DaskExecutor, executor_from_settings
from jobs.local import LocalExecutor
from service.cli import parser as serve_parser
from tests.conftest import ROOT


def test_jetsph_sweep_on_dask(cluster, tmp_path: Path):
    out = tmp_path / "sweep"
    assert jetsph(["sweep", str(ROOT / "engine/spec/examples/tiny_tank_2d.toml"), "--vary", "end_time=0.02,0.03",
                   "--metric", "run.steps", "--dask", cluster.scheduler_address, "--out", str(out)]) == 0
    data = json.loads((out / "sweep.json").read_text())
    assert data["executor"].startswith("dask") and data["counts"]["succeeded"] == 2
    rows = list(csv.DictReader((out / "sweep.csv").read_text().splitlines()))
    assert int(rows[0]["run.steps"]) < int(rows[1]["run.steps"])
    logs = [(out / p["name"] / "log.txt").read_text() for p in data["points"]]
    assert all("dask task" in log for log in logs)


def test_settings_pick_the_executor(cluster, tmp_path: Path, monkeypatch):
    assert serve_parser().parse_args(["--dask", "tcp://127.0.0.1:1"]).dask_scheduler == "tcp://127.0.0.1:1"
    assert isinstance(executor_from_settings(WorkerSettings(data_dir=tmp_path)), LocalExecutor)
    monkeypatch.setenv("JETSPH_DASK_SCHEDULER", cluster.scheduler_address)
    executor = executor_from_settings(WorkerSettings(data_dir=tmp_path))
    try:
        assert isinstance(executor, DaskExecutor) and len(executor.client.nthreads()) == 2
    finally:
        executor.close()
    monkeypatch.setenv("JETSPH_SHARED_JOBS_DIR", str(tmp_path / "shared"))
    assert WorkerSettings(data_dir=tmp_path).jobs_dir == tmp_path / "shared"
