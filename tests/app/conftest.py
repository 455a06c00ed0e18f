"""Fixtures for the app tests live in tests/conftest.py (shared with the area tests); the
browser fixtures of the page tests are here."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest
from playwright.sync_api import Browser, sync_playwright

from tests.app.browser import chromium_path
from tests.app.server import Server


@pytest.fixture(scope="session")
def browser() -> Iterator[Browser]:
    """Headless Debian Chromium (one per test worker)."""
    with sync_playwright() as p:
        # generous timeouts: CI and shared development machines may be loaded
        b = p.chromium.launch(executable_path=chromium_path(), headless=True, timeout=120_000)
        try:
            yield b
        finally:
            b.close()


@pytest.fixture(scope="module")
def live_server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Server]:
    """``aman serve`` on 127.0.0.1 and a fresh SQLite file, without the demo."""
    data_dir: Path = tmp_path_factory.mktemp("live")
    server = Server(f"sqlite:///{data_dir / 'aman.db'}", data_dir)
    server.start()
    try:
        yield server
    finally:
        server.stop()
