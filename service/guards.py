"""Cross-site guards as ASGI middleware: the Host header must be one the service answers to (DNS
rebinding), and a request body must be declared JSON (415 otherwise).

Why: a browser page on another site may send a "simple" cross-origin POST (text/plain, no preflight)
and a rebound DNS name makes the browser talk to this service under the attacker's host name. A JSON
Content-Type forces a CORS preflight, and the Host check refuses the rebound name."""
from __future__ import annotations

from starlette.types import ASGIApp, Receive, Scope, Send

from service.problems import MEDIA_TYPE
from service.schemas import Problem

LOOPBACK_HOSTS = ("localhost", "127.0.0.1", "::1")
_UNSAFE = frozenset({"POST", "PUT", "PATCH", "DELETE"})


def _host_name(value: str) -> str:
    """The name of a Host header value, without port or IPv6 brackets, lower case."""
    if value.startswith("["):
        return value[1:].partition("]")[0].lower()
    return value.rpartition(":")[0].lower() if value.count(":") == 1 else value.lower()


def is_json_media_type(value: str) -> bool:
    """True for application/json and any application/*+json, parameters ignored."""
    media = value.partition(";")[0].strip().lower()
    return media == "application/json" or (media.startswith("application/") and media.endswith("+json"))


async def _refuse(scope: Scope, send: Send, status: int, title: str, detail: str) -> None:
    body = Problem(title=title, status=status, instance=scope.get("path", ""), detail=detail
                   ).model_dump_json(exclude_none=True).encode()
    await send({"type": "http.response.start", "status": status,
                "headers": [(b"content-type", MEDIA_TYPE.encode()), (b"content-length", str(len(body)).encode())]})
    await send({"type": "http.response.body", "body": body})


class HostCheck:
    """400 unless the Host header names one of `allowed` (names, lower case; "*" allows any)."""

    def __init__(self, app: ASGIApp, allowed: list[str]):
        self.app, self.allowed = app, {a.lower() for a in allowed}

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] == "http" and "*" not in self.allowed:
            host = dict(scope["headers"]).get(b"host", b"").decode("latin-1")
            if _host_name(host) not in self.allowed:
                await _refuse(scope, send, 400, "Bad Request", f"host {host!r} is not served here; allowed: "
                              f"{', '.join(sorted(self.allowed))} (JETSPH_ALLOWED_HOSTS)")
                return
        await self.app(scope, receive, send)


class JsonBodyOnly:
    """415 for a POST/PUT/PATCH/DELETE that carries a body without a JSON Content-Type
    (a body-less request, e.g. POST /v1/jobs/{id}/cancel, needs none)."""

    def __init__(self, app: ASGIApp):
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] == "http" and scope["method"] in _UNSAFE:
            headers = dict(scope["headers"])
            length = headers.get(b"content-length", b"0")
            has_body = b"transfer-encoding" in headers or not length.isdigit() or int(length) > 0
            content_type = headers.get(b"content-type", b"").decode("latin-1")
            if has_body and not is_json_media_type(content_type):
                await _refuse(scope, send, 415, "Unsupported Media Type",
                              f"the body must be JSON (Content-Type: application/json), not {content_type or 'untyped'}")
                return
        await self.app(scope, receive, send)
