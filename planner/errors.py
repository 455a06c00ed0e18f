"""Planner errors. Each carries what the caller needs to tell the user what went wrong.

Conventions shared by every domain package (``weather.errors``, ``radar_analysis.errors``):
``loc`` names the offending input field as a tuple path (e.g. ``("waypoints", 3, "x")``) when
there is one, and ``extra`` carries structured context (e.g. an ETA window) that the HTTP layer
adds to the problem body. No HTTP status lives here: ``app.errors`` maps types to statuses.
"""

from __future__ import annotations

from typing import Any


class DomainError(Exception):
    """Base of the errors of every domain package (planner, weather, radar_analysis).

    ``message`` says what is wrong in words a user understands; ``loc`` and ``extra`` as in the
    module docstring.
    """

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


class PlannerError(DomainError):
    """Base class of every planner error."""


class PathGeometryError(PlannerError):
    """Waypoints do not form a flyable path (too close, overlapping turns, ...)."""


class InfeasibleTimeError(PlannerError):
    """An assigned/scheduled time lies outside the achievable window."""


class UnknownAircraftError(PlannerError):
    """An aircraft type that the performance model does not know."""


class SchedulingError(PlannerError):
    """A scheduling problem that cannot be solved as posed."""


class FlyAroundError(PlannerError):
    """A fly-around problem that cannot be solved as posed."""


class OutOfEnvelopeError(PlannerError):
    """A value outside the aircraft type's performance envelope (e.g. a mass not in OEW..MTOW)."""
