"""GET /healthz: is the service up, can it read its queue, and are workers alive (no API key needed)."""
from __future__ import annotations

from fastapi import APIRouter, Request

from jobs.config import package_version
from service import deps
from service.schemas import Health

router = APIRouter(tags=["health"])


@router.get("/healthz")
def healthz(request: Request, queue: deps.QueueDep, settings: deps.SettingsDep) -> Health:
    """Job counts by state, the number of live workers and whether this process's workers have their
    kernels compiled."""
    supervisor = request.app.state.supervisor
    return Health(status="ok", version=package_version("jetsph"), jobs=queue.counts(),
                  workers=len(queue.live_workers(within_s=max(10.0, settings.lease_s))),
                  kernels=None if supervisor is None else supervisor.kernels)
