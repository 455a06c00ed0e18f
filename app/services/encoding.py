"""How schedule documents write instants and the keys that decide what can be reused."""

from __future__ import annotations

import hashlib
from datetime import datetime

from planner.units import from_posix


def key(*parts: object) -> str:
    """A stable digest of ``parts`` (their ``repr``): the cache and reuse keys of a document."""
    return hashlib.sha1(repr(parts).encode(), usedforsecurity=False).hexdigest()


def utc(t: float) -> str:
    """ISO-8601 UTC of an instant [POSIX s], as documents store it."""
    return from_posix(t).isoformat()


def iso(s: str) -> datetime:
    """The instant a document wrote with :func:`utc`."""
    return datetime.fromisoformat(s)
