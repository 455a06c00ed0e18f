"""The request boundary refuses what no airport sends, naming the field in words (issue 11's
validation gaps), and every answer carries the security headers."""

from __future__ import annotations

from typing import Any

import pytest
from fastapi.testclient import TestClient

PLANNER = {"Authorization": "Bearer planner-key"}
ADMIN = {"Authorization": "Bearer admin-key"}

AIRPORT = {
    "runways": [
        {"id": "03", "threshold_lat_deg": 57.6366, "threshold_lon_deg": 12.2538, "heading_deg": 30}
    ],
    "feeder_fixes": [
        {
            "name": "ENTRY-SW",
            "lat_deg": 57.1481,
            "lon_deg": 11.6486,
            "distance_to_threshold_nm": 35.0,
            "runway": "03",
        }
    ],
}
FLIGHT = {"airport_icao": "ESGG", "aircraft_type": "A320", "eta_feeder": "2030-01-01T08:00:00Z"}


@pytest.fixture
def airport(client: TestClient) -> TestClient:
    r = client.put("/v1/airports/ESGG", json=AIRPORT, headers=ADMIN)
    assert r.status_code == 200, r.text
    return client


def _problem(r: Any, status: int = 422) -> dict[str, Any]:
    assert r.status_code == status, r.text
    assert r.headers["content-type"].startswith("application/problem+json")
    body: dict[str, Any] = r.json()
    return body


BAD_CALLSIGNS = [
    ("SAS\x001", "U+0000"),
    ("SAS\r\n1", "U+000D"),
    ("SAS 1", "a space"),
    ('SAS"1', "a quote"),
    ("SAS'1", "a quote"),
    ("SAS\u200f1", "U+200F"),  # right-to-left mark
    ("SAS\u202e1", "U+202E"),  # right-to-left override
    ("sas1", None),  # lower case: not how a transponder sends it
    ("S", None),
    ("SAS123456", None),  # 9 characters: over the Mode S field
]


@pytest.mark.parametrize(("callsign", "why"), BAD_CALLSIGNS)
def test_a_bad_callsign_in_a_surveillance_report_is_refused_naming_it(
    airport: TestClient, callsign: str, why: str | None
) -> None:
    report = {
        "callsign": callsign,
        "time": "2030-01-01T08:00:00Z",
        "lat_deg": 57.6,
        "lon_deg": 12.2,
        "altitude_ft": 5000,
    }
    r = airport.post("/v1/airports/ESGG/surveillance", json={"reports": [report]}, headers=PLANNER)
    err = _problem(r)["errors"][0]
    assert err["loc"] == ["reports", 0, "callsign"]
    assert "callsign is 2 to 8 upper-case letters or digits" in err["msg"]
    if why:
        assert why in err["msg"]
    assert airport.get("/v1/flights").json()["items"] == []


@pytest.mark.parametrize(("callsign", "why"), BAD_CALLSIGNS[2:])
def test_a_bad_callsign_in_the_flight_path_is_refused_and_nothing_is_stored(
    airport: TestClient, callsign: str, why: str | None
) -> None:
    from urllib.parse import quote

    r = airport.put(f"/v1/flights/{quote(callsign, safe='')}", json=FLIGHT, headers=PLANNER)
    err = _problem(r)["errors"][0]
    assert err["loc"] == ["path", "callsign"]
    assert "callsign" in err["msg"]
    assert airport.get("/v1/flights").json()["items"] == []


def test_a_plan_callsign_with_a_control_character_is_refused(client: TestClient) -> None:
    body = {
        "callsign": "SAS1\n",
        "aircraft_type": "A320",
        "path_library_id": "demo-esgg",
        "entry_time": "2019-04-10T13:00:00Z",
        "sta": "2019-04-10T13:17:00Z",
    }
    err = _problem(client.post("/v1/plans", json=body, headers=PLANNER))["errors"][0]
    assert err["loc"] == ["callsign"] and "U+000A" in err["msg"]


