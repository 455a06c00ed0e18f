"""The live schedule on a path library (issue 7: "for each scheduled flight the plan that meets
its STAs"): windows from planner.plan.eta_window in the newest covering forecast, a plan per
sequence entry meeting its STA, the frozen STAs kept, GET /v1/flights/{callsign}/plan, and
concurrent writers serialised by the airport lock.

The app runs with the demo bundle: ESGG runway 03 on the demo library ``demo-esgg`` (5 paths
learnt from the 2019-04-10 tracks), the ERA5 day ``demo-esgg-era5`` and eight flights around
08:00Z (app/demo/schedule/esgg.json; DEMO08 is off every path)."""

from __future__ import annotations

import collections
import json
import threading
from collections.abc import Iterator
from datetime import UTC, datetime, timedelta
from pathlib import Path
from typing import Any

import httpx
import pytest
from fastapi.testclient import TestClient

import weather
from app.main import create_app
from app.services import flight_plans, flight_windows, live_schedule
from planner.plan import eta_window
from planner.wind import CALM
from radar_analysis.library_io import library_from_dict
from tests.app.schedules import settled_schedule
from tests.app.server import Server
from tests.conftest import make_settings

# real servers in processes of their own: among the first tests handed out (tests/conftest.py)
pytestmark = pytest.mark.slow

DEMO = Path(__file__).resolve().parents[2] / "app" / "demo"
LIBRARY = library_from_dict(json.loads((DEMO / "radar" / "esgg_path_library.json").read_text()))
FLIGHTS = json.loads((DEMO / "schedule" / "esgg.json").read_text())["flights"]
ON_PATH = [c for c in FLIGHTS if c != "DEMO08"]
TOLERANCE_S = 1.0  # the demo airport's plan_tolerance_s
ISO_S = 1e-6  # instants are stored as ISO-8601 with microseconds
ADMIN = {"Authorization": "Bearer admin-key"}
PLANNER = {"Authorization": "Bearer planner-key"}


@pytest.fixture(scope="module")
def era5() -> weather.WindField:
    return weather.load(DEMO / "weather" / "esgg_weather_190410.nc")


@pytest.fixture
def demo(tmp_path: Path) -> Iterator[TestClient]:
    with TestClient(create_app(make_settings(tmp_path, load_demo=True))) as c:
        yield c


def _t(s: str) -> datetime:
    return datetime.fromisoformat(s.replace("Z", "+00:00"))


def _entry_time(f: dict[str, Any]) -> datetime:
    return _t(f.get("eta_feeder") or f["time"])


def _schedule(client: TestClient) -> dict[str, dict[str, Any]]:
    """The sequence once the plans of the last change have followed its STAs."""
    return {e["callsign"]: e for e in settled_schedule(client, "ESGG")["sequence"]}


def _clock(monkeypatch: pytest.MonkeyPatch, t: datetime) -> None:
    monkeypatch.setattr(live_schedule, "clock", lambda: t.timestamp())


def test_windows_are_the_planners(demo: TestClient, era5: weather.WindField) -> None:
    seq = _schedule(demo)
    assert set(seq) == set(FLIGHTS)
    paths = {p.id: p for p in LIBRARY.paths}
    for callsign in ON_PATH:
        f, w = FLIGHTS[callsign], seq[callsign]["eta_window"]
        assert w["source"] == "planner", (callsign, w)
        assert w["wind_source"] == "grib:demo-esgg-era5"
        # the path: named by the flight, else the one starting at its feeder fix / position
        assert w["path_match"] == ("path_id" if "path_id" in f else "nearest_entry")
        if "path_id" in f:
            assert w["path_id"] == f["path_id"]
        else:
            assert w["entry_offset_nm"] <= 5.0
        expected = eta_window(
            paths[w["path_id"]], f["aircraft_type"], _entry_time(f), era5, airport_icao="ESGG"
        )
        for name in (
            "gate_earliest",
            "gate_nominal",
            "gate_latest",
            "runway_earliest",
            "runway_nominal",
            "runway_latest",
        ):
            got = _t(w[name])
            assert abs((got - getattr(expected, name)).total_seconds()) <= ISO_S, (callsign, name)
        # the scheduler's nominal ETAs are the planner's
        assert _t(seq[callsign]["eta_runway"]) == _t(w["runway_nominal"])
        assert _t(seq[callsign]["eta_gate"]) == _t(w["gate_nominal"])
    # off every path: the flight record's default window, and the reason
    off = seq["DEMO08"]
    assert off["eta_window"]["source"] == "flight_record"
    assert "no path of library demo-esgg starts within 5 NM" in off["eta_window"]["note"]
    assert off["plan"] is None and off["plan_note"]


