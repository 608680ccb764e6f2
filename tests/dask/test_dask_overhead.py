"""Per-job overhead of the Dask executor against the embedded one for a tiny spec (printed; bounded loosely)."""
from __future__ import annotations

import json
import time
from pathlib import Path

from jobs.dask_executor import DaskExecutor
from jobs.executor import Task
from jobs.local import LocalExecutor
from jobs.store import JobStore


def _one(executor, store: JobStore, job_id: str, spec: dict) -> tuple[float, float]:
    out = store.prepare(job_id, spec)
    t0 = time.perf_counter()
    execution = executor.start(Task(job_id, 1, spec, out, resume=False, render=False, threads=1))
    while (outcome := execution.wait(0.05)) is None:
        pass
    total = time.perf_counter() - t0
    assert outcome.status == "done", outcome
    run = json.loads((out / "metrics.json").read_text())["run"]["wall_time_s"]
    return total, total - run


def test_overhead_per_job_dask_vs_embedded(cluster, tiny_spec, tmp_path: Path):
    spec = tiny_spec("end_time=0.01")
    store = JobStore(tmp_path / "jobs")
    local, dask = LocalExecutor(tmp_path / "nc"), DaskExecutor(cluster.scheduler_address, tmp_path / "nc")
    try:
        _one(local, store, "warm-local", spec), _one(dask, store, "warm-dask-a", spec), _one(dask, store, "warm-dask-b", spec)
        rows = {"embedded": [_one(local, store, f"l{k}", spec) for k in range(3)],
                "dask": [_one(dask, store, f"d{k}", spec) for k in range(3)]}
    finally:
        dask.close()
    summary = {k: {"total_s": min(t for t, _ in v), "overhead_s": min(o for _, o in v)} for k, v in rows.items()}
    print(f"\nper-job overhead (tiny spec, best of 3): {json.dumps(summary)}")
    (tmp_path / "overhead.json").write_text(json.dumps(summary))
    assert summary["dask"]["overhead_s"] < summary["embedded"]["overhead_s"] + 2.0
