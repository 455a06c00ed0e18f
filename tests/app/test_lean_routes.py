"""The hot operations (wind queries, plans) skip FastAPI's dependency solving for a body
accepted off the loop (app/routing.py ``_lean_handler``) and answer exactly what FastAPI's own
request handler answers for the same requests: the same endpoints mounted again with FastAPI's
plain ``APIRoute`` are the reference."""

from __future__ import annotations

import json
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from fastapi.routing import APIRoute
from fastapi.testclient import TestClient

from app.main import create_app
from app.routes import path_libraries, plans, weather
from app.routing import AmanRoute, _lean_handler
from app.store.models import PathLibraryRow
from tests.conftest import KEYS, make_settings

DATA = Path(__file__).resolve().parents[1] / "data"
PLANNER = next(k for k, role in KEYS.items() if role == "planner")


def _route(router: Any, name: str) -> AmanRoute:
    (route,) = [r for r in router.routes if getattr(r, "name", None) == name]
    assert isinstance(route, AmanRoute)
    return route


def test_only_operations_of_the_simplest_shape_are_lean() -> None:
    assert _lean_handler(_route(weather.router, "query_wind")) is not None
    assert _lean_handler(_route(plans.router, "create_plan")) is not None
    # a form upload, a session dependency, a path parameter: FastAPI solves those
    assert _lean_handler(_route(weather.router, "upload_grib")) is None
    assert _lean_handler(_route(weather.router, "delete_grib")) is None
    assert _lean_handler(_route(path_libraries.router, "match_path")) is None


@pytest.fixture
def served(tmp_path: Path) -> Iterator[tuple[TestClient, str]]:
    """The app with the ESGG library and ERA5 day stored, and the wind and plan endpoints
    mounted a second time under ``/plain`` with FastAPI's own route class; and the id of the
    uploaded forecast."""
    app = create_app(make_settings(tmp_path))
    app.router.add_api_route(
        "/plain/weather/wind", weather.query_wind, methods=["POST"], route_class_override=APIRoute
    )
    app.router.add_api_route(
        "/plain/plans", plans.create_plan, methods=["POST"], route_class_override=APIRoute
    )
    with TestClient(app) as c:
        doc = json.loads((DATA / "planner" / "esgg_path_library.json").read_text())
        with app.state.aman.sessions() as s:
            s.add(PathLibraryRow(id="lib-esgg", airport_icao="ESGG", document=doc))
            s.commit()
        nc = DATA / "weather" / "esgg_weather_190410.nc"
        files = {"file": (nc.name, nc.read_bytes())}
        r = c.post("/v1/weather/grib", files=files, headers={"Authorization": f"Bearer {PLANNER}"})
        assert r.status_code == 201, r.text
        yield c, str(r.json()["id"])


def _same(client: TestClient, path: str, body: Any, headers: dict[str, str]) -> int:
    lean = client.post(f"/v1/{path}", json=body, headers=headers)
    plain = client.post(f"/plain/{path}", json=body, headers=headers)
    assert lean.status_code == plain.status_code
    assert lean.headers.get("content-type") == plain.headers.get("content-type")
    assert lean.headers.get("www-authenticate") == plain.headers.get("www-authenticate")
    a, b = lean.json(), plain.json()
    if isinstance(a, dict) and "instance" in a:  # problem+json: names its own path and id
        for k in ("instance", "request_id"):
            a.pop(k, None), b.pop(k, None)
    assert a == b
    return lean.status_code


POINT = {"lat_deg": 57.66, "lon_deg": 12.28, "altitude_ft": 10000, "time": "2019-04-10T08:30:00Z"}
FAR = {**POINT, "lat_deg": 40.0}


def test_wind_answers_equal_fastapis(
    served: tuple[TestClient, str],
    viewer_headers: dict[str, str],
    planner_headers: dict[str, str],
) -> None:
    client, grib = served
    query = {"grib_id": grib, "points": [POINT, {**POINT, "altitude_ft": 30000}]}
    path = "weather/wind"
    assert _same(client, path, query, viewer_headers) == 200
    assert _same(client, path, query, planner_headers) == 200
    assert _same(client, path, {"points": [POINT]}, viewer_headers) == 200  # the newest covering
    assert _same(client, path, {"grib_id": "nope", "points": [POINT]}, viewer_headers) == 404
    assert _same(client, path, {"grib_id": grib, "points": [FAR]}, viewer_headers) == 422
    assert _same(client, path, query, {}) == 401
    assert _same(client, path, query, {"Authorization": "Bearer wrong"}) == 401
    assert _same(client, path, query, {"Authorization": "Basic abc"}) == 401


def test_plan_answers_equal_fastapis(
    served: tuple[TestClient, str], viewer_headers: dict[str, str]
) -> None:
    client, grib = served
    plan = {
        "callsign": "SAS123",
        "aircraft_type": "A320",
        "path_library_id": "lib-esgg",
        "entry_time": "2019-04-10T13:00:00Z",
        "sta": "2019-04-10T13:17:00Z",
        "grib_id": grib,
    }
    assert _same(client, "plans", plan, viewer_headers) == 200
    assert _same(client, "plans", {**plan, "trajectory_interval_s": 30}, viewer_headers) == 200
    assert _same(client, "plans", {**plan, "sta": "2019-04-10T13:01:00Z"}, viewer_headers) == 422
    assert _same(client, "plans", {**plan, "path_library_id": "nope"}, viewer_headers) == 404
    assert _same(client, "plans", plan, {}) == 401
