"""Cancellation: a running job is cancelled within 5 s, keeps what it wrote, and frees its worker;
a queued one is cancelled at once."""
from __future__ import annotations

import time
from pathlib import Path

import psutil

from jobs.queue import JobQueue
from tests.conftest import JOB_TIMEOUT, poll


def _state(client, path: str, *states: str):
    job = client.get(path).json()
    return job["state"] in states and job


def test_cancel_a_running_job(worker_api, tiny_spec, tmp_path: Path):
    with worker_api() as client:
        path = client.post("/v1/jobs", json=tiny_spec("end_time=2.0")).headers["location"]
        poll(lambda: (j := _state(client, path, "running")) and j["progress"]["fraction"] > 0, JOB_TIMEOUT,
             "the job to make progress")
        child = psutil.Process(int(JobQueue(tmp_path / "jobs.db").get(path.rsplit("/", 1)[1]).child.split()[1]))

        asked = time.monotonic()
        answer = client.post(f"{path}/cancel")
        assert answer.status_code == 202 and answer.json()["state"] == "cancelling"
        poll(lambda: _state(client, path, "cancelled"), 5, "the job to be cancelled")
        assert time.monotonic() - asked < 5
        assert not child.is_running() or child.status() == psutil.STATUS_ZOMBIE

        assert client.get(f"{path}/files/spec.json").status_code == 200  # what it wrote is kept
        assert client.get(f"{path}/files/result.h5").status_code == 200
        assert client.post(f"{path}/cancel").status_code == 409

        after = client.post("/v1/jobs", json=tiny_spec()).headers["location"]  # the worker is free again
        poll(lambda: _state(client, after, "succeeded"), JOB_TIMEOUT, "the next job to succeed")


def test_cancel_a_queued_job_at_once(api, tiny_spec):
    path = api.post("/v1/jobs", json=tiny_spec()).headers["location"]
    answer = api.post(f"{path}/cancel")
    assert answer.status_code == 200 and answer.json()["state"] == "cancelled"
    assert api.post(f"{path}/cancel").status_code == 409
    assert api.delete(path).status_code == 204
