"""FastAPI dependencies: the per-process state built in the lifespan, and DB sessions."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import Annotated, Any

from fastapi import Depends, Request
from sqlalchemy import Engine
from sqlalchemy.orm import Session, sessionmaker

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


def get_state(request: Request) -> AppState:
    """The process state (built by the lifespan)."""
    state: AppState = request.app.state.aman
    return state


def get_session(request: Request) -> Iterator[Session]:
    """A session for one request; routes commit what they accept before answering."""
    state = get_state(request)
    session = state.sessions()
    try:
        yield session
    finally:
        session.close()


StateDep = Annotated[AppState, Depends(get_state)]
SessionDep = Annotated[Session, Depends(get_session)]
