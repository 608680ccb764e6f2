"""GET /v1/jobs/{id}/events: a job's progress as server-sent events.

Each change of state or progress is an `event: job` whose data is the job summary (JSON); the stream
ends with `event: end` once the job is finished (or deleted)."""
from __future__ import annotations

import asyncio
from collections.abc import AsyncIterator

from fastapi import APIRouter
from fastapi.sse import EventSourceResponse, ServerSentEvent
from starlette.concurrency import run_in_threadpool

from jobs.queue import JobNotFound
from service import deps
from service.routes.responses import problems
from service.schemas import JobSummary

router = APIRouter(tags=["jobs"])
POLL_S = 0.5  # how often the stream looks at the job [s]


@router.get("/jobs/{job_id}/events", response_class=EventSourceResponse, responses=problems(401, 404))
async def job_events(job: deps.JobDep, queue: deps.QueueDep) -> AsyncIterator[ServerSentEvent]:
    """Stream the job's progress until it finishes."""
    seen = None
    count = 0
    while True:
        view = JobSummary.of(job).model_dump(mode="json")
        key = (job.state, job.progress, job.step, job.attempts)
        if key != seen:
            seen, count = key, count + 1
            yield ServerSentEvent(data=view, event="job", id=str(count))
        if job.terminal:
            yield ServerSentEvent(data=view, event="end", id=str(count + 1))
            return
        await asyncio.sleep(POLL_S)
        try:
            job = await run_in_threadpool(queue.get, job.id)
        except JobNotFound:
            yield ServerSentEvent(data=view, event="end", id=str(count + 1))
            return
