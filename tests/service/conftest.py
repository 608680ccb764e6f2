"""Fixtures that run the app for real on loopback: uvicorn in a thread (optionally with its in-process
worker supervisor), or `python -m service.cli` as a subprocess for restart tests."""
from __future__ import annotations

import os
import socket
import subprocess
import sys
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path

import httpx
import pytest
import uvicorn

from service.app import create_app
from service.config import Settings
from tests.conftest import ROOT, poll

FAST = {"threads_per_job": 1, "lease_s": 3.0, "poll_s": 0.1, "cancel_grace_s": 2.0, "warmup": False}


# A new connection per request: uvicorn closes a connection idle for 5 s (timeout_keep_alive), and a request that
# a client sends on it as it closes gets no answer ("Server disconnected without sending a response", a POST of
# tests/web/test_form.py after a browser test's idle seconds, once in CI).
FRESH_CONNECTIONS = httpx.Limits(max_keepalive_connections=0)


@contextmanager
def live_app(settings: Settings, *, run_workers: bool = False) -> Iterator[httpx.Client]:
    """The app served by uvicorn in a thread on a free loopback port; yields a client bound to it."""
    sock = socket.socket()
    sock.bind(("127.0.0.1", 0))
    server = uvicorn.Server(uvicorn.Config(create_app(settings, run_workers=run_workers), log_level="warning"))
    thread = threading.Thread(target=server.run, kwargs={"sockets": [sock]}, daemon=True)
    thread.start()
    try:
        poll(lambda: server.started, 20, "uvicorn to start")
        with httpx.Client(base_url=f"http://127.0.0.1:{sock.getsockname()[1]}", timeout=30,
                          limits=FRESH_CONNECTIONS) as client:
            yield client
    finally:
        server.should_exit = True
        thread.join(timeout=30)
        sock.close()


@pytest.fixture(scope="module")
def api(tmp_path_factory: pytest.TempPathFactory) -> Iterator[httpx.Client]:
    """An API-only service (no workers) with small caps, shared by a module's tests."""
    settings = Settings(data_dir=tmp_path_factory.mktemp("api"), workers=0, max_particles=50_000,
                        max_end_time=2.0, max_body_bytes=64 * 1024, max_queue=1000)
    with live_app(settings) as client:
        yield client


@pytest.fixture
def worker_api(warm_engine, tmp_path: Path) -> Callable[..., object]:
    """worker_api(**settings) -> context manager of a client to a service running `workers` jobs in-process."""
    def make(**overrides):
        return live_app(Settings(data_dir=tmp_path, **{"workers": 1, **FAST, **overrides}), run_workers=True)
    return make


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture
def serve_process(warm_engine):
    """serve_process(data_dir, port) -> a started `python -m service.cli` (the `jetsph serve` entry point),
    healthy; every one started is killed (by pid) at the end."""
    started: list[subprocess.Popen] = []
    env = {**os.environ, **{f"JETSPH_{k.upper()}": str(v) for k, v in FAST.items()}, "JETSPH_RENDER": "false"}

    def start(data_dir: Path, port: int) -> subprocess.Popen:
        proc = subprocess.Popen([sys.executable, "-m", "service.cli", "--host", "127.0.0.1", "--port", str(port),
                                 "--data-dir", str(data_dir), "--workers", "1"], cwd=ROOT, env=env,
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        started.append(proc)

        def healthy() -> bool:
            assert proc.poll() is None, "the service exited"
            try:
                return httpx.get(f"http://127.0.0.1:{port}/healthz", timeout=2).status_code == 200
            except httpx.TransportError:
                return False
        poll(healthy, 30, "the service to answer /healthz", interval=0.1)
        return proc

    yield start
    for p in started:
        if p.poll() is None:
            p.kill()
            p.wait(timeout=10)
