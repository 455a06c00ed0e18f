"""Changes to an airport or its flights by hand: each is a new version of the airport.

Every PUT or DELETE of a flight (and every PUT of its airport) is a change of the live write
path (app/services/airport_updates.py: serialised per airport, coalesced in a burst, planned
outside the write transaction); a flight moved to another airport changes both.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from sqlalchemy import select
from sqlalchemy.orm import Session

from app.deps import AppState
from app.errors import NotFound, Unprocessable
from app.schemas.references import check_flight_references
from app.schemas.schedule import AirportIn, FlightIn
from app.services import path_library_store
from app.services.airport_updates import (
    Change,
    Context,
    Draft,
    Outcome,
    apply_airport_update,
    cached_airport_of,
)
from app.services.live_schedule import store_schedule
from app.store.models import Airport, Flight, PathLibraryRow
from planner.errors import UnknownAircraftError
from planner.scheduling.separation import SeparationRules, wake_category


def configure_airport(state: AppState, icao: str, body: AirportIn) -> int:
    """Create or replace the configuration of ``icao``; the new schedule version's number."""
    code = icao.upper()
    out = apply_airport_update(state, _PutAirport(code, body.model_dump(mode="json")))
    return _version(out, code)


def register_flight(state: AppState, callsign: str, body: FlightIn) -> tuple[dict[str, Any], int]:
    """Store the flight; (its stored record, the new version of its airport).

    The record has an upper-case ``airport_icao`` and ``wake_category`` filled in from the
    aircraft type when not given. The airport it left (if it moved) gets a new version too.
    404 for an unknown airport, 422 for a wake category or ``path_id`` the airport does not
    know.
    """
    code = body.airport_icao.upper()
    current = cached_airport_of(state, callsign)  # (if it is elsewhere, the batch finds out)
    airports = frozenset({code} | ({current} if current else set()))
    out = apply_airport_update(state, _PutFlight(airports, callsign, body))
    data: dict[str, Any] = out.result
    return data, _version(out, code)


def remove_flight(state: AppState, callsign: str) -> int | None:
    """Delete the flight (404 if unknown); the new version of its airport (None: the airport
    is not configured)."""
    current = cached_airport_of(state, callsign)
    if current is None:
        with state.sessions() as session:
            current = session.scalar(select(Flight.airport_icao).where(Flight.callsign == callsign))
    if current is None:
        raise NotFound(f"no flight {callsign}", loc=("path", "callsign"))
    out = apply_airport_update(state, _DeleteFlight(frozenset({current}), callsign))
    code: str = out.result
    return out.versions.get(code)


def _version(out: Outcome, code: str) -> int:
    version = out.versions.get(code)
    assert version is not None  # a configured airport that changed has a version
    return version


class _PutAirport(Change):
    def __init__(self, code: str, config: dict[str, Any]) -> None:
        self.airports, self.code, self.config = frozenset({code}), code, config

    def apply(self, ctx: Context, draft: Draft) -> None:
        ad = draft.airport(self.code)
        ad.config, ad.config_changed, ad.changed = self.config, True, True


class _PutFlight(Change):
    def __init__(self, airports: frozenset[str], callsign: str, body: FlightIn) -> None:
        self.airports, self.callsigns = airports, frozenset({callsign})
        self.callsign, self.body = callsign, body

    def apply(self, ctx: Context, draft: Draft) -> dict[str, Any]:
        body, code = self.body, self.body.airport_icao.upper()
        config = draft.airport(code).config
        if config is None:
            raise NotFound(f"no airport {code}", loc=("path", "icao"))
        airport = AirportIn.model_validate(config)
        check_flight_references(airport, body, code)
        data = body.model_dump(mode="json")
        data["airport_icao"] = code
        data["wake_category"] = _wake_category(airport, body)
        if body.path_id is not None:
            _check_path(ctx.session, ctx.state, airport, body.path_id)
        draft.put_flight(self.callsign, code, data)
        return data


class _DeleteFlight(Change):
    def __init__(self, airports: frozenset[str], callsign: str) -> None:
        self.airports, self.callsigns, self.callsign = airports, frozenset({callsign}), callsign

    def apply(self, ctx: Context, draft: Draft) -> str:
        code = draft.delete_flight(self.callsign)
        if code is None:
            raise NotFound(f"no flight {self.callsign}", loc=("path", "callsign"))
        return code


def _wake_category(airport: AirportIn, body: FlightIn) -> str:
    """The flight's category in the airport's scheme: given, else from its aircraft type."""
    if body.wake_category is None:
        try:
            return wake_category(body.aircraft_type, airport.separation)
        except UnknownAircraftError as exc:
            raise Unprocessable(
                f"{exc.message}; give wake_category", loc=("body", "aircraft_type")
            ) from exc
    categories = SeparationRules(airport.separation).categories
    if body.wake_category not in categories:
        raise Unprocessable(
            f"wake_category must be one of {categories}", loc=("body", "wake_category")
        )
    return body.wake_category


def _check_path(session: Session, state: AppState, airport: AirportIn, path_id: str) -> None:
    """422 unless ``path_id`` is a path of the airport's library (a missing library passes)."""
    if airport.path_library_id is None:
        raise Unprocessable(
            "path_id needs an airport with a path_library_id", loc=("body", "path_id")
        )
    try:
        library = path_library_store.load_library(session, state, airport.path_library_id)
    except NotFound:
        return  # the library is gone: the schedule falls back to the record and says so
    if path_id not in {p.id for p in library.paths}:
        raise Unprocessable(
            f"no path {path_id} in library {airport.path_library_id}", loc=("body", "path_id")
        )


def load_demo(session: Session, demo_dir: Path) -> None:
    """ESGG runway 03 on the demo path library (``demo-esgg``) and the demo forecast's day.

    Eight flights of 2019-04-10 around 08:00Z: seven on the library's paths (tied by feeder
    fix, by ``path_id`` or by position), whose windows and plans come from the planner in the
    ERA5 winds, and one off every path (DEMO08), scheduled on its record's default window.
    Adds the rows without committing (the demo loader commits once).
    """
    path = demo_dir / "schedule" / "esgg.json"
    if not path.exists():
        return
    demo = json.loads(path.read_text(encoding="utf-8"))
    airport = AirportIn.model_validate(demo["airport"])
    if session.get(PathLibraryRow, airport.path_library_id or "") is None:
        airport.path_library_id = None  # the library's demo was not loaded
    session.add(Airport(icao=demo["icao"], config=airport.model_dump(mode="json")))
    session.flush()
    for callsign, f in demo["flights"].items():
        body = FlightIn.model_validate(f)
        data = body.model_dump(mode="json")
        if body.wake_category is None:
            data["wake_category"] = wake_category(body.aircraft_type, airport.separation)
        session.add(Flight(callsign=callsign, airport_icao=demo["icao"], data=data))
    session.flush()
    store_schedule(session, demo["icao"])
