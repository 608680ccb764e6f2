"""Every error as JSON problem details (RFC 9457): our own ProblemError, HTTP errors, request validation
errors (with each bad field) and unexpected exceptions (500, logged)."""
from __future__ import annotations

import logging
import re
from http import HTTPStatus
from typing import Any

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse
from starlette.exceptions import HTTPException as StarletteHTTPException

from service.schemas import FieldError, Problem

MEDIA_TYPE = "application/problem+json"
_METHODS = {"GET", "PUT", "POST", "DELETE", "OPTIONS", "HEAD", "PATCH", "TRACE"}
log = logging.getLogger("jetsph.service")


class ProblemError(Exception):
    """Raise in a route to answer with a problem; `errors` lists bad fields (422)."""

    def __init__(self, status: int, detail: str | None = None, *, errors: list[dict[str, str]] | None = None,
                 headers: dict[str, str] | None = None, extra: dict[str, Any] | None = None):
        super().__init__(detail or HTTPStatus(status).phrase)
        self.status, self.detail, self.errors, self.headers, self.extra = status, detail, errors, headers, extra


def problem_response(request: Request, status: int, detail: str | None = None, *,
                     errors: list[dict[str, str]] | None = None, headers: dict[str, str] | None = None,
                     extra: dict[str, Any] | None = None) -> JSONResponse:
    """A problem-details response for `request`; `extra`: further Problem fields (e.g. the estimate)."""
    body = Problem(title=HTTPStatus(status).phrase, status=status, detail=detail, instance=request.url.path,
                   errors=None if errors is None else [FieldError(**e) for e in errors], **(extra or {}))
    return JSONResponse(body.model_dump(exclude_none=True), status_code=status, headers=headers,
                        media_type=MEDIA_TYPE)


def _allowed(request: Request) -> str:
    """Every method the published API allows on the request's path (Starlette names only one route's)."""
    methods: set[str] = set()
    for template, operations in request.app.openapi()["paths"].items():
        pattern = "[^/]+".join(re.escape(part) for part in re.split(r"\{[^}]+\}", template))
        if re.fullmatch(pattern, request.url.path):
            methods |= {m.upper() for m in operations if m.upper() in _METHODS}
    if "GET" in methods:
        methods.add("HEAD")  # service.head answers HEAD wherever GET works
    return ", ".join(sorted(methods))


def _field(loc: tuple) -> str:
    return ".".join(str(p) for p in loc) or "(root)"


def install(app: FastAPI) -> None:
    """Register the problem-details exception handlers on `app`."""

    @app.exception_handler(ProblemError)
    async def _problem(request: Request, exc: ProblemError) -> JSONResponse:
        return problem_response(request, exc.status, exc.detail, errors=exc.errors, headers=exc.headers,
                                extra=exc.extra)

    @app.exception_handler(StarletteHTTPException)
    async def _http(request: Request, exc: StarletteHTTPException) -> JSONResponse:
        detail = None if exc.detail == HTTPStatus(exc.status_code).phrase else str(exc.detail)
        headers = dict(getattr(exc, "headers", None) or {})
        if exc.status_code == 405:
            headers["Allow"] = _allowed(request)
        return problem_response(request, exc.status_code, detail, headers=headers or None)

    @app.exception_handler(RequestValidationError)
    async def _invalid(request: Request, exc: RequestValidationError) -> JSONResponse:
        errors = [{"field": _field(tuple(e["loc"])), "reason": e["msg"]} for e in exc.errors()]
        return problem_response(request, 422, "The request is invalid.", errors=errors)

    @app.exception_handler(Exception)
    async def _unexpected(request: Request, exc: Exception) -> JSONResponse:
        log.exception("unhandled error on %s %s", request.method, request.url.path)
        return problem_response(request, 500, "Internal error; see the service log.")
