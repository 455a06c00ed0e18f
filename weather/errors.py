"""Weather errors (see ``planner.errors`` for the shared ``loc``/``extra`` convention)."""

from __future__ import annotations

from typing import Any


class WeatherError(Exception):
    """Base class of every weather error."""

    def __init__(
        self,
        message: str,
        *,
        loc: tuple[str | int, ...] | None = None,
        extra: dict[str, Any] | None = None,
    ) -> None:
        super().__init__(message)
        self.message = message
        self.loc = loc
        self.extra = extra or {}
