"""The durable job queue: one SQLite table in WAL mode, shared by the service and any number of workers.

Every state change is a single guarded UPDATE (the allowed source states come from `models.TRANSITIONS`),
so concurrent writers cannot break the state machine. Running jobs carry a lease (owner, attempt, expiry)
that the worker renews by heartbeat; writes by a worker whose lease was taken over are refused.
"""
from __future__ import annotations

import hashlib
import json
import secrets
import sqlite3
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from jobs.models import ACTIVE, TERMINAL, Job, JobState, Lease, sources

SCHEMA_VERSION = 2  # 2: jobs.phase (the running attempt's phase) and jobs.animation
_ADDED_IN_2 = {"phase": "TEXT", "animation": "INTEGER NOT NULL DEFAULT 0"}  # column: SQL definition

_SCHEMA = """
CREATE TABLE IF NOT EXISTS jobs (
    seq INTEGER PRIMARY KEY AUTOINCREMENT,
    id TEXT NOT NULL UNIQUE,
    state TEXT NOT NULL,
    scenario TEXT NOT NULL,
    title TEXT NOT NULL DEFAULT '',
    spec TEXT NOT NULL,
    spec_hash TEXT NOT NULL,
    idempotency_key TEXT UNIQUE,
    attempts INTEGER NOT NULL DEFAULT 0,
    max_attempts INTEGER NOT NULL,
    progress REAL NOT NULL DEFAULT 0,
    sim_time REAL NOT NULL DEFAULT 0,
    step INTEGER NOT NULL DEFAULT 0,
    wall_s REAL NOT NULL DEFAULT 0,
    phase TEXT,
    error TEXT,
    lease_owner TEXT,
    lease_expires REAL,
    child TEXT,
    created_at REAL NOT NULL,
    started_at REAL,
    finished_at REAL,
    updated_at REAL NOT NULL,
    animation INTEGER NOT NULL DEFAULT 0
);
CREATE INDEX IF NOT EXISTS jobs_by_state ON jobs (state, seq);
CREATE TABLE IF NOT EXISTS workers (
    owner TEXT PRIMARY KEY,
    slots INTEGER NOT NULL,
    busy INTEGER NOT NULL,
    seen_at REAL NOT NULL
);
"""


class JobNotFound(KeyError):
    """No job has this id."""


class StateConflict(RuntimeError):
    """The job's state does not allow the request (e.g. deleting a running job)."""

    def __init__(self, job: Job, action: str):
        super().__init__(f"cannot {action} job {job.id}: it is {job.state}")
        self.job = job


class QueueFull(RuntimeError):
    """The number of queued and running jobs reached the cap."""


class IdempotencyConflict(RuntimeError):
    """An idempotency key was reused with a different spec."""

    def __init__(self, job: Job):
        super().__init__(f"Idempotency-Key already used for job {job.id} with a different spec")
        self.job = job


def spec_hash(spec: dict[str, Any]) -> str:
    """SHA-256 of the canonical JSON of a spec: equal specs hash equal."""
    return hashlib.sha256(json.dumps(spec, sort_keys=True, separators=(",", ":")).encode()).hexdigest()


def _placeholders(states: tuple[JobState, ...] | frozenset[JobState]) -> tuple[str, list[str]]:
    return ",".join("?" * len(states)), [str(s) for s in states]


def _job(row: sqlite3.Row) -> Job:
    data = dict(row)
    data["state"] = JobState(data["state"])
    data["spec"] = json.loads(data["spec"])
    data["animation"] = bool(data["animation"])
    return Job(**data)


