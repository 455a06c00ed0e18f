"""HTTP tests of POST /v1/plans and POST /v1/descents/cas-mach-cas."""

from __future__ import annotations

import json
from datetime import datetime
from pathlib import Path

import pytest
from fastapi.testclient import TestClient

from app.store.blobs import put_blob
from app.store.models import GribFile, PathLibraryRow

DATA = Path(__file__).resolve().parents[1] / "data"


@pytest.fixture
def stored(client: TestClient) -> TestClient:
    """The ESGG library and the ERA5 day stored as the teammates' routes store them."""
    state = client.app.state.aman  # type: ignore[attr-defined]
    doc = json.loads((DATA / "planner" / "esgg_path_library.json").read_text())
    nc = (DATA / "weather" / "esgg_weather_190410.nc").read_bytes()
    with state.sessions() as s:
        s.add(PathLibraryRow(id="lib-esgg", airport_icao="ESGG", document=doc))
        digest = put_blob(s, nc)
        s.add(GribFile(id="era5", sha256=digest, filename="esgg_weather_190410.nc", meta={}))
        s.commit()
    return client


def _plan(client: TestClient, headers: dict[str, str], **kw: object):
    body = {
        "callsign": "SAS123",
        "aircraft_type": "A320",
        "path_library_id": "lib-esgg",
        "entry_time": "2019-04-10T13:00:00Z",
        "grib_id": "era5",
    }
    body.update(kw)
    return client.post("/v1/plans", json=body, headers=headers)


def test_plan_meets_sta(stored: TestClient, viewer_headers: dict[str, str]) -> None:
    # ask for P2's window first (a forced path with an impossible STA returns it in the 422)
    r = _plan(stored, viewer_headers, path_id="P2", sta="2019-04-10T13:00:01Z")
    assert r.status_code == 422
    win = r.json()["eta_window"]
    early, late = datetime.fromisoformat(win["earliest"]), datetime.fromisoformat(win["latest"])
    sta = early + (late - early) / 3
    r = _plan(stored, viewer_headers, path_id="P2", sta=sta.isoformat())
    assert r.status_code == 200, r.text
    out = r.json()
    assert out["path_id"] == "P2" and out["converged"]
    assert abs(out["time_error_s"]) <= 1.0
    assert out["selection"]["method"] == "requested"
    traj = out["trajectory"]
    assert traj[0]["time"].startswith("2019-04-10T13:00:00")
    assert abs((datetime.fromisoformat(traj[-1]["time"]) - sta).total_seconds()) <= 1.0
    assert {"altitude_ft", "tas_kt", "cas_kt", "groundspeed_kt", "heading_deg"} <= traj[0].keys()
    assert out["fuel_kg"] > 0
    assert out["wind_source"] == "grib:era5"


def test_plan_selects_and_reports_candidates(
    stored: TestClient, viewer_headers: dict[str, str]
) -> None:
    # 13 min after entry at the gate: inside the windows of the long paths P2 and P4 (their
    # nominal gate times are 13.2 and 14.3 min, from the library)
    r = _plan(stored, viewer_headers, sta_gate="2019-04-10T13:13:00Z", tolerance_s=3)
    assert r.status_code == 200, r.text
    out = r.json()
    assert out["target"] == "gate"
    cands = out["selection"]["candidates"]
    assert len(cands) == 5
    assert abs(out["time_error_s"]) <= 3.0
    feasible = [c for c in cands if c["feasible"]]
    best = min(feasible, key=lambda c: abs(c["nominal_time_error_s"]))
    assert out["path_id"] == best["path_id"]
    assert out["selection"]["method"] == "closest_nominal_time"


def test_sta_outside_window_is_422_with_window(
    stored: TestClient, viewer_headers: dict[str, str]
) -> None:
    r = _plan(stored, viewer_headers, sta="2019-04-10T15:00:00Z")
    assert r.status_code == 422
    body = r.json()
    assert body["errors"][0]["loc"] == ["body", "sta"]
    assert set(body["eta_window"]) >= {"earliest", "latest"}
    assert len(body["candidates"]) == 5


