"""RFC 9457 problem details for every error the service answers, and the one mapping from
domain exceptions to HTTP statuses (domain packages never know about HTTP)."""

from __future__ import annotations

import logging
import re
from http import HTTPStatus
from typing import Any

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse
from pydantic import BaseModel, Field
from sqlalchemy.exc import IntegrityError
from starlette.exceptions import HTTPException as StarletteHTTPException
from starlette.middleware.body_limit import MAX_BODY_SIZE_SCOPE_KEY

from app.schemas.ids import PATTERN_HELP, bad_character
from planner.errors import (
    FlyAroundError,
    InfeasibleTimeError,
    PathGeometryError,
    PlannerError,
    SchedulingError,
    UnknownAircraftError,
)
from radar_analysis.errors import RadarAnalysisError
from weather.errors import WeatherError

log = logging.getLogger("aman.errors")

PROBLEM_JSON = "application/problem+json"


class ProblemItem(BaseModel):
    """One offending input: where (``loc``) and why (``msg``)."""

    loc: list[str | int]
    msg: str


class Problem(BaseModel):
    """RFC 9457 problem details."""

    type: str = Field(default="about:blank", description="A URI reference naming the problem.")
    title: str
    status: int
    detail: str | None = None
    instance: str | None = None
    request_id: str | None = None
    errors: list[ProblemItem] | None = None

    model_config = {"extra": "allow"}


class AppError(Exception):
    """Errors raised by the HTTP layer itself (not found, conflict, ...)."""

    status = 400
    headers: dict[str, str] | None = None

    def __init__(
        self,
        detail: str,
        *,
        loc: tuple[str | int, ...] | None = None,
        extra: dict[str, Any] | None = None,
    ) -> None:
        super().__init__(detail)
        self.detail = detail
        self.loc = loc
        self.extra = extra or {}


class NotFound(AppError):
    """The resource does not exist."""

    status = 404


class Conflict(AppError):
    """The request conflicts with the current state."""

    status = 409


class Unprocessable(AppError):
    """Well-formed but semantically invalid input."""

    status = 422


class ContentTooLarge(AppError):
    """The request body is over the operation's limit."""

    status = 413

    def __init__(self, limit: int) -> None:
        super().__init__(
            f"the request body is too large: this operation takes at most {limit} bytes "
            f"({limit / 1048576:g} MB)",
            loc=("body",),
            extra={"max_body_bytes": limit},
        )


class UnsupportedMediaType(AppError):
    """The body's media type is not accepted here."""

    status = 415


# The one mapping from domain error types to statuses; most specific first.
DOMAIN_STATUS: list[tuple[type[Exception], int]] = [
    (InfeasibleTimeError, 422),
    (UnknownAircraftError, 422),
    (PathGeometryError, 422),
    (SchedulingError, 422),
    (FlyAroundError, 422),
    (PlannerError, 422),
    (WeatherError, 422),
    (RadarAnalysisError, 422),
]

# Any status -> documented problem response, for the OpenAPI document.
ERROR_RESPONSES: dict[int | str, dict[str, Any]] = {
    code: {
        "model": Problem,
        "description": HTTPStatus(code).phrase,
        "content": {PROBLEM_JSON: {"schema": {"$ref": "#/components/schemas/Problem"}}},
    }
    for code in (400, 401, 403, 404, 405, 409, 413, 415, 422, 500)
}


def responses(*codes: int) -> dict[int | str, dict[str, Any]]:
    """The OpenAPI ``responses`` entry documenting these problem statuses."""
    return {c: ERROR_RESPONSES[c] for c in codes}


def problem_response(
    request: Request | None,
    status: int,
    detail: str | None = None,
    *,
    errors: list[dict[str, Any]] | None = None,
    extra: dict[str, Any] | None = None,
    headers: dict[str, str] | None = None,
) -> JSONResponse:
    """A problem+json response."""
    body: dict[str, Any] = {
        "type": "about:blank",
        "title": HTTPStatus(status).phrase,
        "status": status,
    }
    if detail:
        body["detail"] = detail
    if request is not None:
        body["instance"] = request.url.path
        rid = getattr(request.state, "request_id", None)
        if rid:
            body["request_id"] = rid
    if errors:
        body["errors"] = errors
    if extra:
        for k, v in extra.items():
            body.setdefault(k, v)
    return JSONResponse(body, status_code=status, media_type=PROBLEM_JSON, headers=headers)


def _loc_errors(exc: Any, message: str) -> list[dict[str, Any]] | None:
    loc = getattr(exc, "loc", None)
    return [{"loc": list(loc), "msg": message}] if loc else None


# Kept in the request's state by app/routing.py: the error of a body refused off the loop.
DEFERRED_BODY_ERROR = "aman.deferred_body_error"

_NUMPY_REPR = re.compile(r"np\.(?:float|int|uint|bool_|str_)\w*\(([^()]*)\)")
_MAX_MESSAGE = 400


def clean_message(text: str) -> str:
    """A message fit for a client: numpy reprs as plain numbers (``np.float64(nan)`` ->
    ``nan``), one line, at most 400 characters."""
    text = _NUMPY_REPR.sub(r"\1", " ".join(str(text).split()))
    return text if len(text) <= _MAX_MESSAGE else text[: _MAX_MESSAGE - 1] + "…"


