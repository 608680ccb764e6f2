"""Job states, the allowed transitions between them, and the job record the queue returns."""
from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum
from typing import Any


class JobState(StrEnum):
    """Lifecycle of a job: queued -> running -> succeeded | failed | cancelled (via cancelling)."""

    QUEUED = "queued"
    RUNNING = "running"
    CANCELLING = "cancelling"
    SUCCEEDED = "succeeded"
    FAILED = "failed"
    CANCELLED = "cancelled"


TERMINAL = frozenset({JobState.SUCCEEDED, JobState.FAILED, JobState.CANCELLED})
ACTIVE = frozenset({JobState.QUEUED, JobState.RUNNING, JobState.CANCELLING})
"""States that count against the queue length cap."""

TRANSITIONS: dict[JobState, frozenset[JobState]] = {
    JobState.QUEUED: frozenset({JobState.RUNNING, JobState.CANCELLED}),
    # running -> queued: a retry after a dead child or a lost worker, or a job handed back at shutdown.
    JobState.RUNNING: frozenset({JobState.SUCCEEDED, JobState.FAILED, JobState.CANCELLING, JobState.QUEUED}),
    # A run that finishes while its cancel is pending keeps its true ending (done or an engine error).
    JobState.CANCELLING: frozenset({JobState.CANCELLED, JobState.SUCCEEDED, JobState.FAILED}),
    JobState.SUCCEEDED: frozenset(),
    JobState.FAILED: frozenset(),
    JobState.CANCELLED: frozenset(),
}


def sources(target: JobState) -> tuple[JobState, ...]:
    """The states from which `target` may be entered (drives the queue's guarded UPDATEs)."""
    return tuple(s for s, targets in TRANSITIONS.items() if target in targets)


@dataclass(frozen=True)
class Job:
    """One row of the job table. Times are Unix seconds (UTC)."""

    id: str
    seq: int  # insertion order; the pagination cursor
    state: JobState
    scenario: str
    title: str
    spec: dict[str, Any]  # resolved spec (engine model_dump(mode="json"))
    spec_hash: str
    idempotency_key: str | None
    attempts: int  # starts so far
    max_attempts: int
    progress: float  # simulated time / end time [-], 0..1
    sim_time: float  # simulated time reached [s]
    step: int  # time steps taken [-]
    wall_s: float  # wall time of the current attempt [s]
    phase: str | None  # what the latest attempt was doing: starting, compiling, stepping (None before any)
    error: str | None
    lease_owner: str | None  # worker holding the job while running
    lease_expires: float | None
    child: str | None  # where the current attempt runs (e.g. "pid 1234")
    created_at: float
    started_at: float | None  # first start
    finished_at: float | None
    updated_at: float
    animation: bool = False  # also render images/animation.gif

    @property
    def terminal(self) -> bool:
        """True once the job can no longer change."""
        return self.state in TERMINAL


@dataclass(frozen=True)
class Lease:
    """The fence a worker holds on one attempt of a job: writes succeed only while it still matches."""

    job_id: str
    owner: str
    attempt: int
