"""Scheduling over HTTP: acceptance 1 (OR-Library optima through /v1/schedule/solve), the live
schedule (airport, flights, versions and their retention, freeze) and the diagram endpoints."""

import xml.etree.ElementTree as ET
from datetime import datetime
from pathlib import Path

import numpy as np
import pytest
from fastapi.testclient import TestClient
from pydantic import ValidationError
from sqlalchemy import select

from app.main import create_app
from app.settings import Settings
from app.store.models import ScheduleVersion
from planner.scheduling.orlib import read_airland
from tests.conftest import make_settings

AIRLAND = Path(__file__).resolve().parents[1] / "data" / "airland"
# Proven optima, Beasley et al. (2000), listed in tests/data/airland/KNOWN_OPTIMA.md
OPTIMA = {
    1: (700, 90),
    2: (1480, 210),
    3: (820, 60),
    4: (2520, 640),
    5: (3100, 650),
    6: (24442, 554),
    7: (1550, 0),
    8: (1950, 135),
}


def solve_body(k, runways):
    p = read_airland(AIRLAND / f"airland{k}.txt").problem
    return {
        "aircraft": [
            {
                "id": p.ids[i],
                "earliest_s": p.earliest[i],
                "target_s": p.target[i],
                "latest_s": p.latest[i],
                "cost_early_per_s": p.cost_early[i],
                "cost_late_per_s": p.cost_late[i],
            }
            for i in range(p.n)
        ],
        "separation_s": p.separation.tolist(),
        "runways": runways,
        "method": "optimal",
        "time_limit_s": 60,
    }, p


@pytest.mark.parametrize("runways", [1, 2])
@pytest.mark.parametrize("k", sorted(OPTIMA))
def test_solve_airland_optimum_over_http(client, viewer_headers, k, runways):
    body, p = solve_body(k, runways)
    r = client.post("/v1/schedule/solve", json=body, headers=viewer_headers)
    assert r.status_code == 200, r.text
    out = r.json()
    assert out["optimal"] is True and out["feasible"] is True
    assert out["cost"] == pytest.approx(OPTIMA[k][runways - 1], abs=1e-3)
    # independent check of the returned landings: every ordered pair on a runway separated
    idx = {a: i for i, a in enumerate(p.ids)}
    t = {(x["id"]): (x["time_s"], x["runway"]) for x in out["landings"]}
    for a, (ta, ra) in t.items():
        for b, (tb, rb) in t.items():
            if a != b and ra == rb and ta <= tb:
                assert tb - ta >= p.separation[idx[a], idx[b]] - 1e-6 or (ta == tb and a > b)
    # the elapsed time is reported, not asserted (acceptance figure: <= 10 s, see benchmark)
    assert out["elapsed_s"] > 0


def test_solve_with_categories_and_bad_matrix(client, viewer_headers):
    body = {
        "aircraft": [
            {"id": "H1", "earliest_s": 0, "target_s": 100, "latest_s": 1000, "wake_category": "H"},
            {
                "id": "L1",
                "earliest_s": 0,
                "target_s": 100,
                "latest_s": 1000,
                "wake_category": "L",
                "groundspeed_kt": 120,
            },
        ],
        "separation": "icao",
        "method": "fcfs",
    }
    r = client.post("/v1/schedule/solve", json=body, headers=viewer_headers)
    assert r.status_code == 200, r.text
    times = {x["id"]: x["time_s"] for x in r.json()["landings"]}
    # H leads (index order on equal targets); L follows by 6 NM at 120 kt = 180 s
    assert times["L1"] - times["H1"] == pytest.approx(180.0, abs=1e-6)
    body2 = {**body, "separation_s": [[0, 1]], "separation": None}
    r = client.post("/v1/schedule/solve", json=body2, headers=viewer_headers)
    assert r.status_code == 422
    assert r.headers["content-type"].startswith("application/problem+json")


