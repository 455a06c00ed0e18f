"""Requests for parameterless operation paths go to their route without the router's walk
(app/dispatch.py) and are answered as the walk answers them."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest
from fastapi.testclient import TestClient
from starlette.responses import PlainTextResponse
from starlette.routing import Route

from app.dispatch import _exact_operations
from app.main import create_app
from tests.conftest import make_settings


@pytest.fixture
def app_client(tmp_path: Path) -> Iterator[tuple[TestClient, object]]:
    app = create_app(make_settings(tmp_path))
    with TestClient(app) as c:
        yield c, app


def _answer(client: TestClient, method: str, path: str) -> tuple[int, str | None, bytes]:
    r = client.request(method, path, content=b"{}", follow_redirects=False,
                       headers={"Content-Type": "application/json"})  # fmt: skip
    body = r.content if "problem" not in r.headers.get("content-type", "") else b""
    return r.status_code, r.headers.get("location"), body


def test_the_hot_operations_are_parameterless(app_client: tuple[TestClient, object]) -> None:
    _, app = app_client
    ops = _exact_operations(app)  # type: ignore[arg-type]
    assert {("POST", "/v1/weather/wind"), ("POST", "/v1/plans"), ("GET", "/healthz")} <= ops
    assert not any("{" in path for _, path in ops)


def test_dispatch_answers_as_the_walk(app_client: tuple[TestClient, object]) -> None:
    client, app = app_client
    router = app.router  # type: ignore[attr-defined]
    paths = sorted({p for _, p in _exact_operations(app)})  # type: ignore[arg-type]
    cases = [(m, p + tail) for p in paths for m in ("GET", "POST", "PUT") for tail in ("", "/")]
    dispatch = router.middleware_stack
    assert dispatch != router.app
    fast = [_answer(client, m, p) for m, p in cases]
    router.middleware_stack = router.app  # FastAPI's walk alone
    walk = [_answer(client, m, p) for m, p in cases]
    router.middleware_stack = dispatch
    assert fast == walk
    assert {s for s, _, _ in fast} >= {401, 405}  # unauthenticated, and wrong methods


def test_a_route_added_ahead_is_taken(app_client: tuple[TestClient, object]) -> None:
    client, app = app_client
    assert client.post("/v1/weather/wind", json={}).status_code == 401  # routes learnt
    ahead = Route("/v1/weather/wind", lambda _: PlainTextResponse("ahead"), methods=["POST"])
    app.router.routes.insert(0, ahead)  # type: ignore[attr-defined]
    r = client.post("/v1/weather/wind", json={})
    assert (r.status_code, r.text) == (200, "ahead")


def test_the_pinned_fastapi_has_the_loop_helpers() -> None:
    # On another FastAPI the helpers may be gone: the app then keeps the walk (slower, same
    # answers). This fails so that the upgrade is noticed, and dispatch re-checked against it.
    from app import dispatch

    assert dispatch.HELPERS
