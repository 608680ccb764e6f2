"""Job routes: submit (idempotent), list, read, cancel and delete."""
from __future__ import annotations

import json
from typing import Annotated

from fastapi import APIRouter, Header, Query, Request, Response
from starlette.concurrency import run_in_threadpool

from jobs.models import JobState
from jobs.queue import IdempotencyConflict, JobNotFound, JobQueue, QueueFull, StateConflict
from jobs.store import JobStore
from service import deps
from service.config import Settings
from service.estimate import measured_throughput
from service.openapi import SPEC_BODY
from service.problems import ProblemError
from service.routes.responses import problems
from service.schemas import JobDetail, JobPage, JobSummary
from service.validation import resolve_spec

router = APIRouter(tags=["jobs"])
IdempotencyKey = Annotated[str | None, Header(alias="Idempotency-Key", min_length=1, max_length=200,
                                              description="Submitting again with the same key returns the "
                                                          "same job instead of a new one.")]


def _enqueue(body: object, key: str | None, settings: Settings, queue: JobQueue, store: JobStore,
             response: Response, animation: bool) -> JobDetail:
    spec, est = resolve_spec(body, settings, measured_throughput(queue, store))
    try:
        job, created = queue.submit(spec.model_dump(mode="json"), scenario=spec.scenario, title=spec.title,
                                    idempotency_key=key, max_attempts=settings.max_attempts,
                                    max_active=settings.max_queue, animation=animation)
    except IdempotencyConflict as err:
        raise ProblemError(409, str(err)) from None
    except QueueFull as err:
        raise ProblemError(503, f"{err}; retry later", headers={"Retry-After": "30"}) from None
    response.headers["Location"] = f"/v1/jobs/{job.id}"
    if not created:
        response.headers["Idempotent-Replayed"] = "true"
    return JobDetail.of(job, estimate=est)


async def json_body(request: Request) -> object:
    """The request body parsed as JSON; 422 when it is not JSON (its media type is checked by service.guards)."""
    try:
        return json.loads(await request.body())
    except (ValueError, RecursionError) as err:
        raise ProblemError(422, "The body is not valid JSON.",
                           errors=[{"field": "(body)", "reason": str(err)}]) from None


@router.post("/jobs", status_code=202, openapi_extra=SPEC_BODY, responses=problems(401, 409, 413, 415, 422, 503))
async def submit_job(request: Request, response: Response, settings: deps.SettingsDep, queue: deps.QueueDep,
                     store: deps.StoreDep, idempotency_key: IdempotencyKey = None,
                     animation: Annotated[bool, Query(description="Also render images/animation.gif, one "
                                                      "frame per snapshot (needs off-screen OpenGL).")] = False
                     ) -> JobDetail:
    """Validate a scenario spec, check it against the service's caps and queue it; 202 with the job, its
    resource `estimate` and its `Location`. A spec over a cap is a 422 naming the field, with the estimate."""
    body = await json_body(request)
    return await run_in_threadpool(_enqueue, body, idempotency_key, settings, queue, store, response, animation)


@router.get("/jobs", responses=problems(401, 422))
def list_jobs(queue: deps.QueueDep,
              status: Annotated[list[JobState] | None, Query(description="Only jobs in these states.")] = None,
              cursor: Annotated[str | None, Query(pattern=r"^[0-9]{1,18}$",
                                                  description="`next_cursor` of the previous page.")] = None,
              limit: Annotated[int, Query(ge=1, le=200, description="Jobs per page [-].")] = 50) -> JobPage:
    """Jobs, newest first, one page at a time."""
    jobs, after = queue.page(set(status) if status else None, before=None if cursor is None else int(cursor),
                             limit=limit)
    return JobPage(items=[JobSummary.of(j) for j in jobs], next_cursor=None if after is None else str(after))


@router.get("/jobs/{job_id}", responses=problems(401, 404))
def get_job(job: deps.JobDep) -> JobDetail:
    """A job's state, progress, timings, error and resolved spec."""
    return JobDetail.of(job)


@router.post("/jobs/{job_id}/cancel", status_code=202, responses={200: {"model": JobDetail, "description":
             "Cancelled at once (it was queued)"}, **problems(401, 404, 409)})
def cancel_job(job_id: str, response: Response, queue: deps.QueueDep) -> JobDetail:
    """Cancel a job: at once when queued (200); a running one stops within seconds, keeping what it wrote (202)."""
    try:
        job = queue.request_cancel(job_id)
    except JobNotFound:
        raise ProblemError(404, f"no job {job_id!r}") from None
    except StateConflict as err:
        raise ProblemError(409, str(err)) from None
    if job.state is JobState.CANCELLED:
        response.status_code = 200
    return JobDetail.of(job)


@router.delete("/jobs/{job_id}", status_code=204, response_class=Response, responses=problems(401, 404, 409))
def delete_job(job_id: str, queue: deps.QueueDep, store: deps.StoreDep) -> Response:
    """Remove a finished job and its files; 409 while it is queued or running."""
    try:
        queue.delete(job_id)
    except JobNotFound:
        raise ProblemError(404, f"no job {job_id!r}") from None
    except StateConflict as err:
        raise ProblemError(409, str(err)) from None
    store.remove(job_id)
    return Response(status_code=204)
