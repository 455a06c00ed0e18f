"""The timeline page in a real headless Chromium against ``aman serve``, and its read endpoint.

The page must show exactly the flights and STAs of ``GET /v1/airports/{icao}/schedule``, mark
the frozen ones, and redraw by itself when a change moves an STA. The airport here is live on
the wall clock (the server's): flights enter minutes from now, so the first ones freeze.
"""

from __future__ import annotations

from collections.abc import Iterator
from datetime import UTC, datetime, timedelta
from typing import Any

import httpx
import pytest
from fastapi.testclient import TestClient
from playwright.sync_api import Browser

from tests.app.browser import FULL_HD, LAPTOP, Watched, open_page, screenshot
from tests.app.server import Server

# real servers in processes of their own: among the first tests handed out (tests/conftest.py)
pytestmark = pytest.mark.slow

ICAO = "ESTL"  # a test airport: runway and fixes near Gothenburg, not AIP data
PLANNER = {"Authorization": "Bearer planner-key"}
ADMIN = {"Authorization": "Bearer admin-key"}

AIRPORT: dict[str, Any] = {
    "runways": [
        {
            "id": "21",
            "threshold_lat_deg": 57.6625,
            "threshold_lon_deg": 12.2828,
            "heading_deg": 210.0,
            "gate_distance_nm": 10.0,
        }
    ],
    "feeder_fixes": [
        {"name": "NORTH", "lat_deg": 58.20, "lon_deg": 12.90, "distance_to_threshold_nm": 45.0},
        {"name": "EAST", "lat_deg": 57.75, "lon_deg": 13.30, "distance_to_threshold_nm": 40.0},
        {"name": "WEST", "lat_deg": 57.95, "lon_deg": 11.60, "distance_to_threshold_nm": 38.0},
    ],
    "separation": "icao",
    "freeze_horizon_s": 1200.0,
}

# callsign: (type, feeder fix, minutes from now at the fix)
TRAFFIC = {
    "SAS401": ("A320", "NORTH", 1.0),
    "KLM1163": ("E190", "EAST", 2.5),
    "DLH2AB": ("A321", "WEST", 3.0),
    "BAW788": ("A333", "NORTH", 24.0),
    "NAX33K": ("B738", "EAST", 25.0),
    "FIN5TE": ("AT76", "WEST", 26.0),
    "SAS922": ("CRJ9", "NORTH", 38.0),
}


def iso(t: datetime) -> str:
    return t.astimezone(UTC).strftime("%Y-%m-%dT%H:%M:%SZ")


def put_flight(url: str, callsign: str, kind: str, fix: str, at: datetime) -> None:
    body = {"airport_icao": ICAO, "aircraft_type": kind, "feeder_fix": fix, "eta_feeder": iso(at)}
    r = httpx.put(f"{url}/v1/flights/{callsign}", json=body, headers=PLANNER, timeout=30)
    assert r.status_code == 200, r.text


def schedule(url: str) -> dict[str, Any]:
    r = httpx.get(f"{url}/v1/airports/{ICAO}/schedule", timeout=30)
    assert r.status_code == 200, r.text
    return r.json()  # type: ignore[no-any-return]


def hms(value: str) -> str:
    """The page's rendering of an instant: hh:mm:ss UTC (rounded down, as Date does)."""
    return datetime.fromisoformat(value.replace("Z", "+00:00")).strftime("%H:%M:%S")


@pytest.fixture(scope="module")
def traffic(live_server: Server) -> tuple[str, datetime]:
    """The test airport and its flights on ``live_server``; returns (url, the base time)."""
    url = live_server.url
    r = httpx.put(f"{url}/v1/airports/{ICAO}", json=AIRPORT, headers=ADMIN, timeout=30)
    assert r.status_code == 200, r.text
    base = datetime.now(UTC).replace(microsecond=0)
    for cs, (kind, fix, minutes) in TRAFFIC.items():
        put_flight(url, cs, kind, fix, base + timedelta(minutes=minutes))
    return url, base


