"""Shared fixtures: a real app on a fresh database (SQLite file, or PostgreSQL when
``AMAN_TEST_POSTGRES_URL`` is set — ``.ci/run`` sets it), with known API keys."""

from __future__ import annotations

import os
import uuid
from collections.abc import Iterator
from pathlib import Path

import pytest
from fastapi.testclient import TestClient
from sqlalchemy import create_engine, text

from app.main import create_app
from app.settings import Role, Settings
from app.startup import warm_up_kernels

DATA = Path(__file__).resolve().parent / "data"
KEYS = {"planner-key": Role.planner, "viewer-key": Role.viewer, "admin-key": Role.admin}


def pytest_sessionstart(session: pytest.Session) -> None:
    """The compiled kernels made once, here, before pytest-xdist starts its workers (this is
    the controller, or a run without workers): without numba's cache (a fresh clone) each
    worker and each server a test starts would otherwise compile them at once."""
    if not hasattr(session.config, "workerinput"):
        warm_up_kernels()


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """The tests marked ``slow`` first, the rest in their order. pytest-xdist hands the tests
    out in this order as workers become free: a test of a minute handed out last would run
    alone at the end while the other worker idles."""
    items.sort(key=lambda item: item.get_closest_marker("slow") is None)


def make_settings(tmp_path: Path, **overrides: object) -> Settings:
    """Settings for a test app on a SQLite file in ``tmp_path``."""
    values: dict[str, object] = {
        "data_dir": tmp_path,
        "api_keys": KEYS,
        "load_demo": False,
        "job_workers": 0,
    }
    values.update(overrides)
    return Settings(**values)  # type: ignore[arg-type]


@pytest.fixture
def settings(tmp_path: Path) -> Settings:
    return make_settings(tmp_path)


@pytest.fixture
def client(settings: Settings) -> Iterator[TestClient]:
    with TestClient(create_app(settings)) as c:
        yield c


@pytest.fixture
def planner_headers() -> dict[str, str]:
    return {"Authorization": "Bearer planner-key"}


@pytest.fixture
def viewer_headers() -> dict[str, str]:
    return {"Authorization": "Bearer viewer-key"}


@pytest.fixture
def admin_headers() -> dict[str, str]:
    return {"Authorization": "Bearer admin-key"}


def postgres_base_url() -> str | None:
    """The PostgreSQL server tests must use, if configured (then it must be reachable)."""
    return os.environ.get("AMAN_TEST_POSTGRES_URL") or None


@pytest.fixture
def postgres_url() -> Iterator[str]:
    """A fresh schema on the configured PostgreSQL; fails (not skips) if unreachable.

    Without ``AMAN_TEST_POSTGRES_URL`` the local default (127.0.0.1:5432/test) is used, so the
    PostgreSQL tests run everywhere this project is developed and in CI.
    """
    base = postgres_base_url() or "postgresql+psycopg://postgres@127.0.0.1:5432/test"
    schema = f"aman_test_{uuid.uuid4().hex[:12]}"
    admin = create_engine(base)
    with admin.begin() as conn:  # raises if the server is unreachable: a failure, not a skip
        conn.execute(text(f'CREATE SCHEMA "{schema}"'))
    sep = "&" if "?" in base else "?"
    try:
        yield f"{base}{sep}options=-csearch_path%3D{schema}"
    finally:
        with admin.begin() as conn:
            conn.execute(text(f'DROP SCHEMA "{schema}" CASCADE'))
        admin.dispose()