@pytest.mark.parametrize(
    ("field", "value", "loc"),
    [
        ("airport_icao", "ES G", ["airport_icao"]),
        ("airport_icao", "ESG\u200e", ["airport_icao"]),
        ("aircraft_type", "A3\x0020", ["aircraft_type"]),
        ("runway", "3", ["runway"]),
        ("runway", "37", ["runway"]),
        ("runway", "03X", ["runway"]),
        ("feeder_fix", "ENTRY SW", ["feeder_fix"]),
        ("feeder_fix", "ENTRY\u202eSW", ["feeder_fix"]),
        ("path_id", "P1'; --", ["path_id"]),
        ("wake_category", "M\n", ["wake_category"]),
    ],
)
def test_every_identifier_of_a_flight_is_checked(
    airport: TestClient, field: str, value: str, loc: list[str]
) -> None:
    r = airport.put("/v1/flights/SAS1", json={**FLIGHT, field: value}, headers=PLANNER)
    errs = _problem(r)["errors"]
    assert errs[0]["loc"] == loc, errs
    assert airport.get("/v1/flights").json()["items"] == []


def test_a_runway_or_feeder_fix_the_airport_does_not_have_is_refused(airport: TestClient) -> None:
    r = airport.put("/v1/flights/SAS1", json={**FLIGHT, "runway": "21"}, headers=PLANNER)
    p = _problem(r)
    assert p["errors"][0]["loc"] == ["body", "runway"]
    assert "no runway '21'" in p["detail"] and "03" in p["detail"]
    r = airport.put("/v1/flights/SAS1", json={**FLIGHT, "feeder_fix": "NOWHERE"}, headers=PLANNER)
    p = _problem(r)
    assert p["errors"][0]["loc"] == ["body", "feeder_fix"]
    assert "ENTRY-SW" in p["detail"]
    assert airport.get("/v1/flights").json()["items"] == []
    ok = {**FLIGHT, "runway": "03", "feeder_fix": "ENTRY-SW"}
    assert airport.put("/v1/flights/SAS1", json=ok, headers=PLANNER).status_code == 200


def test_an_airport_whose_feeder_fix_lands_on_a_missing_runway_is_refused(
    client: TestClient,
) -> None:
    fix = {**AIRPORT["feeder_fixes"][0], "runway": "21"}  # type: ignore[dict-item]
    r = client.put("/v1/airports/ESGG", json={**AIRPORT, "feeder_fixes": [fix]}, headers=ADMIN)
    assert _problem(r)["errors"][0]["loc"] == ["body", "feeder_fixes", 0, "runway"]
    twice = {**AIRPORT, "runways": AIRPORT["runways"] * 2}  # type: ignore[operator]
    r = client.put("/v1/airports/ESGG", json=twice, headers=ADMIN)
    assert _problem(r)["errors"][0]["loc"] == ["body", "runways", 1]


@pytest.mark.parametrize(
    ("extra", "field"),
    [
        ({"eta_gate": "2030-01-01T07:59:00Z"}, "eta_gate"),
        ({"eta_runway": "2030-01-01T07:00:00Z"}, "eta_runway"),
        ({"eta_gate": "2030-01-01T08:20:00Z", "eta_runway": "2030-01-01T08:10:00Z"}, "eta_runway"),
        ({"gate_earliest": "2030-01-01T07:30:00Z"}, "gate_earliest"),
        (
            {"gate_earliest": "2030-01-01T08:30:00Z", "gate_latest": "2030-01-01T08:20:00Z"},
            "gate_latest",
        ),
    ],
)
def test_the_times_of_a_flight_must_be_in_order(
    airport: TestClient, extra: dict[str, str], field: str
) -> None:
    r = airport.put("/v1/flights/SAS1", json={**FLIGHT, **extra}, headers=PLANNER)
    err = _problem(r)["errors"][0]
    assert err["loc"] == [field] and "is before" in err["msg"]
    assert airport.get("/v1/flights").json()["items"] == []


