"""The 4-D plan of each scheduled flight: planned after its entry, flown again on request.

A sequence entry keeps a summary of the plan meeting its STA (``plan``), why there is none
(``plan_note``), its reuse key and the inputs that fly it again (``_plan_inputs``): GET
/v1/flights/{callsign}/plan replays those through planner.plan.plan_flight, not a stored
trajectory, and adds the advisory check (app.services.simulations.advisory). The inputs are
known as soon as the STAs are, so a plan still pending in the version (the live write path
stores the STAs first: app/services/airport_updates.py) can be flown on request at once.
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from typing import Any

from sqlalchemy import select
from sqlalchemy.orm import Session

from app.deps import AppState
from app.errors import Conflict, NotFound
from app.schemas.plans import PlanIn, PlanOut
from app.services import path_library_store, schedule_store, simulations, weather_store
from app.services.encoding import iso, key, utc
from app.services.flight_windows import FlightWindow
from app.services.planning_inputs import PlanningInputs
from app.store.models import Flight, GribFile, PathLibraryRow
from app.store.repo import get_or_404
from planner.errors import PlannerError
from planner.paths import PathLibrary
from planner.performance import performance
from planner.plan import plan_flight
from planner.scheduling.live import plan_to_meet
from planner.units import to_posix
from planner.wind import CALM, WindProvider
from weather.errors import WeatherError

_PLAN_CACHE = "schedule.plans"  # state.caches: the replayed plans (a PlanCache)
_SUMMARIES = "schedule.plan_summaries"  # state.caches: the flown entry plans (PlanSummaries)
# The entry's plan_note while its plan is being flown (clients may test the prefix).
PENDING_NOTE = (
    "pending: the plan meeting this STA follows within moments "
    "(GET /v1/flights/{callsign}/plan flies it now)"
)


def entry_plan(
    inputs: PlanningInputs,
    w: FlightWindow,
    aircraft_type: str,
    sta_gate: float,
    sta_runway: float,
    upstream: float,
    tolerance: float,
    prev: dict[str, Any] | None,
    summaries: PlanSummaries | None = None,
) -> dict[str, Any]:
    """The entry's ``plan``, ``plan_note`` and what GET .../plan needs to fly it again.

    ``sta_gate``/``sta_runway`` are the STAs [POSIX s], ``upstream`` the delay absorbed before
    the path (stretch + holding) [s], ``tolerance`` the |ETA - STA| to reach [s]. Reused from
    the previous version's entry ``prev`` when neither its inputs nor its STAs changed, else
    from ``summaries`` (the plans this process flew); a plan found in neither is flown now
    (:func:`fly`) when ``summaries`` is None, else left pending (``_plan_pending``, the note
    :data:`PENDING_NOTE`) for app/services/pending_plans.py.
    """
    if w.planned is None or inputs.library is None:
        return {
            "plan": None,
            "plan_note": "not on a path of the airport's library",
            "_plan_key": None,
            "_plan_inputs": None,
        }
    plan_key = key(w.key, round(sta_runway, 3), round(sta_gate, 3), round(upstream, 3), tolerance)
    if prev is not None and prev.get("_plan_key") == plan_key and not prev.get("_plan_pending"):
        return {k: prev.get(k) for k in ("plan", "plan_note", "_plan_key", "_plan_inputs")}
    replay = {
        "library_id": inputs.library_id,
        "library_version": inputs.library_version,
        "grib_id": w.grib_id,
        "wind_source": w.public["wind_source"],
        "aircraft_type": aircraft_type,
        "path_id": w.planned.path_id,
        "entry_time": utc(w.planned.eta_feeder + upstream),
        "sta": utc(sta_runway),
        "sta_gate": utc(sta_gate),
        "tolerance_s": tolerance,
    }
    if summaries is None:
        flown = fly(inputs.library, inputs.wind(w.grib_id), inputs.elevation, replay)
    else:
        hit = summaries.get(plan_key)
        if hit is None:
            return {
                "plan": None,
                "plan_note": PENDING_NOTE,
                "_plan_key": plan_key,
                "_plan_inputs": replay,
                "_plan_pending": True,
            }
        flown = hit
    return {
        **flown,
        "_plan_key": plan_key,
        "_plan_inputs": replay if flown["plan"] is not None else None,
    }


def fly(
    library: PathLibrary, wind: WindProvider, elevation: float, replay: dict[str, Any]
) -> dict[str, Any]:
    """``{"plan": summary | None, "plan_note": why none | None}`` of an entry's plan inputs.

    planner.scheduling.live.plan_to_meet from the entry time (the absorbed delay included),
    to the STA at the threshold, from the very instants GET .../plan flies again, so both
    give the same plan.
    """
    entered, sta, sta_gate = (iso(replay[k]) for k in ("entry_time", "sta", "sta_gate"))
    try:
        fp = plan_to_meet(
            library,
            replay["path_id"],
            replay["aircraft_type"],
            entered,
            wind,
            sta_runway=sta,
            tolerance=replay["tolerance_s"],
            elevation=elevation,
        )
    except (PlannerError, WeatherError) as exc:
        return {"plan": None, "plan_note": f"no plan meets the STA: {exc.message}"}
    eta_r, eta_g = to_posix(fp.eta_runway), to_posix(fp.eta_gate)
    plan = {
        "path_id": fp.path_id,
        "sap": fp.sap.sap,
        "iterations": fp.sap.nit,
        "converged": fp.sap.success,
        "entry_time": replay["entry_time"],
        "eta_gate": utc(eta_g),
        "eta_runway": utc(eta_r),
        "time_error_s": eta_r - to_posix(sta),
        "gate_time_error_s": eta_g - to_posix(sta_gate),
        "fuel_kg": fp.fuel,
        "wind_source": replay["wind_source"],
    }
    return {"plan": plan, "plan_note": None}


class PlanSummaries:
    """The entry plans this process flew, by plan key (least recently used evicted)."""

    def __init__(self, size: int = 4096) -> None:
        self.size = size
        self._items: OrderedDict[str, dict[str, Any]] = OrderedDict()
        self._lock = threading.Lock()

    def get(self, plan_key: str) -> dict[str, Any] | None:
        """``{"plan", "plan_note"}`` of ``plan_key``, if flown."""
        with self._lock:
            hit = self._items.get(plan_key)
            if hit is not None:
                self._items.move_to_end(plan_key)
            return hit

    def put(self, plan_key: str, flown: dict[str, Any]) -> None:
        """Remember a flown plan (:func:`fly`'s answer)."""
        with self._lock:
            self._items[plan_key] = flown
            while len(self._items) > self.size:
                self._items.popitem(last=False)


def plan_summaries(state: AppState) -> PlanSummaries:
    """The process's :class:`PlanSummaries`."""
    found = state.caches.get(_SUMMARIES)
    if found is None:
        found = state.caches.setdefault(_SUMMARIES, PlanSummaries())
    assert isinstance(found, PlanSummaries)
    return found


class PlanCache:
    """Serialised plans by plan key, least recently used evicted beyond ``size``."""

    def __init__(self, size: int) -> None:
        self.size = size
        self._items: OrderedDict[str, PlanOut] = OrderedDict()
        self._lock = threading.Lock()  # handlers run in FastAPI's thread pool

    def get(self, key: str) -> PlanOut | None:
        """The plan of ``key``, if cached (it becomes the most recently used)."""
        with self._lock:
            out = self._items.get(key)
            if out is not None:
                self._items.move_to_end(key)
            return out

    def put(self, key: str, out: PlanOut) -> None:
        """Cache ``out``, evicting the least recently used beyond ``size``."""
        with self._lock:
            self._items[key] = out
            while len(self._items) > self.size:
                self._items.popitem(last=False)


def _plan_cache(state: AppState) -> PlanCache:
    cache = state.caches.get(_PLAN_CACHE)
    if cache is None:
        cache = state.caches.setdefault(_PLAN_CACHE, PlanCache(256))
    assert isinstance(cache, PlanCache)
    return cache


def flight_plan(session: Session, state: AppState, callsign: str) -> PlanOut:
    """The plan of the flight's entry in the latest version, flown again from its inputs.

    404 when the flight is unknown, not scheduled yet or has no plan (the entry's
    ``plan_note`` says why); 409 when its library or forecast changed since the version was
    stored, or the plan cannot be flown again.
    """
    version, entry, p = _plan_inputs(session, callsign)
    _check_current(session, p, version)
    cache, cache_key = _plan_cache(state), f"{callsign}:{entry['_plan_key']}"
    out = cache.get(cache_key)  # the plan key covers the library version and the forecasts
    if out is None:
        out = _replay(session, state, callsign, p)
        cache.put(cache_key, out)
    return out


def _plan_inputs(session: Session, callsign: str) -> tuple[int, dict[str, Any], dict[str, Any]]:
    """(version, entry, its ``_plan_inputs``) of the flight in its airport's latest version."""
    row = get_or_404(session, Flight, callsign, what="flight", loc=("path", "callsign"))
    last = schedule_store.last_version(session, row.airport_icao)
    entry = None
    if last is not None:
        entry = next((e for e in last.document["sequence"] if e["callsign"] == callsign), None)
    if last is None or entry is None:
        raise NotFound(f"flight {callsign} is not scheduled yet", loc=("path", "callsign"))
    p = entry.get("_plan_inputs")
    if p is None:
        why = entry.get("plan_note") or "no plan"
        raise NotFound(
            f"flight {callsign} has no plan in schedule version {last.version}: {why}",
            loc=("path", "callsign"),
        )
    return last.version, entry, p


def _check_current(session: Session, p: dict[str, Any], version: int) -> None:
    """409 unless the library version and the forecast of the plan are still stored."""
    updated = session.scalar(
        select(PathLibraryRow.updated_at).where(PathLibraryRow.id == p["library_id"])
    )
    if updated is None or updated.isoformat() != p["library_version"]:
        raise Conflict(
            f"path library {p['library_id']} changed since schedule version {version}; "
            "the next flight update replans"
        )
    if p["grib_id"] is not None and session.get(GribFile, p["grib_id"]) is None:
        raise Conflict(
            f"forecast {p['grib_id']} was deleted since schedule version {version}; "
            "the next flight update replans"
        )


def _replay(session: Session, state: AppState, callsign: str, p: dict[str, Any]) -> PlanOut:
    """``POST /v1/plans`` with the stored inputs: path, delayed entry, STA, forecast."""
    library = path_library_store.load_library(session, state, p["library_id"])
    body = PlanIn.model_construct(
        callsign=callsign,
        aircraft_type=p["aircraft_type"],
        path_library_id=p["library_id"],
        path_id=p["path_id"],
        entry_time=iso(p["entry_time"]),
        sta=iso(p["sta"]),
        sta_gate=None,
        grib_id=p["grib_id"],
        tolerance_s=p["tolerance_s"],
        max_iterations=20,
        mass_kg=None,
        no_go_areas=None,
        fly_around=None,
    )
    field: WindProvider = CALM
    if p["grib_id"] is not None:
        field = weather_store.load_wind(session, state, p["grib_id"])
    try:
        plan = plan_flight(
            library,
            body.aircraft_type,
            body.entry_time,
            field,
            sta=body.sta,
            path_id=body.path_id,
            tolerance=body.tolerance_s,
        )
    except (KeyError, PlannerError) as exc:  # the library changed under the same version
        raise Conflict(f"the stored plan cannot be flown again: {exc}") from exc
    out = PlanOut.from_domain(body, plan, performance(body.aircraft_type), p["wind_source"])
    # advisory check: the flight flying this plan in fast time (issue 14)
    out.advisory = simulations.advisory(plan, body.aircraft_type, field, body.tolerance_s)
    return out
