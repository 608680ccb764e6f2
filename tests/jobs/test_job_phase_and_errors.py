"""A job's phase (starting, compiling, stepping) from the child through the queue; a cancel during
start-up ends the child cleanly (SIGTERM, no SIGKILL); an engine error reaches the user as one clean
sentence while its traceback stays with the operator; an old job table gains the phase column."""
from __future__ import annotations

import logging
import sqlite3
from pathlib import Path

from jobs.child import TRACEBACK
from jobs.config import WorkerSettings
from jobs.executor import Task
from jobs.local import LocalExecutor
from jobs.models import Lease
from jobs.queue import JobQueue
from jobs.store import JobStore
from jobs.supervisor import Supervisor
from tests.conftest import poll


def _task(tmp_path: Path, spec: dict, job_id: str = "j1") -> Task:
    out = JobStore(tmp_path / "jobs").prepare(job_id, spec)
    return Task(job_id, 1, spec, out, resume=False, render=False, threads=1)


def test_claim_starts_in_phase_starting_and_heartbeats_record_the_phase(tmp_path, tiny_spec):
    queue = JobQueue(tmp_path / "jobs.db")
    job, _ = queue.submit(tiny_spec(), scenario="custom", title="", idempotency_key=None, max_attempts=1)
    assert job.phase is None
    claimed = queue.claim("w", 10)
    assert claimed.phase == "starting"
    queue.heartbeat(Lease(job.id, "w", claimed.attempts), 10, progress=(0.0, 0.0, 0, 3.0), phase="compiling")
    assert queue.get(job.id).phase == "compiling"
    queue.heartbeat(Lease(job.id, "w", claimed.attempts), 10)  # no phase given: kept
    assert queue.get(job.id).phase == "compiling"


def test_a_version_1_job_table_gains_the_phase_column(tmp_path, tiny_spec):
    path = tmp_path / "jobs.db"
    JobQueue(path)
    with sqlite3.connect(path) as db:  # back to the version 1 table, without the column
        db.execute("ALTER TABLE jobs DROP COLUMN phase")
        db.execute("PRAGMA user_version=1")
    queue = JobQueue(path)
    job, _ = queue.submit(tiny_spec(), scenario="custom", title="", idempotency_key=None, max_attempts=1)
    assert queue.claim("w", 10).phase == "starting" and queue.get(job.id).id == job.id
    with sqlite3.connect(path) as db:
        assert db.execute("PRAGMA user_version").fetchone()[0] == 2


def test_a_child_reports_starting_then_stepping(warm_engine, tmp_path, tiny_spec):
    execution = LocalExecutor(tmp_path / "cache").start(_task(tmp_path, tiny_spec()))
    first = poll(execution.progress, 60, "the first progress line")
    assert first.phase == "starting" and first.step == 0
    assert execution.wait(120).status == "done"
    assert execution.progress().phase == "stepping" and execution.progress().fraction == 1.0


def test_a_cancel_during_start_up_ends_the_child_with_sigterm_alone(warm_engine, tmp_path, tiny_spec):
    execution = LocalExecutor(tmp_path / "cache").start(_task(tmp_path, tiny_spec()))
    poll(lambda: (p := execution.progress()) and p.phase == "starting", 60, "the child to start")
    execution.stop()  # SIGTERM while it still imports the engine
    outcome = execution.wait(10)
    assert outcome is not None, "the child did not end within 10 s of SIGTERM"
    assert (outcome.status, outcome.reason) == ("interrupted", "stopped during start-up")
    assert execution.proc.returncode == 0  # it exited itself, not killed by a signal


def test_an_engine_error_is_one_clean_sentence_and_the_traceback_stays_with_the_operator(
        warm_engine, tmp_path, tiny_spec, caplog):
    spec = {**tiny_spec(), "gravity": "strong", "end_time": -1.0}  # the child's own validation refuses it
    task = _task(tmp_path, spec)
    outcome = LocalExecutor(tmp_path / "cache").start(task).wait(120)
    assert outcome.status == "error"
    assert outcome.reason == "end_time: Input should be greater than 0. gravity: Input should be a valid number."
    log = (task.out_dir / "log.txt").read_text()
    assert "Traceback" not in log and str(Path(__file__).resolve().parent.parent.parent) not in log
    assert TRACEBACK in log  # the log says where the operator finds it
    assert "Traceback" in (task.out_dir / TRACEBACK).read_text()

    settings = WorkerSettings(data_dir=tmp_path, workers=1, warmup=False)
    supervisor = Supervisor(JobQueue(settings.db_path), JobStore(settings.jobs_dir), LocalExecutor(tmp_path), settings)
    with caplog.at_level(logging.ERROR, logger="jetsph.worker"):
        supervisor._log_traceback(task.job_id)
    assert "Traceback" in caplog.text and task.job_id in caplog.text


def test_a_child_on_a_cold_cache_reports_compiling_and_a_cancel_then_ends_it_at_once(tmp_path, tiny_spec,
                                                                                        monkeypatch):
    monkeypatch.setenv("JETSPH_NUMBA_CACHE_ROOT", str(tmp_path / "cold-cache"))  # nothing compiled yet
    execution = LocalExecutor(tmp_path / "cache").start(_task(tmp_path, tiny_spec()))
    poll(lambda: (p := execution.progress()) and p.phase == "compiling", 120, "the child to report compiling")
    assert execution.progress().step == 0
    execution.stop()  # SIGTERM in the middle of a compilation of several minutes
    outcome = execution.wait(10)
    assert outcome is not None, "the child did not end within 10 s of SIGTERM while compiling"
    assert outcome.status == "interrupted" and execution.proc.returncode == 0
