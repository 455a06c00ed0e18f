"""Fuel-priced absorption advisories for schedule entries (planner.fuel.absorption).

Called by the live schedule for each entry: the flight's delay and the scheduler's split
(speed, path stretch, holding) go in, the entry's ``advisory`` and ``fuel_kg`` come out.
Pricing a flight takes about a millisecond once its type's fuel curves exist (cached in the
library per type and setting); building them takes a fraction of a second per type (GD's
fuel(T) front and the descent law). :func:`start_warm_up` builds them at start-up in a
background thread for the aircraft types of the stored flights and the common ones, so the
write path finds them ready; a type first seen on the write path is built there once (one
type's build, never all of them).
"""

from __future__ import annotations

import logging
import threading
import time
from typing import Any

from sqlalchemy import select

from app.deps import AppState
from app.schemas.fuel import AdvisoryOut
from app.store.models import Flight
from planner.errors import PlannerError
from planner.fuel import absorption
from planner.fuel.absorption import ArrivalSetting, advise

log = logging.getLogger("aman.fuel")

# Built at start-up besides the stored flights' types: the demo's and the most frequent
# European arrivals (ICAO type designators openap knows, directly or through its synonyms).
COMMON_TYPES = ("A320", "B738", "A321", "A319", "E190", "CRJ9", "AT76", "A333", "DH8D", "B77W")


def advisory_fields(
    aircraft_type: str,
    delay_s: float,
    split_s: tuple[float, float, float],
    *,
    max_path_stretch_s: float,
    feeder_fix: str | None = None,
) -> dict[str, Any]:
    """``{"advisory": ..., "fuel_kg": ...}`` of one entry (both None if it cannot be priced:
    a type openap does not know)."""
    try:
        a = advise(
            aircraft_type,
            max(float(delay_s), 0.0),
            split_s,
            ArrivalSetting(path_stretch_window=float(max_path_stretch_s)),
        )
    except PlannerError:
        return {"advisory": None, "fuel_kg": None}
    out = AdvisoryOut.from_domain(a, feeder_fix)
    return {"advisory": out.model_dump(mode="json"), "fuel_kg": out.fuel_kg}


def warm_up(types: list[str], stop: threading.Event | None = None) -> float:
    """Build the fuel curves of ``types`` (unknown ones skipped); returns the wall time [s]."""
    t0 = time.perf_counter()
    for t in dict.fromkeys(types):
        if stop is not None and stop.is_set():
            break
        try:
            absorption.prepare(t)
        except PlannerError:
            continue
    return time.perf_counter() - t0


def start_warm_up(state: AppState) -> threading.Thread:
    """:func:`warm_up` of the stored flights' types and :data:`COMMON_TYPES` in a daemon
    thread (``state.caches["fuel_warm_up"]`` holds it and its stop event). The types are read
    here, before the thread starts: the thread touches no database."""
    with state.sessions() as s:
        stored = [
            str(d["aircraft_type"])
            for d in s.scalars(select(Flight.data))
            if d.get("aircraft_type")
        ]
    stop = threading.Event()

    def run() -> None:
        wall = warm_up([*stored, *COMMON_TYPES], stop)
        log.info('{"event": "fuel_curves_ready", "wall_s": %.2f}', wall)

    th = threading.Thread(target=run, name="aman-fuel-curves", daemon=True)
    state.caches["fuel_warm_up"] = (th, stop)
    th.start()
    return th


def stop_warm_up(state: AppState) -> None:
    """Ask the warm-up thread to stop after the type it is building."""
    entry = state.caches.get("fuel_warm_up")
    if entry is not None:
        entry[1].set()