def test_plan_errors(stored: TestClient, viewer_headers: dict[str, str]) -> None:
    assert (
        _plan(
            stored, viewer_headers, path_library_id="nope", sta="2019-04-10T13:20:00Z"
        ).status_code
        == 404
    )
    assert (
        _plan(stored, viewer_headers, grib_id="nope", sta="2019-04-10T13:20:00Z").status_code == 404
    )
    assert (
        _plan(stored, viewer_headers, path_id="P9", sta="2019-04-10T13:20:00Z").status_code == 404
    )
    r = _plan(stored, viewer_headers, aircraft_type="ZZZZ", sta="2019-04-10T13:20:00Z")
    assert r.status_code == 422 and "A320" in r.json()["supported_types"]
    r = _plan(stored, viewer_headers)  # neither sta nor sta_gate
    assert r.status_code == 422
    assert stored.post("/v1/plans", json={}).status_code == 401


def test_descent_window(client: TestClient, viewer_headers: dict[str, str]) -> None:
    body = {
        "aircraft_type": "A320",
        "cruise_altitude_ft": 37000,
        "cruise_mach": 0.78,
        "end_altitude_ft": 10000,
        "cas_kt": 250,
        "required_time_s": 1900,
        "distance_to_go_nm": 200,
    }
    r = client.post("/v1/descents/cas-mach-cas", json=body, headers=viewer_headers)
    assert r.status_code == 200, r.text
    out = r.json()
    assert out["success"]
    assert out["window"]["min_s"] < out["descent_time_s"] < out["window"]["max_s"]
    times = [row["time_s"] for row in out["table"]]
    assert times == sorted(times, reverse=True)  # T_des falls with M*
    assert out["mach_min"] < out["mach"] < out["mach_max"]
    # a tail wind: same descent time at the same M*, longer top-of-descent distance
    r2 = client.post(
        "/v1/descents/cas-mach-cas",
        json={
            **body,
            "required_time_s": None,
            "wind": {"speed_kt": 40, "direction_from_deg": 180},
            "track_deg": 0,
        },
        headers=viewer_headers,
    )
    r3 = client.post(
        "/v1/descents/cas-mach-cas", json={**body, "required_time_s": None}, headers=viewer_headers
    )
    assert r2.json()["descent_time_s"] == pytest.approx(r3.json()["descent_time_s"], rel=1e-9)
    assert r2.json()["top_of_descent_distance_nm"] > r3.json()["top_of_descent_distance_nm"]


def test_descent_errors(client: TestClient, viewer_headers: dict[str, str]) -> None:
    base = {
        "aircraft_type": "A320",
        "cruise_altitude_ft": 37000,
        "cruise_mach": 0.78,
        "end_altitude_ft": 10000,
        "cas_kt": 250,
    }
    bad = {**base, "end_altitude_ft": 38000}
    assert (
        client.post("/v1/descents/cas-mach-cas", json=bad, headers=viewer_headers).status_code
        == 422
    )
    r = client.post(
        "/v1/descents/cas-mach-cas", json={**base, "aircraft_type": "ZZZZ"}, headers=viewer_headers
    )
    assert r.status_code == 422
    hopeless = {**base, "required_time_s": 100, "distance_to_go_nm": 300}
    r = client.post("/v1/descents/cas-mach-cas", json=hopeless, headers=viewer_headers)
    assert r.status_code == 422 and "window" in r.json()
    assert client.post("/v1/descents/cas-mach-cas", json=base).status_code == 401


NO_GO = {
    "type": "FeatureCollection",
    "features": [
        {
            "type": "Feature",
            "properties": {},
            # a ~3.5 km square on P2's first leg, 58.165 N 13.0 E (midpoint of the leg)
            "geometry": {
                "type": "Polygon",
                "coordinates": [
                    [[12.97, 58.15], [13.03, 58.15], [13.03, 58.18], [12.97, 58.18], [12.97, 58.15]]
                ],
            },
        }
    ],
}


def test_plan_flies_around_no_go_area(stored: TestClient, viewer_headers: dict[str, str]) -> None:
    import shapely.geometry

    plain = _plan(stored, viewer_headers, path_id="P2", sta="2019-04-10T13:00:01Z").json()
    win = plain["eta_window"]
    late = datetime.fromisoformat(win["latest"])
    # a late STA: the detour makes the path longer, so aim near the end of the plain window
    r = _plan(
        stored,
        viewer_headers,
        path_id="P2",
        sta=late.isoformat(),
        no_go_areas=NO_GO,
        fly_around={"safety_distance_nm": 2, "corridor_width_nm": 2, "grid_step_nm": 0.5},
    )
    assert r.status_code == 200, r.text
    out = r.json()
    assert out["no_go_areas_applied"]
    area = shapely.geometry.shape(NO_GO["features"][0]["geometry"])
    line = shapely.geometry.LineString([(p["lon_deg"], p["lat_deg"]) for p in out["trajectory"]])
    assert not line.intersects(area)
    # without the area the straight leg crosses it
    line0 = shapely.geometry.LineString([(13.31, 58.317), (12.687, 58.012)])
    assert line0.intersects(area)


