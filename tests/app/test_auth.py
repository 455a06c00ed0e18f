"""Auth (DESIGN.md §3): every non-GET /v1 call needs a key (401 without), a viewer key is 403 on
state-changing calls and admitted to the compute-only ones, a planner key passes; the airport
configuration needs admin. Walks every route the app serves, so new routes are covered."""

from __future__ import annotations

import re
from collections.abc import Iterator

import pytest
from fastapi.testclient import TestClient

from app.main import create_app

# Compute-only endpoints that store nothing (DESIGN.md §3): a viewer may call them.
COMPUTE_ONLY = {
    ("POST", "/v1/weather/wind"),
    ("POST", "/v1/trajectories/synthesize"),
    ("POST", "/v1/trajectories/min-fuel"),
    ("POST", "/v1/plans"),
    ("POST", "/v1/descents/cas-mach-cas"),
    ("POST", "/v1/schedule/solve"),
    ("POST", "/v1/reroutes"),
    ("POST", "/v1/path-libraries/{library_id}/match"),
    ("POST", "/v1/simulations"),
}
ADMIN_ONLY = {("PUT", "/v1/airports/{icao}")}


def _write_routes() -> list[tuple[str, str]]:
    # From the served OpenAPI document: it lists every operation whatever the router nesting.
    out = []
    for path, item in create_app().openapi()["paths"].items():
        if path.startswith("/v1"):
            for m in item:
                if m.upper() not in ("GET", "HEAD"):
                    out.append((m.upper(), path))
    return sorted(out)


def _concrete(path: str) -> str:
    return re.sub(r"\{[^}]+\}", "demo-x", path)


def _normalise(path: str) -> str:
    return re.sub(r"\{[^}]+\}", "{}", path)


WRITE_ROUTES = _write_routes()


@pytest.fixture(scope="module")
def client(tmp_path_factory: pytest.TempPathFactory) -> Iterator[TestClient]:
    # One app for the whole walk (each call is independent; no call here can succeed in
    # changing state, because every body is empty and fails validation after auth).
    from tests.conftest import make_settings

    with TestClient(create_app(make_settings(tmp_path_factory.mktemp("auth")))) as c:
        yield c


def test_there_are_write_routes_to_check() -> None:
    assert WRITE_ROUTES, "no non-GET /v1 routes found"


@pytest.mark.parametrize(("method", "path"), WRITE_ROUTES)
def test_no_key_is_401(client: TestClient, method: str, path: str) -> None:
    r = client.request(method, _concrete(path), json={})
    assert r.status_code == 401, (method, path, r.text)
    assert r.headers["content-type"].startswith("application/problem+json")
    r = client.request(method, _concrete(path), json={}, headers={"Authorization": "Bearer nope"})
    assert r.status_code == 401


@pytest.mark.parametrize(("method", "path"), WRITE_ROUTES)
def test_viewer_is_403_on_state_changes_only(
    client: TestClient, viewer_headers: dict[str, str], method: str, path: str
) -> None:
    r = client.request(method, _concrete(path), json={}, headers=viewer_headers)
    compute = (_normalise(path), method) in {(_normalise(p), m) for m, p in COMPUTE_ONLY}
    if compute:
        assert r.status_code not in (401, 403), (method, path, r.text)
    else:
        assert r.status_code == 403, (method, path, r.text)


@pytest.mark.parametrize(("method", "path"), WRITE_ROUTES)
def test_planner_passes_except_admin_routes(
    client: TestClient,
    planner_headers: dict[str, str],
    admin_headers: dict[str, str],
    method: str,
    path: str,
) -> None:
    r = client.request(method, _concrete(path), json={}, headers=planner_headers)
    admin_only = (_normalise(path), method) in {(_normalise(p), m) for m, p in ADMIN_ONLY}
    if admin_only:
        assert r.status_code == 403, (method, path, r.text)
        r = client.request(method, _concrete(path), json={}, headers=admin_headers)
    assert r.status_code not in (401, 403), (method, path, r.text)


def test_get_open_by_default_and_keyed_when_configured(tmp_path: object) -> None:
    from pathlib import Path

    from tests.conftest import make_settings

    settings = make_settings(Path(str(tmp_path)), read_requires_key=True)
    with TestClient(create_app(settings)) as client:
        assert client.get("/v1/jobs/x").status_code == 401
        assert (
            client.get("/v1/jobs/x", headers={"Authorization": "Bearer viewer-key"}).status_code
            == 404
        )
        assert client.get("/healthz").status_code == 200  # probes stay open
