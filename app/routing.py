"""The route class of every API operation: JSON bodies bounded, decoded and validated off the
event loop.

FastAPI decodes a JSON body (``json.loads``) and validates it against the operation's model on
the event loop, before the handler runs in the thread pool even when the handler is ``def``:
one 54 MB body froze every other request of the process for minutes. :class:`AmanRoute`

1. bounds the body in bytes (the body model's ``MAX_BODY_BYTES``, else
   :data:`app.schemas.limits.DEFAULT_BODY_BYTES`): a declared ``Content-Length`` over it is a
   413 before a byte is read, a chunked body is cut off once it passes it;
2. decodes it with orjson in a worker thread (on the loop for a body of at most
   :data:`INLINE_BODY_BYTES`: less work than the hop to the thread pool and back), refusing
   NaN / Infinity (not JSON; the standard library accepts them), numbers that overflow a
   double and nesting deeper than :data:`~app.schemas.limits.MAX_JSON_DEPTH`, each a 422
   naming where in the document;
3. validates it against the model in the same thread and hands FastAPI the model instance,
   which FastAPI's own validation then accepts as it is (pydantic does not revalidate
   instances). A body model may offer ``validate_fast(doc)``: an instance for a document of
   its common, simple form, checked column-wise, or None to let pydantic validate (and name
   what is wrong).

Errors found in the thread are kept until FastAPI's own dependency solving reaches the body:
authentication still answers first (a request without a key is a 401 whatever its body),
then ``app.errors`` reports the kept errors.

Written here because neither FastAPI nor Starlette offers decoding or validating off the loop;
the hooks used (``APIRoute.get_route_handler``, ``Request._json``) are the ones FastAPI's
"Custom Request and APIRoute class" documentation shows.
"""

from __future__ import annotations

import inspect
import json
import re
from collections.abc import Callable, Coroutine
from dataclasses import dataclass
from typing import Any, get_type_hints

import numpy as np
import orjson
from fastapi import params
from fastapi.exceptions import RequestValidationError
from fastapi.routing import APIRoute
from fastapi.security.base import SecurityBase
from starlette.concurrency import run_in_threadpool
from starlette.requests import Request
from starlette.responses import Response

from app.errors import DEFERRED_BODY_ERROR, AppError, ContentTooLarge
from app.schemas.limits import DEFAULT_BODY_BYTES, MAX_JSON_DEPTH

# Bodies up to this size are decoded and validated on the event loop [bytes]: about a
# millisecond of work at most, where the hop to the thread pool and back costs a tenth of that
# in CPU and a scheduling round trip in latency (issue 11, profiled).
INLINE_BODY_BYTES = 16 * 1024

# Up to where in a refused body its JSON path is worked out for the message [bytes]: beyond,
# the message gives the line and column only (the scan is Python, a few MB/s).
_LOCATE_LIMIT = 4 * 1024 * 1024
_TOKEN = re.compile(rb'"(?:[^"\\]|\\.)*"|[\[\]{},]')


# Stands in for a body refused in the thread: bytes, which no model validates (an instance of
# a class of ours would validate "from attributes" into a model whose fields all have
# defaults); every JSON body of the API is a model (tests/app/test_limits.py checks).
_REFUSED = b"\x00refused in the worker thread\x00"


@dataclass
class _Decoded:
    value: Any
    error: Exception | None = None


def json_path_at(body: bytes, pos: int) -> list[str | int]:
    """The keys and indices leading to byte ``pos`` of a (possibly broken) JSON document."""
    stack: list[list[Any]] = []  # [kind, key or index, expecting a key]
    for m in _TOKEN.finditer(body, 0, pos):
        tok = m.group()
        c = tok[:1]
        if c == b"{":
            stack.append(["o", None, True])
        elif c == b"[":
            stack.append(["a", 0, False])
        elif c in b"}]":
            if stack:
                stack.pop()
        elif c == b",":
            if stack and stack[-1][0] == "a":
                stack[-1][1] += 1
            elif stack:
                stack[-1][2] = True
        elif stack and stack[-1][0] == "o" and stack[-1][2]:
            try:
                stack[-1][1] = json.loads(tok)
            except ValueError:
                stack[-1][1] = tok.decode("utf-8", "replace").strip('"')
            stack[-1][2] = False
    return [s[1] for s in stack if s[1] is not None]


