"""GET /healthz: is the service up, can it read its queue, and are workers alive (no API key needed)."""
from __future__ import annotations

from fastapi import APIRouter

from jobs.config import package_version
from service import deps
from service.schemas import Health

router = APIRouter(tags=["health"])


@router.get("/healthz")
def healthz(queue: deps.QueueDep, settings: deps.SettingsDep) -> Health:
    """Job counts by state and the number of live workers."""
    return Health(status="ok", version=package_version("jetsph"), jobs=queue.counts(),
                  workers=len(queue.live_workers(within_s=max(10.0, settings.lease_s))))
