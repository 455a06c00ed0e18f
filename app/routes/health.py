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

router = APIRouter(tags=["health"], route_class=AmanRoute)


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


@router.get(
    "/healthz",
    operation_id="healthz",
    summary="Liveness: the process answers",
    response_model=Health,
)
async def healthz() -> Response:
    """Alive (says nothing about the database)."""
    # async and constant: a liveness probe must not queue behind work in the thread pool, and
    # its answer is serialised once (a probe polled often costs only the framework's routing)
    return Response(_OK, media_type="application/json")


@router.get(
    "/readyz",
    operation_id="readyz",
    summary="Readiness: database reachable, migrations at head",
    responses={503: {"model": Ready, "description": "Not ready"}, **responses(500)},
)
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
