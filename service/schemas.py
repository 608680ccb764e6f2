"""Response models of the REST API (the request body is the engine's scenario spec)."""
from __future__ import annotations

from datetime import UTC, datetime
from typing import Any, Literal

from pydantic import BaseModel, Field

from jobs.models import Job, JobState
from service.estimate import SpecEstimate

RUNNING_STATES = frozenset({JobState.RUNNING, JobState.CANCELLING})


class FieldError(BaseModel):
    """One invalid field of a request."""

    field: str = Field(description="Dotted path of the field, e.g. materials.rock.elastic.poisson_ratio.")
    reason: str = Field(description="Why it was rejected.")


class Problem(BaseModel):
    """An error, as RFC 9457 problem details (media type application/problem+json)."""

    type: str = Field("about:blank", description="Problem type URI.")
    title: str = Field(description="Short summary of the problem.")
    status: int = Field(description="HTTP status code.")
    detail: str | None = Field(None, description="What went wrong in this case.")
    instance: str | None = Field(None, description="The request path.")
    errors: list[FieldError] | None = Field(None, description="Each invalid field (422 only).")
    estimate: SpecEstimate | None = Field(None, description="What the spec would need (a 422 for exceeded caps).")


class JobProgress(BaseModel):
    """How far a job's current attempt has come."""

    fraction: float = Field(description="Simulated time / end time [-], 0..1.")
    time: float = Field(description="Simulated time reached [s].")
    step: int = Field(description="Time steps taken [-].")
    wall_s: float = Field(description="Wall time of the current attempt [s].")
    phase: Literal["starting", "compiling", "stepping"] | None = Field(
        None, description="What a running attempt is doing: 'starting' (process start-up, loading compiled "
        "kernels), 'compiling' (Numba compiling the kernels, several minutes on a fresh install; time and "
        "step stay 0 meanwhile), 'stepping' (time steps); null when not running.")


class JobTimings(BaseModel):
    """When a job was submitted, first started and finished (UTC)."""

    created_at: datetime
    started_at: datetime | None = None
    finished_at: datetime | None = None
    queued_s: float | None = Field(None, description="Time from submission to first start [s].")
    run_s: float | None = Field(None, description="Time from first start to finish, or to now [s].")


class JobLinks(BaseModel):
    """Where to read a job's parts."""

    self: str
    events: str
    metrics: str
    timeseries: str
    images: str
    result: str


class JobSummary(BaseModel):
    """A job without its spec."""

    id: str
    state: JobState
    scenario: str = Field(description="Scenario kind (the spec's `scenario` tag).")
    title: str
    attempts: int = Field(description="Starts so far [-] (more than 1 after a retry).")
    max_attempts: int = Field(description="Starts allowed when a run's process dies [-].")
    progress: JobProgress
    error: str | None = Field(None, description="Why the job failed, or the note of its last retry.")
    idempotency_key: str | None = None
    animation: bool = Field(False, description="Whether the job also renders images/animation.gif "
                            "(POST /v1/jobs?animation=true).")
    timings: JobTimings
    links: JobLinks

    @classmethod
    def of(cls, job: Job, **extra: Any) -> JobSummary:
        """The API view of a queue record."""
        def at(t: float | None) -> datetime | None:
            return None if t is None else datetime.fromtimestamp(t, UTC)

        end = job.finished_at if job.finished_at is not None else datetime.now(UTC).timestamp()
        base = f"/v1/jobs/{job.id}"
        return cls(
            id=job.id, state=job.state, scenario=job.scenario, title=job.title, attempts=job.attempts,
            max_attempts=job.max_attempts, error=job.error, idempotency_key=job.idempotency_key,
            animation=job.animation,
            progress=JobProgress(fraction=job.progress, time=job.sim_time, step=job.step, wall_s=job.wall_s,
                                 phase=job.phase if job.state in RUNNING_STATES else None),
            timings=JobTimings(created_at=at(job.created_at), started_at=at(job.started_at),
                               finished_at=at(job.finished_at),
                               queued_s=None if job.started_at is None else job.started_at - job.created_at,
                               run_s=None if job.started_at is None else max(0.0, end - job.started_at)),
            links=JobLinks(self=base, events=f"{base}/events", metrics=f"{base}/metrics",
                           timeseries=f"{base}/timeseries", images=f"{base}/images",
                           result=f"{base}/files/result.h5"),
            **extra)


class JobDetail(JobSummary):
    """A job with its resolved spec."""

    spec: dict[str, Any] = Field(description="The resolved scenario spec (defaults filled in).")
    estimate: SpecEstimate | None = Field(None, description="What the spec needs, as estimated when it was "
                                          "submitted (in the 202 of POST /v1/jobs only).")

    @classmethod
    def of(cls, job: Job, **extra: Any) -> JobDetail:
        return super().of(job, spec=job.spec, **extra)


class JobPage(BaseModel):
    """One page of jobs, newest first."""

    items: list[JobSummary]
    next_cursor: str | None = Field(None, description="Pass as `cursor` for the next page; null on the last.")


class Image(BaseModel):
    """An image a job rendered."""

    name: str
    url: str
    bytes: int = Field(description="File size [bytes].")


class ImageList(BaseModel):
    """A job's images, by name."""

    items: list[Image]


class Preset(BaseModel):
    """A named material with the source of each parameter."""

    name: str
    model: str
    description: str
    parameters: dict[str, Any] = Field(description="Material parameters (SI units).")
    sources: dict[str, str] = Field(description="Where each parameter value comes from.")


class Health(BaseModel):
    """Liveness of the service and its queue."""

    status: str
    version: str
    jobs: dict[str, int] = Field(description="Number of jobs in each state.")
    workers: int = Field(description="Workers seen recently (in-process or `jetsph worker`).")
    kernels: Literal["compiling", "ready", "failed", "unknown"] | None = Field(
        None, description="The in-process workers' engine kernels: 'compiling' while the start-up warm-up "
        "runs (jobs wait queued meanwhile, several minutes on a fresh install), 'ready', 'failed' (the first "
        "job compiles them), 'unknown' (no warm-up); null without in-process workers.")
