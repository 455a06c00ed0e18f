"""FastAPI dependencies: the per-process state built in the lifespan, and DB sessions."""

from __future__ import annotations

from collections.abc import AsyncIterator
from dataclasses import dataclass, field
from typing import Annotated, Any

from fastapi import Depends, Request
from sqlalchemy import Engine
from sqlalchemy.orm import Session, sessionmaker
from starlette.concurrency import run_in_threadpool

from app.jobs import JobRunner
from app.settings import Settings


@dataclass
class AppState:
    """What the lifespan builds once per process."""

    settings: Settings
    engine: Engine
    sessions: sessionmaker[Session]
    jobs: JobRunner
    caches: dict[str, Any] = field(default_factory=dict)


# Both dependencies are async, though they do no I/O of their own: a sync dependency costs
# a hop to the thread pool and back per request (two for a generator), more than the work.


def app_state(request: Request) -> AppState:
    """The process state (built by the lifespan). What :data:`StateDep` resolves to; the
    hottest operations (wind queries, plans) read it straight from their ``Request``, one
    dependency fewer for FastAPI to solve per request (profiled, issue 11)."""
    state: AppState = request.app.state.aman
    return state


async def get_state(request: Request) -> AppState:
    """The process state (built by the lifespan)."""
    return app_state(request)


async def get_session(request: Request) -> AsyncIterator[Session]:
    """A session for one request; routes commit what they accept before answering.

    Creating a session opens nothing; closing one that still holds a connection (a read that
    did not commit) rolls back, which is I/O, so that close runs in the thread pool.
    """
    state: AppState = request.app.state.aman
    session = state.sessions()
    try:
        yield session
    finally:
        if session.in_transaction():
            await run_in_threadpool(session.close)
        else:
            session.close()


StateDep = Annotated[AppState, Depends(get_state)]
SessionDep = Annotated[Session, Depends(get_session)]
