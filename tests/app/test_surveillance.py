"""POST /v1/airports/{icao}/surveillance and the runways in use (issue 12, service side), on
SQLite and PostgreSQL, fed with the real ESGG arrivals of 2019-04-10 (tests/data/tracks, OpenSky
ADS-B every 5 s) into the demo airport (runway 03, library ``demo-esgg``, eight flights PUT by
hand around 08:00Z that must keep working)."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pandas as pd
import pytest
from fastapi.testclient import TestClient
from sqlalchemy import create_engine, func, select

from app.main import create_app
from app.services import airport_updates
from app.store.models import Flight, LiveTrackPoint, ScheduleVersion
from radar_analysis.presets import ESGG
from tests.conftest import DATA, make_settings

PLANNER = {"Authorization": "Bearer planner-key"}
VIEWER = {"Authorization": "Bearer viewer-key"}
ADMIN = {"Authorization": "Bearer admin-key"}
URL = "/v1/airports/ESGG/surveillance"
T_START = 1554879600.0  # 2019-04-10T07:00:00Z... the busiest half hour of the day starts here
LIBRARY_PATHS = {"P1", "P2", "P3", "P4", "P5"}


@pytest.fixture(scope="module")
def tracks() -> pd.DataFrame:
    raw = ESGG.read_csv(
        (DATA / "tracks" / "ESGG_190410_actual_trajectories_with_IDs.csv").read_bytes()
    )
    raw = raw.assign(callsign=raw["flightID"].str[6:].str.upper())
    return raw.sort_values(["timestamp", "callsign"]).reset_index(drop=True)


def report(row: Any) -> dict[str, Any]:
    return {
        "callsign": row.callsign,
        "time": pd.Timestamp(row.timestamp, unit="s", tz="UTC").isoformat(),
        "lat_deg": float(row.lat),
        "lon_deg": float(row.lon),
        "altitude_ft": float(row.baroAltitude),
    }


def batches(tracks: pd.DataFrame, t0: float, t1: float, step: float) -> Iterator[list[dict]]:
    sel = tracks[(tracks.timestamp >= t0) & (tracks.timestamp < t1)]
    for _, g in sel.groupby((sel.timestamp - t0) // step):
        yield [report(r) for r in g.itertuples()]


@pytest.fixture(params=["sqlite", "postgresql"])
def database_url(request: pytest.FixtureRequest, tmp_path: Path) -> Iterator[str]:
    if request.param == "sqlite":
        yield f"sqlite:///{tmp_path / 'aman.db'}"
    else:
        yield request.getfixturevalue("postgres_url")


@pytest.fixture
def demo(tmp_path: Path, database_url: str) -> Iterator[TestClient]:
    settings = make_settings(
        tmp_path,
        load_demo=True,
        database_url=database_url,
        surveillance_predictions_per_batch=10000,  # predict every flight due
    )
    with TestClient(create_app(settings), raise_server_exceptions=False) as c:
        c.database_url = database_url  # type: ignore[attr-defined]
        yield c


def _count(c: TestClient, what: Any) -> int:
    engine = create_engine(c.database_url)  # type: ignore[attr-defined]
    try:
        with engine.connect() as conn:
            return int(conn.scalar(select(func.count()).select_from(what)) or 0)
    finally:
        engine.dispose()


def _schedule(c: TestClient) -> dict[str, Any]:
    r = c.get("/v1/airports/ESGG/schedule")
    assert r.status_code == 200, r.text
    return r.json()


def _t(s: str) -> pd.Timestamp:
    return pd.Timestamp(s)


def test_a_real_half_hour_builds_the_schedule(demo: TestClient, tracks: pd.DataFrame) -> None:
    """30-s batches of the real feed: inbound flights join with the library's prediction, the
    hand-made demo flights stay, versions are consecutive, each report is stored once, and no
    STA moves once frozen (the freeze horizon counts from the feed's time)."""
    before = {e["callsign"] for e in _schedule(demo)["sequence"]}
    version = _schedule(demo)["version"]
    frozen: dict[str, str] = {}
    created: set[str] = set()
    removed: dict[str, str] = {}
    accepted = 0
    for batch in batches(tracks, T_START, T_START + 1500, 30.0):
        r = demo.post(URL, json={"reports": batch}, headers=PLANNER)
        assert r.status_code == 200, r.text
        out = r.json()
        assert out["received"] == len(batch)
        assert out["accepted"] + sum(out["dropped"].values()) == len(batch)
        accepted += out["accepted"]
        created |= set(out["created"])
        removed.update({x["callsign"]: x["reason"] for x in out["removed"]})
        if out["schedule_changed"]:
            assert out["version"] == version + 1
            version = out["version"]
        sched = _schedule(demo)
        assert sched["version"] == version
        assert _t(sched["generated_at"]) == _t(out["feed_time"])
        for e in sched["sequence"]:
            if e["callsign"] in frozen:
                assert e["sta_runway"] == frozen[e["callsign"]], e["callsign"]
            elif e["frozen"]:
                frozen[e["callsign"]] = e["sta_runway"]
    assert len(created) >= 6
    assert _count(demo, LiveTrackPoint) == accepted  # never stored twice
    sched = {e["callsign"]: e for e in _schedule(demo)["sequence"]}
    assert before <= set(sched)  # the flights PUT by hand are still scheduled
    assert all(sched[cs]["eta_window"]["source"] != "surveillance" for cs in before)
    live = [e for cs, e in sched.items() if cs in created]
    assert live, "no surveillance flight left in the schedule"
    for e in live:
        assert e["eta_window"]["source"] == "surveillance"
        p = e["prediction"]
        assert p is not None and p["path_id"] in LIBRARY_PATHS
        assert _t(e["eta_runway"]) == _t(p["eta_runway_p50"])
        assert 0 < p["time_to_go_s"] < 3600 and p["distance_to_go_nm"] > 0
        # the library's learnt model gives the 80% interval (issue 12's prediction API)
        assert _t(p["eta_runway_p10"]) <= _t(p["eta_runway_p50"]) <= _t(p["eta_runway_p90"])
        assert p["model"] in {"learnt-quantiles", "conditioned-nominal"}
        assert p["runway"] == "03" and 0 < p["probability"] <= 1
    # the tracks of this day end on final, about 10 NM out: they are lost, not landed
    assert set(removed.values()) <= {"lost", "landed"}
    flight = demo.get(f"/v1/flights/{live[0]['callsign']}")
    assert flight.status_code == 200 and flight.json()["airport_icao"] == "ESGG"
    # a flight PUT by hand keeps working next to them
    r = demo.put(
        "/v1/flights/HAND1",
        json={
            "airport_icao": "ESGG",
            "aircraft_type": "A320",
            "feeder_fix": "ENTRY-SW",
            "eta_feeder": "2019-04-10T09:00:00Z",
        },
        headers=PLANNER,
    )
    assert r.status_code == 200, r.text
    assert "HAND1" in {e["callsign"] for e in _schedule(demo)["sequence"]}


def test_duplicates_and_late_reports_are_counted_never_stored_twice(
    demo: TestClient, tracks: pd.DataFrame
) -> None:
    first, second = list(batches(tracks, T_START, T_START + 60, 30.0))[:2]
    assert demo.post(URL, json={"reports": second}, headers=PLANNER).status_code == 200
    n = _count(demo, LiveTrackPoint)
    assert n == len(second)
    r = demo.post(URL, json={"reports": second + second[:3]}, headers=PLANNER).json()
    assert r["accepted"] == 0 and r["dropped"]["duplicate"] == len(second) + 3
    r = demo.post(URL, json={"reports": first}, headers=PLANNER).json()
    late = sum(1 for x in first if x["callsign"] in {y["callsign"] for y in second})
    assert r["dropped"]["out_of_order"] == late and r["accepted"] == len(first) - late
    assert _count(demo, LiveTrackPoint) == n + len(first) - late


def test_jumps_distance_and_future_are_dropped(demo: TestClient, tracks: pd.DataFrame) -> None:
    (batch,) = list(batches(tracks, T_START, T_START + 10, 10.0))[:1]
    a = dict(batch[0])
    jump = {
        **a,
        "time": (_t(a["time"]) + pd.Timedelta(seconds=5)).isoformat(),
        "lat_deg": a["lat_deg"] + 1.0,
    }
    far = {**a, "callsign": "FAR1", "lat_deg": 60.5}  # 170 NM north of ESGG
    ahead = {**a, "callsign": "NEXT1", "time": "2199-01-01T00:00:00Z"}
    r = demo.post(URL, json={"reports": [a, jump, far, ahead]}, headers=PLANNER).json()
    assert r["accepted"] == 1
    assert r["dropped"] == {
        "future": 1,
        "outside_radius": 1,
        "out_of_order": 0,
        "duplicate": 0,
        "impossible_jump": 1,
    }


def test_a_failed_batch_writes_nothing(
    demo: TestClient, tracks: pd.DataFrame, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The schedule step fails (after the batch was screened and its flights changed, before
    the write transaction): nothing of the batch stays, and the same batch is taken whole
    afterwards."""
    batch_list = list(batches(tracks, T_START, T_START + 120, 60.0))
    assert demo.post(URL, json={"reports": batch_list[0]}, headers=PLANNER).status_code == 200
    points, flights = _count(demo, LiveTrackPoint), _count(demo, Flight)
    versions, version = _count(demo, ScheduleVersion), _schedule(demo)["version"]

    def broken(*args: Any, **kwargs: Any) -> Any:
        raise RuntimeError("disk full (injected)")

    monkeypatch.setattr(airport_updates, "compute_schedule", broken)
    r = demo.post(URL, json={"reports": batch_list[1]}, headers=PLANNER)
    assert r.status_code == 500
    assert (_count(demo, LiveTrackPoint), _count(demo, Flight)) == (points, flights)
    assert _count(demo, ScheduleVersion) == versions and _schedule(demo)["version"] == version
    monkeypatch.undo()
    r = demo.post(URL, json={"reports": batch_list[1]}, headers=PLANNER)
    assert r.status_code == 200, r.text
    assert r.json()["accepted"] == len(batch_list[1])
    assert r.json()["version"] == version + 1


def test_flights_leave_and_are_lost(demo: TestClient, tracks: pd.DataFrame) -> None:
    batch = next(batches(tracks, T_START, T_START + 60, 60.0))
    out = demo.post(URL, json={"reports": batch}, headers=PLANNER).json()
    assert out["created"], out
    cs = out["created"][0]
    mine = [x for x in batch if x["callsign"] == cs]
    # one report 150 NM away (outside the radius): it left
    far = {
        **mine[-1],
        "time": (_t(mine[-1]["time"]) + pd.Timedelta(seconds=5)).isoformat(),
        "lat_deg": 60.2,
    }
    r = demo.post(URL, json={"reports": [far]}, headers=PLANNER).json()
    assert r["dropped"]["outside_radius"] == 1
    assert {"callsign": cs, "reason": "left"} in r["removed"]
    # the others go silent: a report of another flight 6 min later makes them lost
    others = set(out["created"]) - {cs}
    late = {
        **far,
        "callsign": "LATE1",
        "lat_deg": 57.9,
        "time": (_t(far["time"]) + pd.Timedelta(seconds=360)).isoformat(),
    }
    r = demo.post(URL, json={"reports": [late]}, headers=PLANNER).json()
    assert {x["callsign"] for x in r["removed"] if x["reason"] == "lost"} == others
    assert not others & {e["callsign"] for e in _schedule(demo)["sequence"]}


@pytest.mark.parametrize(
    ("body", "loc"),
    [
        ({"reports": []}, ["reports"]),
        ({"reports": [{"callsign": "sas1 "}]}, ["reports", 0, "callsign"]),
        (
            {
                "reports": [
                    {
                        "callsign": "SAS1",
                        "time": "2019-04-10T07:00:00Z",
                        "lat_deg": 91,
                        "lon_deg": 12,
                        "altitude_ft": 3000,
                    }
                ]
            },
            ["reports", 0, "lat_deg"],
        ),
        (
            {
                "reports": [
                    {
                        "callsign": "SAS1",
                        "time": "2019-04-10T07:00:00",
                        "lat_deg": 57,
                        "lon_deg": 12,
                        "altitude_ft": 3000,
                    }
                ]
            },
            ["reports", 0, "time"],
        ),
        (
            {
                "reports": [
                    {
                        "callsign": "SAS1",
                        "time": "2019-04-10T07:00:00Z",
                        "lat_deg": 57,
                        "lon_deg": 12,
                        "altitude_ft": 3000,
                        "icao24": "xyz",
                    }
                ]
            },
            ["reports", 0, "icao24"],
        ),
    ],
)
def test_bad_batches_are_422_naming_the_field(
    client: TestClient, body: dict[str, Any], loc: list[Any]
) -> None:
    r = client.post(URL, json=body, headers=PLANNER)
    assert r.status_code == 422, r.text
    assert any(e["loc"][-len(loc) :] == loc for e in r.json()["errors"]), r.json()


def test_batch_size_is_bounded_and_roles_checked(client: TestClient) -> None:
    one = {
        "callsign": "SAS1",
        "time": "2019-04-10T07:00:00Z",
        "lat_deg": 57.6,
        "lon_deg": 12.2,
        "altitude_ft": 3000,
    }
    r = client.post(URL, json={"reports": [one] * 2001}, headers=PLANNER)
    assert r.status_code == 422 and r.json()["errors"][0]["loc"][-1] == "reports"
    assert client.post(URL, json={"reports": [one]}).status_code == 401
    assert client.post(URL, json={"reports": [one]}, headers=VIEWER).status_code == 403
    r = client.post(URL, json={"reports": [one]}, headers=PLANNER)
    assert r.status_code == 404 and r.json()["errors"][0]["loc"] == ["path", "icao"]


def test_runways_in_use(demo: TestClient) -> None:
    version = _schedule(demo)["version"]
    r = demo.put("/v1/airports/ESGG/runways-in-use", json={"runways": ["21"]}, headers=PLANNER)
    assert r.status_code == 422
    err = r.json()["errors"][0]
    assert err["loc"] == ["body", "runways", 0] and "'21'" in err["msg"]
    assert _schedule(demo)["version"] == version  # refused: nothing stored
    r = demo.put(
        "/v1/airports/ESGG/runways-in-use",
        json={"runways": ["03"], "time": "2019-04-10T07:00:00Z"},
        headers=PLANNER,
    )
    assert r.status_code == 200, r.text
    assert r.json() == {"airport_icao": "ESGG", "runways_in_use": ["03"], "version": version + 1}
    sched = _schedule(demo)
    assert sched["version"] == version + 1
    assert _t(sched["generated_at"]) == _t("2019-04-10T07:00:00Z")
    assert demo.get("/v1/airports/ESGG/runways-in-use").json()["runways_in_use"] == ["03"]
    assert demo.get("/v1/airports/ESGG").json()["runways_in_use"] == ["03"]
    assert (
        demo.put(
            "/v1/airports/ESGG/runways-in-use", json={"runways": ["03"]}, headers=VIEWER
        ).status_code
        == 403
    )
    # the admin's full configuration is checked the same way
    config = demo.get("/v1/airports/ESGG").json()
    config.pop("icao")
    config["runways_in_use"] = ["03", "09"]
    r = demo.put("/v1/airports/ESGG", json=config, headers=ADMIN)
    assert r.status_code == 422
    assert r.json()["errors"][0]["loc"] == ["body", "runways_in_use", 1]


def test_runway_ends_default_to_the_registry(client: TestClient) -> None:
    """An airport PUT without runways gets its ends from OurAirports (planner.aerodromes):
    Landvetter's 03 and 21, thresholds about 3.3 km apart, headings opposite."""
    r = client.put("/v1/airports/ESGG", json={}, headers=ADMIN)
    assert r.status_code == 200, r.text
    rws = {x["id"]: x for x in r.json()["runways"]}
    assert set(rws) == {"03", "21"}
    assert abs((rws["21"]["heading_deg"] - rws["03"]["heading_deg"]) % 360 - 180) < 1
    assert rws["03"]["elevation_ft"] is not None
    r = client.put("/v1/airports/ESGG/runways-in-use", json={"runways": ["21"]}, headers=PLANNER)
    assert r.status_code == 200 and r.json()["runways_in_use"] == ["21"]
    r = client.put("/v1/airports/ESGG/runways-in-use", json={"runways": ["09"]}, headers=PLANNER)
    assert r.status_code == 422 and "'09'" in r.json()["errors"][0]["msg"]
    r = client.put("/v1/airports/ESGG", json={"runways_in_use": ["09"]}, headers=ADMIN)
    assert r.status_code == 422 and r.json()["errors"][0]["loc"] == ["body", "runways_in_use", 0]
    r = client.put("/v1/airports/QQQQ", json={}, headers=ADMIN)  # no such aerodrome
    assert r.status_code == 422 and r.json()["errors"][0]["loc"] == ["body", "runways"]


def test_a_flight_put_by_hand_is_taken_over_by_its_reports(
    demo: TestClient, tracks: pd.DataFrame
) -> None:
    """A flight PUT by hand is scheduled from its record until reports of its callsign come:
    then it is updated (not created twice), keeps its hand-given type and wake category, and
    its ETA comes from surveillance."""
    batch = next(batches(tracks, T_START, T_START + 60, 60.0))
    cs = batch[0]["callsign"]
    body = {
        "airport_icao": "ESGG",
        "aircraft_type": "B744",
        "feeder_fix": "ENTRY-SW",
        "eta_feeder": "2019-04-10T07:05:00Z",
    }
    assert demo.put(f"/v1/flights/{cs}", json=body, headers=PLANNER).status_code == 200
    hand = {e["callsign"]: e for e in _schedule(demo)["sequence"]}[cs]
    assert hand["eta_window"]["source"] != "surveillance"
    out = demo.post(URL, json={"reports": batch}, headers=PLANNER).json()
    assert cs in out["updated"] and cs not in out["created"]
    entry = {e["callsign"]: e for e in _schedule(demo)["sequence"]}[cs]
    assert entry["eta_window"]["source"] == "surveillance"
    f = demo.get(f"/v1/flights/{cs}").json()
    assert f["aircraft_type"] == "B744" and f["wake_category"] == "H"
    assert f["feeder_fix"] is None and f["position"] is not None


def test_predictions_per_batch_is_a_count(tmp_path: Path, tracks: pd.DataFrame) -> None:
    """At most ``surveillance_predictions_per_batch`` flights are predicted per batch, those
    due longest first: the same feed gives the same schedule however busy the machine is."""
    settings = make_settings(
        tmp_path,
        load_demo=True,
        database_url=f"sqlite:///{tmp_path / 'aman.db'}",
        surveillance_predictions_per_batch=2,
    )
    window = tracks[(tracks.timestamp >= T_START) & (tracks.timestamp < T_START + 900)]
    callsigns = list(dict.fromkeys(window.callsign))[:5]
    assert len(callsigns) == 5
    first = [window[window.callsign == cs].iloc[:2] for cs in callsigns]
    later = [window[window.callsign == cs].iloc[2:3] for cs in callsigns]
    with TestClient(create_app(settings), raise_server_exceptions=False) as c:

        def predicted() -> set[str]:
            seq = _schedule(c)["sequence"]
            return {e["callsign"] for e in seq if e["callsign"] in callsigns and e["prediction"]}

        batch = [report(r) for g in first for r in g.itertuples()]
        r = c.post(URL, json={"reports": batch}, headers=PLANNER)
        assert r.status_code == 200, r.text
        assert len(predicted()) == 2
        batch = [report(r) for g in later for r in g.itertuples()]
        r = c.post(URL, json={"reports": batch}, headers=PLANNER)
        assert r.status_code == 200, r.text
        got = predicted()
        assert len(got) == 4  # the two predicted before are not due yet: two others are
