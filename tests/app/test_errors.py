"""Every error the service answers is RFC 9457 problem+json (acceptance 3 of the foundation)."""

from __future__ import annotations

import logging
from pathlib import Path

import pytest
from fastapi import Request
from fastapi.testclient import TestClient

from app.main import create_app
from tests.conftest import make_settings

PROBLEM = "application/problem+json"


def _is_problem(r: object, status: int) -> dict[str, object]:
    resp = r  # httpx.Response
    assert resp.status_code == status, resp.text  # type: ignore[attr-defined]
    assert resp.headers["content-type"].startswith(PROBLEM)  # type: ignore[attr-defined]
    body = resp.json()  # type: ignore[attr-defined]
    assert body["status"] == status
    assert body["title"]
    assert body["type"] == "about:blank"
    return body  # type: ignore[no-any-return]


def test_404_unknown_route(client: TestClient) -> None:
    body = _is_problem(client.get("/v1/no-such-thing"), 404)
    assert "/v1/no-such-thing" in str(body["detail"])


def test_405_wrong_method(client: TestClient) -> None:
    _is_problem(client.delete("/healthz"), 405)


def test_413_declared_body_too_large(tmp_path: Path) -> None:
    settings = make_settings(tmp_path, max_upload_mb=0.001)  # ~1 kB
    with TestClient(create_app(settings)) as client:
        r = client.post(
            "/v1/jobs/x",
            content=b"x" * 5000,
            headers={"Authorization": "Bearer planner-key"},
        )
        body = _is_problem(r, 413)
        assert "AMAN_MAX_UPLOAD_MB" in str(body["detail"])


def test_413_streamed_body_too_large(tmp_path: Path) -> None:
    settings = make_settings(tmp_path, max_upload_mb=0.001)

    def chunks():  # no Content-Length: counted as it streams
        for _ in range(10):
            yield b"y" * 1000

    app = create_app(settings)

    async def sink(request: Request) -> dict[str, int]:  # any route that reads its body
        return {"n": len(await request.body())}

    app.add_api_route("/v1/sink", sink, methods=["POST"])
    with TestClient(app) as client:
        r = client.post("/v1/sink", content=chunks())
        _is_problem(r, 413)
        assert client.post("/v1/sink", content=b"small").json() == {"n": 5}


def test_500_has_no_stack_trace_and_is_logged_with_request_id(
    tmp_path: Path, caplog: pytest.LogCaptureFixture
) -> None:
    app = create_app(make_settings(tmp_path))

    def boom() -> None:
        raise RuntimeError("secret internal detail")

    app.add_api_route("/v1/boom", boom, methods=["GET"])
    with TestClient(app, raise_server_exceptions=False) as client, caplog.at_level(logging.ERROR):
        r = client.get("/v1/boom", headers={"X-Request-ID": "req-123"})
        body = _is_problem(r, 500)
    assert "secret internal detail" not in r.text
    assert "Traceback" not in r.text
    assert body["request_id"] == "req-123"
    assert any(getattr(rec, "request_id", None) == "req-123" for rec in caplog.records)
    assert any("secret internal detail" in (rec.exc_text or "") for rec in caplog.records)


def test_request_id_echoed_and_json_access_log(
    client: TestClient, caplog: pytest.LogCaptureFixture
) -> None:
    with caplog.at_level(logging.INFO, logger="aman.access"):
        r = client.get("/healthz", headers={"X-Request-ID": "abc-1"})
    assert r.headers["x-request-id"] == "abc-1"
    import json

    lines = [json.loads(rec.getMessage()) for rec in caplog.records if rec.name == "aman.access"]
    assert lines and lines[-1]["path"] == "/healthz" and lines[-1]["status"] == 200
    assert lines[-1]["request_id"] == "abc-1" and lines[-1]["duration_ms"] >= 0
    # A missing or unsafe client id is replaced by a fresh one.
    r2 = client.get("/healthz", headers={"X-Request-ID": "bad id with spaces"})
    assert r2.headers["x-request-id"] != "bad id with spaces"


def test_keys_never_logged(client: TestClient, caplog: pytest.LogCaptureFixture) -> None:
    with caplog.at_level(logging.DEBUG):
        client.get("/v1/jobs/x", headers={"Authorization": "Bearer planner-key"})
        client.get("/v1/jobs/x", headers={"Authorization": "Bearer wrong-secret-key"})
    text = "\n".join(rec.getMessage() for rec in caplog.records)
    assert "planner-key" not in text and "wrong-secret-key" not in text


def test_401_and_403_are_problems(client: TestClient, viewer_headers: dict[str, str]) -> None:
    r = client.delete("/v1/weather/grib/x")
    body = _is_problem(r, 401)
    assert r.headers["www-authenticate"].lower().startswith("bearer")
    assert "bearer" in str(body["detail"]).lower()
    body = _is_problem(client.delete("/v1/weather/grib/x", headers=viewer_headers), 403)
    assert "planner" in str(body["detail"])


def test_415_not_a_weather_file(client: TestClient, planner_headers: dict[str, str]) -> None:
    png = b"\x89PNG\r\n\x1a\n" + bytes(200)
    r = client.post(
        "/v1/weather/grib", files={"file": ("x.png", png, "image/png")}, headers=planner_headers
    )
    body = _is_problem(r, 415)
    assert body["detail"]


def test_422_names_the_field(client: TestClient, viewer_headers: dict[str, str]) -> None:
    r = client.post(
        "/v1/weather/wind",
        json={"points": [{"lat_deg": 95, "lon_deg": 12, "altitude_ft": 5000, "time": "x"}]},
        headers=viewer_headers,
    )
    body = _is_problem(r, 422)
    locs = [e["loc"] for e in body["errors"]]  # type: ignore[union-attr]
    assert ["points", 0, "lat_deg"] in locs and ["points", 0, "time"] in locs
    assert all(e["msg"] for e in body["errors"])  # type: ignore[union-attr]