def _decode_error(body: bytes, exc: orjson.JSONDecodeError) -> RequestValidationError:
    pos = exc.pos
    where = f"line {exc.lineno}, column {exc.colno}"
    ahead = body[pos : pos + 9].lstrip(b"-+")
    if ahead.startswith((b"NaN", b"Infinity", b"nan", b"inf")):
        msg = f"NaN and Infinity are not JSON numbers ({where}); send a finite number"
    elif "infinity when parsed" in exc.msg:
        msg = f"the number is too large for a double ({where}); send a finite number"
    elif "depth limit" in exc.msg or "recursion" in exc.msg:
        msg = f"the document is nested deeper than {MAX_JSON_DEPTH} levels ({where})"
    elif "UTF-8" in exc.msg or "utf-8" in exc.msg:
        msg = f"the body is not UTF-8 text ({where})"
    else:
        msg = f"not valid JSON: {exc.msg.split(':')[0]} ({where})"
    loc: list[str | int] = ["body"]
    if pos <= _LOCATE_LIMIT:
        loc += json_path_at(body, pos)
    return RequestValidationError([{"type": "json_invalid", "loc": tuple(loc), "msg": msg}])


def too_deep(doc: Any, limit: int = MAX_JSON_DEPTH) -> list[str | int] | None:
    """The path to the first container of ``doc`` nested deeper than ``limit``, or None."""

    def walk(obj: Any, depth: int) -> list[str | int] | None:
        items: Any
        if isinstance(obj, dict):
            items = obj.items()
        elif isinstance(obj, list):
            items = enumerate(obj)
        else:
            return None
        if depth > limit:
            return []
        for k, v in items:
            if isinstance(v, dict | list):
                p = walk(v, depth + 1)
                if p is not None:
                    return [k, *p]
        return None

    return walk(doc, 1)


_NOT_STRUCTURE = bytes(c for c in range(256) if c not in b'"[]{}')
_STEP = np.zeros(256, dtype=np.int32)
_STEP[[ord("["), ord("{")]] = 1
_STEP[[ord("]"), ord("}")]] = -1


def nested_deeper_than(body: bytes, limit: int = MAX_JSON_DEPTH) -> bool:
    """Whether the valid JSON document ``body`` nests containers deeper than ``limit`` (the
    outermost at depth 1).

    On the bytes, in a few C-speed passes: escaped backslashes and quotes dropped, then all
    but quotes and brackets, then the strings (in the usual case, strings without brackets:
    pairs of adjacent quotes); the depth is the running sum over the bracket structure left.
    A few per cent of a Python walk over every value (which took as long as validating a
    100-point wind query).
    """
    if b"\\" in body:
        body = body.replace(b"\\\\", b"").replace(b'\\"', b"")
    bare = body.translate(None, _NOT_STRUCTURE)
    if len(bare) - bare.count(b'"') <= limit:  # not even that many brackets
        return False
    flat = bare.replace(b'""', b"")
    if b'"' in flat:  # some string holds a bracket: drop the strings one by one
        flat = b"".join(bare.split(b'"')[::2])
    depth = np.cumsum(_STEP[np.frombuffer(flat, dtype=np.uint8)])
    return bool(depth.max(initial=0) > limit)


