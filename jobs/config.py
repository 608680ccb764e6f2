"""Worker settings, from `JETSPH_*` environment variables (the service's settings extend these)."""
from __future__ import annotations

import os
from importlib import metadata
from pathlib import Path

from pydantic import Field
from pydantic_settings import BaseSettings, SettingsConfigDict


class WorkerSettings(BaseSettings):
    """Where jobs live and how workers run them."""

    model_config = SettingsConfigDict(env_prefix="JETSPH_", extra="ignore")

    data_dir: Path = Field(Path("jetsph-data"), description="Folder of the job database, the job folders "
                           "and the Numba cache.")
    workers: int = Field(1, ge=0, le=256, description="Jobs run at once, each in its own child process [-]; "
                         "0 runs none (an API-only service).")
    threads_per_job: int = Field(0, ge=0, le=1024, description="NUMBA_NUM_THREADS of each job [-]; "
                                 "0: the CPU count divided by `workers`.")
    max_attempts: int = Field(3, ge=1, le=20, description="Starts a job gets when its child process dies "
                              "(killed, out of memory) before it fails [-].")
    lease_s: float = Field(30.0, gt=0, le=3600, description="Lease on a running job, renewed by heartbeat [s]; "
                           "a vanished worker's jobs are recovered once it expires.")
    poll_s: float = Field(0.5, gt=0, le=10, description="Queue poll and heartbeat interval [s].")
    cancel_grace_s: float = Field(3.0, gt=0, le=600, description="Time a stopping child gets to write what "
                                  "it has before it is killed [s].")
    render: bool = Field(True, description="Render images/*.png for each job.")
    warmup: bool = Field(True, description="Compile the engine's kernels (jetsph warmup) when the workers "
                         "start, before they take the first job, instead of in the first job (several minutes on a fresh install).")
    animation: bool = Field(False, description="Also render images/animation.gif (one frame per snapshot) "
                            "for every job; one job asks for it with POST /v1/jobs?animation=true.")
    dask_scheduler: str | None = Field(None, description="Address of a Dask scheduler (tcp://host:port) to run "
                                       "jobs on instead of local child processes (see jobs/dask_executor.py).")
    shared_jobs_dir: Path | None = Field(None, description="Folder of the job folders when it is not "
                                         "data_dir/jobs, e.g. a shared mount every Dask worker sees at this path.")

    @property
    def db_path(self) -> Path:
        """The SQLite job database."""
        return self.data_dir / "jobs.db"

    @property
    def jobs_dir(self) -> Path:
        """The folder holding one folder per job."""
        return self.shared_jobs_dir if self.shared_jobs_dir is not None else self.data_dir / "jobs"

    @property
    def job_threads(self) -> int:
        """NUMBA_NUM_THREADS for each job [-]."""
        return self.threads_per_job or max(1, (os.cpu_count() or 1) // max(1, self.workers))

    @property
    def numba_cache_dir(self) -> Path:
        """Numba's on-disk cache for this engine and Numba version, so warm jobs skip compiling."""
        return self.data_dir / "numba-cache" / f"jetsph-{package_version('jetsph')}-numba-{package_version('numba')}"


def package_version(package: str) -> str:
    """The installed version of `package`, or "dev" when it runs from a source tree."""
    try:
        return metadata.version(package)
    except metadata.PackageNotFoundError:
        return "dev"
