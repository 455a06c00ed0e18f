"""Full garbage collections between requests (app/idle_gc.py): the automatic collector keeps
the young generations only while the service runs, and gets the full collection back when it
stops; a full collection is due when idle (and not too soon) or after too long regardless."""

from __future__ import annotations

import gc
import time

from fastapi.testclient import TestClient

from app import idle_gc
from app.main import create_app
from app.settings import Settings


def test_the_service_takes_the_full_collection_while_it_runs(settings: Settings) -> None:
    before = gc.get_threshold()
    with TestClient(create_app(settings)) as c:
        during = gc.get_threshold()
        assert c.get("/healthz").status_code == 200
    assert idle_gc.REQUESTS.n == 0  # the answered request was counted out
    assert during[:2] == before[:2] and during[2] > 10**6
    assert gc.get_threshold() == before


def test_a_full_collection_is_due_when_idle_or_after_too_long() -> None:
    collector = idle_gc.IdleCollector()
    now = time.perf_counter()
    requests = idle_gc.REQUESTS
    saved = (requests.n, requests.last_end)
    try:
        requests.n, requests.last_end = 0, now - 2 * idle_gc.IDLE_S
        collector._last = now - idle_gc.MIN_INTERVAL_S - 1.0
        assert collector.due(now)  # idle, and long enough since the last one
        collector._last = now - 1.0
        assert not collector.due(now)  # idle, but one ran a second ago
        requests.n = 1  # a request in flight
        collector._last = now - idle_gc.MIN_INTERVAL_S - 1.0
        assert not collector.due(now)
        collector._last = now - idle_gc.MAX_INTERVAL_S - 1.0
        assert collector.due(now)  # too long without one: even under load
    finally:
        requests.n, requests.last_end = saved
