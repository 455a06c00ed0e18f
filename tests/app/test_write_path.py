"""The live write path under concurrent writers (issue 11, acceptance 1), on SQLite and on
PostgreSQL: 8 threads x 50 flight PUTs to one airport - no answer >= 500, every acknowledged
write readable at once, the versions consecutive - and two app instances on one database
(two replicas: each its own in-process queues) writing to the same airport.

In the second the airport is the demo's ESGG (library ``demo-esgg``, ERA5 forecast), so every
PUT moves a flight on a learnt path: its window is the planner's and the plans of the flights
whose STAs moved follow the version (app/services/pending_plans.py), checked once the burst
is over."""

from __future__ import annotations

import collections
import threading
from collections.abc import Iterator
from contextlib import ExitStack, contextmanager
from datetime import datetime, timedelta
from pathlib import Path
from typing import Any

import pytest
from fastapi.testclient import TestClient

from app.main import create_app
from tests.app.schedules import AIRPORT, FIXES, T0, TYPES, settled_schedule
from tests.conftest import make_settings

# real servers in processes of their own: among the first tests handed out (tests/conftest.py)
pytestmark = pytest.mark.slow

PLANNER = {"Authorization": "Bearer planner-key"}
ADMIN = {"Authorization": "Bearer admin-key"}
TOLERANCE_S = 1.0  # the demo airport's plan_tolerance_s


@pytest.fixture(params=["sqlite", "postgresql"])
def database_url(request: pytest.FixtureRequest, tmp_path: Path) -> Iterator[str]:
    if request.param == "sqlite":
        yield f"sqlite:///{tmp_path / 'aman.db'}"
    else:
        yield request.getfixturevalue("postgres_url")


@contextmanager
def _apps(
    tmp_path: Path, database_url: str, n: int, *, demo: bool = True
) -> Iterator[list[TestClient]]:
    """``n`` app instances (each its own process state) on one database, with the demo or
    with ESGG configured without a path library (every window from the flight record)."""
    with ExitStack() as stack:
        clients = []
        for k in range(n):
            settings = make_settings(
                tmp_path / f"app{k}",
                database_url=database_url,
                load_demo=demo,
                demo_traffic=False,
            )
            clients.append(stack.enter_context(TestClient(create_app(settings))))
        if not demo:
            r = clients[0].put("/v1/airports/ESGG", json=AIRPORT, headers=ADMIN)
            assert r.status_code == 200, r.text
        yield clients


def _flight(k: int, shift_s: int) -> dict[str, Any]:
    """Flight ``k`` of the burst: one every 2 min from T0, moved by ``shift_s``."""
    t = T0 + timedelta(seconds=120 * k + shift_s)
    return {
        "airport_icao": "ESGG",
        "aircraft_type": TYPES[k % len(TYPES)],
        "feeder_fix": FIXES[k % len(FIXES)],
        "eta_feeder": t.isoformat().replace("+00:00", "Z"),
    }