def decode_and_validate(
    body: bytes,
    validate: Callable[[Any], Any] | None,
    from_bytes: Callable[[bytes], Any] | None = None,
) -> _Decoded:
    """Decode ``body`` (orjson) and validate it with ``validate``; errors are returned, not
    raised (they are reported once authentication has passed). A model's
    ``validate_json_fast(body)`` (``from_bytes``) is tried first: an instance for a body of
    its plain form, read without decoding into Python objects, of that form's depth (no
    nesting scan), or None to decode and validate as below.

    The nesting is checked after the model accepted the document: a typed field refuses a
    nested value at once, and a document over a list limit is refused without scanning it;
    a document of a model's simple form (``validate_fast``) has that form's depth, declared
    as the model's ``FAST_FORM_DEPTH``, and needs no scan when that is within the limit.
    """
    if from_bytes is not None and (plain := from_bytes(body)) is not None:
        return _Decoded(plain)
    try:
        doc = orjson.loads(body)
    except orjson.JSONDecodeError as exc:
        return _Decoded(_REFUSED, _decode_error(body, exc))
    value = doc
    depth_known = False
    if validate is not None:
        try:
            value = validate(doc)
        except (RequestValidationError, AppError) as exc:
            return _Decoded(_REFUSED, exc)
        if isinstance(value, _Shallow):
            value, depth_known = value.value, True
    if not depth_known and nested_deeper_than(body):
        deep = too_deep(doc) or []  # where, walking the document (only for the message)
        msg = f"the document is nested deeper than {MAX_JSON_DEPTH} levels"
        loc = ("body", *deep)
        err = RequestValidationError([{"type": "json_invalid", "loc": loc, "msg": msg}])
        return _Decoded(_REFUSED, err)
    return _Decoded(value)


def is_json(content_type: str | None) -> bool:
    """Whether the media type is JSON (``application/json`` or ``application/*+json``)."""
    if not content_type:
        return False
    media = content_type.split(";", 1)[0].strip().lower()
    return media.startswith("application/") and (
        media == "application/json" or media.endswith("+json")
    )


class AmanRoute(APIRoute):
    """An APIRoute whose JSON body is bounded, decoded and validated off the event loop.

    ``max_body_bytes``: the body model's ``MAX_BODY_BYTES``, else the default. Checked here
    rather than with FastAPI's ``max_body_size``, whose Starlette responder replaces the
    answer to a declared oversized body by a plain-text 413 (this one is problem+json and
    names the limit).
    """

    def __init__(self, path: str, endpoint: Callable[..., Any], **kwargs: Any) -> None:
        super().__init__(path, endpoint, **kwargs)
        field = self.body_field
        annotation = getattr(getattr(field, "field_info", None), "annotation", None)
        self.max_body_bytes: int | None = None
        if field is not None and not isinstance(field.field_info, params.Form):
            self.max_body_bytes = int(getattr(annotation, "MAX_BODY_BYTES", DEFAULT_BODY_BYTES))

    def get_route_handler(self) -> Callable[[Request], Coroutine[Any, Any, Response]]:
        """FastAPI's handler, after the body was read within its limit, decoded and validated
        in a worker thread."""
        handler = super().get_route_handler()
        field = self.body_field
        if field is None:
            lean_no_body = _lean_handler(self)
            if lean_no_body is None:
                return handler

            async def without_body(request: Request) -> Response:
                return await lean_no_body(request, None)

            return without_body
        if isinstance(field.field_info, params.Form):
            return handler
        validate = None if self._embed_body_fields else _validator(field)
        from_bytes = (
            None
            if self._embed_body_fields
            else getattr(field.field_info.annotation, "validate_json_fast", None)
        )
        limit = int(getattr(field.field_info.annotation, "MAX_BODY_BYTES", DEFAULT_BODY_BYTES))

        async def off_loop(request: Request) -> Response:
            declared = request.headers.get("content-length", "")
            if declared.isdigit() and int(declared) > limit:
                raise ContentTooLarge(limit)
            if is_json(request.headers.get("content-type")):
                body = await _read(request, limit)
                if len(body) <= INLINE_BODY_BYTES:
                    decoded = decode_and_validate(body, validate, from_bytes) if body else None
                else:
                    decoded = await run_in_threadpool(
                        decode_and_validate, body, validate, from_bytes
                    )
                if decoded is not None:
                    if decoded.error is None and lean is not None:
                        return await lean(request, decoded.value)
                    request._json = decoded.value
                    if decoded.error is not None:
                        request.scope.setdefault("state", {})[DEFERRED_BODY_ERROR] = decoded.error
            return await handler(request)

        lean = _lean_handler(self)
        return off_loop


LeanHandler = Callable[[Request, Any], Coroutine[Any, Any, Response]]


