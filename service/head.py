"""HEAD wherever GET works (RFC 9110 §9.3.2), as ASGI middleware: a HEAD request runs as the GET it
mirrors and gets that GET's status and headers without the body. A streamed GET (the events stream)
is told the client left once its headers are out, so it ends instead of streaming to nobody."""
from __future__ import annotations

from starlette.types import ASGIApp, Message, Receive, Scope, Send


class HeadAsGet:
    """Answer HEAD by running GET and dropping the body."""

    def __init__(self, app: ASGIApp):
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http" or scope["method"] != "HEAD":
            await self.app(scope, receive, send)
            return
        headers_sent = False

        async def head_receive() -> Message:
            if headers_sent:
                return {"type": "http.disconnect"}
            return await receive()

        async def head_send(message: Message) -> None:
            nonlocal headers_sent
            if message["type"] == "http.response.start":
                await send(message)
                await send({"type": "http.response.body", "body": b"", "more_body": False})
                headers_sent = True

        await self.app({**scope, "method": "GET"}, head_receive, head_send)
