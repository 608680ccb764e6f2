"""`jetsph worker`: run the worker supervisor in the foreground until SIGINT or SIGTERM."""
from __future__ import annotations

import argparse
import logging
import signal
import sys
import threading
from pathlib import Path

from jobs.config import WorkerSettings
from jobs.supervisor import Supervisor


def parser() -> argparse.ArgumentParser:
    """The `jetsph worker` flags (each overrides its JETSPH_* environment variable)."""
    p = argparse.ArgumentParser(prog="jetsph worker", description="Run queued jetsph jobs from the data dir.")
    p.add_argument("--data-dir", type=Path, help="job database and folders (JETSPH_DATA_DIR)")
    p.add_argument("--workers", type=int, help="jobs run at once (JETSPH_WORKERS)")
    p.add_argument("--dask", dest="dask_scheduler", metavar="tcp://HOST:PORT", help="be a compute-only Dask "
                   "worker of this scheduler, running --workers jobs at once (JETSPH_DASK_SCHEDULER)")
    return p


def settings_from(args: argparse.Namespace) -> WorkerSettings:
    """Settings from the environment with the given flags on top."""
    return WorkerSettings(**{k: v for k, v in vars(args).items() if v is not None})


def main(argv: list[str]) -> int:
    """Entry point of `jetsph worker`; returns the exit code."""
    settings = settings_from(parser().parse_args(argv))
    if settings.workers < 1:
        print("jetsph worker: --workers must be at least 1", file=sys.stderr)
        return 2
    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(levelname)s %(name)s: %(message)s")
    if settings.dask_scheduler:
        from jobs.dask_executor import run_dask_worker
        return run_dask_worker(settings.dask_scheduler, settings.workers, threads_per_job=settings.threads_per_job)
    done = threading.Event()
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: done.set())
    supervisor = Supervisor.from_settings(settings)
    supervisor.start()
    while not done.wait(1.0):
        pass
    supervisor.stop()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