def test_bad_no_go_areas(stored: TestClient, viewer_headers: dict[str, str]) -> None:
    bad = {
        "type": "FeatureCollection",
        "features": [{"type": "Feature", "geometry": {"type": "Point", "coordinates": [13, 58]}}],
    }
    r = _plan(stored, viewer_headers, sta="2019-04-10T13:20:00Z", no_go_areas=bad)
    assert r.status_code == 422
    assert r.json()["errors"][0]["loc"][:2] == ["body", "no_go_areas"]


def test_docs_examples_run_on_the_demo_data(tmp_path: Path) -> None:
    # the /docs examples name the demo rows (demo-esgg, demo-esgg-era5): they must work as is
    from app.main import create_app
    from app.schemas.plans import DescentIn, PlanIn
    from tests.conftest import make_settings

    headers = {"Authorization": "Bearer viewer-key"}
    with TestClient(create_app(make_settings(tmp_path, load_demo=True))) as c:
        plan = PlanIn.model_config["json_schema_extra"]["examples"][0]  # type: ignore[index]
        r = c.post("/v1/plans", json=plan, headers=headers)
        assert r.status_code == 200, r.text
        assert r.json()["converged"]
        desc = DescentIn.model_config["json_schema_extra"]["examples"][0]  # type: ignore[index]
        r = c.post("/v1/descents/cas-mach-cas", json=desc, headers=headers)
        assert r.status_code == 200, r.text


def _locs(r) -> list[list[object]]:  # type: ignore[no-untyped-def]
    return [e["loc"] for e in r.json().get("errors", [])]


def test_mass_outside_the_type_range_is_a_422_naming_it(
    stored: TestClient, viewer_headers: dict[str, str]
) -> None:
    # fuzz regression: mass_kg 699999 for an A320 was a 500 (overflow in openap's fuel law)
    r = _plan(stored, viewer_headers, sta="2019-04-10T13:17:00Z", mass_kg=699999.0)
    assert r.status_code == 422, r.text
    assert r.headers["content-type"].startswith("application/problem+json")
    assert _locs(r) == [["body", "mass_kg"]]
    assert r.json()["mass_range_kg"] == {"min": 42600.0, "max": 78000.0}


def test_descent_mass_outside_the_type_range_is_a_422(
    client: TestClient, viewer_headers: dict[str, str]
) -> None:
    # fuzz regression: mass_kg 5e-324 was a 500 (overflow in divide, planner/descent.py)
    base = {"aircraft_type": "A320", "cruise_altitude_ft": 37000, "cruise_mach": 0.78,
            "end_altitude_ft": 10000, "cas_kt": 250}  # fmt: skip
    url = "/v1/descents/cas-mach-cas"
    r = client.post(url, json={**base, "mass_kg": 5e-324}, headers=viewer_headers)
    assert r.status_code == 422 and _locs(r) == [["mass_kg"]]  # the schema's 1000 kg floor
    r = client.post(url, json={**base, "mass_kg": 1000.0}, headers=viewer_headers)
    assert r.status_code == 422 and _locs(r) == [["body", "mass_kg"]]  # below the A320's OEW
    head = {**base, "wind": {"speed_kt": 300, "direction_from_deg": 0}, "track_deg": 0}
    r = client.post(url, json=head, headers=viewer_headers)
    assert r.status_code == 422 and _locs(r) == [["body", "wind"]]


def test_entry_time_outside_the_forecast_or_the_calendar_is_a_422(
    stored: TestClient, viewer_headers: dict[str, str]
) -> None:
    r = _plan(stored, viewer_headers, entry_time="2019-04-09T13:00:00Z", sta="2019-04-09T13:17:00Z")
    assert r.status_code == 422 and _locs(r) == [["body", "entry_time"]]
    # still air: the trajectory's instants ran past year 9999 (a 500 from datetime)
    r = _plan(stored, viewer_headers, grib_id=None, entry_time="9999-12-31T23:59:00Z",
              sta="9999-12-31T23:59:59Z")  # fmt: skip
    assert r.status_code == 422 and _locs(r) == [["entry_time"]]


