"""`jetsph serve`: the REST API with an in-process worker supervisor, under uvicorn."""
from __future__ import annotations

import argparse
import logging
import sys
from pathlib import Path

import uvicorn

from service.app import create_app
from service.config import Settings


def parser() -> argparse.ArgumentParser:
    """The `jetsph serve` flags (each overrides its JETSPH_* environment variable)."""
    p = argparse.ArgumentParser(
        prog="jetsph serve", description="Serve the jetsph REST API and run its jobs.",
        epilog="Security: set JETSPH_API_KEY to require an API key (X-API-Key or Authorization: Bearer) on every "
        "/v1 route; serve beyond loopback (--host 0.0.0.0) only with a key, and name the host names clients use "
        "in JETSPH_ALLOWED_HOSTS (other Host headers get 400). Caps: JETSPH_MAX_PARTICLES, JETSPH_MAX_END_TIME, "
        "JETSPH_MAX_OUTPUTS, JETSPH_MAX_SAMPLES, JETSPH_MAX_STEPS, JETSPH_MAX_WALL_S, JETSPH_MAX_MEMORY_BYTES, "
        "JETSPH_MAX_DISK_BYTES (see README).")
    p.add_argument("--host", help="interface to listen on (JETSPH_HOST, default 127.0.0.1)")
    p.add_argument("--port", type=int, help="TCP port (JETSPH_PORT, default 8000)")
    p.add_argument("--data-dir", type=Path, help="job database and folders (JETSPH_DATA_DIR)")
    p.add_argument("--workers", type=int, help="jobs run at once in this process's workers; 0 for none, "
                                               "e.g. with a separate `jetsph worker` (JETSPH_WORKERS)")
    p.add_argument("--dask", dest="dask_scheduler", metavar="tcp://HOST:PORT", help="run jobs on this Dask "
                   "scheduler's workers; --workers is then the jobs in flight at once (JETSPH_DASK_SCHEDULER)")
    return p


def warn_if_exposed(settings: Settings) -> bool:
    """Log a warning when the service listens beyond loopback without an API key, or on every interface
    with no host names allowed (remote clients' Host headers would all get 400); True when it warned."""
    log = logging.getLogger("jetsph.service")
    warned = False
    if settings.beyond_loopback and settings.api_key is None:
        log.warning("serving on %s without an API key: anyone who can reach this port can submit and cancel jobs "
                    "and read results; set JETSPH_API_KEY (and JETSPH_ALLOWED_HOSTS to the host names clients use)",
                    settings.host)
        warned = True
    if settings.host in ("0.0.0.0", "::") and not settings.allowed_hosts:
        log.warning("listening on every interface but answering only Host names %s; set JETSPH_ALLOWED_HOSTS to "
                    "the names remote clients use", ", ".join(settings.served_hosts))
        warned = True
    return warned


def main(argv: list[str]) -> int:
    """Entry point of `jetsph serve`; returns the exit code."""
    args = parser().parse_args(argv)
    settings = Settings(**{k: v for k, v in vars(args).items() if v is not None})
    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(levelname)s %(name)s: %(message)s")
    warn_if_exposed(settings)
    uvicorn.run(create_app(settings, run_workers=True), host=settings.host, port=settings.port,
                log_level="info", timeout_graceful_shutdown=5)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
