"""ASGI middleware: request ids + one JSON log line per request, the upload-size limit and
the security headers, in one pure ASGI layer.

One layer rather than three: each layer is a coroutine call and a wrapped ``send`` per
request, and on a cheap answer (``/healthz``) those wrappers cost as much as the route
(profiled, issue 11).
"""

from __future__ import annotations

import logging
import random
import re
import time
from collections.abc import Callable
from typing import Any

import orjson
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from app import idle_gc, timing
from app.express import Express, admitted, read_body, replay
from app.logqueue import sole_batching_handler
from app.routing import is_json

log = logging.getLogger("aman.access")
_RID_OK = re.compile(r"^[A-Za-z0-9._:-]{1,128}$")
_READS = frozenset({"GET", "HEAD", "OPTIONS"})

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
_CSP = b"content-security-policy"
_CACHE = b"cache-control"
_PAGE_CSP = (_CSP, PAGE_CSP.encode())
_API_CSP = (_CSP, API_CSP.encode())
_NO_STORE = (_CACHE, b"no-store")
_OURS = frozenset(h[0] for h in _ALWAYS) | {_CSP, _CACHE}
_JSON = (b"content-type", b"application/json")
_FOR_JSON = (*_ALWAYS, _API_CSP, _NO_STORE)


def new_request_id() -> str:
    """A fresh request id: 128 random bits as 32 hex digits (a correlation id, not a secret:
    the module's Mersenne Twister, reseeded in every forked worker, rather than ``uuid4``'s
    system call per request)."""
    return f"{random.getrandbits(128):032x}"


def _log_request(line: dict[str, Any]) -> None:
    """One access-log line as JSON, built without the caller lookup of ``Logger.info`` (the
    access log names no source line), and handed straight to the batching handler when that
    is all a record would reach (:func:`app.logqueue.sole_batching_handler`: the line it
    would write, without building the record)."""
    if log.isEnabledFor(logging.INFO):
        msg = orjson.dumps(line).decode()
        handler = sole_batching_handler(log, logging.INFO)
        if handler is not None:
            handler.append_line(msg)
        else:
            log.handle(log.makeRecord(log.name, logging.INFO, __file__, 0, msg, (), None))


def security_headers(headers: list[tuple[bytes, bytes]]) -> list[tuple[bytes, bytes]]:
    """``headers`` with the security headers the answer does not set itself: ``nosniff``,
    ``no-referrer``, no framing, a content security policy (:data:`PAGE_CSP` for HTML pages,
    :data:`API_CSP` otherwise) and ``Cache-Control: no-store`` (API answers are live data and
    may carry what a shared cache must not keep; static assets and pages set theirs)."""
    if len(headers) == 2 and headers[1] == _JSON and headers[0][0] == b"content-length":
        headers.extend(_FOR_JSON)  # the usual answer (Response of JSON): what the loop adds
        return headers
    own = set()
    html = False
    for k, v in headers:
        k = k.lower()
        if k in _OURS:
            own.add(k)
        elif k == b"content-type" and v.startswith(b"text/html"):
            html = True
    if not own:
        headers.extend(_ALWAYS)
    else:
        headers.extend(h for h in _ALWAYS if h[0] not in own)
    if _CSP not in own:
        headers.append(_PAGE_CSP if html else _API_CSP)
    if _CACHE not in own:
        headers.append(_NO_STORE)
    return headers


class _BodyTooLarge(Exception):
    pass


