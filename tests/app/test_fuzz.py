"""Bad input never crashes: schemathesis generates requests from our own OpenAPI document for
every operation (valid and invalid), sent with a planner key to an app loaded with the demo
bundle; no response may be a 5xx, and every 4xx must be problem+json."""

from __future__ import annotations

import tempfile
from pathlib import Path

import schemathesis
from hypothesis import HealthCheck, settings

from app import demo
from app.main import _router_modules, build_state, create_app
from tests.conftest import make_settings

HEADERS = {"Authorization": "Bearer admin-key"}


def _fuzz_app() -> object:
    tmp = Path(tempfile.mkdtemp(prefix="aman-fuzz-"))
    s = make_settings(tmp, load_demo=True, max_upload_mb=2)
    app = create_app(s)
    # Build the process state as the lifespan would (schemathesis' ASGI transport does not run
    # the lifespan), with the demo bundle so ids such as "demo-esgg" exist.
    app.state.aman = build_state(s)
    demo.load(app.state.aman.sessions, _router_modules())
    return app


schema = schemathesis.openapi.from_asgi("/openapi.json", _fuzz_app())


@schema.parametrize()
@settings(
    max_examples=12,
    deadline=None,
    suppress_health_check=list(HealthCheck),
    derandomize=True,
)
def test_no_server_errors(case: schemathesis.Case) -> None:
    response = case.call(headers=HEADERS)
    assert response.status_code < 500, (case.method, case.path, response.text[:500])
    if response.status_code >= 400:
        assert response.headers["content-type"][0].startswith("application/problem+json") or (
            response.headers["content-type"][0].startswith("application/json")
            and response.status_code == 503
        ), (case.method, case.path, response.headers)
