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
from functools import lru_cache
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
    a type openap does not know).

    A live schedule prices every entry of every version, and most delays are the previous
    version's again while the scheduler's split drifts (the speed window shrinks as the
    flight nears the gate): the advice of a (type, delay, window, fix) is computed once
    (:func:`_advisory`, memoised) and only the split's own fuel, ``rule_fuel_kg``, each time
    (planner.fuel.absorption.rule_fuel, the same expression as ``advise``'s).
    """
    delay = max(float(delay_s), 0.0)
    window = float(max_path_stretch_s)
    base = _advisory(aircraft_type, delay, window, feeder_fix)
    if base is None:
        return {"advisory": None, "fuel_kg": None}
    r_speed, r_stretch, r_hold = (float(x) for x in split_s)
    rule = absorption.rule_fuel(
        aircraft_type, (r_speed, r_stretch, r_hold), ArrivalSetting(path_stretch_window=window)
    )
    return {"advisory": {**base, "rule_fuel_kg": rule}, "fuel_kg": base["fuel_kg"]}


@lru_cache(maxsize=4096)  # a few minutes of a busy airport's delays (~2 kB each)
def _advisory(
    aircraft_type: str, delay_s: float, max_path_stretch_s: float, feeder_fix: str | None
) -> dict[str, Any] | None:
    """The advisory document of ``delay_s`` [s] (its ``rule_fuel_kg`` of a split of zeros:
    :func:`advisory_fields` puts the split's), None for a type openap does not know. A pure
    function of its arguments: a type's fuel curves are built once and never change. Shared
    between callers: never change it in place."""
    try:
        a = advise(
            aircraft_type,
            delay_s,
            (0.0, 0.0, 0.0),
            ArrivalSetting(path_stretch_window=max_path_stretch_s),
        )
    except PlannerError:
        return None
    return AdvisoryOut.from_domain(a, feeder_fix).model_dump(mode="json")


def loadable(types: list[str]) -> list[str]:
    """``types`` whose openap data could be read (:func:`planner.fuel.absorption.load`: on
    the calling thread, as it must be the main one), unknown ones left out, each once."""
    out = []
    for t in dict.fromkeys(types):
        try:
            absorption.load(t)
        except PlannerError:
            continue
        out.append(t)
    return out


def warm_up(types: list[str], stop: threading.Event | None = None) -> float:
    """Build the fuel curves of ``types`` (each :func:`loadable` first); returns the wall
    time [s]."""
    t0 = time.perf_counter()
    for t in types:
        if stop is not None and stop.is_set():
            break
        absorption.prepare(t)
    return time.perf_counter() - t0


def start_warm_up(state: AppState) -> threading.Thread:
    """:func:`warm_up` of the stored flights' types and :data:`COMMON_TYPES` in a daemon
    thread (``state.caches["fuel_warm_up"]`` holds it and its stop event).

    Here, on the caller's thread: the stored types (the thread touches no database) and the
    openap data of every type (its constructors swap the process-wide warning filters, which
    a second thread must not do, :func:`planner.fuel.absorption.load`); ~50 ms a type, once
    per process. The thread then only computes.
    """
    with state.sessions() as s:
        stored = [
            str(d["aircraft_type"])
            for d in s.scalars(select(Flight.data))
            if d.get("aircraft_type")
        ]
    types = loadable([*stored, *COMMON_TYPES])
    stop = threading.Event()

    def run() -> None:
        try:
            wall = warm_up(types, stop)
        except Exception:  # an optimisation: what it did not build, the write path builds
            log.warning('{"event": "fuel_warm_up_failed"}')
            return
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