@pytest.fixture
def timeline(browser: Browser, traffic: tuple[str, datetime]) -> Iterator[Watched]:
    w = open_page(browser, FULL_HD)
    w.page.goto(f"{traffic[0]}/timeline/{ICAO}")
    w.page.wait_for_selector("body[data-version]")
    yield w
    w.page.context.close()


def page_rows(w: Watched) -> list[dict[str, str]]:
    rows: list[dict[str, str]] = w.page.eval_on_selector_all(
        "#sequence tbody tr",
        """rows => rows.map(r => ({
            callsign: r.dataset.callsign, sta: r.dataset.sta, frozen: r.dataset.frozen,
            sta_text: r.querySelector('td.sta').textContent,
            eta_text: r.querySelector('td.eta').textContent,
            cls: r.className}))""",
    )
    return rows


def ladder_marks(w: Watched) -> dict[str, dict[str, str]]:
    marks: list[dict[str, str]] = w.page.eval_on_selector_all(
        ".ladder g[data-sta]",
        """gs => gs.map(g => ({callsign: g.dataset.callsign, sta: g.dataset.sta,
            frozen: g.dataset.frozen, y: g.dataset.y, cls: g.getAttribute('class')}))""",
    )
    return {m["callsign"]: m for m in marks}


def test_timeline_shows_the_schedule_and_marks_frozen_flights(
    timeline: Watched, traffic: tuple[str, datetime]
) -> None:
    w = timeline
    api = schedule(traffic[0])
    assert w.page.get_attribute("body", "data-version") == str(api["version"])
    by_cs = {e["callsign"]: e for e in api["sequence"]}
    assert set(by_cs) == set(TRAFFIC)

    rows = page_rows(w)
    assert [r["callsign"] for r in rows] == [
        e["callsign"] for e in sorted(api["sequence"], key=lambda e: e["sta_runway"])
    ]
    for r in rows:
        e = by_cs[r["callsign"]]
        assert r["sta"] == e["sta_runway"]
        assert r["sta_text"] == hms(e["sta_runway"])
        assert r["eta_text"] == hms(e["eta_runway"])
        assert r["frozen"] == str(e["frozen"]).lower()
        assert ("frozen" in r["cls"]) == e["frozen"]

    # every flight is on the runway's ladder with its STA, the frozen ones marked
    marks = ladder_marks(w)
    assert set(marks) == set(by_cs)
    for cs, m in marks.items():
        assert m["sta"] == by_cs[cs]["sta_runway"]
        assert ("frozen" in m["cls"]) == by_cs[cs]["frozen"]
    frozen = {cs for cs, e in by_cs.items() if e["frozen"]}
    assert frozen, "the flights due within the freeze horizon must be frozen"
    assert frozen != set(by_cs), "the later flights must not be frozen"
    assert w.page.locator(".ladder .freeze-line").count() == 1
    assert w.page.locator(".ladder .now-line").count() == 1
    assert w.page.locator("#sequence .tag", has_text="FROZEN").count() == len(frozen)

    # the plan view draws every flight at its latest known position
    assert w.page.locator("#plan g.ac-pos").count() == len(TRAFFIC)
    # a later STA is higher up the ladder (the future is upwards)
    ordered = sorted(by_cs, key=lambda cs: by_cs[cs]["sta_runway"])
    ys = [float(marks[cs]["y"]) for cs in ordered]
    assert ys == sorted(ys, reverse=True)

    shot = screenshot(w.page, "timeline-1920x1080")
    assert shot.stat().st_size > 20_000
    assert w.problems() == []