def _burst(
    clients: list[TestClient], writers: int, updates: int, per_writer: int, *, plans: bool
) -> None:
    """``writers`` threads (spread over ``clients``), each PUTting ``updates`` times to its
    own ``per_writer`` callsigns in turn; then the invariants (``plans``: and the plans)."""
    start = clients[0].get("/v1/airports/ESGG/schedule").json()["version"]
    status: collections.Counter[int] = collections.Counter()
    versions: set[int] = set()
    last: dict[str, dict[str, Any]] = {}
    unreadable: list[str] = []
    lock = threading.Lock()

    def writer(w: int) -> None:
        c = clients[w % len(clients)]
        for i in range(updates):
            k = w * per_writer + i % per_writer
            callsign, body = f"WP{k:03d}", _flight(k, 7 * ((i * 13 + w) % 9) - 28)
            r = c.put(f"/v1/flights/{callsign}", json=body, headers=PLANNER)
            with lock:
                status[r.status_code] += 1
            if r.status_code != 200:
                continue
            # acknowledged: readable at once, from any instance
            got = clients[(w + 1) % len(clients)].get(f"/v1/flights/{callsign}").json()
            with lock:
                versions.add(int(r.headers["AMAN-Schedule-Version"]))
                last[callsign] = body
                if got["eta_feeder"].replace("+00:00", "Z") != body["eta_feeder"]:
                    unreadable.append(callsign)

    threads = [threading.Thread(target=writer, args=(w,)) for w in range(writers)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()

    assert status == {200: writers * updates}, status  # no 5xx, no 409: nothing refused
    assert not unreadable, unreadable
    schedule = settled_schedule(clients[0], "ESGG")
    # consecutive: every version after the burst's start came from an acknowledged change
    assert versions == set(range(start + 1, schedule["version"] + 1))
    assert len(versions) <= writers * updates  # (a burst shares versions: coalesced)
    stored = {f["callsign"]: f for f in clients[-1].get("/v1/flights").json()["items"]}
    for callsign, body in last.items():
        assert stored[callsign]["eta_feeder"].replace("+00:00", "Z") == body["eta_feeder"]
    entries = {e["callsign"]: e for e in schedule["sequence"]}
    assert set(last) <= set(entries)
    if plans:
        _check_plans(entries, last)


def _check_plans(entries: dict[str, dict[str, Any]], last: dict[str, Any]) -> None:
    planned = 0
    for callsign in last:  # the plans followed the last STAs (none is pending any more)
        e = entries[callsign]
        assert e["eta_window"]["source"] == "planner", e["eta_window"]
        if e["plan"] is None:
            # the scheduler may ask more speed absorption than the path can fly (as before
            # issue 11, when plans were flown inside the write): said, not pending
            assert e["plan_note"].startswith("no plan meets the STA"), e["plan_note"]
            continue
        planned += 1
        sta = datetime.fromisoformat(e["sta_runway"])
        eta = datetime.fromisoformat(e["plan"]["eta_runway"])
        assert abs((eta - sta).total_seconds()) <= TOLERANCE_S + 1e-6
    assert planned >= len(last) // 2


def test_eight_writers_fifty_puts_each(tmp_path: Path, database_url: str) -> None:
    """(ESGG without a library: the write path itself, not the planner, is under test; the
    next test has the library and the plans.)"""
    with _apps(tmp_path, database_url, 1, demo=False) as clients:
        _burst(clients, writers=8, updates=50, per_writer=6, plans=False)


def test_two_instances_on_one_database(tmp_path: Path, database_url: str) -> None:
    """Each instance serialises its own writers; between them the write transaction's check
    (SQLite's single writer, PostgreSQL's advisory lock) makes one plan again."""
    with _apps(tmp_path, database_url, 2) as clients:
        _burst(clients, writers=4, updates=20, per_writer=4, plans=True)


def test_a_refused_change_leaves_the_others_of_its_burst(
    client: TestClient, admin_headers: dict[str, str]
) -> None:
    """Changes coalesced into one version are applied one by one: a refused one (422, 404)
    is refused alone and the burst's others are stored."""
    airport = {
        "runways": [
            {"id": "03", "threshold_lat_deg": 57.66, "threshold_lon_deg": 12.28, "heading_deg": 30}
        ]
    }
    assert client.put("/v1/airports/ESGG", json=airport, headers=admin_headers).status_code == 200
    status: dict[str, int] = {}
    lock = threading.Lock()

    def writer(w: int) -> None:
        for i in range(10):
            callsign = f"R{w}X{i}"
            body: dict[str, Any] = {
                "airport_icao": "ESGG",
                "aircraft_type": "A320",
                "eta_feeder": f"2019-04-10T08:{10 * w + i:02d}:00Z",
            }
            if i % 3 == 1:
                body["wake_category"] = "Q"  # not a category: 422
            if i % 3 == 2:
                body["airport_icao"] = "NONE"  # no such airport: 404
            r = client.put(f"/v1/flights/{callsign}", json=body, headers=PLANNER)
            with lock:
                status[callsign] = r.status_code

    threads = [threading.Thread(target=writer, args=(w,)) for w in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    expected = {f"R{w}X{i}": (200, 422, 404)[i % 3] for w in range(4) for i in range(10)}
    assert status == expected
    seq = client.get("/v1/airports/ESGG/schedule").json()["sequence"]
    assert {e["callsign"] for e in seq} == {c for c, s in expected.items() if s == 200}


def test_a_flight_moved_to_another_airport_changes_both(
    client: TestClient, admin_headers: dict[str, str]
) -> None:
    airport = {
        "runways": [
            {"id": "03", "threshold_lat_deg": 57.66, "threshold_lon_deg": 12.28, "heading_deg": 30}
        ]
    }
    for code in ("AAAA", "BBBB"):
        r = client.put(f"/v1/airports/{code}", json=airport, headers=admin_headers)
        assert r.status_code == 200 and r.headers["AMAN-Schedule-Version"] == "1"
    body = {"airport_icao": "AAAA", "aircraft_type": "A320", "eta_feeder": "2019-04-10T08:00:00Z"}
    r = client.put("/v1/flights/MOVE1", json=body, headers=PLANNER)
    assert r.status_code == 200 and r.headers["AMAN-Schedule-Version"] == "2"
    r = client.put("/v1/flights/MOVE1", json={**body, "airport_icao": "bbbb"}, headers=PLANNER)
    assert r.status_code == 200 and r.headers["AMAN-Schedule-Version"] == "2"  # BBBB's
    a = client.get("/v1/airports/AAAA/schedule").json()
    b = client.get("/v1/airports/BBBB/schedule").json()
    assert (a["version"], [e["callsign"] for e in a["sequence"]]) == (3, [])
    assert (b["version"], [e["callsign"] for e in b["sequence"]]) == (2, ["MOVE1"])
    assert client.get("/v1/flights/MOVE1").json()["airport_icao"] == "BBBB"
    r = client.delete("/v1/flights/MOVE1", headers=PLANNER)
    assert r.status_code == 204 and r.headers["AMAN-Schedule-Version"] == "3"
    assert client.get("/v1/airports/BBBB/schedule").json()["sequence"] == []


def test_the_plan_of_a_moved_sta_is_there_at_once(tmp_path: Path) -> None:
    """The version stores the new STAs first; GET /v1/flights/{callsign}/plan flies the plan
    meeting them at once, and the schedule shows the same plan once it followed."""
    with _apps(tmp_path, f"sqlite:///{tmp_path / 'aman.db'}", 1) as (c,):
        r = c.put("/v1/flights/NEW1", json=_flight(0, 0), headers=PLANNER)
        assert r.status_code == 200, r.text
        version = int(r.headers["AMAN-Schedule-Version"])
        plan = c.get("/v1/flights/NEW1/plan")
        assert plan.status_code == 200, plan.text
        schedule = settled_schedule(c, "ESGG")
        assert schedule["version"] == version  # the plans followed in the same version
        e = next(x for x in schedule["sequence"] if x["callsign"] == "NEW1")
        out = plan.json()
        end = datetime.fromisoformat(out["trajectory"][-1]["time"])
        assert abs((end - datetime.fromisoformat(e["sta_runway"])).total_seconds()) <= 1.0 + 1e-6
        assert (out["sap"], out["iterations"]) == (e["plan"]["sap"], e["plan"]["iterations"])
