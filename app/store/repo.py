"""Small repository helpers shared by the routes and services."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, TypeVar

from sqlalchemy.exc import IntegrityError
from sqlalchemy.orm import Session

from app.errors import NotFound

M = TypeVar("M")


def get_or_404(
    session: Session, model: type[M], key: Any, *, what: str, loc: tuple[str | int, ...]
) -> M:
    """The row of ``model`` with primary key ``key``, or a 404 naming ``what`` and ``loc``."""
    row = session.get(model, key)
    if row is None:
        raise NotFound(f"no {what} {key}", loc=loc)
    return row


def commit_or_existing(session: Session, row: M, find_existing: Callable[[], M | None]) -> M:
    """Commit ``row``; if the same content was stored concurrently (a unique key), the other
    writer's row is the answer: content-addressed uploads are idempotent under races too."""
    try:
        session.commit()
    except IntegrityError:
        session.rollback()
        found = find_existing()
        if found is None:
            raise
        return found
    return row