class JobQueue:
    """The job table at `path` (created on first use, WAL journal)."""

    def __init__(self, path: Path, *, busy_timeout_s: float = 30.0):
        self.path = Path(path)
        self.busy_timeout_s = busy_timeout_s
        self.path.parent.mkdir(parents=True, exist_ok=True)
        with self._connect() as db:
            db.execute("PRAGMA journal_mode=WAL")
            version = db.execute("PRAGMA user_version").fetchone()[0]
            if version == 0:
                db.executescript(_SCHEMA)
            elif version == 1:  # a version-1 database gains the columns it lacks (animation off for its jobs)
                have = {row[1] for row in db.execute("PRAGMA table_info(jobs)")}
                for column, definition in _ADDED_IN_2.items():
                    if column not in have:
                        db.execute(f"ALTER TABLE jobs ADD COLUMN {column} {definition}")
            if version < SCHEMA_VERSION:
                db.execute(f"PRAGMA user_version={SCHEMA_VERSION}")

    @contextmanager
    def _connect(self) -> Iterator[sqlite3.Connection]:
        """A short-lived connection in autocommit mode; `BEGIN IMMEDIATE` where a read must guard a write."""
        db = sqlite3.connect(self.path, timeout=self.busy_timeout_s, isolation_level=None)
        try:
            db.row_factory = sqlite3.Row
            db.execute("PRAGMA synchronous=FULL")
            yield db
        finally:
            db.close()

    @contextmanager
    def _transaction(self) -> Iterator[sqlite3.Connection]:
        with self._connect() as db:
            db.execute("BEGIN IMMEDIATE")
            try:
                yield db
            except BaseException:
                db.execute("ROLLBACK")
                raise
            db.execute("COMMIT")

    def journal_mode(self) -> str:
        """The database's journal mode ("wal")."""
        with self._connect() as db:
            return db.execute("PRAGMA journal_mode").fetchone()[0]

    # ----------------------------------------------------------------------------------------- reads
    def get(self, job_id: str) -> Job:
        """The job; JobNotFound when there is none."""
        with self._connect() as db:
            row = db.execute("SELECT * FROM jobs WHERE id = ?", (job_id,)).fetchone()
        if row is None:
            raise JobNotFound(job_id)
        return _job(row)

    def page(self, states: set[JobState] | None = None, *, before: int | None = None,
             limit: int = 50) -> tuple[list[Job], int | None]:
        """Jobs newest first, optionally in `states`, with seq below `before`; and the next cursor."""
        where, args = ["1=1"], []
        if states:
            marks, names = _placeholders(tuple(states))
            where.append(f"state IN ({marks})")
            args += names
        if before is not None:
            where.append("seq < ?")
            args.append(before)
        with self._connect() as db:
            rows = db.execute(f"SELECT * FROM jobs WHERE {' AND '.join(where)} ORDER BY seq DESC LIMIT ?",
                              (*args, limit + 1)).fetchall()
        jobs = [_job(r) for r in rows[:limit]]
        return jobs, (jobs[-1].seq if len(rows) > limit else None)

    def counts(self) -> dict[str, int]:
        """Number of jobs in each state."""
        with self._connect() as db:
            rows = db.execute("SELECT state, COUNT(*) FROM jobs GROUP BY state").fetchall()
        return {str(s): 0 for s in JobState} | {state: n for state, n in rows}

    # --------------------------------------------------------------------------------- submission
    def submit(self, spec: dict[str, Any], *, scenario: str, title: str = "", idempotency_key: str | None = None,
               max_attempts: int = 3, max_active: int | None = None, animation: bool = False) -> tuple[Job, bool]:
        """Enqueue a resolved spec; returns (job, created). A known idempotency key returns its job
        (IdempotencyConflict when the spec differs); QueueFull when `max_active` jobs are active.
        `animation`: the job also renders images/animation.gif."""
        digest = spec_hash(spec)
        now = time.time()
        with self._transaction() as db:
            if idempotency_key is not None:
                row = db.execute("SELECT * FROM jobs WHERE idempotency_key = ?", (idempotency_key,)).fetchone()
                if row is not None:
                    job = _job(row)
                    if job.spec_hash != digest:
                        raise IdempotencyConflict(job)
                    return job, False
            if max_active is not None:
                marks, names = _placeholders(ACTIVE)
                active = db.execute(f"SELECT COUNT(*) FROM jobs WHERE state IN ({marks})", names).fetchone()[0]
                if active >= max_active:
                    raise QueueFull(f"{active} jobs are queued or running (cap {max_active})")
            job_id = secrets.token_hex(8)
            db.execute(
                "INSERT INTO jobs (id, state, scenario, title, spec, spec_hash, idempotency_key, max_attempts,"
                " created_at, updated_at, animation) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                (job_id, JobState.QUEUED, scenario, title, json.dumps(spec), digest, idempotency_key,
                 max_attempts, now, now, int(animation)))
            row = db.execute("SELECT * FROM jobs WHERE id = ?", (job_id,)).fetchone()
        return _job(row), True

    def request_cancel(self, job_id: str) -> Job:
        """Cancel a queued job at once, or mark a running one `cancelling` for its worker to stop.
        Cancelling a job already cancelling is a no-op; StateConflict for a finished job."""
        now = time.time()
        with self._connect() as db:
            row = db.execute(
                "UPDATE jobs SET state = CASE state WHEN ? THEN ? ELSE ? END,"
                " finished_at = CASE state WHEN ? THEN ? ELSE finished_at END, updated_at = ?"
                " WHERE id = ? AND state IN (?, ?) RETURNING *",
                (JobState.QUEUED, JobState.CANCELLED, JobState.CANCELLING, JobState.QUEUED, now, now,
                 job_id, JobState.QUEUED, JobState.RUNNING)).fetchone()
        if row is not None:
            return _job(row)
        job = self.get(job_id)
        if job.state is JobState.CANCELLING:
            return job
        raise StateConflict(job, "cancel")

    def delete(self, job_id: str) -> Job:
        """Remove a finished job's row (the caller removes its folder); StateConflict while active."""
        marks, names = _placeholders(TERMINAL)
        with self._connect() as db:
            row = db.execute(f"DELETE FROM jobs WHERE id = ? AND state IN ({marks}) RETURNING *",
                             (job_id, *names)).fetchone()
        if row is not None:
            return _job(row)
        raise StateConflict(self.get(job_id), "delete")

    # ------------------------------------------------------------------------------------ workers
    def claim(self, owner: str, lease_s: float) -> Job | None:
        """Atomically take the oldest queued job for `owner`, starting its next attempt; None when idle."""
        now = time.time()
        with self._connect() as db:
            row = db.execute(
                "UPDATE jobs SET state = ?, attempts = attempts + 1, lease_owner = ?, lease_expires = ?,"
                " child = NULL, wall_s = 0, phase = 'starting', started_at = COALESCE(started_at, ?), updated_at = ?"
                " WHERE seq = (SELECT seq FROM jobs WHERE state = ? ORDER BY seq LIMIT 1) AND state = ?"
                " RETURNING *",
                (JobState.RUNNING, owner, now + lease_s, now, now, JobState.QUEUED, JobState.QUEUED)).fetchone()
        return None if row is None else _job(row)

    def heartbeat(self, lease: Lease, lease_s: float, *, progress: tuple[float, float, int, float] | None = None,
                  phase: str | None = None, child: str | None = None) -> JobState | None:
        """Renew the lease and record progress (fraction, sim time [s], step, wall [s]), the attempt's phase
        (starting, compiling, stepping) and where it runs; returns the job's state (CANCELLING asks the
        worker to stop), None if the lease is lost."""
        now = time.time()
        sets, args = ["lease_expires = ?", "updated_at = ?"], [now + lease_s, now]
        if progress is not None:
            sets.append("progress = ?, sim_time = ?, step = ?, wall_s = ?")
            args += list(progress)
        if phase is not None:
            sets.append("phase = ?")
            args.append(phase)
        if child is not None:
            sets.append("child = ?")
            args.append(child)
        with self._connect() as db:
            row = db.execute(
                f"UPDATE jobs SET {', '.join(sets)} WHERE id = ? AND lease_owner = ? AND attempts = ?"
                " AND state IN (?, ?) RETURNING state",
                (*args, lease.job_id, lease.owner, lease.attempt, JobState.RUNNING, JobState.CANCELLING)).fetchone()
        return None if row is None else JobState(row[0])

    def finish(self, lease: Lease, state: JobState, error: str | None = None) -> bool:
        """End the leased attempt in a terminal `state`; False if the lease was lost."""
        now = time.time()
        marks, names = _placeholders(sources(state))
        with self._connect() as db:
            row = db.execute(
                "UPDATE jobs SET state = ?, error = ?, finished_at = ?, updated_at = ?, lease_owner = NULL,"
                " lease_expires = NULL, progress = CASE WHEN ? THEN 1.0 ELSE progress END"
                f" WHERE id = ? AND lease_owner = ? AND attempts = ? AND state IN ({marks}) RETURNING id",
                (state, error, now, now, state is JobState.SUCCEEDED, lease.job_id, lease.owner, lease.attempt,
                 *names)).fetchone()
        return row is not None

    def release(self, lease: Lease, note: str | None, *, count_attempt: bool) -> bool:
        """Put the leased job back in the queue (a retry when `count_attempt`, else a hand-back that
        does not use up an attempt); False if the lease was lost or the job is being cancelled."""
        now = time.time()
        with self._connect() as db:
            row = db.execute(
                "UPDATE jobs SET state = ?, error = ?, updated_at = ?, lease_owner = NULL, lease_expires = NULL,"
                " child = NULL, attempts = attempts - ? WHERE id = ? AND lease_owner = ? AND attempts = ?"
                " AND state = ? RETURNING id",
                (JobState.QUEUED, note, now, 0 if count_attempt else 1, lease.job_id, lease.owner, lease.attempt,
                 JobState.RUNNING)).fetchone()
        return row is not None

    def recover(self) -> list[str]:
        """Recover jobs whose lease expired (their worker is gone): cancelling ones become cancelled,
        running ones are queued again, or failed once they used up their attempts. Returns their ids."""
        now = time.time()
        lost = "lease_expires < ?"
        with self._transaction() as db:
            ids = [r[0] for r in db.execute(
                f"SELECT id FROM jobs WHERE state IN (?, ?) AND {lost}",
                (JobState.RUNNING, JobState.CANCELLING, now))]
            db.execute(f"UPDATE jobs SET state = ?, finished_at = ?, updated_at = ?, lease_owner = NULL,"
                       f" lease_expires = NULL WHERE state = ? AND {lost}",
                       (JobState.CANCELLED, now, now, JobState.CANCELLING, now))
            db.execute(f"UPDATE jobs SET state = ?, finished_at = ?, updated_at = ?, lease_owner = NULL,"
                       f" lease_expires = NULL, error = 'worker lost on attempt ' || attempts || ' of '"
                       f" || max_attempts || '; giving up' WHERE state = ? AND {lost} AND attempts >= max_attempts",
                       (JobState.FAILED, now, now, JobState.RUNNING, now))
            db.execute(f"UPDATE jobs SET state = ?, updated_at = ?, lease_owner = NULL, lease_expires = NULL,"
                       f" child = NULL, error = 'worker lost on attempt ' || attempts || '; retrying'"
                       f" WHERE state = ? AND {lost}",
                       (JobState.QUEUED, now, JobState.RUNNING, now))
        return ids

    def lease_owners(self) -> set[str]:
        """Owners currently holding leases."""
        with self._connect() as db:
            return {r[0] for r in db.execute("SELECT DISTINCT lease_owner FROM jobs WHERE lease_owner IS NOT NULL")}

    def expire_owner(self, owner: str) -> None:
        """Expire every lease of `owner` now (it is known dead), so `recover` picks its jobs up."""
        with self._connect() as db:
            db.execute("UPDATE jobs SET lease_expires = 0 WHERE lease_owner = ?", (owner,))

    def beat_worker(self, owner: str, slots: int, busy: int) -> None:
        """Record that a worker is alive, with its slot count and how many are busy."""
        with self._connect() as db:
            db.execute("INSERT INTO workers (owner, slots, busy, seen_at) VALUES (?, ?, ?, ?) ON CONFLICT (owner)"
                       " DO UPDATE SET slots = excluded.slots, busy = excluded.busy, seen_at = excluded.seen_at",
                       (owner, slots, busy, time.time()))

    def forget_worker(self, owner: str) -> None:
        """Remove a worker that stopped cleanly."""
        with self._connect() as db:
            db.execute("DELETE FROM workers WHERE owner = ?", (owner,))

    def live_workers(self, within_s: float) -> list[dict[str, Any]]:
        """Workers seen in the last `within_s` seconds."""
        with self._connect() as db:
            rows = db.execute("SELECT * FROM workers WHERE seen_at >= ? ORDER BY owner",
                              (time.time() - within_s,)).fetchall()
        return [dict(r) for r in rows]
