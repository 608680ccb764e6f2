"""The app factory: wires settings, queue, store, routes, problem handlers, limits, CORS and the web page,
and (for `jetsph serve`) runs the worker supervisor for the app's lifetime."""
from __future__ import annotations

from collections.abc import AsyncIterator
from contextlib import asynccontextmanager

from fastapi import APIRouter, Depends, FastAPI
from fastapi.middleware.cors import CORSMiddleware
from starlette.concurrency import run_in_threadpool

from jobs.config import package_version
from jobs.queue import JobQueue
from jobs.store import JobStore
from jobs.supervisor import Supervisor
from service import docs, openapi, problems
from service.config import Settings
from service.deps import require_api_key
from service.guards import HostCheck, JsonBodyOnly
from service.head import HeadAsGet
from service.limits import BodyLimit
from service.routes import catalogue, estimate, events, health, jobs, results, sweeps
from service.web import WebMount

DESCRIPTION = ("Submit water-jet rock-breaking scenarios, follow their progress and fetch metrics, images "
               "and HDF5 results. Jobs run in worker processes; this API only validates, queues and reads.")


def create_app(settings: Settings | None = None, *, run_workers: bool = False) -> FastAPI:
    """The FastAPI app over `settings` (from the environment when None); with `run_workers`, a worker
    supervisor with `settings.workers` slots runs in this process while the app is up."""
    settings = settings or Settings()
    queue, store = JobQueue(settings.db_path), JobStore(settings.jobs_dir)

    @asynccontextmanager
    async def lifespan(app: FastAPI) -> AsyncIterator[None]:
        supervisor = Supervisor.from_settings(settings) if run_workers and settings.workers > 0 else None
        app.state.supervisor = supervisor
        if supervisor is not None:
            supervisor.start()
        try:
            yield
        finally:
            if supervisor is not None:
                await run_in_threadpool(supervisor.stop)

    app = FastAPI(title="jetsph", version=package_version("jetsph"), description=DESCRIPTION, lifespan=lifespan,
                  docs_url=None, redoc_url=None)
    app.state.settings, app.state.queue, app.state.store = settings, queue, store
    app.state.supervisor = None
    problems.install(app)
    openapi.install(app)
    docs.install(app)
    v1 = APIRouter(prefix="/v1", dependencies=[Depends(require_api_key)] if settings.api_key else [])
    for module in (jobs, estimate, events, results, catalogue, sweeps):
        v1.include_router(module.router)
    app.include_router(v1)
    app.include_router(health.router)
    app.add_middleware(JsonBodyOnly)
    app.add_middleware(BodyLimit, max_bytes=settings.max_body_bytes)
    if settings.cors_origins:
        app.add_middleware(CORSMiddleware, allow_origins=settings.cors_origins, allow_methods=["*"],
                           allow_headers=["*"], expose_headers=["Location", "Idempotent-Replayed"])
    app.add_middleware(HeadAsGet)
    app.add_middleware(HostCheck, allowed=settings.served_hosts)  # outermost: before anything is read
    if settings.web_dir.is_dir():
        app.router.routes.append(WebMount(settings.web_dir))
    return app
