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
    req: dict[str, Any] = copy.deepcopy(EXAMPLE)
    req["grid_step_nm"] = 0.005
    r = client.post("/v1/reroutes", json=req, headers=viewer_headers)
    assert r.status_code == 422
    assert r.json()["max_grid_nodes"] > 0


def test_bow_tie_polygon_is_repaired_and_said_so(
    client: TestClient, viewer_headers: dict[str, str]
) -> None:
    req: dict[str, Any] = copy.deepcopy(EXAMPLE)
    bow = [[11.70, 57.78], [11.90, 57.88], [11.90, 57.78], [11.70, 57.88], [11.70, 57.78]]
    req["no_go_areas"]["features"][0]["geometry"]["coordinates"] = [bow]
    r = client.post("/v1/reroutes", json=req, headers=viewer_headers)
    assert r.status_code == 200, r.text
    assert any("make_valid" in n for n in r.json()["notes"])