class ServiceMiddleware:
    """Per request, in this order:

    1. assigns ``X-Request-ID`` (echoing a sane client one; kept in the scope's state for
       problem+json answers) and logs the request as one JSON line when it is answered;
    2. refuses a body over the upload limit with a problem+json 413 before it is read into
       memory: a declared ``Content-Length`` over the limit at once, a chunked body as it
       streams, once it passes the limit;
    3. adds the security headers (:func:`security_headers`) to every answer, and
       ``Server-Timing`` to a write that timed phases (where the request's time went:
       app/timing.py);
    4. answers an operation's plain case on its express lane (:mod:`app.express`) when it
       has one, else hands the request (its body replayed if it was read) to the app.
    """

    def __init__(
        self,
        app: ASGIApp,
        max_bytes: Callable[[], int],
        express: dict[tuple[str, str], Express] | None = None,
    ) -> None:
        self.app = app
        self._max_bytes = max_bytes
        self.express = express or {}

    @property
    def max_bytes(self) -> int:
        """The upload limit [bytes], read from settings when first needed (not at import)."""
        return self._max_bytes()

    async def _reject(self, scope: Scope, send: Send) -> None:
        body = orjson.dumps(
            {
                "type": "about:blank",
                "title": "Content Too Large",
                "status": 413,
                "detail": f"request body exceeds AMAN_MAX_UPLOAD_MB ({self.max_bytes} bytes)",
                "instance": scope.get("path"),
                "request_id": scope.get("state", {}).get("request_id"),
            }
        )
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

    async def _express(
        self,
        scope: Scope,
        receive: Receive,
        send: Send,
        lane: Express,
        declared: int,
        authorization: bytes | None,
        content_type: bytes,
    ) -> tuple[bool, Receive]:
        """Answer on ``lane`` (True), or False and the ``receive`` the app reads the request
        from (the messages read here first)."""
        state = getattr(getattr(scope.get("app"), "state", None), "aman", None)
        if (
            state is None or not state.settings.express_lanes or scope.get("root_path")
            or declared > lane.max_body_bytes
            or not is_json(content_type.decode("latin-1"))
            or not admitted(authorization, lane.role, state.settings)
        ):  # fmt: skip
            return False, receive
        body, messages = await read_body(receive, declared)
        answer = None
        if body is not None:
            try:
                answer = lane.answer(state, body)
            except Exception:  # the general path answers it, and reports what went wrong
                answer = None
        if answer is None:
            return False, replay(messages, receive)
        headers = [(b"content-length", str(len(answer)).encode()), _JSON]
        await send({"type": "http.response.start", "status": 200, "headers": headers})
        await send({"type": "http.response.body", "body": answer})
        return True, receive

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        t0 = time.perf_counter()
        lane = self.express.get((scope["method"], scope["path"])) if self.express else None
        # only writes have phases (the live write path); a read, or a computation of an
        # express lane (which times no phases), pays nothing for timing
        phases = None if scope["method"] in _READS or lane is not None else timing.start()
        idle_gc.REQUESTS.begin()
        limit = self.max_bytes
        rid = ""
        declared: int | None = None
        chunked = False
        authorization: bytes | None = None
        content_type = b""
        for k, v in scope.get("headers", ()):
            k = k.lower()
            if k == b"x-request-id":
                rid = v.decode("latin-1")
            # the first of a repeated header, as the route reads it (Starlette's headers.get)
            elif lane is not None and k == b"authorization" and authorization is None:
                authorization = v
            elif lane is not None and k == b"content-type" and not content_type:
                content_type = v
            elif k == b"content-length":
                try:
                    declared = int(v)
                except ValueError:
                    declared = None
            elif k == b"transfer-encoding":
                chunked = True
        if not rid or not _RID_OK.match(rid):
            rid = new_request_id()
        scope.setdefault("state", {})["request_id"] = rid
        rid_header = (b"x-request-id", rid.encode())
        status = 500
        started = False

        async def _send(message: Message) -> None:
            nonlocal status, started
            if message["type"] == "http.response.start":
                status = message["status"]
                started = True
                headers = security_headers(list(message.get("headers", ())))
                headers.append(rid_header)
                if phases is not None and phases.entries:
                    headers.append((b"server-timing", phases.header()))
                message["headers"] = headers
            await send(message)

        # a body of the declared length (the server delivers no more than it), or none (HTTP/1
        # without a length or chunked encoding has no body, RFC 9112 6.3): nothing to count
        counted = chunked or (declared is None and scope.get("http_version", "1.1")[:1] != "1")
        seen = 0

        async def _receive() -> Message:
            nonlocal seen
            message = await receive()
            if message["type"] == "http.request":
                seen += len(message.get("body", b""))
                if seen > limit:
                    raise _BodyTooLarge
            return message

        try:
            if declared is not None and declared > limit:
                await self._reject(scope, _send)
                return
            if lane is not None and declared is not None and not chunked:
                answered, receive = await self._express(scope, receive, _send, lane, declared,
                                                        authorization, content_type)  # fmt: skip
                if answered:
                    return
            await self.app(scope, _receive if counted else receive, _send)
        except _BodyTooLarge:
            if not started:
                await self._reject(scope, _send)
        finally:
            idle_gc.REQUESTS.end()
            _log_request(
                {
                    "event": "request",
                    "method": scope.get("method"),
                    "path": scope.get("path"),
                    "status": status,
                    "duration_ms": round((time.perf_counter() - t0) * 1000, 2),
                    "request_id": rid,
                }
            )
