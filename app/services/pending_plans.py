"""Plans follow the STAs: the plans a schedule version left pending, flown after its commit.

The live write path stores a version with a flight's new STAs at once and leaves the plan
meeting them pending (app/services/airport_updates.py). Here one background thread per
process flies the pending plans of the airports it is asked for, nearest STA first, into the
process's :class:`~app.services.flight_plans.PlanSummaries`; it yields to the writers (a
change of the airport waiting or being applied in this process comes first). GET
.../schedule shows a flown plan at once (:func:`with_plans`), and the next version of the
airport stores it. A process that reads a version another process wrote flies its pending
plans itself: a plan is a pure function of the inputs the entry keeps.
"""

from __future__ import annotations

import logging
import threading
import time
from typing import Any

from app.deps import AppState
from app.errors import AppError
from app.schemas.schedule import AirportIn
from app.services import flight_plans, schedule_store
from app.services.planning_inputs import PlanningInputs
from app.store.models import Airport
from weather.errors import WeatherError

log = logging.getLogger("aman.plans")

# An airport's plans are flown once its versions came QUIET_S apart, MAX_WAIT_S after the
# first one asked for them at the latest: plans flown for a version that the next one moves
# again are wasted, and a feed's burst comes faster than that.
QUIET_S = 0.25
MAX_WAIT_S = 1.0
YIELD_S = 0.01  # how long the thread steps aside while a writer of the airport is busy [s]
MAX_YIELD_S = 1.0  # ... at most before it flies one plan anyway, under a continuous feed [s]
_FILLER = "schedule.pending_plans"


def has_pending(doc: dict[str, Any]) -> bool:
    """Whether a version's document has an entry whose plan is pending."""
    return any(e.get("_plan_pending") for e in doc.get("sequence", []))


def with_plans(state: AppState, icao: str, doc: dict[str, Any]) -> dict[str, Any]:
    """The document with the pending plans this process has flown since it was stored; the
    others are asked for (they stay pending in the answer)."""
    if not has_pending(doc):
        return doc
    summaries = flight_plans.plan_summaries(state)
    sequence, missing = [], False
    for e in doc["sequence"]:
        if e.get("_plan_pending"):
            flown = summaries.get(e["_plan_key"])
            if flown is None:
                missing = True
            else:
                e = {**{k: v for k, v in e.items() if k != "_plan_pending"}, **flown}
        sequence.append(e)
    if missing:
        request(state, icao, committed=False)
    return {**doc, "sequence": sequence}


def request(state: AppState, icao: str, *, committed: bool = True) -> None:
    """Fly the pending plans of ``icao``'s latest version (in the background); ``committed``:
    asked by a new version (the airport is not quiet yet), else by a reader."""
    _filler(state).request(icao, committed)


def stop(state: AppState, timeout_s: float = 5.0) -> None:
    """At shutdown: fly no more plans (those pending are flown by the next start's reads)."""
    found = state.caches.get(_FILLER)
    if isinstance(found, _Filler):
        found.stop(timeout_s)


class _Filler:
    """The background thread: started when asked, ends when nothing is left to fly."""

    def __init__(self, state: AppState) -> None:
        self.state = state
        self._lock = threading.Lock()
        self._airports: list[str] = []
        self._thread: threading.Thread | None = None
        self._first: dict[str, float] = {}  # airport -> when its plans were first asked for
        self._last: dict[str, float] = {}  # airport -> its newest version's request
        self.stopped = False

    def stop(self, timeout_s: float) -> None:
        """Fly nothing more; wait for the plan being flown (at most ``timeout_s``)."""
        with self._lock:
            self.stopped = True
            self._airports.clear()
            thread = self._thread
        if thread is not None:
            thread.join(timeout_s)

    def request(self, icao: str, committed: bool) -> None:
        now = time.monotonic()
        with self._lock:
            if self.stopped:
                return
            if committed:
                self._last[icao] = now
            if icao not in self._airports:
                self._airports.append(icao)
                self._first[icao] = now
            if self._thread is None:
                self._thread = threading.Thread(
                    target=self._run, name="aman-pending-plans", daemon=True
                )
                self._thread.start()

    def _next(self) -> str | None:
        """The airport to fly now: the first quiet one (or waiting too long); sleeps until
        one is; None when none is asked for."""
        while True:
            with self._lock:
                if not self._airports or self.stopped:
                    self._thread = None
                    return None
                now, due = time.monotonic(), []
                for icao in self._airports:
                    quiet = self._last.get(icao, 0.0) + QUIET_S
                    due.append((min(quiet, self._first[icao] + MAX_WAIT_S), icao))
                at, icao = min(due)
                if at <= now:
                    self._airports.remove(icao)
                    return icao
            time.sleep(min(at - now, QUIET_S))

    def _run(self) -> None:
        while True:
            icao = self._next()
            if icao is None:
                return
            try:
                fill(self.state, icao)
            except Exception:  # the entries stay pending; GET .../plan still flies them
                log.exception("flying the pending plans of %s failed", icao)


def _filler(state: AppState) -> _Filler:
    found = state.caches.get(_FILLER)
    if found is None:
        found = state.caches.setdefault(_FILLER, _Filler(state))
    assert isinstance(found, _Filler)
    return found


def fill(state: AppState, icao: str) -> int:
    """Fly the pending plans of ``icao``'s latest version not flown yet, nearest STA first
    (until this process commits a newer version). Returns the number flown."""
    from app.services.airport_updates import writers_busy  # it imports this module

    summaries = flight_plans.plan_summaries(state)
    filler = state.caches.get(_FILLER)

    def stopped() -> bool:
        return isinstance(filler, _Filler) and filler.stopped

    flown = 0
    with state.sessions() as session:
        while True:
            last = schedule_store.last_document(session, state, icao)
            config = session.get(Airport, icao)
            if last is None or config is None:
                return flown
            version, doc = last
            todo = [
                e
                for e in doc.get("sequence", [])
                if e.get("_plan_pending") and summaries.get(e["_plan_key"]) is None
            ]
            if not todo:
                return flown
            todo.sort(key=lambda e: str(e["sta_runway"]))
            inputs = PlanningInputs(session, state, AirportIn.model_validate(config.config))
            for e in todo:
                if stopped():
                    return flown
                waited = 0.0
                while writers_busy(state, icao) and waited < MAX_YIELD_S:
                    time.sleep(YIELD_S)
                    waited += YIELD_S
                summaries.put(e["_plan_key"], _fly(inputs, e["_plan_inputs"]))
                flown += 1
                if schedule_store.cached_version(state, icao) not in (None, version):
                    # a newer version: if it left plans pending it asked for them itself
                    # (the flown ones count), once the airport is quiet again
                    return flown
            session.rollback()  # read the version afresh: another process may have stored one


def _fly(inputs: PlanningInputs, replay: dict[str, Any]) -> dict[str, Any]:
    """The entry's plan, or why there is none (its library changed, its forecast is gone)."""
    if inputs.library is None or (replay["library_id"], replay["library_version"]) != (
        inputs.library_id,
        inputs.library_version,
    ):
        return {
            "plan": None,
            "plan_note": f"path library {replay['library_id']} changed since this version; "
            "the next flight update replans",
        }
    try:
        wind = inputs.wind(replay["grib_id"])
    except (AppError, WeatherError) as exc:
        why = getattr(exc, "detail", None) or getattr(exc, "message", str(exc))
        return {"plan": None, "plan_note": f"no plan: forecast {replay['grib_id']}: {why}"}
    return flight_plans.fly(inputs.library, wind, inputs.elevation, replay)