def test_every_entry_on_a_path_carries_a_plan_meeting_its_sta(demo: TestClient) -> None:
    seq = _schedule(demo)
    delayed = 0
    for callsign in ON_PATH:
        e = seq[callsign]
        plan = e["plan"]
        assert plan is not None, (callsign, e["plan_note"])
        assert plan["converged"] and plan["path_id"] == e["eta_window"]["path_id"]
        error = (_t(plan["eta_runway"]) - _t(e["sta_runway"])).total_seconds()
        assert abs(error) <= TOLERANCE_S + ISO_S, (callsign, error)
        assert plan["time_error_s"] == pytest.approx(error, abs=ISO_S)
        # the delay absorbed upstream is flown first: the plan enters that much later
        upstream = e["absorption"]["path_stretch_s"] + e["absorption"]["holding_s"]
        entry = _entry_time(FLIGHTS[callsign]) + timedelta(seconds=upstream)
        assert abs((_t(plan["entry_time"]) - entry).total_seconds()) <= ISO_S
        assert plan["fuel_kg"] > 0
        delayed += e["delay_s"] > 1.0
    assert delayed >= 2  # the demo has conflicts, so some plans slow down (SAP < 0)


def test_plan_endpoint_returns_the_trajectory_meeting_the_sta(
    demo: TestClient, viewer_headers: dict[str, str]
) -> None:
    seq = _schedule(demo)
    for callsign in ("DEMO01", "DEMO04"):  # delayed by speed control / on time, on P1 / P4
        e = seq[callsign]
        r = demo.get(f"/v1/flights/{callsign}/plan")
        assert r.status_code == 200, r.text
        out = r.json()
        traj = out["trajectory"]
        assert out["path_id"] == e["plan"]["path_id"]
        assert out["sap"] == pytest.approx(e["plan"]["sap"], abs=1e-12)
        assert out["iterations"] == e["plan"]["iterations"]
        assert _t(traj[0]["time"]) == _t(e["plan"]["entry_time"])
        end = (_t(traj[-1]["time"]) - _t(e["sta_runway"])).total_seconds()
        assert abs(end) <= TOLERANCE_S + ISO_S
        assert _t(out["eta_runway"]) == _t(e["plan"]["eta_runway"])
        # the same as asking POST /v1/plans with the schedule's inputs
        body = {
            "callsign": callsign,
            "aircraft_type": FLIGHTS[callsign]["aircraft_type"],
            "path_library_id": "demo-esgg",
            "path_id": out["path_id"],
            "entry_time": e["plan"]["entry_time"],
            "sta": e["sta_runway"],
            "grib_id": "demo-esgg-era5",
            "tolerance_s": TOLERANCE_S,
        }
        posted = demo.post("/v1/plans", json=body, headers=viewer_headers)
        assert posted.status_code == 200, posted.text
        # GET adds the advisory check (issue 14); POST /v1/plans does not run it
        assert out["advisory"] is not None
        assert posted.json() == {**out, "advisory": None}
    # no plan: off every path / unknown flight
    assert demo.get("/v1/flights/DEMO08/plan").status_code == 404
    assert demo.get("/v1/flights/NOBODY/plan").status_code == 404


def test_frozen_flights_keep_their_stas_and_plans(
    demo: TestClient, planner_headers: dict[str, str], monkeypatch: pytest.MonkeyPatch
) -> None:
    before = _schedule(demo)
    now = datetime(2019, 4, 10, 7, 58, tzinfo=UTC)
    _clock(monkeypatch, now)
    horizon = timedelta(seconds=1200)  # the demo's freeze_horizon_s
    frozen = [c for c, e in before.items() if _t(e["sta_runway"]) <= now + horizon]
    assert len(frozen) >= 3
    # a heavy entering on P2 before everyone wants the first slot
    r = demo.put(
        "/v1/flights/HEAVY1",
        json={
            "airport_icao": "ESGG",
            "aircraft_type": "A333",
            "feeder_fix": "ENTRY-NE",
            "eta_feeder": "2019-04-10T07:53:00Z",
        },
        headers=planner_headers,
    )
    assert r.status_code == 200, r.text
    after = _schedule(demo)
    for c in frozen:
        assert after[c]["frozen"]
        assert after[c]["sta_runway"] == before[c]["sta_runway"]
        assert after[c]["sta_gate"] == before[c]["sta_gate"]
        assert after[c]["plan"] == before[c]["plan"]
    heavy = after["HEAVY1"]
    assert not heavy["frozen"] and heavy["plan"] is not None
    nominal = _t(heavy["eta_window"]["runway_nominal"])
    assert _t(heavy["sta_runway"]) > nominal  # it had to give way to the frozen flights
    error = (_t(heavy["plan"]["eta_runway"]) - _t(heavy["sta_runway"])).total_seconds()
    assert abs(error) <= TOLERANCE_S + ISO_S


