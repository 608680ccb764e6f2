"""The web page: static files from the web folder at `/`, answering GET and HEAD only and never under
the API's /v1/, so that a method an API path lacks (e.g. GET /v1/estimate) still gets the API's own 405
(with its Allow header) instead of the file server's 404."""
from __future__ import annotations

from pathlib import Path

from starlette.routing import Match, Mount
from starlette.staticfiles import StaticFiles
from starlette.types import Scope

API = "/v1/"


class WebMount(Mount):
    """A catch-all static mount that steps aside for the API's paths and for methods other than GET and HEAD."""

    def __init__(self, directory: Path):
        super().__init__("/", app=StaticFiles(directory=directory, html=True), name="web")

    def matches(self, scope: Scope) -> tuple[Match, Scope]:
        if scope["type"] == "http" and (scope["method"] not in ("GET", "HEAD") or scope["path"].startswith(API)):
            return Match.NONE, {}
        return super().matches(scope)
