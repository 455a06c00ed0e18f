"""Liveness and readiness."""

from __future__ import annotations

from fastapi import APIRouter
from fastapi.responses import JSONResponse, Response
from pydantic import BaseModel
from sqlalchemy import text

from app.deps import StateDep
from app.errors import responses
from app.routing import AmanRoute
from app.store.db import migration_status

router = APIRouter(route_class=AmanRoute)  # the probes: register() below


class Health(BaseModel):
    """Liveness answer."""

    status: str


class Ready(BaseModel):
    """Readiness answer: database reachable and schema at the code's migration head."""

    status: str
    database: str
    migration: str | None
    migration_head: str | None


_OK = Health(status="ok").model_dump_json().encode()


async def healthz() -> Response:
    """Alive (says nothing about the database)."""
    # async and constant: a liveness probe must not queue behind work in the thread pool, and
    # its answer is serialised once (a probe polled often costs only the framework's routing)
    return Response(_OK, media_type="application/json")


def readyz(state: StateDep) -> JSONResponse:
    """Ready when the database answers and its schema is at the migration head."""
    try:
        with state.engine.connect() as conn:
            conn.execute(text("SELECT 1"))
        current, head = migration_status(state.engine)
        db = "ok"
    except Exception as exc:  # readiness reports, it does not fail
        current, head, db = None, None, f"unreachable: {type(exc).__name__}"
    ok = db == "ok" and current == head
    body = Ready(
        status="ready" if ok else "not ready", database=db, migration=current, migration_head=head
    )
    return JSONResponse(body.model_dump(), status_code=200 if ok else 503)


def register(target: APIRouter) -> None:
    """Add the probes to ``target``: this module's ``router``, and the application's own
    router (:func:`app.main.create_app`), where a probe polled every few seconds is matched
    without the extra routing level of an included router (profiled, issue 11)."""
    target.add_api_route(
        "/healthz",
        healthz,
        methods=["GET"],
        operation_id="healthz",
        summary="Liveness: the process answers",
        response_model=Health,
        tags=["health"],
        route_class_override=AmanRoute,
    )
    target.add_api_route(
        "/readyz",
        readyz,
        methods=["GET"],
        operation_id="readyz",
        summary="Readiness: database reachable, migrations at head",
        responses={503: {"model": Ready, "description": "Not ready"}, **responses(500)},
        tags=["health"],
        route_class_override=AmanRoute,
    )


register(router)
