"""Changes to an airport or its flights: each locks the airport and stores a new version.

Every PUT or DELETE of a flight (and every PUT of its airport) locks the airport's row,
changes it, reschedules all its flights (:func:`app.services.live_schedule.store_schedule`)
and commits version + 1; a flight moved to another airport reschedules both.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from sqlalchemy.orm import Session

from app.deps import AppState
from app.errors import NotFound, Unprocessable
from app.schemas.references import check_flight_references
from app.schemas.schedule import AirportIn, FlightIn
from app.services import path_library_store, schedule_store
from app.services.live_schedule import store_schedule
from app.store.models import Airport, Flight, PathLibraryRow
from planner.errors import UnknownAircraftError
from planner.scheduling.separation import SeparationRules, wake_category


def configure_airport(session: Session, state: AppState, icao: str, body: AirportIn) -> None:
    """Create or replace the configuration of ``icao`` and commit its new schedule version."""
    code = icao.upper()
    schedule_store.lock_airports(session, [code])
    row = session.get(Airport, code)
    if row is None:
        session.add(Airport(icao=code, config=body.model_dump(mode="json")))
    else:
        row.config = body.model_dump(mode="json")
    session.flush()
    stored = [store_schedule(session, code, state)]
    schedule_store.commit(session, state, stored)


def register_flight(
    session: Session, state: AppState, callsign: str, body: FlightIn
) -> dict[str, Any]:
    """Store the flight, commit a new version of its airport (and of the one it left).

    Returns the stored record (upper-case ``airport_icao``, ``wake_category`` filled in from
    the aircraft type when not given). 404 for an unknown airport, 422 for a wake category or
    ``path_id`` the airport does not know.
    """
    code = body.airport_icao.upper()
    row = schedule_store.locked_flight(session, callsign, also=code)
    airport = schedule_store.airport_config(session, code)
    check_flight_references(airport, body, code)
    data = body.model_dump(mode="json")
    data["airport_icao"] = code
    data["wake_category"] = _wake_category(airport, body)
    if body.path_id is not None:
        _check_path(session, state, airport, body.path_id)
    old_airport = None
    if row is None:
        session.add(Flight(callsign=callsign, airport_icao=code, data=data))
    else:
        old_airport = row.airport_icao if row.airport_icao != code else None
        row.airport_icao, row.data = code, data
    session.flush()
    stored = [store_schedule(session, code, state)]
    if old_airport is not None and session.get(Airport, old_airport) is not None:
        stored.append(store_schedule(session, old_airport, state))
    schedule_store.commit(session, state, stored)
    return data


def remove_flight(session: Session, state: AppState, callsign: str) -> None:
    """Delete the flight (404 if unknown) and commit a new version of its airport."""
    row = schedule_store.locked_flight(session, callsign)
    if row is None:
        raise NotFound(f"no flight {callsign}", loc=("path", "callsign"))
    code = row.airport_icao
    session.delete(row)
    session.flush()
    stored = []
    if session.get(Airport, code) is not None:
        stored.append(store_schedule(session, code, state))
    schedule_store.commit(session, state, stored)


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
