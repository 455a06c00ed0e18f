"""Reading a live schedule in tests: the plans follow the STAs (app/services/pending_plans.py),
so a test that checks plans right after a change waits until none is pending."""

from __future__ import annotations

import time
from datetime import UTC, datetime
from typing import Any, Protocol

PENDING = "pending:"  # how a plan_note starts while the plan is being flown

# ESGG runway 03 and its five entry fixes, without a path library (the demo's, app/demo):
# the airport the live-write and replica tests write flights to
AIRPORT = {
    "runways": [
        {
            "id": "03",
            "threshold_lat_deg": 57.6547,
            "threshold_lon_deg": 12.2707,
            "heading_deg": 30.0,
        }
    ],
    "feeder_fixes": [
        {"name": name, "lat_deg": lat, "lon_deg": lon, "distance_to_threshold_nm": 40.0}
        for name, lat, lon in [
            ("ENTRY-SW", 57.3, 11.6),
            ("ENTRY-NE", 58.2, 13.0),
            ("ENTRY-S", 57.0, 12.3),
            ("ENTRY-N", 58.3, 12.2),
            ("ENTRY-W", 57.7, 11.3),
        ]
    ],
}
FIXES = ["ENTRY-SW", "ENTRY-NE", "ENTRY-S", "ENTRY-N", "ENTRY-W"]
TYPES = ["A320", "B738", "E190", "A321"]
T0 = datetime(2019, 4, 10, 8, 30, tzinfo=UTC)  # after the demo's own flights, in its forecast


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