def test_live_schedule_flow(client, admin_headers, planner_headers):
    airport = {
        "runways": [
            {
                "id": "03",
                "threshold_lat_deg": 57.6366,
                "threshold_lon_deg": 12.2538,
                "heading_deg": 30.0,
            }
        ],
        "feeder_fixes": [
            {"name": "F1", "lat_deg": 57.1, "lon_deg": 11.7, "distance_to_threshold_nm": 40.0}
        ],
        "separation": "recat_eu",
    }
    assert client.put("/v1/airports/TEST", json=airport, headers=planner_headers).status_code == 403
    r = client.put("/v1/airports/TEST", json=airport, headers=admin_headers)
    assert r.status_code == 200, r.text
    assert client.get("/v1/airports/TEST").json()["separation"] == "recat_eu"
    for i, (typ, t) in enumerate(
        [("B744", "08:00:00"), ("A320", "08:00:10"), ("E190", "08:00:20")]
    ):
        r = client.put(
            f"/v1/flights/T{i}",
            headers=planner_headers,
            json={
                "airport_icao": "TEST",
                "aircraft_type": typ,
                "feeder_fix": "F1",
                "eta_feeder": f"2030-01-01T{t}Z",
            },
        )
        assert r.status_code == 200, r.text
    assert client.get("/v1/flights/T0").json()["wake_category"] == "B"
    assert len(client.get("/v1/flights").json()["items"]) >= 3
    s = client.get("/v1/airports/TEST/schedule").json()
    assert s["version"] == 4  # airport PUT + three flight PUTs, one version each
    seq = s["sequence"]
    assert [e["callsign"] for e in seq] == ["T0", "T1", "T2"]
    sta = np.array(
        [datetime.fromisoformat(e["sta_runway"].replace("Z", "+00:00")).timestamp() for e in seq]
    )
    gaps = np.diff(sta)
    # RECAT-EU B -> D 4 NM, D -> E MRS 3 NM at the default approach speeds (135/125 kt); the
    # ROTs (60/55 s) are shorter
    assert gaps[0] == pytest.approx(4 * 3600 / 135, abs=1e-3)
    assert gaps[1] >= 3 * 3600 / 125 - 1e-3
    for e in seq:
        a = e["absorption"]
        assert e["delay_s"] == pytest.approx(a["speed_s"] + a["path_stretch_s"] + a["holding_s"])
    assert client.delete("/v1/flights/T1", headers=planner_headers).status_code == 204
    assert client.delete("/v1/flights/T1", headers=planner_headers).status_code == 404
    s2 = client.get("/v1/airports/TEST/schedule").json()
    assert s2["version"] == 5 and [e["callsign"] for e in s2["sequence"]] == ["T0", "T2"]
    svg = client.get("/v1/airports/TEST/time-distance.svg")
    assert svg.status_code == 200 and svg.headers["content-type"].startswith("image/svg+xml")
    ids = [
        el.get("id")
        for el in ET.fromstring(svg.content).iter()
        if (el.get("id") or "").startswith("flight-")
    ]
    assert sorted(ids) == ["flight-T0", "flight-T2"]
    png = client.get("/v1/airports/TEST/time-distance.png")
    assert png.status_code == 200 and png.content[:8] == b"\x89PNG\r\n\x1a\n"
    assert (
        client.put(
            "/v1/flights/XX",
            headers=planner_headers,
            json={
                "airport_icao": "NONE",
                "aircraft_type": "A320",
                "eta_feeder": "2030-01-01T08:00:00Z",
            },
        ).status_code
        == 404
    )


def test_only_the_newest_schedule_versions_are_kept(tmp_path, monkeypatch):
    """AMAN_SCHEDULE_VERSIONS_KEPT: storing a version deletes the airport's older ones (and
    no other airport's); numbering goes on from the latest."""
    monkeypatch.setenv("AMAN_SCHEDULE_VERSIONS_KEPT", "7")
    assert Settings().schedule_versions_kept == 7
    with pytest.raises(ValidationError):
        Settings(schedule_versions_kept=0)

    admin = {"Authorization": "Bearer admin-key"}
    planner = {"Authorization": "Bearer planner-key"}
    airport = {
        "runways": [
            {"id": "03", "threshold_lat_deg": 57.6, "threshold_lon_deg": 12.3, "heading_deg": 30}
        ]
    }
    with TestClient(create_app(make_settings(tmp_path, schedule_versions_kept=3))) as c:
        assert c.put("/v1/airports/AAAA", json=airport, headers=admin).status_code == 200
        assert c.put("/v1/airports/BBBB", json=airport, headers=admin).status_code == 200
        for i in range(5):  # AAAA versions 2..6
            body = {
                "airport_icao": "AAAA",
                "aircraft_type": "A320",
                "eta_feeder": f"2030-01-01T08:0{i}:00Z",
            }
            assert c.put(f"/v1/flights/F{i}", json=body, headers=planner).status_code == 200
        s = c.get("/v1/airports/AAAA/schedule").json()
        assert s["version"] == 6 and len(s["sequence"]) == 5

        def versions(icao):
            with c.app.state.aman.sessions() as session:
                q = select(ScheduleVersion.version).where(ScheduleVersion.airport_icao == icao)
                return sorted(session.scalars(q))

        assert versions("AAAA") == [4, 5, 6]
        assert versions("BBBB") == [1]  # another airport's versions are not touched
        assert c.delete("/v1/flights/F0", headers=planner).status_code == 204
        assert versions("AAAA") == [5, 6, 7]
        assert c.get("/v1/airports/AAAA/schedule").json()["version"] == 7
