"""The latest known position of each flight of an airport (the timeline's plan view).

A surveillance-tracked flight's record carries its latest report (position and time, with the
report's altitude, ground speed and track under ``_surveillance``); any other flight is where
its record puts it: its ``position`` at ``time``, else its feeder fix (or the first waypoint of
its ``path_id``) at ``eta_feeder``.
"""

from __future__ import annotations

from typing import Any

from sqlalchemy import select
from sqlalchemy.orm import Session

from app.deps import AppState
from app.errors import NotFound
from app.schemas.timeline import FlightPosition
from app.services import path_library_store, schedule_store
from app.store.models import Flight
from planner.paths import PathLibrary


def latest_positions(session: Session, state: AppState, icao: str) -> list[FlightPosition]:
    """Every flight of ``icao`` with a known position, by callsign (404 for no airport)."""
    code = icao.upper()
    airport = schedule_store.airport_config(session, code)
    fixes = {f.name: (f.lat_deg, f.lon_deg) for f in airport.feeder_fixes}
    rows = session.execute(
        select(Flight.callsign, Flight.data)
        .where(Flight.airport_icao == code)
        .order_by(Flight.callsign)
    ).all()
    library: PathLibrary | None = None
    if airport.path_library_id is not None and any(d.get("path_id") for _, d in rows):
        try:
            library = path_library_store.load_library(session, state, airport.path_library_id)
        except NotFound:
            library = None  # the library is gone: those flights have no known position
    out = []
    for callsign, data in rows:
        pos = _record_position(callsign, data, fixes, library)
        if pos is not None:
            out.append(pos)
    return out


def _record_position(
    callsign: str,
    data: dict[str, Any],
    fixes: dict[str, tuple[float, float]],
    library: PathLibrary | None,
) -> FlightPosition | None:
    """Where the flight record puts the flight, if anywhere."""
    at = data.get("time") or data.get("eta_feeder")
    sv = data.get("_surveillance")
    if data.get("position") is not None and isinstance(sv, dict) and "last_report_s" in sv:
        p = data["position"]
        return FlightPosition(
            callsign=callsign,
            lat_deg=p["lat_deg"],
            lon_deg=p["lon_deg"],
            time=at,
            altitude_ft=sv.get("altitude_ft"),
            groundspeed_kt=sv.get("groundspeed_kt"),
            track_deg=sv.get("track_deg"),
            source="surveillance",
        )
    if data.get("position") is not None:
        p = data["position"]
        return FlightPosition(
            callsign=callsign,
            lat_deg=p["lat_deg"],
            lon_deg=p["lon_deg"],
            time=at,
            source="flight_record",
        )
    if data.get("feeder_fix") in fixes:
        lat, lon = fixes[data["feeder_fix"]]
        return FlightPosition(
            callsign=callsign, lat_deg=lat, lon_deg=lon, time=at, source="feeder_fix"
        )
    if library is not None and data.get("path_id"):
        for path in library.paths:
            if path.id == data["path_id"]:
                w = path.waypoints[0]
                return FlightPosition(
                    callsign=callsign, lat_deg=w.lat, lon_deg=w.lon, time=at, source="path_entry"
                )
    return None
