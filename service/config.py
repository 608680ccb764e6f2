"""Service settings: the worker settings plus limits, auth and CORS, from `JETSPH_*` environment variables."""
from __future__ import annotations

from pathlib import Path
from typing import Annotated

import psutil
from pydantic import Field, SecretStr, field_validator
from pydantic_settings import NoDecode

from jobs.config import WorkerSettings
from service.guards import LOOPBACK_HOSTS

WEB_DIR = Path(__file__).resolve().parent.parent / "web"


class Settings(WorkerSettings):
    """Everything `jetsph serve` is configured by."""

    host: str = Field("127.0.0.1", description="Interface to listen on.")
    port: int = Field(8000, ge=0, le=65535, description="TCP port to listen on.")
    max_particles: int = Field(2_000_000, ge=1, description="Largest particle count a job may have [-].")
    max_end_time: float = Field(10.0, gt=0, description="Longest simulated time a job may ask for [s].")
    max_outputs: int = Field(10_000, ge=1, description="Most result.h5 snapshots a job may write "
                             "(end_time / output_interval + 1) [-].")
    max_samples: int = Field(500_000, ge=1, description="Most timeseries.csv rows a job may sample "
                             "(20 per output interval) [-].")
    max_steps: int = Field(10_000_000, ge=1, description="Most time steps a job may need at its CFL time step [-].")
    max_wall_s: float = Field(86_400.0, gt=0, description="Longest estimated stepping wall time of a job [s].")
    max_memory_bytes: int = Field(default_factory=lambda: int(0.8 * psutil.virtual_memory().total), ge=1,
                                  description="Largest estimated peak memory of a job [bytes]; default 80 % "
                                  "of this machine's RAM.")
    max_disk_bytes: int = Field(50_000_000_000, ge=1, description="Largest estimated size of a job's files [bytes].")
    throughput: float = Field(500_000.0, gt=0, description="Particle-steps per second [1/s] the wall-time "
                              "estimate assumes until finished jobs have measured it.")
    allowed_hosts: Annotated[list[str], NoDecode] = Field(
        default_factory=list, description="Host names the service answers to besides loopback and `host` "
        "(comma separated in the environment; * for any), against DNS rebinding.")
    max_queue: int = Field(1000, ge=1, description="Most jobs queued or running at once [-]; more get 503.")
    max_body_bytes: int = Field(1_048_576, ge=1024, description="Largest request body [bytes]; more get 413.")
    api_key: SecretStr | None = Field(None, description="When set, every /v1 route needs it, as X-API-Key "
                                      "or as an Authorization: Bearer token.")
    cors_origins: Annotated[list[str], NoDecode] = Field(
        default_factory=list, description="Origins allowed by CORS (comma separated in the environment).")
    web_dir: Path = Field(WEB_DIR, description="Folder of the web page served at / (when present).")

    @property
    def served_hosts(self) -> list[str]:
        """Host header names accepted: loopback, the listening interface when it is a name or address
        (not a wildcard) and `allowed_hosts`."""
        own = [] if self.host in ("0.0.0.0", "::", "") else [self.host]
        return [*LOOPBACK_HOSTS, *own, *self.allowed_hosts]

    @property
    def beyond_loopback(self) -> bool:
        """True when the service listens on an interface other hosts can reach."""
        return self.host not in LOOPBACK_HOSTS

    @field_validator("cors_origins", "allowed_hosts", mode="before")
    @classmethod
    def _split(cls, value: object) -> object:
        return [o.strip() for o in value.split(",") if o.strip()] if isinstance(value, str) else value

    @field_validator("api_key", mode="before")
    @classmethod
    def _blank_is_none(cls, value: object) -> object:
        return None if value == "" else value
