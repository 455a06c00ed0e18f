"""HTTP tests of POST /v1/simulations (issue 14): synthesis and plan references, truth-wind
errors, the 422s for references the aircraft cannot fly, and no NaN in any response."""

from __future__ import annotations

import copy
import json
import math
from datetime import datetime
from pathlib import Path
from typing import Any

import pytest
from fastapi.testclient import TestClient

from app.schemas.simulations import EXAMPLE
from app.schemas.trajectories import EXAMPLE as SYNTHESIS
from app.store.blobs import put_blob
from app.store.models import GribFile, PathLibraryRow

DATA = Path(__file__).resolve().parents[1] / "data"
URL = "/v1/simulations"


@pytest.fixture
def stored(client: TestClient) -> TestClient:
    state = client.app.state.aman  # type: ignore[attr-defined]
    doc = json.loads((DATA / "planner" / "esgg_path_library.json").read_text())
    nc = (DATA / "weather" / "esgg_weather_190410.nc").read_bytes()
    with state.sessions() as s:
        s.add(PathLibraryRow(id="lib-esgg", airport_icao="ESGG", document=doc))
        digest = put_blob(s, nc)
        s.add(GribFile(id="era5", sha256=digest, filename="esgg_weather_190410.nc", meta={}))
        s.commit()
    return client


def _finite(x: Any) -> bool:
    if isinstance(x, float):
        return math.isfinite(x)
    if isinstance(x, dict):
        return all(_finite(v) for v in x.values())
    if isinstance(x, list):
        return all(_finite(v) for v in x)
    return True


def _post(client: TestClient, headers: dict[str, str], body: dict[str, Any]):  # type: ignore[no-untyped-def]
    return client.post(URL, json=body, headers=headers)


def test_example_synthesis_with_a_wind_error(client: TestClient, viewer_headers) -> None:  # type: ignore[no-untyped-def]
    r = _post(client, viewer_headers, EXAMPLE)  # the /docs example: 10 kt more headwind
    assert r.status_code == 200, r.text
    out = r.json()
    assert out["reference_kind"] == "synthesis" and out["time_control"] is True
    assert out["reference_gate_delay_s"] == 0.0 == out["reference_threshold_delay_s"]
    # proportional time control leaves a few seconds (dw / k_vx along track)
    assert 1.0 < out["threshold_time_error_s"] < 10.0
    assert out["bank_limit_deg"] == 30.0
    assert out["samples"][0]["t_s"] == 0.0 and len(out["samples"]) > 30
    assert _finite(out)


def test_synthesis_calm_meets_the_times(client: TestClient, viewer_headers) -> None:  # type: ignore[no-untyped-def]
    body = {"reference": {"synthesis": SYNTHESIS}, "step_s": 0.5}
    out = _post(client, viewer_headers, body).json()
    assert abs(out["threshold_time_error_s"]) <= 0.5
    assert abs(out["gate_time_error_s"]) <= 0.5
    assert out["max_cross_track_error_ft"] < 100.0
    assert out["fuel_kg"] == 0.0  # E72's model has no forces


def test_plan_through_a_perturbed_truth(stored: TestClient, viewer_headers) -> None:  # type: ignore[no-untyped-def]
    plan = {
        "callsign": "SAS123",
        "aircraft_type": "A320",
        "path_library_id": "lib-esgg",
        "path_id": "P2",
        "entry_time": "2019-04-10T13:00:00Z",
        "sta": "2019-04-10T13:13:00Z",
        "grib_id": "era5",
        "tolerance_s": 1.0,
    }
    r = _post(stored, viewer_headers, {"reference": {"plan": plan}})
    if r.status_code == 422:  # the STA outside P2's window: take the window's middle
        w = r.json()["eta_window"]
        early, late = datetime.fromisoformat(w["earliest"]), datetime.fromisoformat(w["latest"])
        plan["sta"] = (early + (late - early) / 2).isoformat()
        r = _post(stored, viewer_headers, {"reference": {"plan": plan}})
    assert r.status_code == 200, r.text
    base = r.json()
    assert abs(base["threshold_time_error_s"]) < 3.0
    # the planner's final starts at approach speed: flown at the airspeed-rate limit the
    # reference may pass the gate late, never the threshold
    assert base["reference_gate_delay_s"] >= 0.0
    assert base["reference_threshold_delay_s"] < 0.01
    assert base["gate_time_error_s"] == pytest.approx(base["reference_gate_delay_s"], abs=3.0)
    assert base["fuel_kg"] > 50.0 and 0.0 <= base["mean_throttle"] <= 1.0
    body = {
        "reference": {"plan": plan},
        "truth_wind": {"random_error": {"sigma_kt": 8, "seed": 3}},
        "time_control": False,
        "output_interval_s": 30,
    }
    out = _post(stored, viewer_headers, body).json()
    assert "random error 8 kt" in out["truth_wind"]
    assert abs(out["threshold_time_error_s"]) > abs(base["threshold_time_error_s"])
    assert _finite(out)


