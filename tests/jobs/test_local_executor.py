"""The local executor's child environment: Numba threads per job and a per-version cache under the data dir."""
from __future__ import annotations

from pathlib import Path

from jobs.config import WorkerSettings
from jobs.local import PARENT_PID_ENV, LocalExecutor


def test_child_env_sets_threads_and_cache(tmp_path: Path, monkeypatch):
    monkeypatch.delenv("NUMBA_CACHE_DIR", raising=False)
    settings = WorkerSettings(data_dir=tmp_path, workers=2, threads_per_job=3)
    env = LocalExecutor(settings.numba_cache_dir).child_env(settings.job_threads)
    assert env["NUMBA_NUM_THREADS"] == "3" and env[PARENT_PID_ENV].isdigit()
    cache = Path(env["NUMBA_CACHE_DIR"])
    assert cache.parent == tmp_path / "numba-cache" and "numba-" in cache.name


def test_an_explicit_cache_dir_wins(tmp_path: Path, monkeypatch):
    monkeypatch.setenv("NUMBA_CACHE_DIR", "/somewhere")
    assert LocalExecutor(tmp_path).child_env(1)["NUMBA_CACHE_DIR"] == "/somewhere"


def test_default_threads_split_the_cpus(monkeypatch):
    monkeypatch.setattr("os.cpu_count", lambda: 8)
    assert WorkerSettings(workers=3).job_threads == 2 and WorkerSettings(workers=16).job_threads == 1
