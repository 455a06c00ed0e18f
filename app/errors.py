"""RFC 9457 problem details for every error the service answers, and the one mapping from
domain exceptions to HTTP statuses (domain packages never know about HTTP)."""

from __future__ import annotations

import logging
from http import HTTPStatus
from typing import Any

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse
from pydantic import BaseModel, Field
from sqlalchemy.exc import IntegrityError
from starlette.exceptions import HTTPException as StarletteHTTPException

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
        headers = dict(exc.headers) if exc.headers else None
        return problem_response(request, exc.status_code, detail, headers=headers)

    @app.exception_handler(RequestValidationError)
    async def _validation(request: Request, exc: RequestValidationError) -> JSONResponse:
        errs = [
            {
                "loc": [p for p in e.get("loc", ()) if p != "body" or len(e.get("loc", ())) == 1]
                or ["body"],
                "msg": e.get("msg", "invalid"),
            }
            for e in exc.errors()
        ]
        first = errs[0] if errs else {"loc": ["body"], "msg": "invalid"}
        detail = f"{'.'.join(str(p) for p in first['loc'])}: {first['msg']}"
        return problem_response(request, 422, detail, errors=errs)

    @app.exception_handler(AppError)
    async def _app_error(request: Request, exc: AppError) -> JSONResponse:
        return problem_response(
            request,
            exc.status,
            exc.detail,
            errors=_loc_errors(exc, exc.detail),
            extra=exc.extra,
            headers=exc.headers,
        )

    async def _domain(request: Request, exc: Exception) -> JSONResponse:
        status = status_for(exc) or 422
        message = getattr(exc, "message", None) or str(exc)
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