def test_an_update_replans_only_the_flights_it_moves(
    demo: TestClient, planner_headers: dict[str, str], monkeypatch: pytest.MonkeyPatch
) -> None:
    _clock(monkeypatch, datetime(2019, 4, 10, 7, 0, tzinfo=UTC))  # nothing frozen
    calls: collections.Counter[str] = collections.Counter()
    windows: collections.Counter[str] = collections.Counter()
    real_plan, real_window = flight_plans.plan_to_meet, flight_windows.planned_window

    def plan(*args: Any, **kw: Any) -> Any:
        calls[args[1]] += 1
        return real_plan(*args, **kw)

    def window(*args: Any, **kw: Any) -> Any:
        windows[args[0].id] += 1
        return real_window(*args, **kw)

    monkeypatch.setattr(flight_plans, "plan_to_meet", plan)
    monkeypatch.setattr(flight_windows, "planned_window", window)
    before = _schedule(demo)
    # the same data again: nothing to fly
    body = FLIGHTS["DEMO07"]
    assert demo.put("/v1/flights/DEMO07", json=body, headers=planner_headers).status_code == 200
    assert not calls and not windows
    again = _schedule(demo)
    assert {c: e["plan"] for c, e in again.items()} == {c: e["plan"] for c, e in before.items()}
    # the last lander 2.5 min later (more than its 84 s delay): its window (in still air to pick
    # the forecast, then in the forecast) and its plan only
    later = {**body, "eta_feeder": "2019-04-10T08:14:30Z"}
    assert demo.put("/v1/flights/DEMO07", json=later, headers=planner_headers).status_code == 200
    moved = _schedule(demo)
    changed = {c for c in moved if moved[c]["sta_runway"] != before[c]["sta_runway"]}
    assert changed == {"DEMO07"}
    assert windows == {"P1": 2} and calls == {"P1": 1}
    e = moved["DEMO07"]
    assert abs((_t(e["plan"]["eta_runway"]) - _t(e["sta_runway"])).total_seconds()) <= 1.0


def test_calm_air_when_no_forecast_covers_the_flight(
    demo: TestClient, planner_headers: dict[str, str]
) -> None:
    body = {
        "airport_icao": "ESGG",
        "aircraft_type": "A320",
        "feeder_fix": "ENTRY-S",
        "eta_feeder": "2019-04-12T08:00:00Z",  # the demo forecast is of 2019-04-10
    }
    assert demo.put("/v1/flights/LATE1", json=body, headers=planner_headers).status_code == 200
    e = _schedule(demo)["LATE1"]
    w = e["eta_window"]
    assert w["source"] == "planner" and w["path_id"] == "P3"
    assert w["wind_source"].startswith("calm air, ISA: no stored forecast covers")
    expected = eta_window(
        LIBRARY.paths[2], "A320", _t(body["eta_feeder"]), CALM, airport_icao="ESGG"
    )
    assert abs((_t(w["runway_latest"]) - expected.runway_latest).total_seconds()) <= ISO_S
    assert e["plan"]["wind_source"] == w["wind_source"]
    r = demo.get("/v1/flights/LATE1/plan")
    assert r.status_code == 200 and r.json()["wind_source"] == w["wind_source"]


