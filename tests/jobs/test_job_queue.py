"""The SQLite job queue: WAL, idempotent submission, caps, atomic claims, fenced leases, recovery."""
from __future__ import annotations

import multiprocessing
import sqlite3
import threading
from pathlib import Path

import pytest

from jobs.models import JobState, Lease
from jobs.queue import IdempotencyConflict, JobNotFound, JobQueue, QueueFull, StateConflict

SPEC = {"scenario": "custom", "end_time": 1.0}


def _submit(q: JobQueue, n: int = 1, **kw) -> list[str]:
    return [q.submit({**SPEC, "n": k}, scenario="custom", **kw)[0].id for k in range(n)]


def _lease(job) -> Lease:
    return Lease(job.id, job.lease_owner, job.attempts)


def test_wal_and_durable_across_reopen(tmp_path: Path):
    q = JobQueue(tmp_path / "jobs.db")
    [job_id] = _submit(q)
    assert q.journal_mode() == "wal"
    again = JobQueue(tmp_path / "jobs.db").get(job_id)
    assert again.state is JobState.QUEUED and again.spec["n"] == 0 and again.attempts == 0


def test_idempotency_key_returns_the_same_job(tmp_path: Path):
    q = JobQueue(tmp_path / "jobs.db")
    first, created = q.submit(SPEC, scenario="custom", idempotency_key="k")
    second, created_again = q.submit(dict(SPEC), scenario="custom", idempotency_key="k")
    assert created and not created_again and first.id == second.id
    with pytest.raises(IdempotencyConflict):
        q.submit({**SPEC, "end_time": 2.0}, scenario="custom", idempotency_key="k")


def test_queue_cap_counts_active_jobs(tmp_path: Path):
    q = JobQueue(tmp_path / "jobs.db")
    _submit(q, 2, max_active=2)
    with pytest.raises(QueueFull):
        _submit(q, 1, max_active=2)
    q.request_cancel(q.page()[0][0].id)
    _submit(q, 1, max_active=2)  # a cancelled job frees its place


def _claim_all(path: str, owner: str, out) -> None:
    q = JobQueue(Path(path))
    while (job := q.claim(owner, lease_s=60)) is not None:
        out.put(job.id)
    out.put(None)


def test_claims_are_atomic_across_processes(tmp_path: Path):
    q = JobQueue(tmp_path / "jobs.db")
    ids = _submit(q, 40)
    ctx = multiprocessing.get_context("spawn")
    out = ctx.Queue()
    procs = [ctx.Process(target=_claim_all, args=(str(q.path), f"w{k}", out)) for k in range(4)]
    for p in procs:
        p.start()
    claimed, done = [], 0
    while done < len(procs):
        item = out.get(timeout=60)
        done += item is None
        claimed += [item] if item is not None else []
    for p in procs:
        p.join(timeout=30)
    assert sorted(claimed) == sorted(ids)  # every job claimed exactly once
    assert {j.attempts for j in q.page(limit=100)[0]} == {1}


def test_lease_fences_a_lost_worker(tmp_path: Path):
    q = JobQueue(tmp_path / "jobs.db")
    _submit(q)
    job = q.claim("old", lease_s=60)
    old = _lease(job)
    assert q.heartbeat(old, 60, progress=(0.5, 0.1, 7, 1.0), child="pid 1") is JobState.RUNNING
    assert q.get(job.id).step == 7 and q.get(job.id).child == "pid 1"
    q.expire_owner("old")
    assert q.recover() == [job.id]
    assert q.get(job.id).state is JobState.QUEUED
    new = _lease(q.claim("new", lease_s=60))
    assert new.attempt == 2
    assert q.heartbeat(old, 60) is None and not q.finish(old, JobState.SUCCEEDED)  # the old owner is fenced off
    assert q.finish(new, JobState.SUCCEEDED)
    done = q.get(job.id)
    assert done.state is JobState.SUCCEEDED and done.progress == 1.0 and done.lease_owner is None


