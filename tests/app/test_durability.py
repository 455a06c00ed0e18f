"""Durability (foundation acceptance 5): what the API acknowledged survives a restart and a
SIGKILL in the middle of a write burst, on SQLite and on PostgreSQL. The service runs as a real
``aman serve`` process; the database is the real one."""

from __future__ import annotations

import threading
import time
from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest
from sqlalchemy import create_engine, text

from tests.app.server import Server
from tests.conftest import DATA

# real servers in processes of their own: among the first tests handed out (tests/conftest.py)
pytestmark = pytest.mark.slow

ADMIN = {"Authorization": "Bearer admin-key"}
PLANNER = {"Authorization": "Bearer planner-key"}
AIRPORT = {
    "runways": [
        {
            "id": "03",
            "threshold_lat_deg": 57.6547,
            "threshold_lon_deg": 12.2707,
            "heading_deg": 30.0,
        }
    ],
    "separation": "icao",
}
GRIB = DATA / "weather" / "uv_on_different_levels.grib"


def _flight(i: int, minute: int = 0) -> dict[str, object]:
    return {
        "airport_icao": "ESGG",
        "aircraft_type": "A320",
        "eta_feeder": f"2019-04-10T{8 + i // 60:02d}:{i % 60:02d}:{minute:02d}Z",
    }


@pytest.fixture(params=["sqlite", "postgresql"])
def database_url(request: pytest.FixtureRequest, tmp_path: Path) -> Iterator[str]:
    if request.param == "sqlite":
        yield f"sqlite:///{tmp_path / 'aman.db'}"
    else:
        yield request.getfixturevalue("postgres_url")


def test_restart_reads_everything_back(database_url: str, tmp_path: Path) -> None:
    server = Server(database_url, tmp_path)
    server.start()
    try:
        with httpx.Client(base_url=server.url, timeout=30) as c:
            assert c.put("/v1/airports/ESGG", json=AIRPORT, headers=ADMIN).status_code == 200
            for i in range(5):
                r = c.put(f"/v1/flights/SAS{i}", json=_flight(i), headers=PLANNER)
                assert r.status_code in (200, 201), r.text
            with GRIB.open("rb") as fh:
                up = c.post("/v1/weather/grib", files={"file": (GRIB.name, fh)}, headers=PLANNER)
            assert up.status_code == 201, up.text
            before = {
                "airport": c.get("/v1/airports/ESGG").json(),
                "flights": c.get("/v1/flights").json(),
                "grib": c.get(f"/v1/weather/grib/{up.json()['id']}").json(),
                "schedule": c.get("/v1/airports/ESGG/schedule").json(),
            }
    finally:
        server.stop()

    again = Server(database_url, tmp_path)  # a new process on the same database
    again.start()
    try:
        with httpx.Client(base_url=again.url, timeout=30) as c:
            after = {
                "airport": c.get("/v1/airports/ESGG").json(),
                "flights": c.get("/v1/flights").json(),
                "grib": c.get(f"/v1/weather/grib/{up.json()['id']}").json(),
                "schedule": c.get("/v1/airports/ESGG/schedule").json(),
            }
            # The stored file is still usable, not just listed.
            with GRIB.open("rb") as fh:
                re_up = c.post("/v1/weather/grib", files={"file": (GRIB.name, fh)}, headers=PLANNER)
            assert re_up.json()["id"] == up.json()["id"]
    finally:
        again.stop()
    assert after == before
    assert len(after["flights"]["items"]) == 5


def test_sigkill_during_write_burst_loses_no_acknowledged_write(
    database_url: str, tmp_path: Path
) -> None:
    server = Server(database_url, tmp_path)
    server.start()
    acknowledged: dict[str, dict[str, object]] = {}
    lock = threading.Lock()
    stop = threading.Event()

    def writer(w: int) -> None:
        with httpx.Client(base_url=server.url, timeout=10) as c:
            i = 0
            while not stop.is_set() and i < 500:
                callsign, body = f"W{w}F{i}", _flight(i % 120, minute=w)
                try:
                    r = c.put(f"/v1/flights/{callsign}", json=body, headers=PLANNER)
                except httpx.HTTPError:
                    return  # the server died under us: this write was never acknowledged
                if r.status_code in (200, 201):
                    with lock:
                        acknowledged[callsign] = body
                else:
                    assert r.status_code < 500, r.text
                i += 1

    try:
        with httpx.Client(base_url=server.url, timeout=30) as c:
            assert c.put("/v1/airports/ESGG", json=AIRPORT, headers=ADMIN).status_code == 200
        threads = [threading.Thread(target=writer, args=(w,)) for w in range(3)]
        for t in threads:
            t.start()
        deadline = time.monotonic() + 20
        while len(acknowledged) < 30 and time.monotonic() < deadline:
            time.sleep(0.05)
        server.kill()  # SIGKILL mid-burst
        stop.set()
        for t in threads:
            t.join(timeout=30)
    finally:
        server.kill()
    assert len(acknowledged) >= 30, "the burst did not get going"

    if database_url.startswith("sqlite"):
        eng = create_engine(database_url)
        with eng.connect() as conn:
            assert conn.execute(text("PRAGMA integrity_check")).scalar() == "ok"
        eng.dispose()

    again = Server(database_url, tmp_path)
    again.start()
    try:
        with httpx.Client(base_url=again.url, timeout=30) as c:
            stored = {f["callsign"]: f for f in c.get("/v1/flights").json()["items"]}
            schedule = c.get("/v1/airports/ESGG/schedule")
            assert schedule.status_code == 200
    finally:
        again.stop()
    missing = set(acknowledged) - set(stored)
    assert not missing, f"{len(missing)} acknowledged writes lost: {sorted(missing)[:5]}"
    for callsign, body in acknowledged.items():
        assert stored[callsign]["eta_feeder"].replace("+00:00", "Z") == body["eta_feeder"]