def test_flight_record_validation_and_position(
    demo: TestClient, planner_headers: dict[str, str]
) -> None:
    base = {"airport_icao": "ESGG", "aircraft_type": "A320"}

    def put(callsign: str, **kw: object) -> httpx.Response:
        return demo.put(f"/v1/flights/{callsign}", json={**base, **kw}, headers=planner_headers)

    at = "2019-04-10T09:00:00Z"
    r = put("BAD1", path_id="P9", eta_feeder=at)
    assert r.status_code == 422 and r.json()["errors"][0]["loc"] == ["body", "path_id"]
    r = put("BAD2", eta_feeder="2019-04-10T09:00:00Z", time="2019-04-10T09:00:00Z")
    assert r.status_code == 422
    assert put("BAD3", feeder_fix="ENTRY-S").status_code == 422  # no time at all
    assert put("A" * 17, feeder_fix="ENTRY-S", eta_feeder="2019-04-10T09:00:00Z").status_code == 422
    r = put("BAD4", feeder_fix="ENTRY-S", eta_feeder="9999-12-31T23:59:00Z")
    assert r.status_code == 422  # its STAs would not be datetimes any more
    r = put(
        "BAD5", feeder_fix="ENTRY-S", eta_feeder="2019-04-10T09:00:00Z", final_groundspeed_kt=1e-9
    )
    assert r.status_code == 422
    # a type openap does not know, with its wake category: on a path, but the record's window
    r = put("ZZZ1", aircraft_type="ZZZZ", wake_category="M", feeder_fix="ENTRY-S", eta_feeder=at)
    assert r.status_code == 200, r.text
    e = _schedule(demo)["ZZZ1"]
    assert e["eta_window"]["source"] == "flight_record" and e["plan"] is None
    assert e["eta_window"]["note"].startswith("the planner cannot fly it: unknown aircraft type")
    # a position 1.4 NM from P4's entry at a time: tied to P4, entry = that time
    r = put("POS1", position={"lat_deg": 58.48, "lon_deg": 13.27}, time="2019-04-10T09:00:00Z")
    assert r.status_code == 200, r.text
    w = _schedule(demo)["POS1"]["eta_window"]
    assert (w["path_id"], w["path_match"]) == ("P4", "nearest_entry")
    assert 0.5 < w["entry_offset_nm"] < 2.0
    # an airport without a library: path_id refused, windows from the record
    airport = demo.get("/v1/airports/ESGG").json()
    del airport["icao"]
    airport["path_library_id"] = None
    assert demo.put("/v1/airports/ESGX", json=airport, headers=ADMIN).status_code == 200
    assert put("NOLIB", airport_icao="ESGX", path_id="P1", eta_feeder=at).status_code == 422
    assert put("NOLIB", airport_icao="ESGX", feeder_fix="ENTRY-S", eta_feeder=at).status_code == 200
    e = demo.get("/v1/airports/ESGX/schedule").json()["sequence"][0]
    assert e["eta_window"]["source"] == "flight_record" and e["plan"] is None
    assert e["eta_window"]["note"] == "the airport has no path_library_id"


def test_plan_is_refused_once_its_library_changed(demo: TestClient) -> None:
    lib = demo.get("/v1/path-libraries/demo-esgg").json()
    r = demo.put("/v1/path-libraries/demo-esgg", json=lib, headers=ADMIN)
    assert r.status_code in (200, 201), r.text
    r = demo.get("/v1/flights/DEMO03/plan")
    assert r.status_code == 409 and "changed" in r.json()["detail"]


# ---------------------------------------------------------------- concurrency (real server)


@pytest.fixture(params=["sqlite", "postgresql"])
def database_url(request: pytest.FixtureRequest, tmp_path: Path) -> Iterator[str]:
    if request.param == "sqlite":
        yield f"sqlite:///{tmp_path / 'aman.db'}"
    else:
        yield request.getfixturevalue("postgres_url")


def test_concurrent_writers_get_consecutive_versions(database_url: str, tmp_path: Path) -> None:
    """Six writers PUT and DELETE the same ten callsigns (often with unchanged data, which
    writes nothing before the schedule): without the airport lock about half of them lost the
    race for uq_schedule_version (409); with it, none does and no version number is skipped.

    Changes that arrive while one is being planned are coalesced into one version (issue
    11), so each acknowledged change names its version (``AMAN-Schedule-Version``): together
    they are every version after the airport's first, none skipped."""
    server = Server(database_url, tmp_path)
    server.start()
    status: collections.Counter[int] = collections.Counter()
    versions: set[int] = set()
    lock = threading.Lock()
    airport = {
        "runways": [
            {"id": "03", "threshold_lat_deg": 57.66, "threshold_lon_deg": 12.28, "heading_deg": 30}
        ]
    }

    def writer(w: int) -> None:
        with httpx.Client(base_url=server.url, timeout=60, headers=PLANNER) as c:
            for i in range(25):
                body = {
                    "airport_icao": "ESGG",
                    "aircraft_type": "A320",
                    "eta_feeder": f"2019-04-10T08:{i % 60:02d}:00Z",
                }
                r = c.put(f"/v1/flights/S{i % 10}", json=body)
                d = c.delete(f"/v1/flights/S{(i + w) % 10}") if i % 5 == w % 5 else None
                with lock:
                    for x in (r, d):
                        if x is not None:
                            status[x.status_code] += 1
                            if x.status_code in (200, 204):
                                versions.add(int(x.headers["AMAN-Schedule-Version"]))

    try:
        with httpx.Client(base_url=server.url, timeout=60) as c:
            r = c.put("/v1/airports/ESGG", json=airport, headers=ADMIN)
            assert r.status_code == 200
        threads = [threading.Thread(target=writer, args=(w,)) for w in range(6)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        with httpx.Client(base_url=server.url, timeout=60) as c:
            version = c.get("/v1/airports/ESGG/schedule").json()["version"]
    finally:
        server.stop()
    assert set(status) <= {200, 204, 404}, status
    assert versions == set(range(2, version + 1))
