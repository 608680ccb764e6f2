"""Request dependencies: the app's settings, queue and store, and the optional API key check."""
from __future__ import annotations

import hmac
from typing import Annotated

from fastapi import Depends, Request, Security
from fastapi.security import APIKeyHeader, HTTPAuthorizationCredentials, HTTPBearer

from jobs.models import Job
from jobs.queue import JobNotFound, JobQueue
from jobs.store import JobStore
from service.config import Settings
from service.problems import ProblemError

_api_key_header = APIKeyHeader(name="X-API-Key", auto_error=False, description="The service's API key.")
_bearer = HTTPBearer(auto_error=False, description="The service's API key as a bearer token.")


def settings(request: Request) -> Settings:
    """The app's settings."""
    return request.app.state.settings


def queue(request: Request) -> JobQueue:
    """The app's job queue."""
    return request.app.state.queue


def store(request: Request) -> JobStore:
    """The app's job folders."""
    return request.app.state.store


def require_api_key(request: Request, key: Annotated[str | None, Security(_api_key_header)] = None,
                    bearer: Annotated[HTTPAuthorizationCredentials | None, Security(_bearer)] = None) -> None:
    """401 unless the configured API key comes as X-API-Key or a bearer token (used only when one is set)."""
    expected = settings(request).api_key
    given = key if key is not None else (bearer.credentials if bearer is not None else None)
    if given is None or not hmac.compare_digest(given.encode(), expected.get_secret_value().encode()):
        raise ProblemError(401, "a valid API key is required (X-API-Key header or Authorization: Bearer)",
                           headers={"WWW-Authenticate": "Bearer"})


def job(job_id: str, q: Annotated[JobQueue, Depends(queue)]) -> Job:
    """The job named in the path; 404 when there is none."""
    try:
        return q.get(job_id)
    except JobNotFound:
        raise ProblemError(404, f"no job {job_id!r}") from None


SettingsDep = Annotated[Settings, Depends(settings)]
QueueDep = Annotated[JobQueue, Depends(queue)]
StoreDep = Annotated[JobStore, Depends(store)]
JobDep = Annotated[Job, Depends(job)]