def test_a_30_digit_integer_is_refused_not_stored(client: TestClient) -> None:
    path = {
        "id": "P1",
        "n_tracks": 123456789012345678901234567890,
        "waypoints": [
            {
                "lat_deg": 57.0 + i / 10,
                "lon_deg": 12.0,
                "altitude_ft": {"min": 3000, "median": 4000, "max": 5000},
                "groundspeed_kt": {"min": 200, "median": 220, "max": 250},
            }
            for i in range(2)
        ],
    }
    body = {"airport_icao": "ESGG", "paths": [path]}
    r = client.put("/v1/path-libraries/big", json=body, headers=PLANNER)
    err = _problem(r)["errors"][0]
    assert err["loc"] == ["paths", 0, "n_tracks"]
    assert client.get("/v1/path-libraries/big").status_code == 404
    r = client.post(
        "/v1/schedule/solve",
        json={
            "aircraft": [{"id": "A", "earliest_s": 0, "target_s": 1, "latest_s": 9}],
            "runways": 10**30,
        },
        headers=PLANNER,
    )
    assert _problem(r)["errors"][0]["loc"] == ["runways"]


def _nested(depth: int) -> Any:
    doc: Any = 1
    for _ in range(depth):
        doc = {"a": doc}
    return doc


@pytest.mark.parametrize("depth", [40, 5000])
def test_deeply_nested_json_is_a_422_naming_where(client: TestClient, depth: int) -> None:
    # a free-form field (a GeoJSON feature's properties) is where nesting could hide
    body = {
        "callsign": "SAS1",
        "aircraft_type": "A320",
        "path_library_id": "demo-esgg",
        "entry_time": "2019-04-10T13:00:00Z",
        "sta": "2019-04-10T13:17:00Z",
        "no_go_areas": {"type": "FeatureCollection", "features": [{"properties": None}]},
    }
    text = (
        '{"callsign": "SAS1", "aircraft_type": "A320", "path_library_id": "demo-esgg", '
        '"entry_time": "2019-04-10T13:00:00Z", "sta": "2019-04-10T13:17:00Z", '
        '"no_go_areas": {"type": "FeatureCollection", "features": [{"properties": '
        + '{"a": ' * depth
        + "1"
        + "}" * depth
        + "}]}}"
    )
    assert body  # the document above, written out because json.dumps cannot nest so deep
    r = client.post(
        "/v1/plans",
        content=text.encode(),
        headers={**PLANNER, "Content-Type": "application/json"},
    )
    p = _problem(r)
    err = p["errors"][0]
    assert "nested deeper than 32 levels" in err["msg"]
    assert err["loc"][:4] == ["no_go_areas", "features", 0, "properties"], err


@pytest.mark.parametrize("literal", ["NaN", "Infinity", "-Infinity", "1e999"])
def test_nan_and_infinity_are_refused_naming_where(client: TestClient, literal: str) -> None:
    text = (
        '{"aircraft": [{"id": "A", "earliest_s": 0, "target_s": 60, "latest_s": 600}, '
        '{"id": "B", "earliest_s": 0, "target_s": ' + literal + ', "latest_s": 600}]}'
    )
    r = client.post(
        "/v1/schedule/solve",
        content=text.encode(),
        headers={**PLANNER, "Content-Type": "application/json"},
    )
    p = _problem(r)
    err = p["errors"][0]
    assert err["loc"] == ["aircraft", 1, "target_s"], err
    assert "finite number" in err["msg"]


def test_broken_json_is_a_422_with_line_and_column(client: TestClient) -> None:
    r = client.post(
        "/v1/schedule/solve",
        content=b'{"aircraft": [}',
        headers={**PLANNER, "Content-Type": "application/json"},
    )
    err = _problem(r)["errors"][0]
    assert err["loc"] == ["aircraft", 0] and "line 1, column 15" in err["msg"]


def test_unauthenticated_requests_are_401_before_their_body_is_judged(client: TestClient) -> None:
    r = client.post(
        "/v1/schedule/solve",
        content=b'{"aircraft": NaN}',
        headers={"Content-Type": "application/json"},
    )
    assert _problem(r, 401)


def test_a_corrupt_grib_is_refused_without_the_decoder_s_own_text(client: TestClient) -> None:
    data = b"GRIB" + b"\x00\x00\x00\x02" + bytes(range(256)) * 8
    r = client.post("/v1/weather/grib", files={"file": ("x.grib2", data)}, headers=PLANNER)
    assert r.status_code in (415, 422), r.text
    p = r.json()
    assert "Memory" not in r.text and "eccodes" not in p["detail"].lower()


def test_messages_carry_no_numpy_reprs() -> None:
    from app.errors import clean_message

    assert clean_message("got np.float64(nan) and np.int64(3)") == "got nan and 3"
    assert len(clean_message("x" * 5000)) == 400