@pytest.mark.parametrize(
    ("properties", "field"),
    [
        ({"speed_kt": 1e308}, "speed_kt"),
        ({"speed_kt": "fast"}, "speed_kt"),
        ({"track_deg": float("1e300")}, "track_deg"),
    ],
)
def test_bad_moving_area_properties_are_a_422_naming_them(
    stored: TestClient, viewer_headers: dict[str, str], properties: dict[str, object], field: str
) -> None:
    # speed_kt 1e308 overflowed in planner.flyaround; "fast" was a ValueError (500)
    bad = json.loads(json.dumps(NO_GO))
    bad["features"][0]["properties"] = properties
    r = _plan(stored, viewer_headers, sta="2019-04-10T13:20:00Z", no_go_areas=bad)
    assert r.status_code == 422, r.text
    assert _locs(r) == [["body", "no_go_areas", "features", 0, "properties", field]]


def test_a_path_ending_above_the_airport_is_a_422_naming_it(
    client: TestClient, planner_headers: dict[str, str]
) -> None:
    # Issue 11: a hand-made path whose last waypoint lies at ESGG's reference point (57.6628,
    # 12.2798, openap's airport table), 3000 ft above the field, used to answer "the wind
    # exceeds the airspeed" in calm air (a 1 m final). Without a runway no final can be built.
    def wp(lat: float, lon: float, ft: float, name: str | None = None) -> dict[str, object]:
        return {"name": name, "lat_deg": lat, "lon_deg": lon,
                "altitude_ft": {"min": ft, "median": ft, "max": ft},
                "groundspeed_kt": {"min": 180, "median": 220, "max": 250}}  # fmt: skip

    lib = {
        "airport_icao": "ESGG",
        "paths": [
            {"id": "ARP", "waypoints": [wp(57.30, 11.90, 8000), wp(57.66, 12.28, 3500, "ARP")]}
        ],
    }
    r = client.put("/v1/path-libraries/lib-arp", json=lib, headers=planner_headers)
    assert r.status_code in (200, 201), r.text
    body = {"callsign": "SAS123", "aircraft_type": "A320", "path_library_id": "lib-arp",
            "entry_time": "2019-04-10T13:00:00Z", "sta": "2019-04-10T13:20:00Z"}  # fmt: skip
    r = client.post("/v1/plans", json=body, headers=planner_headers)
    assert r.status_code == 422, r.text
    problem = r.json()
    assert problem["errors"][0]["loc"] == ["body", "path_id"]
    assert "path 'ARP'" in problem["detail"] and "last waypoint 'ARP' (index 1" in problem["detail"]
    assert "wind" not in problem["detail"]
    assert problem["last_waypoint"]["index"] == 1


def test_the_client_chooses_the_trajectory_sampling(
    stored: TestClient, viewer_headers: dict[str, str]
) -> None:
    full = _plan(stored, viewer_headers, sta_gate="2019-04-10T13:13:00Z", tolerance_s=3)
    thin = _plan(stored, viewer_headers, sta_gate="2019-04-10T13:13:00Z", tolerance_s=3,
                 trajectory_interval_s=60)  # fmt: skip
    assert full.status_code == thin.status_code == 200, thin.text
    a, b = full.json()["trajectory"], thin.json()["trajectory"]
    assert len(b) < len(a) / 4
    assert b[0] == a[0] and b[-1] == a[-1]  # the entry and the threshold
    assert any(p["time"] == thin.json()["eta_gate"].replace("+00:00", "Z") for p in b)
    assert {tuple(p.items()) for p in b} <= {tuple(p.items()) for p in a}  # samples, as they are
    r = _plan(stored, viewer_headers, sta_gate="2019-04-10T13:13:00Z", trajectory_interval_s=0)
    assert r.status_code == 422 and r.json()["errors"][0]["loc"][-1] == "trajectory_interval_s"


def test_a_deleted_library_is_not_planned_on_from_a_cached_lookup(
    stored: TestClient, viewer_headers: dict[str, str], planner_headers: dict[str, str]
) -> None:
    assert _plan(stored, viewer_headers, sta="2019-04-10T13:17:00Z").status_code == 200
    r = stored.delete("/v1/path-libraries/lib-esgg", headers=planner_headers)
    assert r.status_code == 204, r.text
    r = _plan(stored, viewer_headers, sta="2019-04-10T13:17:00Z")  # within the reuse second
    assert r.status_code == 404 and r.json()["errors"][0]["loc"] == ["body", "path_library_id"]
