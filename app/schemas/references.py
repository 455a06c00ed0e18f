"""References between documents checked against an airport's configuration (pure functions).

A flight naming a runway or a feeder fix its airport does not have, an airport whose feeder
fix lands on a runway it does not list, or whose runways in use are not among its runways, is
a 422 naming the field and the known values; nothing is stored. Duck-typed on the attributes
used, so the schema modules and services can call them without import cycles.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any, Protocol

from app.errors import Unprocessable

Loc = tuple[str | int, ...]


class _Runway(Protocol):
    id: str


class _Fix(Protocol):
    name: str
    runway: str | None


def _known(values: Iterable[str]) -> str:
    listed = ", ".join(values)
    return listed or "none"


def unknown_runways(runways: Sequence[_Runway], ids: Sequence[str], loc: Loc) -> None:
    """422 naming the first of ``ids`` that is no runway of ``runways`` (and the known ones)."""
    known = [r.id for r in runways]
    for i, rid in enumerate(ids):
        if rid not in known:
            raise Unprocessable(
                f"unknown runway {rid!r}; the airport's runways are {_known(known)}",
                loc=(*loc, i),
                extra={"known_runways": known},
            )


def _unique(values: Sequence[str], what: str, loc: Loc) -> None:
    seen: set[str] = set()
    for i, v in enumerate(values):
        if v in seen:
            raise Unprocessable(f"{what} {v!r} is listed twice", loc=(*loc, i))
        seen.add(v)


def check_airport_references(airport: Any) -> None:
    """The configuration's own references: runway ids and feeder-fix names unique, each feeder
    fix's runway and each runway in use among its runways (only when it lists runways: an
    empty list is filled from the registry first, then checked again)."""
    runways: Sequence[_Runway] = airport.runways
    fixes: Sequence[_Fix] = airport.feeder_fixes
    _unique([r.id for r in runways], "runway", ("body", "runways"))
    _unique([f.name for f in fixes], "feeder fix", ("body", "feeder_fixes"))
    if not runways:
        return
    known = [r.id for r in runways]
    for i, f in enumerate(fixes):
        if f.runway is not None and f.runway not in known:
            raise Unprocessable(
                f"feeder fix {f.name} lands on runway {f.runway!r}, which the airport does not "
                f"have; its runways are {_known(known)}",
                loc=("body", "feeder_fixes", i, "runway"),
                extra={"known_runways": known},
            )
    if airport.runways_in_use is not None:
        unknown_runways(runways, airport.runways_in_use, ("body", "runways_in_use"))


def check_flight_references(airport: Any, flight: Any, icao: str) -> None:
    """422 when ``flight`` names a runway or feeder fix that the configuration of ``icao``
    (``airport``) does not have (the message lists the ones it has)."""
    runways = [r.id for r in airport.runways]
    if flight.runway is not None and flight.runway not in runways:
        raise Unprocessable(
            f"airport {icao} has no runway {flight.runway!r}; its runways are {_known(runways)}",
            loc=("body", "runway"),
            extra={"known_runways": runways},
        )
    fixes = [f.name for f in airport.feeder_fixes]
    if flight.feeder_fix is not None and flight.feeder_fix not in fixes:
        raise Unprocessable(
            f"airport {icao} has no feeder fix {flight.feeder_fix!r}; its feeder fixes are "
            f"{_known(fixes)}",
            loc=("body", "feeder_fix"),
            extra={"known_feeder_fixes": fixes},
        )
