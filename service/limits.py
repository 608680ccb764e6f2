"""Request body size cap as ASGI middleware: 413 (problem details) for a declared or streamed body over it.

The rest of a refused body is read and dropped (up to DRAIN_FACTOR times the cap) before answering, so
the client, still uploading, gets the 413 instead of a reset connection."""
from __future__ import annotations

from starlette.types import ASGIApp, Message, Receive, Scope, Send

from service.problems import MEDIA_TYPE
from service.schemas import Problem

DRAIN_FACTOR = 16


class _TooLarge(Exception):
    """Raised from `receive` once the body passes the cap; args[0]: whether more body follows."""


class BodyLimit:
    """Refuse request bodies larger than `max_bytes`, whether announced by Content-Length or streamed."""

    def __init__(self, app: ASGIApp, max_bytes: int):
        self.app, self.max_bytes = app, max_bytes

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        length = dict(scope["headers"]).get(b"content-length")
        if length is not None and length.isdigit() and int(length) > self.max_bytes:
            await self._reject(scope, receive, send)
            return
        seen = 0
        started = False

        async def counting_receive() -> Message:
            nonlocal seen
            message = await receive()
            if message["type"] == "http.request":
                seen += len(message.get("body", b""))
                if seen > self.max_bytes:
                    raise _TooLarge(message.get("more_body", False))
            return message

        async def tracking_send(message: Message) -> None:
            nonlocal started
            started = started or message["type"] == "http.response.start"
            await send(message)

        try:
            await self.app(scope, counting_receive, tracking_send)
        except _TooLarge as exc:
            if started:
                raise
            await self._reject(scope, receive, send, more_body=exc.args[0])

    async def _reject(self, scope: Scope, receive: Receive, send: Send, *, more_body: bool = True) -> None:
        dropped = 0
        while more_body and dropped <= DRAIN_FACTOR * self.max_bytes:
            message = await receive()
            dropped += len(message.get("body", b""))
            more_body = message["type"] == "http.request" and message.get("more_body", False)
        body = Problem(title="Content Too Large", status=413, instance=scope.get("path", ""),
                       detail=f"the request body exceeds {self.max_bytes} bytes (JETSPH_MAX_BODY_BYTES)"
                       ).model_dump_json(exclude_none=True).encode()
        await send({"type": "http.response.start", "status": 413,
                    "headers": [(b"content-type", MEDIA_TYPE.encode()), (b"content-length", str(len(body)).encode())]})
        await send({"type": "http.response.body", "body": body})
