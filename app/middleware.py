"""ASGI middleware: request ids + one JSON log line per request, and the upload-size limit."""

from __future__ import annotations

import json
import logging
import re
import time
import uuid
from collections.abc import Callable
from typing import Any

from starlette.types import ASGIApp, Message, Receive, Scope, Send

log = logging.getLogger("aman.access")
_RID_OK = re.compile(r"^[A-Za-z0-9._:-]{1,128}$")


class RequestLogMiddleware:
    """Assigns ``X-Request-ID`` (echoing a sane client one) and logs each request as JSON."""

    def __init__(self, app: ASGIApp) -> None:
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        headers = {k.decode().lower(): v.decode("latin-1") for k, v in scope.get("headers", [])}
        rid = headers.get("x-request-id", "")
        if not _RID_OK.match(rid):
            rid = uuid.uuid4().hex
        scope.setdefault("state", {})["request_id"] = rid
        status = {"code": 500}
        t0 = time.perf_counter()

        async def _send(message: Message) -> None:
            if message["type"] == "http.response.start":
                status["code"] = message["status"]
                message.setdefault("headers", [])
                message["headers"] = [
                    *message["headers"],
                    (b"x-request-id", rid.encode()),
                ]
            await send(message)

        try:
            await self.app(scope, receive, _send)
        finally:
            line: dict[str, Any] = {
                "event": "request",
                "method": scope.get("method"),
                "path": scope.get("path"),
                "status": status["code"],
                "duration_ms": round((time.perf_counter() - t0) * 1000, 2),
                "request_id": rid,
            }
            log.info(json.dumps(line))


class _BodyTooLarge(Exception):
    pass


class UploadLimitMiddleware:
    """Refuses bodies over the limit with 413 before they are read into memory.

    A declared ``Content-Length`` over the limit is refused at once; a body without one
    (chunked) is counted as it streams and cut off when it passes the limit.
    """

    def __init__(self, app: ASGIApp, max_bytes: Callable[[], int]) -> None:
        self.app = app
        self._max_bytes = max_bytes

    @property
    def max_bytes(self) -> int:
        """The limit [bytes], read from settings when first needed (not at import)."""
        return self._max_bytes()

    async def _reject(self, scope: Scope, send: Send) -> None:
        body = json.dumps(
            {
                "type": "about:blank",
                "title": "Content Too Large",
                "status": 413,
                "detail": f"request body exceeds AMAN_MAX_UPLOAD_MB ({self.max_bytes} bytes)",
                "instance": scope.get("path"),
                "request_id": scope.get("state", {}).get("request_id"),
            }
        ).encode()
        await send(
            {
                "type": "http.response.start",
                "status": 413,
                "headers": [
                    (b"content-type", b"application/problem+json"),
                    (b"content-length", str(len(body)).encode()),
                    (b"connection", b"close"),
                ],
            }
        )
        await send({"type": "http.response.body", "body": body})

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        limit = self.max_bytes
        for k, v in scope.get("headers", []):
            if k.lower() == b"content-length":
                try:
                    declared = int(v)
                except ValueError:
                    declared = 0
                if declared > limit:
                    await self._reject(scope, send)
                    return
        seen = {"n": 0, "started": False}

        async def _receive() -> Message:
            message = await receive()
            if message["type"] == "http.request":
                seen["n"] += len(message.get("body", b""))
                if seen["n"] > limit:
                    raise _BodyTooLarge
            return message

        async def _send(message: Message) -> None:
            if message["type"] == "http.response.start":
                seen["started"] = True
            await send(message)

        try:
            await self.app(scope, _receive, _send)
        except _BodyTooLarge:
            if not seen["started"]:
                await self._reject(scope, send)


# Pages (Swagger UI, ReDoc, the timeline) load everything from this service (app/routes/pages.py):
# scripts only from files of 'self', never inline. Styles may be inline: Swagger UI sets style
# attributes and ReDoc injects <style> elements (styled-components) at run time. ReDoc's search
# runs in a worker it starts from a blob: URL; the favicon of ReDoc's footer is a data: image.
PAGE_CSP = (
    "default-src 'self'; script-src 'self'; style-src 'self' 'unsafe-inline'; "
    "img-src 'self' data:; font-src 'self'; connect-src 'self'; worker-src 'self' blob:; "
    "object-src 'none'; base-uri 'none'; form-action 'self'; frame-ancestors 'none'"
)
# API answers are data, never a document to render (OWASP REST Security cheat sheet).
API_CSP = "default-src 'none'; frame-ancestors 'none'"

_ALWAYS = (
    (b"x-content-type-options", b"nosniff"),
    (b"referrer-policy", b"no-referrer"),
    (b"x-frame-options", b"DENY"),
)


class SecurityHeadersMiddleware:
    """Security headers on every answer: ``nosniff``, ``no-referrer``, no framing, a content
    security policy (:data:`PAGE_CSP` for HTML pages, :data:`API_CSP` otherwise) and
    ``Cache-Control: no-store`` where the route set no caching of its own (API answers are
    live data and may carry what a shared cache must not keep; static assets set theirs)."""

    def __init__(self, app: ASGIApp) -> None:
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return

        async def _send(message: Message) -> None:
            if message["type"] == "http.response.start":
                headers = list(message.get("headers", []))
                names = {k.lower() for k, _ in headers}
                html = any(
                    k.lower() == b"content-type" and v.startswith(b"text/html") for k, v in headers
                )
                headers.extend(h for h in _ALWAYS if h[0] not in names)
                if b"content-security-policy" not in names:
                    csp = PAGE_CSP if html else API_CSP
                    headers.append((b"content-security-policy", csp.encode()))
                if b"cache-control" not in names:
                    headers.append((b"cache-control", b"no-store"))
                message["headers"] = headers
            await send(message)

        await self.app(scope, receive, _send)
