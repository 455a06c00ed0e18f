"""Liveness and readiness."""

from __future__ import annotations

from fastapi.testclient import TestClient


def test_healthz(client: TestClient) -> None:
    assert client.get("/healthz").json() == {"status": "ok"}


def test_readyz_reports_database_and_migration(client: TestClient) -> None:
    r = client.get("/readyz")
    assert r.status_code == 200
    body = r.json()
    assert body["status"] == "ready" and body["database"] == "ok"
    assert body["migration"] == body["migration_head"] and body["migration"] is not None


def test_readyz_not_ready_when_database_gone(client: TestClient) -> None:
    state = client.app.state.aman  # type: ignore[attr-defined]
    state.engine.dispose()
    from sqlalchemy import create_engine

    state.engine = create_engine("postgresql+psycopg://nobody@127.0.0.1:1/none")
    r = client.get("/readyz")
    assert r.status_code == 503 and r.json()["status"] == "not ready"


def test_native_telemetry_off_unless_the_setting_turns_it_on(tmp_path) -> None:
    from app.main import create_app
    from tests.conftest import make_settings

    for on in (False, True):
        app = create_app(make_settings(tmp_path / str(on), telemetry=on))
        with TestClient(app) as c:
            assert c.get("/healthz").status_code == 200
            # FastAPI's own configuration, which it reads on every request (app/main.py)
            config = app._telemetry  # type: ignore[attr-defined]
            assert [config[k] for k in ("tracing", "metrics", "logs")] == [on] * 3