def validation_item(e: dict[str, Any]) -> dict[str, Any]:
    """One pydantic/FastAPI error as ``{loc, msg}``: ``loc`` without the leading ``body``,
    ``msg`` in words (what a pattern means, which character is refused; no library prefix)."""
    loc = list(e.get("loc", ()))
    if len(loc) > 1 and loc[0] == "body":
        loc = loc[1:]
    typ = e.get("type", "")
    ctx = e.get("ctx") or {}
    msg = str(e.get("msg", "invalid"))
    if typ == "string_pattern_mismatch":
        msg = PATTERN_HELP.get(str(ctx.get("pattern")), "does not have the expected form")
        value = e.get("input")
        bad = bad_character(value) if isinstance(value, str) else None
        if bad:
            msg = f"{msg}; the value {bad}"
    elif typ == "too_short" and "min_length" in ctx:
        msg = f"at least {ctx['min_length']} needed, got {ctx.get('actual_length')}"
    elif typ == "too_long" and "what" not in ctx and "max_length" in ctx:
        msg = f"at most {ctx['max_length']} allowed, got {ctx.get('actual_length')}"
    elif typ == "value_error" and msg.startswith("Value error, "):
        msg = msg[len("Value error, ") :]
    elif typ == "assertion_error" and msg.startswith("Assertion failed, "):
        msg = msg[len("Assertion failed, ") :]
    elif typ == "missing" and loc == ["body"]:
        msg = "a JSON body is required"
    elif typ in ("model_attributes_type", "dict_type") and loc == ["body"]:
        msg = "the body must be a JSON object (Content-Type: application/json)"
    return {"loc": loc or ["body"], "msg": clean_message(msg)}


def status_for(exc: Exception) -> int | None:
    """The HTTP status of a domain error, or ``None`` if it is not one."""
    for typ, status in DOMAIN_STATUS:
        if isinstance(exc, typ):
            return status
    return None


def install(app: FastAPI) -> None:
    """Register the handlers that turn every error into problem+json."""

    @app.exception_handler(StarletteHTTPException)
    async def _http(request: Request, exc: StarletteHTTPException) -> JSONResponse:
        detail = exc.detail if isinstance(exc.detail, str) else None
        if exc.status_code == 404 and detail == "Not Found":
            detail = f"no route for {request.method} {request.url.path}"
        if exc.status_code == 405:
            detail = f"{request.method} is not allowed on {request.url.path}"
        if exc.status_code == 413:
            limit = request.scope.get(MAX_BODY_SIZE_SCOPE_KEY)
            detail = "the request body is too large" + (
                f": this operation takes at most {limit} bytes" if limit else ""
            )
        headers = dict(exc.headers) if exc.headers else None
        return problem_response(request, exc.status_code, detail, headers=headers)

    @app.exception_handler(RequestValidationError)
    async def _validation(request: Request, exc: RequestValidationError) -> JSONResponse:
        raw = list(exc.errors())
        deferred = request.scope.get("state", {}).pop(DEFERRED_BODY_ERROR, None)
        if isinstance(deferred, AppError):
            return await _app_error(request, deferred)
        if isinstance(deferred, RequestValidationError):
            # the body was refused in the worker thread (app/routing.py): its errors replace
            # FastAPI's about the stand-in body
            raw = [e for e in raw if tuple(e.get("loc", ()))[:1] != ("body",)]
            raw += list(deferred.errors())
        errs = [validation_item(e) for e in raw]
        first = errs[0] if errs else {"loc": ["body"], "msg": "invalid"}
        detail = f"{'.'.join(str(p) for p in first['loc'])}: {first['msg']}"
        return problem_response(request, 422, detail, errors=errs)

    @app.exception_handler(AppError)
    async def _app_error(request: Request, exc: AppError) -> JSONResponse:
        detail = clean_message(exc.detail)
        return problem_response(
            request,
            exc.status,
            detail,
            errors=_loc_errors(exc, detail),
            extra=exc.extra,
            headers=exc.headers,
        )

    async def _domain(request: Request, exc: Exception) -> JSONResponse:
        status = status_for(exc) or 422
        message = clean_message(getattr(exc, "message", None) or str(exc))
        return problem_response(
            request,
            status,
            message,
            errors=_loc_errors(exc, message),
            extra=getattr(exc, "extra", None),
        )

    for typ, _ in DOMAIN_STATUS:
        app.add_exception_handler(typ, _domain)

    @app.exception_handler(IntegrityError)
    async def _integrity(request: Request, exc: IntegrityError) -> JSONResponse:
        # A concurrent write won the race for a unique key: the client may retry.
        log.warning("integrity conflict", extra={"path": request.url.path})
        return problem_response(request, 409, "conflicting concurrent update; retry the request")

    @app.exception_handler(Exception)
    async def _unhandled(request: Request, exc: Exception) -> JSONResponse:
        rid = getattr(request.state, "request_id", "-")
        log.error(
            "unhandled error", exc_info=exc, extra={"request_id": rid, "path": request.url.path}
        )
        return problem_response(
            request, 500, f"internal error; quote request id {rid} to the operator"
        )
