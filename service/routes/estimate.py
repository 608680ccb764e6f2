"""POST /v1/estimate: what a spec would cost (particles, steps, wall time, memory, disk) and which of the
service's caps it exceeds, without queueing it, so a form can show the cost before submitting."""
from __future__ import annotations

from fastapi import APIRouter, Request
from pydantic import BaseModel, Field
from starlette.concurrency import run_in_threadpool

from service import deps
from service.estimate import SpecEstimate, measured_throughput
from service.openapi import SPEC_BODY
from service.routes.jobs import json_body
from service.routes.responses import problems
from service.schemas import FieldError
from service.validation import estimate_spec, limit_errors, parse_body

router = APIRouter(tags=["jobs"])


class EstimateReport(BaseModel):
    """A spec's estimate and the caps it exceeds."""

    accepted: bool = Field(description="True when POST /v1/jobs would accept the spec (no cap exceeded).")
    estimate: SpecEstimate
    errors: list[FieldError] = Field(description="Each exceeded cap, naming the field to change.")


@router.post("/estimate", openapi_extra=SPEC_BODY, responses=problems(401, 413, 415, 422))
async def estimate_job(request: Request, settings: deps.SettingsDep, queue: deps.QueueDep,
                       store: deps.StoreDep) -> EstimateReport:
    """Validate a scenario spec and estimate its cost; 200 even when it exceeds a cap (see `accepted`),
    422 when the spec itself is invalid."""
    body = await json_body(request)

    def report() -> EstimateReport:
        spec = parse_body(body)
        est = estimate_spec(spec, settings, measured_throughput(queue, store))
        errors = limit_errors(spec, est, settings)
        return EstimateReport(accepted=not errors, estimate=est, errors=[FieldError(**e) for e in errors])

    return await run_in_threadpool(report)
