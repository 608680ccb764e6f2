"""The Dask executor behind the supervisor, on a real two-worker LocalCluster: the same sweep gives the
same metrics per point as the embedded queue; a cancel stops the job's process within 5 s; a Dask worker
process killed mid-job -> the job finishes on the other worker, resuming from its checkpoint."""
from __future__ import annotations

import json
import os
import signal
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import psutil

from jobs.config import WorkerSettings
from jobs.dask_executor import PROGRESS_FILE, DaskExecution, DaskExecutor
from jobs.executor import Task
from jobs.local import LocalExecutor
from jobs.models import JobState
from jobs.queue import JobQueue
from jobs.store import JobStore
from jobs.supervisor import Supervisor
from jobs.sweeps import Parameter, create_sweep, sweep_status
from tests.conftest import JOB_TIMEOUT, poll

FAST = {"threads_per_job": 1, "lease_s": 5.0, "poll_s": 0.1, "cancel_grace_s": 2.0, "render": False}


@contextmanager
def supervisor(data_dir: Path, executor) -> Iterator[tuple[JobQueue, JobStore]]:
    settings = WorkerSettings(data_dir=data_dir, workers=2, **FAST)
    queue, store = JobQueue(settings.db_path), JobStore(settings.jobs_dir)
    sup = Supervisor(queue, store, executor, settings)
    sup.start()
    try:
        yield queue, store
    finally:
        sup.stop()


@contextmanager
def dask_supervisor(cluster, data_dir: Path) -> Iterator[tuple[JobQueue, JobStore]]:
    executor = DaskExecutor(cluster.scheduler_address, data_dir / "numba-cache")
    try:
        with supervisor(data_dir, executor) as qs:
            yield qs
    finally:
        executor.close()


def _finished(queue: JobQueue, ids: list[str]) -> bool:
    return all(queue.get(i).terminal for i in ids)


def test_same_sweep_same_metrics_on_dask_and_embedded(cluster, tiny_spec, tmp_path: Path):
    params = [Parameter("end_time", [0.02, 0.03])]
    tables = {}
    with supervisor(tmp_path / "embedded", LocalExecutor(tmp_path / "numba-cache")) as (q1, s1), \
            dask_supervisor(cluster, tmp_path / "dask") as (q2, s2):
        sweeps = {"embedded": (q1, s1, create_sweep(q1, tiny_spec(), params, metrics=["run.steps"])),
                  "dask": (q2, s2, create_sweep(q2, tiny_spec(), params, metrics=["run.steps"]))}
        for name, (q, s, sweep) in sweeps.items():
            ids = [p["job_id"] for p in sweep.points]
            poll(lambda q=q, ids=ids: _finished(q, ids), JOB_TIMEOUT, f"the {name} sweep")
            status = sweep_status(q, sweep, s.folder)
            assert status["counts"]["succeeded"] == 2, [(q.get(i).state, q.get(i).attempts, q.get(i).error,
                                                         s.folder(i)) for i in ids]
            tables[name] = [json.loads((s.folder(p["job_id"]) / "metrics.json").read_text())
                            for p in sweep.points]
    for emb, dsk in zip(tables["embedded"], tables["dask"]):
        for key in ("particles", "steps", "simulated_time_s", "last_dt_s", "pair_interactions"):
            assert emb["run"][key] == dsk["run"][key], key
        assert emb["scenario"] == dsk["scenario"]  # same floats, bit for bit (one thread each)
    assert tables["dask"][0]["run"]["steps"] < tables["dask"][1]["run"]["steps"]


def _where(store: JobStore, job_id: str) -> dict:
    try:
        return json.loads((store.folder(job_id) / PROGRESS_FILE).read_text())
    except (OSError, ValueError):
        return {}


def test_cancel_a_running_dask_job_stops_its_process_within_5_s(cluster, tiny_spec, tmp_path: Path):
    with dask_supervisor(cluster, tmp_path) as (queue, store):
        job, _ = queue.submit(tiny_spec("end_time=5.0"), scenario="custom")
        where = poll(lambda: (w := _where(store, job.id)) and (w.get("progress") or {}).get("fraction", 0) > 0
                     and w, JOB_TIMEOUT, "the Dask job to make progress")
        child = psutil.Process(where["child_pid"])
        assert child.is_running() and child.ppid() == where["worker_pid"]  # a child of the Dask worker
        asked = time.monotonic()
        queue.request_cancel(job.id)
        poll(lambda: queue.get(job.id).state is JobState.CANCELLED, 5, "the Dask job to be cancelled")
        poll(lambda: not child.is_running() or child.status() == psutil.STATUS_ZOMBIE, 5 - (time.monotonic() - asked),
             "the job's process to end")
        assert time.monotonic() - asked < 5
        assert (store.folder(job.id) / "result.h5").is_file()  # what it wrote is kept


def test_a_killed_dask_worker_loses_no_job(cluster, tiny_spec, tmp_path: Path):
    with dask_supervisor(cluster, tmp_path) as (queue, store):
        job, _ = queue.submit(tiny_spec("end_time=0.6", "output_interval=0.05"), scenario="custom")
        folder = store.folder(job.id)
        first = poll(lambda: (w := _where(store, job.id)) and (folder / "checkpoint.npz").is_file()
                     and (w.get("progress") or {}).get("fraction", 0) > 0.1 and w, JOB_TIMEOUT,
                     "a checkpoint of the Dask job")
        child = psutil.Process(first["child_pid"])
        os.kill(first["worker_pid"], signal.SIGKILL)  # the Dask worker process, not its nanny
        poll(lambda: not child.is_running() or child.status() == psutil.STATUS_ZOMBIE, 10,
             "the job's process to die with its worker")
        poll(lambda: queue.get(job.id).terminal, JOB_TIMEOUT, "the job to finish after the worker loss")
        done = queue.get(job.id)
        assert done.state is JobState.SUCCEEDED, done.error
        last = _where(store, job.id)
        assert last["worker"] != first["worker"] and last["worker_pid"] != first["worker_pid"]
        log = (folder / "log.txt").read_text()
        assert log.count("dask task") == 2 and "resuming from checkpoint" in log
        metrics = json.loads((folder / "metrics.json").read_text())
        assert abs(metrics["run"]["simulated_time_s"] - 0.6) < 1e-9


def _finished_task_with_a_large_result(i: int) -> dict:
    """A task whose result takes longer to fetch than a poll's timeout (10 MB)."""
    return {"outcome": {"status": "done", "reason": ""}, "padding": "x" * 10_000_000, "i": i}


def test_wait_fetches_a_finished_result_whatever_the_poll_timeout(cluster, tmp_path: Path):
    """A finished task is an outcome, never `died`: a poll timeout shorter than the result's fetch once made
    distributed's sync() raise UnboundLocalError for a succeeded task (a sweep job failed in CI under load)."""
    from distributed import Client

    with Client(cluster.scheduler_address, set_as_default=False) as client:
        for i in range(5):
            future = client.submit(_finished_task_with_a_large_result, i, pure=False)
            task = Task(f"job{i}", 1, {}, tmp_path, resume=False, render=False, threads=1)
            execution = DaskExecution(client, future, task, tmp_path)
            deadline, outcome = time.monotonic() + 60.0, None
            while outcome is None and time.monotonic() < deadline:
                outcome = execution.wait(0.0)
            assert outcome is not None and outcome.status == "done", outcome
            assert execution.info["i"] == i