def test_bank_over_the_limit_is_a_422_naming_the_waypoint(client, viewer_headers) -> None:  # type: ignore[no-untyped-def]
    syn = copy.deepcopy(SYNTHESIS)
    # a tight turn at high speed: 1500 ft radius at ~180 kt needs ~55 deg of bank at WP4
    syn["waypoints"][4]["turn_radius_ft"] = 1500
    syn["waypoints"][3]["speed_min_kt"] = syn["waypoints"][3]["speed_max_kt"]
    r = _post(client, viewer_headers, {"reference": {"synthesis": syn}})
    assert r.status_code == 422, r.text
    p = r.json()
    assert "bank" in p["detail"]
    loc = p["errors"][0]["loc"]
    assert loc[:4] == ["body", "reference", "synthesis", "waypoints"]
    assert isinstance(loc[4], int)


def test_speed_outside_the_envelope_is_a_422(client, viewer_headers) -> None:  # type: ignore[no-untyped-def]
    # the E72 STOL speeds (65 kt at touchdown) flown by an A320
    body = {"reference": {"synthesis": SYNTHESIS}, "aircraft_type": "A320"}
    r = _post(client, viewer_headers, body)
    assert r.status_code == 422, r.text
    p = r.json()
    assert "airspeed" in p["detail"] and p["quantity"] == "airspeed"
    assert p["errors"][0]["loc"][:4] == ["body", "reference", "synthesis", "waypoints"]


def test_malformed_requests(client, viewer_headers, stored) -> None:  # type: ignore[no-untyped-def]
    both = {"reference": {"synthesis": SYNTHESIS, "plan": None}, "step_s": 0.01}
    assert _post(client, viewer_headers, both).status_code == 422
    assert _post(client, viewer_headers, {"reference": {}}).status_code == 422
    body = {"reference": {"synthesis": SYNTHESIS}, "truth_wind": {"grib_id": "nope"}}
    r = _post(client, viewer_headers, body)
    assert r.status_code == 404
    assert r.json()["errors"][0]["loc"] == ["body", "truth_wind", "grib_id"]
    # no runway frame: the synthesis sits at 0 N 0 E, outside the ESGG field
    body = {"reference": {"synthesis": SYNTHESIS}, "truth_wind": {"grib_id": "era5"}}
    r = _post(stored, viewer_headers, body)
    assert r.status_code == 422
    assert r.json()["errors"][0]["loc"] == ["body", "truth_wind", "grib_id"]
    assert client.post(URL, json=EXAMPLE).status_code == 401


def test_advisory_check_on_the_flights_plan(tmp_path: Path) -> None:
    from app.main import create_app
    from tests.conftest import make_settings

    with TestClient(create_app(make_settings(tmp_path, load_demo=True))) as demo:
        seq = demo.get("/v1/airports/ESGG/schedule").json()["sequence"]
        on_path = [e for e in seq if e.get("plan")]
        assert on_path
        e = on_path[0]
        out = demo.get(f"/v1/flights/{e['callsign']}/plan").json()
        adv = out["advisory"]
        assert adv is not None and adv["target"] == "runway"
        assert adv["tolerance_s"] >= 10.0
        # flown through the plan's own forecast with time control: on time, and flyable
        assert adv["flyable"] is True and adv["reason"] is None
        assert abs(adv["time_error_s"]) <= adv["tolerance_s"]
        assert adv["meets_sta"] is True
        assert adv["fuel_kg"] > 0.0
        assert _finite(adv)
