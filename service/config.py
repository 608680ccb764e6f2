"""Service settings: the worker settings plus limits, auth and CORS, from `JETSPH_*` environment variables."""
from __future__ import annotations

from pathlib import Path
from typing import Annotated

from pydantic import Field, SecretStr, field_validator
from pydantic_settings import NoDecode

from jobs.config import WorkerSettings

WEB_DIR = Path(__file__).resolve().parent.parent / "web"


class Settings(WorkerSettings):
    """Everything `jetsph serve` is configured by."""

    host: str = Field("127.0.0.1", description="Interface to listen on.")
    port: int = Field(8000, ge=0, le=65535, description="TCP port to listen on.")
    max_particles: int = Field(2_000_000, ge=1, description="Largest particle count a job may have [-].")
    max_end_time: float = Field(10.0, gt=0, description="Longest simulated time a job may ask for [s].")
    max_queue: int = Field(1000, ge=1, description="Most jobs queued or running at once [-]; more get 503.")
    max_body_bytes: int = Field(1_048_576, ge=1024, description="Largest request body [bytes]; more get 413.")
    api_key: SecretStr | None = Field(None, description="When set, every /v1 route needs it, as X-API-Key "
                                      "or as an Authorization: Bearer token.")
    cors_origins: Annotated[list[str], NoDecode] = Field(
        default_factory=list, description="Origins allowed by CORS (comma separated in the environment).")
    web_dir: Path = Field(WEB_DIR, description="Folder of the web page served at / (when present).")

    @field_validator("cors_origins", mode="before")
    @classmethod
    def _split(cls, value: object) -> object:
        return [o.strip() for o in value.split(",") if o.strip()] if isinstance(value, str) else value

    @field_validator("api_key", mode="before")
    @classmethod
    def _blank_is_none(cls, value: object) -> object:
        return None if value == "" else value
