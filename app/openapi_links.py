"""OpenAPI links between the operations that create a resource and those that read, use or
delete it (OpenAPI 3.1 §4.8.20): clients and docs see how the calls chain, and schemathesis'
stateful tests follow them (tests/app/test_fuzz.py).

Added to the generated document in one place, from :data:`LINKS`, rather than in each route's
``responses``: a link names two operations, often of two route modules.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from fastapi import FastAPI

# source operationId -> [(link name, target operationId, {parameter: runtime expression})]
_BY_PATH_ICAO = {"icao": "$request.path.icao"}
_BY_PATH_CALLSIGN = {"callsign": "$request.path.callsign"}
_BY_PATH_LIBRARY = {"library_id": "$request.path.library_id"}
LINKS: dict[str, list[tuple[str, str, dict[str, str]]]] = {
    "put_airport": [
        ("GetAirport", "get_airport", _BY_PATH_ICAO),
        ("GetSchedule", "get_schedule", _BY_PATH_ICAO),
        ("GetRunwaysInUse", "get_runways_in_use", _BY_PATH_ICAO),
        ("PutRunwaysInUse", "put_runways_in_use", _BY_PATH_ICAO),
        ("PostSurveillance", "post_surveillance", _BY_PATH_ICAO),
        ("GetPositions", "get_positions", _BY_PATH_ICAO),
        ("GetTimeDistanceSvg", "get_time_distance_svg", _BY_PATH_ICAO),
    ],
    "put_flight": [
        ("GetFlight", "get_flight", _BY_PATH_CALLSIGN),
        ("GetFlightPlan", "get_flight_plan", _BY_PATH_CALLSIGN),
        ("DeleteFlight", "delete_flight", _BY_PATH_CALLSIGN),
        ("GetSchedule", "get_schedule", {"icao": "$response.body#/airport_icao"}),
    ],
    "list_flights": [
        ("GetFlight", "get_flight", {"callsign": "$response.body#/items/0/callsign"}),
    ],
    "put_path_library": [
        ("GetPathLibrary", "get_path_library", _BY_PATH_LIBRARY),
        ("GetPathLibraryGeojson", "get_path_library_geojson", _BY_PATH_LIBRARY),
        ("MatchPath", "match_path", _BY_PATH_LIBRARY),
        ("DeletePathLibrary", "delete_path_library", _BY_PATH_LIBRARY),
    ],
    "list_path_libraries": [
        ("GetPathLibrary", "get_path_library", {"library_id": "$response.body#/items/0/id"}),
        ("MatchPath", "match_path", {"library_id": "$response.body#/items/0/id"}),
    ],
    "create_path_library": [
        ("GetJob", "get_job", {"job_id": "$response.body#/job_id"}),
    ],
    "upload_grib": [
        ("GetGrib", "get_grib", {"grib_id": "$response.body#/id"}),
        ("DeleteGrib", "delete_grib", {"grib_id": "$response.body#/id"}),
    ],
    "list_grib": [
        ("GetGrib", "get_grib", {"grib_id": "$response.body#/items/0/id"}),
    ],
    "upload_tracks": [
        ("GetTracks", "get_tracks", {"track_set_id": "$response.body#/id"}),
        ("DeleteTracks", "delete_tracks", {"track_set_id": "$response.body#/id"}),
    ],
    "list_tracks": [
        ("GetTracks", "get_tracks", {"track_set_id": "$response.body#/items/0/id"}),
    ],
}


def add_links(doc: dict[str, Any]) -> dict[str, Any]:
    """``doc`` with :data:`LINKS` on every 2xx response of each source operation (in place)."""
    ops = {
        op.get("operationId"): op
        for item in doc.get("paths", {}).values()
        for op in item.values()
        if isinstance(op, dict)
    }
    for source, links in LINKS.items():
        op = ops.get(source)
        if op is None:
            continue
        for status, response in op.get("responses", {}).items():
            if not str(status).startswith("2"):
                continue
            response["links"] = {
                name: {"operationId": target, "parameters": dict(params)}
                for name, target, params in links
                if target in ops
            }
    return doc


def install(app: FastAPI) -> None:
    """Make ``app.openapi()`` return the generated document with the links (FastAPI's
    documented way to extend it: replace ``app.openapi``)."""
    generate: Callable[[], dict[str, Any]] = app.openapi

    def openapi() -> dict[str, Any]:
        if app.openapi_schema is None:
            app.openapi_schema = add_links(generate())
        return app.openapi_schema

    app.openapi = openapi  # type: ignore[method-assign]
