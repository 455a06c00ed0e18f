"""Bad input never crashes: schemathesis generates requests from our own OpenAPI document for
every operation (valid and invalid), sent with an admin key to an app loaded with the demo
bundle, and follows the document's links between operations in stateful scenarios (PUT a
flight, then GET, plan or DELETE it; PUT a library, then match against it...). No response
may be a 5xx; every 4xx is problem+json naming no library internals.

Bounded for the suite's time budget (about a minute in all): a few examples per operation
(fewer for the ones that plan or fly), a few short stateful scenarios.
"""

from __future__ import annotations

import tempfile
from collections.abc import AsyncIterator
from contextlib import asynccontextmanager
from pathlib import Path
from typing import Any

import pytest
import schemathesis
from hypothesis import HealthCheck, settings
from schemathesis.generation.stateful.state_machine import APIStateMachine

from app import demo
from app.main import _router_modules, build_state, create_app
from tests.conftest import make_settings

HEADERS = {"Authorization": "Bearer admin-key"}
# A request that computes is slow on a loaded machine, not wrong: wait for the answer (the
# transport's 10 s default made the test flaky under load).
CALL = {"headers": HEADERS, "timeout": 120}
# Operations that plan, fly or build something per request: fewer examples.
HEAVY = [
    "put_path_library",
    "create_plan",
    "create_simulation",
    "create_reroutes",
    "plan_min_fuel",
    "synthesize_trajectory",
    "solve_schedule",
    "post_surveillance",
    "query_wind",
]
# Library and runtime text that must never reach a client (app/errors.py sanitises).
LEAKS = ("np.float64", "np.int64", "Traceback", "Memory allocation", "sqlalchemy", "pydantic")


@asynccontextmanager
async def _no_lifespan(_app: object) -> AsyncIterator[None]:
    yield


SETTINGS = make_settings(Path(tempfile.mkdtemp(prefix="aman-fuzz-")), load_demo=True,
                         max_upload_mb=2)  # fmt: skip


def _fuzz_app() -> Any:
    """The app, without its state: collecting this module (in every pytest-xdist worker) must
    not build it; :func:`fuzz_state` does, once, before the first test here runs."""
    app = create_app(SETTINGS)
    # The lifespan, which schemathesis' ASGI transport may run, builds no state: it is built
    # by fuzz_state.
    app.router.lifespan_context = _no_lifespan
    return app


APP = _fuzz_app()


@pytest.fixture(scope="module", autouse=True)
def fuzz_state() -> None:
    """Build the process state as the lifespan would (schemathesis' ASGI transport does not
    run the lifespan), with the demo bundle so ids such as "demo-esgg" exist; once."""
    if getattr(APP.state, "aman", None) is not None:
        return
    state = build_state(SETTINGS)
    # Jobs are accepted and queued but not run: what is tested here is the answers. A build
    # the fuzzer submits would otherwise run in a job thread for up to two minutes each,
    # beside the rest of the suite (seen: seven at once, ~250 s of CPU on a 2-core machine);
    # the builds themselves are tested in tests/app/test_path_libraries.py and
    # tests/radar_analysis/. So the runner built here claims nothing.
    state.jobs.shutdown()
    demo.load(state.sessions, _router_modules())
    APP.state.aman = state


schema = schemathesis.openapi.from_asgi("/openapi.json", APP)
# The computing operations without schemathesis' coverage phase (its boundary cases, e.g. a
# library of 200 paths of 1,000 waypoints, cost seconds each): their examples and fuzzing.
computing = schemathesis.openapi.from_asgi("/openapi.json", APP)
computing.config.phases.update(phases=["examples", "fuzzing"])


def check(method: str, path: str, response: Any) -> None:
    """No server error; a client error is problem+json without library text."""
    assert response.status_code < 500, (method, path, response.text[:500])
    if response.status_code >= 400:
        ctype = response.headers.get("content-type", [""])
        ctype = ctype[0] if isinstance(ctype, list) else ctype
        assert ctype.startswith("application/problem+json"), (method, path, ctype)
        text = response.text
        assert not any(leak in text for leak in LEAKS), (method, path, text[:500])


_FAST = dict(deadline=None, suppress_health_check=list(HealthCheck), derandomize=True)


@schema.exclude(operation_id=HEAVY).parametrize()
@settings(max_examples=8, **_FAST)  # type: ignore[arg-type]
def test_no_server_errors(case: schemathesis.Case) -> None:
    check(case.method, case.path, case.call(**CALL))


@computing.include(operation_id=HEAVY).parametrize()
@settings(max_examples=4, **_FAST)  # type: ignore[arg-type]
def test_no_server_errors_in_computing_operations(case: schemathesis.Case) -> None:
    check(case.method, case.path, case.call(**CALL))


class Scenarios(schema.as_state_machine()):  # type: ignore[misc]
    """Chains of calls along the document's links (app/openapi_links.py)."""

    def get_call_kwargs(self, case: schemathesis.Case) -> dict[str, Any]:
        return dict(CALL)

    def validate_response(self, response: Any, case: schemathesis.Case, **kwargs: Any) -> None:
        check(case.method, case.path, response)


def test_the_document_links_creating_operations_to_their_readers() -> None:
    raw = schema.raw_schema
    links = {
        (op.get("operationId"), link.get("operationId"))
        for item in raw["paths"].values()
        for op in item.values()
        for r in op.get("responses", {}).values()
        for link in r.get("links", {}).values()
    }
    assert {
        ("put_flight", "get_flight"),
        ("put_flight", "delete_flight"),
        ("put_path_library", "match_path"),
        ("put_airport", "post_surveillance"),
        ("create_path_library", "get_job"),
        ("upload_grib", "delete_grib"),
    } <= links


def test_stateful_scenarios_have_no_server_errors() -> None:
    assert isinstance(Scenarios(), APIStateMachine)
    Scenarios.run(
        settings=settings(
            max_examples=8,
            stateful_step_count=5,
            **_FAST,  # type: ignore[arg-type]
        )
    )