def test_api_answers_carry_the_security_headers_and_no_store(client: TestClient) -> None:
    for r in (
        client.get("/healthz"),
        client.get("/v1/flights"),
        client.get("/v1/flights/NOBODY"),
        client.post("/v1/schedule/solve", json={}),
        client.get("/openapi.json"),
    ):
        assert r.headers["x-content-type-options"] == "nosniff"
        assert r.headers["referrer-policy"] == "no-referrer"
        assert r.headers["x-frame-options"] == "DENY"
        assert r.headers["content-security-policy"] == "default-src 'none'; frame-ancestors 'none'"
        assert r.headers["cache-control"] == "no-store"


@pytest.mark.parametrize("path", ["/docs", "/redoc", "/timeline/ESGG"])
def test_pages_carry_a_csp_of_local_assets_and_revalidate(client: TestClient, path: str) -> None:
    r = client.get(path)
    assert r.status_code == 200 and r.headers["content-type"].startswith("text/html")
    csp = dict([*d.split(" ", 1), ""][:2] for d in r.headers["content-security-policy"].split("; "))
    assert csp["default-src"] == "'self'" and csp["script-src"] == "'self'"
    assert csp["frame-ancestors"] == "'none'" and csp["object-src"] == "'none'"
    assert "http" not in r.headers["content-security-policy"]  # nothing from elsewhere
    assert r.headers["cache-control"] == "no-cache"
    assert r.headers["x-content-type-options"] == "nosniff"


def test_static_assets_keep_their_own_caching(client: TestClient) -> None:
    r = client.get("/static/vendor/swagger-ui-bundle.js")
    assert r.status_code == 200
    assert r.headers["cache-control"] == "public, max-age=86400"
    assert r.headers["x-content-type-options"] == "nosniff"
    assert client.get("/static/docs.js").headers["cache-control"] == "no-cache"


def test_logging_goes_through_a_buffer_to_a_writer_thread(client: TestClient) -> None:
    import logging

    from app.logqueue import BatchingHandler

    assert any(isinstance(h, BatchingHandler) for h in logging.getLogger().handlers)
    assert not any(type(h) is logging.StreamHandler for h in logging.getLogger().handlers)


def test_the_batching_handler_writes_every_line_from_its_thread_and_at_close() -> None:
    import io
    import logging
    import threading
    import time

    from app.logqueue import BatchingHandler

    writers: set[str] = set()

    class Stream(io.StringIO):
        def write(self, s: str) -> int:
            writers.add(threading.current_thread().name)
            return super().write(s)

    stream = Stream()
    handler = BatchingHandler(stream, interval_s=0.01)
    handler.setFormatter(logging.Formatter("%(message)s"))
    logger = logging.getLogger("test.batching")
    logger.propagate = False
    logger.addHandler(handler)
    try:
        for k in range(100):
            logger.warning("line %d", k)
        deadline = time.monotonic() + 10
        while stream.getvalue().count("\n") < 100 and time.monotonic() < deadline:
            time.sleep(0.01)
        assert writers == {"aman-log-writer"}  # never the caller's thread
        logger.warning("last")
    finally:
        logger.removeHandler(handler)
        handler.close()
    assert stream.getvalue().splitlines() == [f"line {k}" for k in range(100)] + ["last"]


def test_registry_runways_are_checked_against_the_feeder_fixes(client: TestClient) -> None:
    # no runways given: ESGG's come from the registry (03 and 21); a fix on 09 is refused
    fix = {**AIRPORT["feeder_fixes"][0], "runway": "09"}  # type: ignore[dict-item]
    r = client.put("/v1/airports/ESGG", json={"feeder_fixes": [fix]}, headers=ADMIN)
    assert _problem(r)["errors"][0]["loc"] == ["body", "feeder_fixes", 0, "runway"]
    assert client.get("/v1/airports/ESGG").status_code == 404
    fix["runway"] = "21"
    r = client.put("/v1/airports/ESGG", json={"feeder_fixes": [fix]}, headers=ADMIN)
    assert r.status_code == 200, r.text
    assert [w["id"] for w in client.get("/v1/airports/ESGG").json()["runways"]] == ["03", "21"]