def test_timeline_moves_a_flight_when_its_sta_moves(
    timeline: Watched, traffic: tuple[str, datetime]
) -> None:
    url, base = traffic
    w = timeline
    before = schedule(url)
    entry = next(e for e in before["sequence"] if e["callsign"] == "SAS922")
    assert not entry["frozen"]
    y0 = float(ladder_marks(w)["SAS922"]["y"])

    # a planner's change: SAS922 reaches its fix 6 minutes later
    put_flight(url, "SAS922", "CRJ9", "NORTH", base + timedelta(minutes=44))
    after = schedule(url)
    moved = next(e for e in after["sequence"] if e["callsign"] == "SAS922")
    assert moved["sta_runway"] > entry["sta_runway"]

    # the page notices the new version by itself (it polls every 2 s)
    w.page.wait_for_function(
        f"() => document.body.dataset.version === '{after['version']}'", timeout=60_000
    )
    mark = ladder_marks(w)["SAS922"]
    assert mark["sta"] == moved["sta_runway"]
    assert float(mark["y"]) < y0  # later: further up
    row = next(r for r in page_rows(w) if r["callsign"] == "SAS922")
    assert row["sta_text"] == hms(moved["sta_runway"])
    assert w.problems() == []


def test_timeline_moves_a_flight_when_a_surveillance_batch_moves_its_sta(
    timeline: Watched, traffic: tuple[str, datetime]
) -> None:
    url, _ = traffic
    w = timeline
    before = next(e for e in schedule(url)["sequence"] if e["callsign"] == "FIN5TE")
    assert not before["frozen"]
    y0 = float(ladder_marks(w)["FIN5TE"]["y"])

    # radar contact: FIN5TE is already 25 NM north of the field, far earlier than its flight
    # plan said; its reports take the hand-registered flight over
    now = datetime.now(UTC).replace(microsecond=0)
    reports = [
        {
            "callsign": "FIN5TE",
            "time": iso(now - timedelta(seconds=10 - 5 * k)),
            "lat_deg": 58.08 - 0.004 * k,
            "lon_deg": 12.45,
            "altitude_ft": 9000 - 100 * k,
            "groundspeed_kt": 250,
            "track_deg": 200,
            "aircraft_type": "AT76",
        }
        for k in range(2)
    ]
    r = httpx.post(
        f"{url}/v1/airports/{ICAO}/surveillance",
        json={"reports": reports},
        headers=PLANNER,
        timeout=60,
    )
    assert r.status_code == 200, r.text
    assert r.json()["accepted"] == 2
    after = schedule(url)
    moved = next(e for e in after["sequence"] if e["callsign"] == "FIN5TE")
    assert moved["sta_runway"] < before["sta_runway"]

    w.page.wait_for_function(
        f"() => document.body.dataset.version === '{after['version']}'", timeout=60_000
    )
    mark = ladder_marks(w)["FIN5TE"]
    assert mark["sta"] == moved["sta_runway"]
    assert float(mark["y"]) > y0  # earlier: further down
    pos = {
        p["callsign"]: p for p in httpx.get(f"{url}/v1/airports/{ICAO}/positions").json()["items"]
    }
    assert pos["FIN5TE"]["source"] == "surveillance"
    assert w.problems() == []


def test_timeline_on_a_laptop_screen(browser: Browser, traffic: tuple[str, datetime]) -> None:
    w = open_page(browser, LAPTOP)
    w.page.goto(f"{traffic[0]}/timeline/{ICAO}")
    w.page.wait_for_selector("body[data-version]")
    # the ladder, the plan view and the table are all on screen, none collapsed
    for sel in (".ladder", "#plan", "#sequence"):
        box = w.page.locator(sel).bounding_box()
        assert box is not None and box["width"] > 300 and box["height"] > 150, sel
        assert box["x"] + box["width"] <= LAPTOP["width"] + 1, sel
    screenshot(w.page, "timeline-1366x768")
    assert w.problems() == []
    w.page.context.close()


def test_timeline_of_an_unknown_airport_says_so(browser: Browser, live_server: Server) -> None:
    w = open_page(browser)
    w.page.goto(f"{live_server.url}/timeline/ZZZZ")
    w.page.wait_for_selector("#notice:not([hidden])")
    assert "ZZZZ" in w.page.inner_text("#notice")
    assert w.page.inner_text("#status") == "NO DATA"
    # the 404s of its API calls are the only console errors
    assert w.page_errors == [] and w.outside_requests == []
    assert all("404" in m for m in w.console_errors)
    w.page.context.close()


