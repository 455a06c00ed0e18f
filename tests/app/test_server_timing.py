"""Where a request's time goes (app/timing.py): the ``Server-Timing`` header of a write, with
the live write path's phases on a surveillance batch (what benchmarks/replay.py records per
batch to tell a late batch's cause). Structure and consistency only: no speed is asserted."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest
from fastapi.testclient import TestClient

from app.main import create_app
from replay.driver import parse_header
from tests.conftest import make_settings

PLANNER = {"Authorization": "Bearer planner-key"}
# the write path's phases, in the order they end (app/services/airport_updates.py; a batch
# that changes no flight computes no schedule: no "schedule" phase)
WRITE_PATH = ["queue", "load", "apply", "begin", "check", "write", "commit", "after"]


@pytest.fixture
def demo(tmp_path: Path) -> Iterator[TestClient]:
    with TestClient(create_app(make_settings(tmp_path, load_demo=True))) as c:
        yield c


def test_an_answer_without_phases_carries_no_timing(demo: TestClient) -> None:
    # reads are never timed, and a write that timed no phase (a wind query) carries nothing:
    # the header would cost every cheap request ~10 us for nothing to read in it
    r = demo.get("/healthz")
    assert r.status_code == 200
    assert "server-timing" not in r.headers
    w = demo.post(
        "/v1/weather/wind",
        json={"points": [{"lat_deg": 57.7, "lon_deg": 12.3, "altitude_ft": 10000.0}]},
        headers=PLANNER,
    )
    assert w.status_code in (200, 422), w.text
    assert "server-timing" not in w.headers


def test_a_surveillance_batch_names_every_phase_of_the_write_path(demo: TestClient) -> None:
    body = {
        "reports": [
            {
                "callsign": "SAS123",
                "time": "2019-04-10T08:30:00Z",
                "lat_deg": 57.95,
                "lon_deg": 12.6,
                "altitude_ft": 9000.0,
                "aircraft_type": "A320",
            }
        ]
    }
    r = demo.post("/v1/airports/ESGG/surveillance", json=body, headers=PLANNER)
    assert r.status_code == 200, r.text
    assert r.json()["accepted"] == 1
    timing = parse_header(r.headers["server-timing"])
    assert [k for k in timing if k in WRITE_PATH] == WRITE_PATH
    assert {"app", "gc", "update", "predict"} <= set(timing)
    for name in [*WRITE_PATH, "predict", "update"]:
        t = timing[name]
        assert t["dur"] >= 0 and t["cpu"] >= 0 and t["rq"] >= 0, (name, t)
    # the parts lie inside the whole (each rounded to 0.01 ms), the whole inside the request
    parts = sum(timing[k]["dur"] for k in WRITE_PATH)
    assert parts <= timing["update"]["dur"] + 0.01 * len(WRITE_PATH)
    assert timing["update"]["dur"] <= timing["app"]["dur"] + 0.01
    assert timing["predict"]["dur"] <= timing["apply"]["dur"] + 0.01


def test_parse_header_reads_durations_and_descriptions() -> None:
    value = (
        'app;dur=30.10;desc="cpu=17.30", gc;dur=0.00;desc="n=0", '
        'commit;dur=4.5;desc="cpu=0.7 rq=0.1"'
    )
    assert parse_header(value) == {
        "app": {"dur": 30.1, "cpu": 17.3},
        "gc": {"dur": 0.0, "n": 0.0},
        "commit": {"dur": 4.5, "cpu": 0.7, "rq": 0.1},
    }
    assert parse_header("") == {}
