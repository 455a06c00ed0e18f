"""How schedule documents write instants and the keys that decide what can be reused."""

from __future__ import annotations

import hashlib
from datetime import datetime
from functools import lru_cache

from planner.units import from_posix


def key(*parts: object) -> str:
    """A stable digest of ``parts`` (their ``repr``): the cache and reuse keys of a document."""
    return hashlib.sha1(repr(parts).encode(), usedforsecurity=False).hexdigest()


@lru_cache(maxsize=1 << 16)
def utc(t: float) -> str:
    """ISO-8601 UTC of an instant [POSIX s], as documents store it.

    Memoised (a pure function of the float): a live schedule writes every entry's times on
    every version, and most of them are the previous version's instants again.
    """
    return from_posix(t).isoformat()


def iso(s: str) -> datetime:
    """The instant a document wrote with :func:`utc`."""
    return datetime.fromisoformat(s)
