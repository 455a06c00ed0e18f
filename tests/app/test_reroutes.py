"""POST /v1/reroutes (issue 8): GeoJSON in and out, errors as problem+json."""

from __future__ import annotations

import copy
import json
from pathlib import Path
from typing import Any

from fastapi.testclient import TestClient

EXAMPLE = json.loads(
    (
        Path(__file__).resolve().parents[2] / "app" / "demo" / "reroutes" / "esgg_reroute.json"
    ).read_text()
)


def test_demo_example_gives_routes_keeping_the_safety_distance(
    client: TestClient, viewer_headers: dict[str, str]
) -> None:
    r = client.post("/v1/reroutes", json=EXAMPLE, headers=viewer_headers)
    assert r.status_code == 200, r.text
    body = r.json()
    assert body["routes"] and body["chosen_index"] is not None
    for route in body["routes"]:
        assert route["min_clearance_nm"] >= EXAMPLE["safety_distance_nm"] - 1e-6
        first, last = route["waypoints"][0], route["waypoints"][-1]
        assert abs(first["lat_deg"] - EXAMPLE["origin"]["lat_deg"]) < 1e-6
        assert abs(last["lon_deg"] - EXAMPLE["destination"]["lon_deg"]) < 1e-6
    feats = body["geojson"]["features"]
    assert len(feats) == len(body["routes"]) and feats[0]["geometry"]["type"] == "LineString"


def test_needs_a_key(client: TestClient) -> None:
    assert client.post("/v1/reroutes", json=EXAMPLE).status_code == 401


def test_origin_inside_an_area_is_a_422_naming_it(
    client: TestClient, viewer_headers: dict[str, str]
) -> None:
    req: dict[str, Any] = copy.deepcopy(EXAMPLE)
    req["origin"] = {"lat_deg": 57.83, "lon_deg": 11.80}  # inside the CB cell
    r = client.post("/v1/reroutes", json=req, headers=viewer_headers)
    assert r.status_code == 422
    assert r.headers["content-type"].startswith("application/problem+json")
    assert ["body", "origin"] in [e["loc"] for e in r.json().get("errors", [])] or r.json().get(
        "loc"
    ) == ["body", "origin"]


def test_grid_too_large_is_a_422_with_the_limit(
    client: TestClient, viewer_headers: dict[str, str]
) -> None:
    # the finest step the schema accepts over a ~560 km trip: ~3000 x 2000 nodes of 185 m
    req: dict[str, Any] = copy.deepcopy(EXAMPLE)
    req["grid_step_nm"] = 0.1
    req["destination"] = {"lat_deg": 54.0, "lon_deg": 18.0}
    r = client.post("/v1/reroutes", json=req, headers=viewer_headers)
    assert r.status_code == 422
    body = r.json()
    assert body["grid_nodes"] > body["max_grid_nodes"] > 0
    assert body["errors"][0]["loc"] == ["body", "grid_step_nm"]


def test_bow_tie_polygon_is_repaired_and_said_so(
    client: TestClient, viewer_headers: dict[str, str]
) -> None:
    req: dict[str, Any] = copy.deepcopy(EXAMPLE)
    bow = [[11.70, 57.78], [11.90, 57.88], [11.90, 57.78], [11.70, 57.88], [11.70, 57.78]]
    req["no_go_areas"]["features"][0]["geometry"]["coordinates"] = [bow]
    r = client.post("/v1/reroutes", json=req, headers=viewer_headers)
    assert r.status_code == 200, r.text
    assert any("make_valid" in n for n in r.json()["notes"])


def test_degenerate_speed_and_grid_step_are_422s_naming_them(
    client: TestClient, viewer_headers: dict[str, str]
) -> None:
    # fuzz regressions: groundspeed_kt 5e-324 and grid_step_nm 5e-324 were 500s inside
    # planner.flyaround (inf horizon, inf grid levels); the schema now holds physical ranges
    for field, value in [("groundspeed_kt", 5e-324), ("grid_step_nm", 5e-324),
                         ("safety_distance_nm", 5e-324), ("groundspeed_kt", 1e4)]:  # fmt: skip
        req: dict[str, Any] = copy.deepcopy(EXAMPLE)
        req[field] = value
        r = client.post("/v1/reroutes", json=req, headers=viewer_headers)
        assert r.status_code == 422, (field, r.text)
        assert r.headers["content-type"].startswith("application/problem+json")
        assert [e["loc"] for e in r.json()["errors"]] == [[field]]


def test_bad_area_properties_and_coordinates_are_422s(
    client: TestClient, viewer_headers: dict[str, str]
) -> None:
    cases = [
        ({"speed_kt": 1e308}, None, ["properties", "speed_kt"]),
        ({"radius_nm": -1}, None, ["properties", "radius_nm"]),
        ({"track_deg": "north"}, None, ["properties", "track_deg"]),
        ({}, [[[11.7, 57.78], [11.86, 157.76], [11.92, 57.84], [11.7, 57.78]]], ["geometry"]),
    ]
    for props, coords, where in cases:
        req: dict[str, Any] = copy.deepcopy(EXAMPLE)
        feat = req["no_go_areas"]["features"][0]
        feat["properties"] = props
        if coords is not None:
            feat["geometry"]["coordinates"] = coords
        r = client.post("/v1/reroutes", json=req, headers=viewer_headers)
        assert r.status_code == 422, (props, r.text)
        assert r.json()["errors"][0]["loc"] == ["body", "no_go_areas", "features", 0, *where]


def test_wind_not_slower_than_the_airspeed_is_a_422(
    client: TestClient, viewer_headers: dict[str, str]
) -> None:
    # the wind triangle has no solution on some tracks: every route came back unflyable
    req: dict[str, Any] = copy.deepcopy(EXAMPLE)
    req.update(
        groundspeed_kt=50, criterion="fastest", wind={"speed_kt": 300, "direction_from_deg": 90}
    )
    r = client.post("/v1/reroutes", json=req, headers=viewer_headers)
    assert r.status_code == 422
    assert [e["loc"] for e in r.json()["errors"]] == [["wind"]]


def test_each_route_says_how_it_was_found(
    client: TestClient, viewer_headers: dict[str, str]
) -> None:
    # Every route carries its generator; the shortest-path safety net is offered beside the
    # paper's tangent routes when an area blocks the direct line.
    body = copy.deepcopy(EXAMPLE)
    r = client.post("/v1/reroutes", json=body, headers=viewer_headers)
    assert r.status_code == 200, r.text
    methods = {route["method"] for route in r.json()["routes"]}
    assert methods <= {"tangents", "visibility"} and "tangents" in methods
