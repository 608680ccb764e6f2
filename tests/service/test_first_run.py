"""A first run that explains itself: the API shows a running job's phase (compiling while Numba compiles,
time and step still 0), the service compiles the kernels at start-up (health `kernels`), and
`jetsph serve` warns when it listens beyond loopback without an API key and names JETSPH_API_KEY."""
from __future__ import annotations

import logging

import service.cli
from jobs.models import Lease
from jobs.queue import JobQueue
from service.config import Settings
from tests.conftest import JOB_TIMEOUT, poll
from tests.service.conftest import live_app


def test_a_compiling_attempt_shows_phase_compiling(tmp_path, tiny_spec):
    with live_app(Settings(data_dir=tmp_path, workers=0)) as client:
        path = client.post("/v1/jobs", json=tiny_spec()).headers["location"]
        assert client.get(path).json()["progress"]["phase"] is None  # queued
        queue = JobQueue(tmp_path / "jobs.db")
        job = queue.claim("w", 30)  # what a worker does; its child then reports the compile
        assert client.get(path).json()["progress"]["phase"] == "starting"
        queue.heartbeat(Lease(job.id, "w", job.attempts), 30, progress=(0.0, 0.0, 0, 42.0), phase="compiling")
        progress = client.get(path).json()["progress"]
        assert progress == {"fraction": 0.0, "time": 0.0, "step": 0, "wall_s": 42.0, "phase": "compiling"}
        assert client.get("/v1/jobs").json()["items"][0]["progress"]["phase"] == "compiling"


def test_the_service_warms_the_kernels_before_its_first_job(worker_api, tiny_spec):
    with worker_api(warmup=True) as client:
        assert client.get("/healthz").json()["kernels"] in ("compiling", "ready")
        path = client.post("/v1/jobs", json=tiny_spec()).headers["location"]
        poll(lambda: client.get("/healthz").json()["kernels"] == "ready", JOB_TIMEOUT, "the warm-up to finish")
        job = poll(lambda: (j := client.get(path).json())["state"] == "succeeded" and j, JOB_TIMEOUT, "the job")
        assert job["progress"]["phase"] is None  # finished
        metrics = client.get(f"{path}/metrics").json()
        assert metrics["run"]["compile_s"] < 1.0  # the warm-up compiled (or loaded) everything before it


def test_without_workers_health_has_no_kernel_state(api):
    assert api.get("/healthz").json()["kernels"] is None


def test_serving_beyond_loopback_without_a_key_warns(caplog):
    with caplog.at_level(logging.WARNING, logger="jetsph.service"):
        assert service.cli.warn_if_exposed(Settings(host="0.0.0.0"))
    assert "JETSPH_API_KEY" in caplog.text and "0.0.0.0" in caplog.text
    assert not service.cli.warn_if_exposed(Settings(host="0.0.0.0", api_key="k", allowed_hosts="jets.example"))
    assert not service.cli.warn_if_exposed(Settings(host="127.0.0.1"))
    caplog.clear()
    with caplog.at_level(logging.WARNING, logger="jetsph.service"):
        assert service.cli.warn_if_exposed(Settings(host="0.0.0.0", api_key="k"))  # with a key, no host names
    assert "JETSPH_ALLOWED_HOSTS" in caplog.text and "without an API key" not in caplog.text


def test_serve_help_names_the_api_key_and_the_caps():
    text = service.cli.parser().format_help()
    for name in ("JETSPH_API_KEY", "JETSPH_ALLOWED_HOSTS", "JETSPH_MAX_STEPS", "JETSPH_MAX_OUTPUTS"):
        assert name in text, name