def _lean_handler(route: APIRoute) -> LeanHandler | None:
    """For an operation of the simplest shape — a JSON body or none, maybe the ``Request``,
    and dependencies that take only the ``Request`` and security schemes (``HTTPBearer``) and
    are plain ``async def`` — that answers a ``Response`` itself: a handler that calls the
    dependencies and the endpoint directly with a body validated already (None without a
    body), or None.

    What FastAPI's request handler does for such an operation, without its general dependency
    solving (a third of the CPU of a 100-point wind query, issue 11, profiled). Only for a
    body accepted off the loop: any refused body goes through FastAPI's handler, which reports
    it as ever; the dependencies' exceptions (401, 403) propagate as they do from FastAPI's.
    The operation stays FastAPI's for everything else (OpenAPI, dependency overrides are not
    used by this app).
    """
    d = route.dependant
    if (
        d.path_params or d.query_params or d.header_params or d.cookie_params
        or len(d.body_params) > 1 or route._embed_body_fields
        or d.response_param_name or d.background_tasks_param_name
        or d.security_scopes_param_name or d.websocket_param_name
        or d.http_connection_param_name or d.call is None
    ):  # fmt: skip
        return None
    try:
        returns = get_type_hints(d.call).get("return")
    except (NameError, TypeError):
        return None
    if not (isinstance(returns, type) and issubclass(returns, Response)):
        return None
    deps: list[tuple[str, Callable[..., Any], str | None, list[tuple[str, Any]]]] = []
    for sub in d.dependencies:
        if not _plain_async(sub) or sub.name is None or sub.call is None:
            return None
        schemes: list[tuple[str, Any]] = []
        for s in sub.dependencies:
            if not isinstance(s.call, SecurityBase) or s.dependencies or s.name is None:
                return None
            schemes.append((s.name, s.call))
        deps.append((sub.name, sub.call, sub.request_param_name, schemes))
    endpoint = d.call
    body_name = d.body_params[0].name if d.body_params else None
    request_name = d.request_param_name
    is_async = inspect.iscoroutinefunction(endpoint)

    async def lean(request: Request, body: Any) -> Response:
        values: dict[str, Any] = {}
        for name, call, req_name, schemes in deps:
            kwargs = {n: await scheme(request) for n, scheme in schemes}
            if req_name is not None:
                kwargs[req_name] = request
            values[name] = await call(**kwargs)
        if body_name is not None:
            values[body_name] = body
        if request_name is not None:
            values[request_name] = request
        if is_async:
            response: Response = await endpoint(**values)
        else:
            response = await run_in_threadpool(endpoint, **values)
        return response

    return lean


def _plain_async(d: Any) -> bool:
    """Whether the dependency ``d`` is an ``async def`` taking at most the request and
    security schemes (nothing else FastAPI would have to parse or clean up after)."""
    return bool(
        inspect.iscoroutinefunction(d.call)
        and not (d.path_params or d.query_params or d.header_params or d.cookie_params)
        and not d.body_params
        and not (d.response_param_name or d.background_tasks_param_name)
        and not (d.security_scopes_param_name or d.websocket_param_name)
        and not d.http_connection_param_name
    )


async def _read(request: Request, limit: int) -> bytes:
    """The body, refused (413) as soon as more than ``limit`` bytes arrived (chunked bodies
    declare no length)."""
    chunks = []
    n = 0
    async for chunk in request.stream():
        n += len(chunk)
        if n > limit:
            raise ContentTooLarge(limit)
        chunks.append(chunk)
    body = b"".join(chunks)
    request._body = body  # what FastAPI reads next
    return body


@dataclass
class _Shallow:
    """A body validated in its model's simple form, nested no deeper than the limit."""

    value: Any


def _validator(field: Any) -> Callable[[Any], Any]:
    model = field.field_info.annotation
    fast: Callable[[Any], Any] | None = getattr(model, "validate_fast", None)
    # the simple form's nesting (validate_fast checks every value's type): within the limit,
    # a document it accepts needs no scan of its bytes
    shallow = int(getattr(model, "FAST_FORM_DEPTH", MAX_JSON_DEPTH + 1)) <= MAX_JSON_DEPTH

    def validate(doc: Any) -> Any:
        if fast is not None and (value := fast(doc)) is not None:
            return _Shallow(value) if shallow else value
        value, errors = field.validate(doc, {}, loc=("body",))
        if errors:
            raise RequestValidationError(errors)
        return value

    return validate
