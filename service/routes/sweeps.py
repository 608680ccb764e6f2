"""Sweep routes: create a parameter sweep (one job per point), read its states and metrics table
(JSON or CSV), list sweeps, and cancel what has not finished."""
from __future__ import annotations

import os
from typing import Any, Literal

from fastapi import APIRouter, Query, Response
from pydantic import BaseModel, Field
from starlette.concurrency import run_in_threadpool

from jobs.queue import JobQueue, QueueFull
from jobs.store import JobStore
from jobs.sweeps import (
    DEFAULT_MAX_POINTS,
    Parameter,
    SweepError,
    SweepNotFound,
    SweepTable,
    cancel_sweep,
    create_sweep,
    sweep_status,
    table_csv,
)
from service import deps
from service.config import Settings
from service.estimate import measured_throughput
from service.problems import ProblemError
from service.routes.responses import problems
from service.validation import resolve_spec

router = APIRouter(tags=["sweeps"])


class SweepParameter(BaseModel):
    """One swept field of the spec."""

    path: str = Field(min_length=1, max_length=200, description="Dotted path, as `jetsph run --set` "
                      "(e.g. jet_velocity, standoff, bodies.0.upper).")
    values: list[Any] = Field(min_length=1, max_length=10_000, description="Values the field takes.")


class SweepRequest(BaseModel):
    """A base spec and the parameters to vary."""

    base: dict[str, Any] = Field(description="The base scenario spec (as for POST /v1/jobs).")
    parameters: list[SweepParameter] = Field(min_length=1, max_length=16)
    mode: Literal["product", "zip"] = Field("product", description="product: every combination; zip: the "
                                            "k-th values of every parameter together.")
    metrics: list[str] | None = Field(None, max_length=64, description="Dotted paths in metrics.json to "
                                      "tabulate (e.g. scenario.crater_depth_m); default by scenario.")
    title: str = Field("", max_length=200)


def max_points() -> int:
    """The cap on points per sweep (JETSPH_MAX_SWEEP_POINTS, default 256)."""
    try:
        return max(1, int(os.environ.get("JETSPH_MAX_SWEEP_POINTS", DEFAULT_MAX_POINTS)))
    except ValueError:
        return DEFAULT_MAX_POINTS


def _create(body: SweepRequest, settings: Settings, queue: JobQueue, store: JobStore) -> dict[str, Any]:
    throughput = measured_throughput(queue, store)
    try:
        sweep = create_sweep(queue, body.base, [Parameter(p.path, p.values) for p in body.parameters],
                             mode=body.mode, metrics=body.metrics, title=body.title, max_points=max_points(),
                             resolve=lambda data: resolve_spec(data, settings, throughput)[0], max_attempts=settings.max_attempts,
                             max_active=settings.max_queue)
    except SweepError as err:
        raise ProblemError(422, str(err), errors=err.errors) from None
    except QueueFull as err:
        raise ProblemError(503, f"{err}; retry later", headers={"Retry-After": "30"}) from None
    return sweep.id


def _sweep(sweep_id: str, queue: JobQueue):
    try:
        return SweepTable(queue.path).get(sweep_id)
    except SweepNotFound:
        raise ProblemError(404, f"no sweep {sweep_id!r}") from None


@router.post("/sweeps", status_code=202, responses=problems(400, 401, 413, 415, 422, 503))
async def submit_sweep(body: SweepRequest, response: Response, settings: deps.SettingsDep, queue: deps.QueueDep,
                       store: deps.StoreDep) -> dict[str, Any]:
    """Validate every point and queue one job per point; 202 with the sweep and its `Location`."""
    sweep_id = await run_in_threadpool(_create, body, settings, queue, store)
    response.headers["Location"] = f"/v1/sweeps/{sweep_id}"
    return sweep_status(queue, _sweep(sweep_id, queue), store.folder)


@router.get("/sweeps", responses=problems(401, 422))
def list_sweeps(queue: deps.QueueDep,
                limit: int = Query(50, ge=1, le=200, description="Sweeps to list, newest first [-].")):
    """Sweeps, newest first (id, title, mode, point count)."""
    return {"items": [{"id": s.id, "title": s.title, "mode": s.mode, "total": len(s.points),
                       "created_at": s.created_at, "cancelled_at": s.cancelled_at,
                       "links": {"self": f"/v1/sweeps/{s.id}", "table": f"/v1/sweeps/{s.id}/table.csv"}}
                      for s in SweepTable(queue.path).page(limit)]}


@router.get("/sweeps/{sweep_id}", responses={200: {"content": {"text/csv": {}}}, **problems(401, 404, 422)})
def get_sweep(sweep_id: str, queue: deps.QueueDep, store: deps.StoreDep,
              format: Literal["json", "csv"] = Query("json", description="csv: the metrics table only.")):
    """The sweep's point states and, as points finish, the table of chosen metrics per point."""
    status = sweep_status(queue, _sweep(sweep_id, queue), store.folder)
    if format == "csv":
        return Response(table_csv(status), media_type="text/csv")
    return status


@router.get("/sweeps/{sweep_id}/table.csv", response_class=Response,
            responses={200: {"content": {"text/csv": {}}}, **problems(401, 404)})
def get_sweep_csv(sweep_id: str, queue: deps.QueueDep, store: deps.StoreDep) -> Response:
    """The metrics table as CSV: index, parameter values, state, metrics."""
    return Response(table_csv(sweep_status(queue, _sweep(sweep_id, queue), store.folder)), media_type="text/csv")


@router.delete("/sweeps/{sweep_id}", status_code=202, responses=problems(401, 404))
def delete_sweep(sweep_id: str, queue: deps.QueueDep, store: deps.StoreDep) -> dict[str, Any]:
    """Cancel every point that has not finished (queued ones at once, running ones within seconds);
    finished points and their files are kept."""
    sweep = _sweep(sweep_id, queue)
    cancel_sweep(queue, sweep)
    return sweep_status(queue, _sweep(sweep_id, queue), store.folder)
