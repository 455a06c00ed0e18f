"""The express lane of the wind query (app/express.py): the same answers as the general path.

One app on a real forecast (tests/data/weather, see its PROVENANCE.md); each request is sent
with the lane on and again with it off (``AMAN_EXPRESS_LANES``), and the two answers must be
the same: status, body, content type and security headers. The middleware's own mechanism
(who is admitted, the body replayed to the app when the lane declines or fails) is tested
with a lane of the test's own around a small ASGI app.
"""

from __future__ import annotations

import json
import re
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from fastapi.testclient import TestClient
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from starlette.types import Receive, Scope, Send

from app.express import Express, admitted
from app.express import lanes as express_lanes
from app.main import create_app
from app.middleware import ServiceMiddleware
from app.routes import weather as weather_routes
from app.routes.weather import express_wind
from app.settings import Role
from tests.conftest import make_settings

NC = Path(__file__).resolve().parents[1] / "data" / "weather" / "esgg_weather_190410.nc"
VIEWER = {"Authorization": "Bearer viewer-key", "Content-Type": "application/json"}
_COMPARED = ("content-type", "content-length", "cache-control", "content-security-policy",
             "x-content-type-options", "referrer-policy", "x-frame-options")  # fmt: skip


@pytest.fixture(scope="module")
def wind_client(tmp_path_factory: pytest.TempPathFactory) -> Iterator[tuple[TestClient, str]]:
    settings_ = make_settings(tmp_path_factory.mktemp("express"))
    with TestClient(create_app(settings_)) as c:
        r = c.post(
            "/v1/weather/grib",
            files={"file": (NC.name, NC.read_bytes())},
            headers={"Authorization": "Bearer planner-key"},
        )
        assert r.status_code == 201, r.text
        yield c, str(r.json()["id"])


def _both(client: TestClient, body: bytes, headers: Any) -> tuple[Any, Any]:
    settings_ = client.app.state.aman.settings  # type: ignore[attr-defined]
    answers = []
    for on in (True, False):
        settings_.express_lanes = on
        answers.append(client.post("/v1/weather/wind", content=body, headers=headers))
    settings_.express_lanes = True
    return answers[0], answers[1]


def _same(a: Any, b: Any) -> None:
    assert a.status_code == b.status_code, (a.text, b.text)
    if a.headers.get("content-type") == "application/problem+json":
        pa, pb = a.json(), b.json()
        pa.pop("request_id", None)
        pb.pop("request_id", None)
        assert pa == pb
    else:
        assert a.content == b.content
    for h in _COMPARED:
        assert a.headers.get(h) == b.headers.get(h), h


def _point(lat: float, lon: float, alt: float, when: str) -> dict[str, Any]:
    return {"lat_deg": lat, "lon_deg": lon, "altitude_ft": alt, "time": when}


points = st.lists(
    st.builds(
        _point,
        st.floats(56.0, 60.0, allow_nan=False),  # the file's grid and a little beyond
        st.floats(8.0, 15.0, allow_nan=False),
        st.floats(-1000.0, 60000.0, allow_nan=False),
        st.sampled_from(
            [
                "2019-04-10T00:00:00Z",
                "2019-04-10T08:30:00Z",
                "2019-04-10T23:59:59.5Z",
                "2019-04-11T06:00:00Z",
            ]
        ),
    ),
    min_size=1,
    max_size=40,
)