def test_recovery_fails_a_job_out_of_attempts_and_cancels_a_cancelling_one(tmp_path: Path):
    q = JobQueue(tmp_path / "jobs.db")
    a, b = _submit(q, 2, max_attempts=1)
    q.claim("w", 60), q.claim("w", 60)
    q.request_cancel(b)
    q.expire_owner("w")
    assert sorted(q.recover()) == sorted([a, b])
    assert q.get(a).state is JobState.FAILED and "giving up" in q.get(a).error
    assert q.get(b).state is JobState.CANCELLED


def test_handing_back_does_not_use_an_attempt(tmp_path: Path):
    q = JobQueue(tmp_path / "jobs.db")
    _submit(q)
    lease = _lease(q.claim("w", 60))
    assert q.release(lease, "shutdown", count_attempt=False)
    assert q.get(lease.job_id).attempts == 0
    retry = _lease(q.claim("w", 60))
    assert q.release(retry, "died", count_attempt=True)
    assert q.get(lease.job_id).attempts == 1 and q.get(lease.job_id).error == "died"


def test_cancel_and_delete_follow_the_state_machine(tmp_path: Path):
    q = JobQueue(tmp_path / "jobs.db")
    queued, running = _submit(q, 2)
    assert q.request_cancel(queued).state is JobState.CANCELLED  # at once
    lease = _lease(q.claim("w", 60))
    assert lease.job_id == running
    assert q.request_cancel(running).state is JobState.CANCELLING
    assert q.request_cancel(running).state is JobState.CANCELLING  # idempotent
    with pytest.raises(StateConflict):
        q.delete(running)
    assert q.heartbeat(lease, 60) is JobState.CANCELLING
    assert q.finish(lease, JobState.CANCELLED)
    with pytest.raises(StateConflict):
        q.request_cancel(running)
    q.delete(running)
    with pytest.raises(JobNotFound):
        q.get(running)


def test_pages_newest_first_with_filter(tmp_path: Path):
    q = JobQueue(tmp_path / "jobs.db")
    ids = _submit(q, 5)
    q.request_cancel(ids[1])
    first, cursor = q.page(limit=2)
    second, cursor2 = q.page(before=cursor, limit=2)
    third, end = q.page(before=cursor2, limit=2)
    assert [j.id for j in first + second + third] == ids[::-1] and end is None
    assert [j.id for j in q.page({JobState.CANCELLED})[0]] == [ids[1]]
    assert q.counts()["queued"] == 4


def test_a_busy_database_waits_instead_of_failing(tmp_path: Path):
    q = JobQueue(tmp_path / "jobs.db", busy_timeout_s=10)
    blocker = sqlite3.connect(q.path, isolation_level=None, check_same_thread=False)
    blocker.execute("BEGIN IMMEDIATE")
    t = threading.Timer(0.3, lambda: blocker.execute("COMMIT"))
    t.start()
    _submit(q)  # blocks until the other writer commits
    t.join()
    assert q.counts()["queued"] == 1


def test_animation_flag_is_stored_and_a_version_1_database_gains_it(tmp_path: Path):
    """submit(animation=True) is kept on the job; a database made before the column (user_version 1) is
    migrated on open: its jobs read animation False and new ones can ask for it."""
    from jobs import queue as queue_module

    old = tmp_path / "old.db"
    with sqlite3.connect(old) as db:
        db.executescript(queue_module._SCHEMA.replace(",\n    animation INTEGER NOT NULL DEFAULT 0", ""))
        db.execute("PRAGMA user_version=1")
        db.execute("INSERT INTO jobs (id, state, scenario, spec, spec_hash, max_attempts, created_at, updated_at)"
                   " VALUES ('old', 'queued', 'custom', '{}', 'h', 3, 0, 0)")
    q = JobQueue(old)
    assert q.get("old").animation is False
    job, _ = q.submit(SPEC, scenario="custom", animation=True)
    assert q.get(job.id).animation is True
    with sqlite3.connect(old) as db:
        assert db.execute("PRAGMA user_version").fetchone()[0] == queue_module.SCHEMA_VERSION == 2
    fresh = JobQueue(tmp_path / "new.db")
    assert fresh.submit(SPEC, scenario="custom")[0].animation is False
