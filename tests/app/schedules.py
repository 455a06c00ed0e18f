"""Reading a live schedule in tests: the plans follow the STAs (app/services/pending_plans.py),
so a test that checks plans right after a change waits until none is pending."""

from __future__ import annotations

import time
from typing import Any, Protocol

PENDING = "pending:"  # how a plan_note starts while the plan is being flown


class _Client(Protocol):
    def get(self, url: str) -> Any: ...


def pending(schedule: dict[str, Any]) -> list[str]:
    """Callsigns of the entries whose plan is still being flown."""
    return [
        e["callsign"]
        for e in schedule["sequence"]
        if e["plan"] is None and (e["plan_note"] or "").startswith(PENDING)
    ]


def settled_schedule(client: _Client, icao: str, timeout_s: float = 60.0) -> dict[str, Any]:
    """GET /v1/airports/{icao}/schedule once no plan of it is pending (fails after
    ``timeout_s``: plans that never come are a bug)."""
    deadline = time.monotonic() + timeout_s
    while True:
        r = client.get(f"/v1/airports/{icao}/schedule")
        assert r.status_code == 200, r.text
        out: dict[str, Any] = r.json()
        waiting = pending(out)
        if not waiting:
            return out
        assert time.monotonic() < deadline, f"plans still pending: {waiting}"
        time.sleep(0.02)