@settings(
    max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(pts=points, with_id=st.booleans())
def test_the_lane_answers_what_the_general_path_answers(
    wind_client: tuple[TestClient, str], pts: list[dict[str, Any]], with_id: bool
) -> None:
    client, grib_id = wind_client
    doc: dict[str, Any] = {"points": pts}
    if with_id:
        doc["grib_id"] = grib_id
    _same(*_both(client, json.dumps(doc).encode(), VIEWER))


P = b'{"lat_deg": 57.66, "lon_deg": 12.28, "altitude_ft": 10000, "time": "2019-04-10T08:30:00Z"}'
PLAIN = b'{"grib_id": "%s", "points": [P]}'


def _with(**fields: bytes) -> bytes:
    """The plain body with some of its point's values written as given."""
    point = P
    for k, v in fields.items():
        point = re.sub(rb'"%s": [^,}]+' % k.encode(), b'"%s": %s' % (k.encode(), v), point)
    return PLAIN.replace(b"P", point)


@pytest.mark.parametrize(
    ("body", "headers"),
    [
        # the plain case, then what the lane leaves to the general path
        (PLAIN, VIEWER),
        (PLAIN, {**VIEWER, "Authorization": "Bearer wrong"}),
        (PLAIN, {"Content-Type": "application/json"}),
        (PLAIN, {**VIEWER, "Authorization": "Basic dmlld2VyLWtleQ=="}),
        (PLAIN, {**VIEWER, "Authorization": "BEARER viewer-key"}),
        (PLAIN, {**VIEWER, "Content-Type": "text/plain"}),
        (PLAIN, {**VIEWER, "Content-Type": "application/json; charset=utf-8"}),
        # a repeated header: the first is the one read, on either path
        (
            PLAIN,
            [
                ("Authorization", "Bearer wrong"),
                ("Authorization", "Bearer viewer-key"),
                ("Content-Type", "application/json"),
            ],
        ),
        (
            PLAIN,
            [
                ("Authorization", "Bearer viewer-key"),
                ("Authorization", "Bearer wrong"),
                ("Content-Type", "application/json"),
            ],
        ),
        (b'{"grib_id": "no-such-file", "points": [P]}', VIEWER),
        (b'{"grib_id": "%s", "points": []}', VIEWER),
        (b'{"grib_id": "%s", "points": [P], "extra": 1}', VIEWER),
        (b'{"grib_id": "%s", "points": [P]', VIEWER),
        (b'{"grib_id": "\\u0041", "points": [P]}', VIEWER),
        (_with(altitude_ft=b"150000"), VIEWER),
        (_with(lat_deg=b"10.0"), VIEWER),
        (_with(time=b'"2019-05-10T08:30:00Z"'), VIEWER),
        (_with(lat_deg=b"NaN"), VIEWER),
        (_with(lon_deg=b"1e400"), VIEWER),
    ],
)
def test_every_other_case_is_answered_as_the_general_path_answers_it(
    wind_client: tuple[TestClient, str], body: bytes, headers: Any
) -> None:
    client, grib_id = wind_client
    doc = body.replace(b"P", P).replace(b"%s", grib_id.encode())
    _same(*_both(client, doc, headers))


def test_the_lane_answers_the_plain_case_and_declines_the_rest(
    wind_client: tuple[TestClient, str],
) -> None:
    client, grib_id = wind_client
    state = client.app.state.aman  # type: ignore[attr-defined]
    plain = {"grib_id": grib_id, "points": [_point(57.66, 12.28, 10000, "2019-04-10T08:30:00Z")]}
    answer = express_wind(state, json.dumps(plain).encode())
    general = client.post("/v1/weather/wind", json=plain, headers=VIEWER)
    assert answer is not None and answer == general.content
    for doc in (
        {"points": plain["points"]},  # which forecast: the general path looks it up
        {"grib_id": "no-such-file", "points": plain["points"]},
        {"grib_id": grib_id, "points": [_point(10.0, 12.28, 10000, "2019-04-10T08:30:00Z")]},
        {"grib_id": grib_id, "points": plain["points"] * 257},  # beyond what runs on the loop
    ):
        assert express_wind(state, json.dumps(doc).encode()) is None


def test_the_lane_reads_no_more_than_its_loop_budget(wind_client: tuple[TestClient, str]) -> None:
    """A large query is decoded off the event loop by the general path, not scanned on it."""
    client, grib_id = wind_client
    lane = express_lanes([weather_routes])[("POST", "/v1/weather/wind")]
    assert lane.max_body_bytes == weather_routes.EXPRESS_WIND_BODY_BYTES <= 64 * 1024
    point = _point(57.66, 12.28, 10000, "2019-04-10T08:30:00Z")
    n = weather_routes.INLINE_WIND_POINTS
    body = json.dumps({"grib_id": grib_id, "points": [point] * n}).encode()
    assert len(body) <= lane.max_body_bytes  # a query the route answers on the loop fits
    big = json.dumps({"grib_id": grib_id, "points": [point] * 2000}).encode()
    assert len(big) > lane.max_body_bytes
    _same(*_both(client, big, VIEWER))


@pytest.mark.parametrize(
    ("header", "role", "expected"),
    [
        (b"Bearer viewer-key", Role.viewer, True),
        (b"bearer viewer-key", Role.viewer, True),
        (b"Bearer planner-key", Role.viewer, True),
        (b"Bearer viewer-key", Role.planner, False),
        (b"Bearer admin-key", Role.planner, True),
        (b"Bearer unknown", Role.viewer, False),
        (b"Bearer ", Role.viewer, False),
        (b"Bearer  viewer-key", Role.viewer, False),
        (b"Basic viewer-key", Role.viewer, False),
        (None, Role.viewer, False),
    ],
)
def test_admitted_is_what_the_role_dependency_admits(
    tmp_path: Path, header: bytes | None, role: Role, expected: bool
) -> None:
    assert admitted(header, role, make_settings(tmp_path)) is expected


class _State:
    def __init__(self, tmp_path: Path) -> None:
        self.settings = make_settings(tmp_path)


class _App:
    """An ASGI app that answers what body it read, for the middleware's lane mechanism."""

    def __init__(self, tmp_path: Path) -> None:
        self.state = type("S", (), {"aman": _State(tmp_path)})()

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        body = b""
        while True:
            m = await receive()
            body += m.get("body", b"")
            if not m.get("more_body", False):
                break
        payload = b'{"general": ' + json.dumps(body.decode()).encode() + b"}"
        await send({"type": "http.response.start", "status": 200,
                    "headers": [(b"content-type", b"application/json")]})  # fmt: skip
        await send({"type": "http.response.body", "body": payload})


def _lane_client(tmp_path: Path, answer: Any) -> TestClient:
    inner = _App(tmp_path)
    lane = Express("POST", "/lane", Role.viewer, 1000, answer)
    middleware = ServiceMiddleware(
        inner, max_bytes=lambda: 10_000, express={("POST", "/lane"): lane}
    )

    async def app(scope: Scope, receive: Receive, send: Send) -> None:
        scope["app"] = inner
        await middleware(scope, receive, send)

    return TestClient(app)


def test_the_middleware_answers_on_the_lane_or_replays_the_body(tmp_path: Path) -> None:
    def answer(state: Any, body: bytes) -> bytes | None:
        if body == b"fail":
            raise RuntimeError("a fault of the lane")
        return b'{"lane": true}' if body == b"plain" else None

    client = _lane_client(tmp_path, answer)
    json_viewer = {"Authorization": "Bearer viewer-key", "Content-Type": "application/json"}
    r = client.post("/lane", content=b"plain", headers=json_viewer)
    assert r.json() == {"lane": True}
    assert r.headers["x-content-type-options"] == "nosniff" and r.headers["x-request-id"]
    assert r.headers["cache-control"] == "no-store"
    # declined, failed, not admitted, not JSON, over the lane's limit, chunked: the app reads
    # the very body that was sent
    for body, headers in [
        (b"other", json_viewer),
        (b"fail", json_viewer),
        (b"plain", {"Content-Type": "application/json"}),
        (b"plain", {**json_viewer, "Authorization": "Bearer wrong"}),
        (b"plain", {**json_viewer, "Content-Type": "text/plain"}),
        (b"plain" + b" " * 1000, json_viewer),
    ]:
        r = client.post("/lane", content=body, headers=headers)
        assert r.status_code == 200 and r.json() == {"general": body.decode()}
    r = client.post("/lane", content=iter([b"pl", b"ain"]), headers=json_viewer)  # chunked
    assert r.json() == {"general": "plain"}
    r = client.post("/other", content=b"plain", headers=json_viewer)
    assert r.json() == {"general": "plain"}