# ------------------------------------------------------------------ the read endpoint


def test_positions_of_each_kind_of_flight_record(
    client: TestClient, admin_headers: dict[str, str], planner_headers: dict[str, str]
) -> None:
    assert (
        client.put(f"/v1/airports/{ICAO}", json=AIRPORT, headers=admin_headers).status_code == 200
    )
    at = "2026-12-17T08:00:00Z"
    flights = {
        "ATFIX": {"feeder_fix": "EAST", "eta_feeder": at},
        "ATPOS": {"position": {"lat_deg": 57.9, "lon_deg": 12.1}, "time": at},
    }
    for cs, extra in flights.items():
        body = {"airport_icao": ICAO, "aircraft_type": "A320", **extra}
        r = client.put(f"/v1/flights/{cs}", json=body, headers=planner_headers)
        assert r.status_code == 200, r.text
    r = client.get(f"/v1/airports/{ICAO.lower()}/positions")
    assert r.status_code == 200
    items = {p["callsign"]: p for p in r.json()["items"]}
    assert items["ATFIX"]["source"] == "feeder_fix"
    assert (items["ATFIX"]["lat_deg"], items["ATFIX"]["lon_deg"]) == (57.75, 13.30)
    assert items["ATPOS"]["source"] == "flight_record"
    assert (items["ATPOS"]["lat_deg"], items["ATPOS"]["lon_deg"]) == (57.9, 12.1)
    assert items["ATPOS"]["time"] == at


def test_positions_of_an_unknown_airport_is_404(client: TestClient) -> None:
    r = client.get("/v1/airports/ZZZZ/positions")
    assert r.status_code == 404
    assert r.headers["content-type"].startswith("application/problem+json")


def test_timeline_page_is_served_for_a_valid_code_only(client: TestClient) -> None:
    r = client.get(f"/timeline/{ICAO}")
    assert r.status_code == 200 and r.headers["content-type"].startswith("text/html")
    assert "timeline.js" in r.text
    assert client.get("/timeline/not-an-icao").status_code == 404


@pytest.fixture(scope="module")
def demo_server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Server]:
    """``aman serve`` with the demo, as ``make serve`` starts it (the real ESGG morning)."""
    data_dir = tmp_path_factory.mktemp("demo")
    server = Server(f"sqlite:///{data_dir / 'aman.db'}", data_dir, demo=True)
    server.start(timeout=300)
    try:
        yield server
    finally:
        server.stop()


def test_demo_timeline_shows_the_real_esgg_morning(browser: Browser, demo_server: Server) -> None:
    url = demo_server.url
    api = httpx.get(f"{url}/v1/airports/ESGG/schedule", timeout=60).json()
    w = open_page(browser, FULL_HD)
    w.page.goto(f"{url}/timeline/ESGG")
    w.page.wait_for_selector("body[data-version]")
    # a replayed moment: now is the feed's time, not the wall clock
    assert w.page.inner_text("#status") == "REPLAY"
    assert w.page.inner_text("#now") == hms(api["generated_at"]) + "Z"
    assert w.page.locator(".ladder .now-line").count() == 1
    rows = page_rows(w)
    assert {r["callsign"] for r in rows} == {e["callsign"] for e in api["sequence"]}
    frozen = {e["callsign"] for e in api["sequence"] if e["frozen"]}
    assert frozen and {r["callsign"] for r in rows if r["frozen"] == "true"} == frozen
    # the plan view: the library's paths and every flight with a known position
    geo = httpx.get(f"{url}/v1/path-libraries/demo-esgg/paths.geojson", timeout=60).json()
    assert w.page.locator("#plan polyline.path").count() == len(geo["features"])
    positions = httpx.get(f"{url}/v1/airports/ESGG/positions", timeout=60).json()["items"]
    assert w.page.locator("#plan g.ac-pos").count() == len(positions)
    screenshot(w.page, "timeline-esgg-demo")
    assert w.problems() == []
    w.page.context.close()
