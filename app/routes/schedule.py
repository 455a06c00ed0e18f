"""Scheduling: stateless solver, airport configuration, flights and the live schedule.

Live schedule (DESIGN §1: path + SAP -> ETA window -> scheduler -> planner again). Every PUT or
DELETE of a flight (and every PUT of its airport) locks the airport's row, reschedules all its
flights and stores version + 1:

1. Path: a flight flies the path of the airport's library it names (``path_id``), else the
   path whose first waypoint lies within 5 NM of its ``position`` or feeder fix
   (planner.scheduling.live.tie_to_path); its ``eta_feeder``/``time`` is the time there.
2. Window: planner.plan.eta_window on that path, in the newest stored forecast covering the
   flight from its entry to its still-air latest landing + 5 min (calm air, ISA, when none
   does - the entry's ``eta_window.wind_source`` says which). A flight on no path, or that
   the planner cannot fly, keeps its record's window, and ``eta_window.note`` says why.
3. Schedule: freeze horizon + time-distance blocking (planner.scheduling.live.reschedule).
4. Plan: planner.scheduling.live.plan_to_meet (entry delayed by the path stretch + holding,
   SAP iteration to the STA at the threshold) for every flight on a path; the entry keeps a
   summary, GET /v1/flights/{callsign}/plan flies it again from the inputs the version keeps.

Windows, plans and whole entries are carried over from the previous version while their
inputs (flight data, library version, the set of stored forecasts, STA) are unchanged, so an
update only flies the flights it moved.
"""

from __future__ import annotations

import hashlib
import json
import threading
import time
from collections import OrderedDict
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any

import numpy as np
from fastapi import APIRouter, Response
from fastapi import Path as PathParam
from pyproj import Geod
from sqlalchemy import func, select, update
from sqlalchemy.orm import Session

from app.auth import AdminDep, PlannerDep, ReaderDep, ViewerDep
from app.deps import AppState, SessionDep, StateDep
from app.errors import Conflict, NotFound, Unprocessable, responses
from app.routes import path_libraries
from app.routes import weather as weather_routes
from app.schemas.plans import PlanIn, PlanOut
from app.schemas.schedule import (
    AirportIn,
    AirportOut,
    FeederFix,
    FlightIn,
    FlightList,
    FlightOut,
    Landing,
    RunwayConfig,
    ScheduleOut,
    SolveIn,
    SolveOut,
)
from app.store.blobs import get_blob
from app.store.models import Airport, Flight, GribFile, PathLibraryRow, ScheduleVersion
from planner.errors import PlannerError, UnknownAircraftError
from planner.paths import ApproachPath, PathLibrary
from planner.performance import performance
from planner.plan import field_elevation, plan_flight
from planner.scheduling.diagram import DiagramFlight, render
from planner.scheduling.live import (
    ENTRY_RADIUS,
    LiveFlight,
    PathTie,
    PlannedWindow,
    default_window,
    plan_to_meet,
    planned_flight,
    planned_window,
    reschedule,
    tie_to_path,
)
from planner.scheduling.problem import make_problem
from planner.scheduling.separation import (
    SeparationRules,
    final_groundspeed,
    runway_separation,
    wake_category,
)
from planner.scheduling.solve import solve
from planner.units import KT, NM, from_posix, to_posix
from planner.wind import CALM, WindProvider
from radar_analysis.library_io import library_from_dict
from weather.errors import WeatherError

router = APIRouter(tags=["scheduling"])

# the store's key lengths (Airport.icao, Flight.callsign): longer ids are a 422, not a 500
IcaoPath = Annotated[str, PathParam(min_length=4, max_length=4, description="ICAO code")]
CallsignPath = Annotated[str, PathParam(min_length=1, max_length=16)]

_UPSTREAM_GS = 250.0 * KT  # default ground speed feeder -> gate without a plan [m/s]
_GATE_GS = 180.0 * KT  # default ground speed at the gate [m/s]
_FINAL_GS = 150.0 * KT  # default mean ground speed gate -> threshold [m/s]
_DEFAULT_FEEDER_NM = 40.0
_GEOD = Geod(ellps="WGS84")


@router.post(
    "/v1/schedule/solve",
    summary="Solve a static landing problem (what-if, benchmarks)",
    responses=responses(401, 403, 422),
)
def solve_schedule(body: SolveIn, _: ViewerDep) -> SolveOut:
    """FCFS, CPS or the exact MILP (Beasley et al. 2000) for the given aircraft."""
    n = len(body.aircraft)
    if body.separation_s is not None:
        if len(body.separation_s) != n or any(len(row) != n for row in body.separation_s):
            raise Unprocessable(f"separation_s must be {n}x{n}", loc=("body", "separation_s"))
        s = np.asarray(body.separation_s, dtype=np.float64)
    else:
        rules = SeparationRules(scheme=body.separation or "icao")
        cats = []
        for i, a in enumerate(body.aircraft):
            if a.wake_category not in rules.categories:
                raise Unprocessable(
                    f"wake_category must be one of {rules.categories} without separation_s",
                    loc=("body", "aircraft", i, "wake_category"),
                )
            cats.append(a.wake_category)
        gs = final_groundspeed(cats, rules)
        given = [a.groundspeed_kt for a in body.aircraft]
        gs = np.array([g * KT if g is not None else d for g, d in zip(given, gs, strict=True)])
        s = runway_separation(cats, rules, gs)
    problem = make_problem(
        [a.earliest_s for a in body.aircraft],
        [a.target_s for a in body.aircraft],
        [a.latest_s for a in body.aircraft],
        s,
        cost_early=[a.cost_early_per_s for a in body.aircraft],
        cost_late=[a.cost_late_per_s for a in body.aircraft],
        n_runways=body.runways,
        ids=[a.id for a in body.aircraft],
    )
    t0 = time.perf_counter()
    res = solve(problem, body.method, time_limit=body.time_limit_s, k=body.max_shift)
    elapsed = time.perf_counter() - t0
    return SolveOut(
        landings=[
            Landing(id=problem.ids[i], runway=int(res.runway[i]) + 1, time_s=float(res.times[i]))
            for i in res.order()
        ],
        cost=res.cost,
        method=res.method,
        optimal=res.optimal,
        gap=res.gap,
        feasible=res.feasible,
        message=res.message,
        elapsed_s=elapsed,
    )


# ---------------------------------------------------------------- locking


def _lock_airports(session: Session, codes: Iterable[str]) -> set[str]:
    """Lock the rows of these airports until the transaction ends; the codes that exist.

    Every operation that stores a schedule version takes this lock before it reads anything,
    so that "read the latest version, store version + 1" is serialised per airport and two
    concurrent writers never race for ``uq_schedule_version``. Codes are locked in sorted
    order, so two operations on the same pair of airports cannot deadlock.
    """
    found = set()
    sqlite = session.get_bind().dialect.name == "sqlite"
    for code in sorted(set(codes)):
        if sqlite:
            # SQLite has no row locks (FOR UPDATE is dropped) and pysqlite opens its
            # transaction at the first write, not at a SELECT: a no-op write takes the
            # database's write lock now (waiting busy_timeout), before the reads below.
            session.execute(
                update(Airport)
                .where(Airport.icao == code)
                .values(updated_at=Airport.updated_at)
                .execution_options(synchronize_session=False)
            )
        row = session.scalars(
            select(Airport)
            .where(Airport.icao == code)
            .with_for_update()
            .execution_options(populate_existing=True)
        ).first()
        if row is not None:
            found.add(code)
    return found


# ---------------------------------------------------------------- airports


def _airport(session: Session, icao: str) -> AirportIn:
    row = session.get(Airport, icao.upper())
    if row is None:
        raise NotFound(f"no airport {icao.upper()}", loc=("path", "icao"))
    return AirportIn.model_validate(row.config)


@router.put(
    "/v1/airports/{icao}",
    summary="Configure an airport (runways, feeder fixes, separation)",
    responses=responses(401, 403, 409, 422),
)
def put_airport(
    icao: IcaoPath, body: AirportIn, session: SessionDep, state: StateDep, _: AdminDep
) -> AirportOut:
    """Create or replace the configuration; the live schedule is recomputed."""
    code = icao.upper()
    _lock_airports(session, [code])
    row = session.get(Airport, code)
    if row is None:
        session.add(Airport(icao=code, config=body.model_dump(mode="json")))
    else:
        row.config = body.model_dump(mode="json")
    session.flush()
    stored = [store_schedule(session, code, state)]
    session.commit()
    remember_committed(state, stored)
    return AirportOut(icao=code, **body.model_dump())


@router.get("/v1/airports/{icao}", summary="An airport's configuration", responses=responses(404))
def get_airport(icao: IcaoPath, session: SessionDep, _: ReaderDep) -> AirportOut:
    """The stored configuration."""
    return AirportOut(icao=icao.upper(), **_airport(session, icao).model_dump())


# ---------------------------------------------------------------- flights


def _flight_out(row: Flight) -> FlightOut:
    return FlightOut(callsign=row.callsign, **row.data)


def _locked_flight(session: Session, callsign: str, also: str | None = None) -> Flight | None:
    """The flight's row, read after locking its airport (and ``also``) (see _lock_airports)."""
    for _ in range(3):
        current = session.scalar(select(Flight.airport_icao).where(Flight.callsign == callsign))
        wanted = {c for c in (current, also) if c is not None}
        _lock_airports(session, wanted)
        row = session.get(Flight, callsign, populate_existing=True)
        if row is None or row.airport_icao in wanted:
            return row
        # moved to another airport between the read and the lock: lock that one too
    raise Conflict("the flight is being moved between airports concurrently; retry")


def _check_path(session: Session, state: AppState, airport: AirportIn, path_id: str) -> None:
    if airport.path_library_id is None:
        raise Unprocessable(
            "path_id needs an airport with a path_library_id", loc=("body", "path_id")
        )
    try:
        library = path_libraries.load_library(session, state, airport.path_library_id)
    except NotFound:
        return  # the library is gone: the schedule falls back to the record and says so
    if path_id not in {p.id for p in library.paths}:
        raise Unprocessable(
            f"no path {path_id} in library {airport.path_library_id}", loc=("body", "path_id")
        )


@router.put(
    "/v1/flights/{callsign}",
    summary="Register or update a flight (reschedules its airport)",
    responses=responses(401, 403, 404, 409, 422),
)
def put_flight(
    callsign: CallsignPath, body: FlightIn, session: SessionDep, state: StateDep, _: PlannerDep
) -> FlightOut:
    """Store the flight and store a new schedule version of its airport."""
    code = body.airport_icao.upper()
    row = _locked_flight(session, callsign, also=code)
    airport = _airport(session, code)
    data = body.model_dump(mode="json")
    data["airport_icao"] = code
    if body.wake_category is None:
        try:
            data["wake_category"] = wake_category(body.aircraft_type, airport.separation)
        except UnknownAircraftError as exc:
            raise Unprocessable(
                f"{exc.message}; give wake_category", loc=("body", "aircraft_type")
            ) from exc
    elif body.wake_category not in SeparationRules(airport.separation).categories:
        raise Unprocessable(
            f"wake_category must be one of {SeparationRules(airport.separation).categories}",
            loc=("body", "wake_category"),
        )
    if body.path_id is not None:
        _check_path(session, state, airport, body.path_id)
    old_airport = None
    if row is None:
        session.add(Flight(callsign=callsign, airport_icao=code, data=data))
    else:
        old_airport = row.airport_icao if row.airport_icao != code else None
        row.airport_icao, row.data = code, data
    session.flush()
    stored = [store_schedule(session, code, state)]
    if old_airport is not None and session.get(Airport, old_airport) is not None:
        stored.append(store_schedule(session, old_airport, state))
    session.commit()
    remember_committed(state, stored)
    return FlightOut(callsign=callsign, **{**data, "airport_icao": code})


@router.get("/v1/flights", summary="All registered flights")
def list_flights(session: SessionDep, _: ReaderDep, airport_icao: str | None = None) -> FlightList:
    """Every flight (optionally of one airport)."""
    q = select(Flight).order_by(Flight.callsign)
    if airport_icao:
        q = q.where(Flight.airport_icao == airport_icao.upper())
    return FlightList(items=[_flight_out(r) for r in session.scalars(q)])


@router.get("/v1/flights/{callsign}", summary="One flight", responses=responses(404))
def get_flight(callsign: CallsignPath, session: SessionDep, _: ReaderDep) -> FlightOut:
    """The stored flight."""
    row = session.get(Flight, callsign)
    if row is None:
        raise NotFound(f"no flight {callsign}", loc=("path", "callsign"))
    return _flight_out(row)


@router.delete(
    "/v1/flights/{callsign}",
    status_code=204,
    summary="Remove a flight (reschedules its airport)",
    responses=responses(401, 403, 404, 409),
)
def delete_flight(
    callsign: CallsignPath, session: SessionDep, state: StateDep, _: PlannerDep
) -> Response:
    """Delete the flight and store a new schedule version."""
    row = _locked_flight(session, callsign)
    if row is None:
        raise NotFound(f"no flight {callsign}", loc=("path", "callsign"))
    code = row.airport_icao
    session.delete(row)
    session.flush()
    stored = []
    if session.get(Airport, code) is not None:
        stored.append(store_schedule(session, code, state))
    session.commit()
    remember_committed(state, stored)
    return Response(status_code=204)


# ---------------------------------------------------------------- live schedule: inputs

_WINDOW_MODEL = "planner-window-1"  # part of every cache key: bump when the model changes
_FORECAST_MARGIN_S = 300.0  # beyond the still-air latest landing, for the wind's effect [s]


def _now() -> float:
    """The current time [POSIX s] (tests and benchmarks replace it to replay a day)."""
    return time.time()


def _key(*parts: object) -> str:
    return hashlib.sha1(repr(parts).encode(), usedforsecurity=False).hexdigest()


def _utc(t: float) -> str:
    return from_posix(t).isoformat()


class _Inputs:
    """What planning an airport's flights needs, read once per reschedule.

    The library comes from the radar-analysis routes' store and parse cache, forecasts and
    decoded fields from the weather routes' (``state`` None: the demo loader, parsed directly).
    """

    def __init__(self, session: Session, state: AppState | None, airport: AirportIn) -> None:
        self.session, self.state = session, state
        self.library: PathLibrary | None = None
        self.library_id = airport.path_library_id
        self.library_version = ""
        self.note: str | None = None
        self.elevation = 0.0
        self._fingerprint: str | None = None
        self._fields: dict[str, WindProvider] = {}
        self._ties: dict[tuple[str | None, tuple[float, float] | None], PathTie | None] = {}
        if self.library_id is None:
            self.note = "the airport has no path_library_id"
            return
        updated = session.scalar(
            select(PathLibraryRow.updated_at).where(PathLibraryRow.id == self.library_id)
        )
        if updated is None:
            self.note = f"path library {self.library_id} not found"
            return
        self.library_version = updated.isoformat()
        if state is not None:
            self.library = path_libraries.load_library(session, state, self.library_id)
        else:
            row = session.get(PathLibraryRow, self.library_id)
            assert row is not None
            self.library = library_from_dict(row.document)
        self.elevation = field_elevation(self.library.airport_icao)

    def tie(self, path_id: str | None, point: tuple[float, float] | None) -> PathTie | None:
        """live.tie_to_path, once per (path_id, point): flights share a few feeder fixes."""
        assert self.library is not None
        k = (path_id, point)
        if k not in self._ties:
            self._ties[k] = tie_to_path(self.library, path_id=path_id, point=point)
        return self._ties[k]

    @property
    def forecasts(self) -> str:
        """Fingerprint of the stored forecasts (any upload or delete changes it)."""
        if self._fingerprint is None:
            ids = self.session.scalars(select(GribFile.id).order_by(GribFile.id)).all()
            self._fingerprint = _key(*ids)
        return self._fingerprint

    def covering(self, path: ApproachPath, t0: float, t1: float) -> GribFile | None:
        """The newest stored forecast covering the path from ``t0`` to ``t1`` [POSIX s]."""
        lat = np.array([w.lat for w in path.waypoints])
        lon = np.array([w.lon for w in path.waypoints])
        try:
            return weather_routes.latest_covering(self.session, lat, lon, np.array([t0, t1]))
        except Unprocessable:
            return None

    def wind(self, grib_id: str | None) -> WindProvider:
        """The decoded field of ``grib_id`` (calm air for None)."""
        if grib_id is None:
            return CALM
        field = self._fields.get(grib_id)
        if field is None:
            row = self.session.get(GribFile, grib_id)
            if row is None:
                raise NotFound(f"no GRIB file {grib_id}")
            if self.state is not None:
                field = weather_routes.wind_field(self.session, self.state, row)
            else:
                data = get_blob(self.session, row.sha256)
                if data is None:
                    raise NotFound(f"the content of GRIB file {grib_id} is missing")
                field = weather_routes.decode(data)
            self._fields[grib_id] = field
        return field


@dataclass
class _Window:
    """A flight's window for the scheduler, its description and its cache key."""

    flight: LiveFlight
    runway_id: str
    public: dict[str, Any]  # the entry's ``eta_window``
    planned: PlannedWindow | None = None
    key: str | None = None
    grib_id: str | None = None
    path_id: str | None = None


def _runway(airport: AirportIn, d: FlightIn) -> tuple[int, RunwayConfig, FeederFix | None]:
    """(runway index, runway, feeder fix): the flight's, else its fix's, else the first."""
    rw_ids = [r.id for r in airport.runways]
    fix = next((f for f in airport.feeder_fixes if f.name == d.feeder_fix), None)
    rw_id = d.runway or (fix.runway if fix and fix.runway else None) or rw_ids[0]
    k = rw_ids.index(rw_id) if rw_id in rw_ids else 0
    return k, airport.runways[k], fix


def _final_groundspeed(airport: AirportIn, d: FlightIn, category: str) -> float:
    if d.final_groundspeed_kt:
        return d.final_groundspeed_kt * KT
    return SeparationRules(airport.separation).approach_speed(category)


def _record_window(
    airport: AirportIn, callsign: str, category: str, d: FlightIn, note: str | None
) -> tuple[LiveFlight, str, dict[str, Any]]:
    """The window from the flight record (explicit or default margins): the fallback."""
    k, runway, fix = _runway(airport, d)
    if d.position is not None:
        _, _, dist = _GEOD.inv(
            d.position.lon_deg,
            d.position.lat_deg,
            runway.threshold_lon_deg,
            runway.threshold_lat_deg,
        )
        feeder = max(float(dist), 1.0)
    else:
        feeder = (fix.distance_to_threshold_nm if fix else _DEFAULT_FEEDER_NM) * NM
    gate = min(runway.gate_distance_nm * NM, feeder)
    t_feeder = to_posix(d.entry_time)
    if d.eta_runway is not None:
        t_runway = to_posix(d.eta_runway)
    else:
        t_runway = t_feeder + (feeder - gate) / _UPSTREAM_GS + gate / _FINAL_GS
    t_gate = to_posix(d.eta_gate) if d.eta_gate is not None else t_runway - gate / _FINAL_GS
    g_lo, g_hi, f_lo, f_hi = default_window(t_feeder, t_gate, t_runway)
    if d.gate_earliest is not None:
        g_lo = min(to_posix(d.gate_earliest), t_gate)
    if d.gate_latest is not None:
        g_hi = max(to_posix(d.gate_latest), t_gate)
    flight = LiveFlight(
        callsign=callsign,
        runway=k,
        wake_category=category,
        eta_feeder=t_feeder,
        eta_gate=t_gate,
        eta_runway=t_runway,
        gate_earliest=g_lo,
        gate_latest=g_hi,
        final_min=f_lo,
        final_max=f_hi,
        final_groundspeed=_final_groundspeed(airport, d, category),
        gate_groundspeed=_GATE_GS,
        feeder_distance=feeder,
        gate_distance=gate,
    )
    public = {
        "source": "flight_record",
        "gate_earliest": _utc(g_lo),
        "gate_nominal": _utc(t_gate),
        "gate_latest": _utc(g_hi),
        "runway_earliest": _utc(g_lo + f_lo),
        "runway_nominal": _utc(t_runway),
        "runway_latest": _utc(g_hi + f_hi),
        "note": note,
    }
    return flight, runway.id, public


def _tie(inputs: _Inputs, airport: AirportIn, d: FlightIn) -> tuple[PathTie | None, str | None]:
    """The flight's path in the airport's library (live.tie_to_path), or why there is none."""
    if inputs.library is None:
        return None, inputs.note
    fix = next((f for f in airport.feeder_fixes if f.name == d.feeder_fix), None)
    point = None
    if d.position is not None:
        point = (d.position.lat_deg, d.position.lon_deg)
    elif fix is not None:
        point = (fix.lat_deg, fix.lon_deg)
    tie = inputs.tie(d.path_id, point)
    if tie is not None:
        return tie, None
    if d.path_id is not None:
        return None, f"no path {d.path_id} in library {inputs.library_id}"
    if point is None:
        return None, "neither a position nor a known feeder fix to match a path with"
    radius = ENTRY_RADIUS / NM
    where = "position" if d.position is not None else "feeder fix"
    return (
        None,
        f"no path of library {inputs.library_id} starts within {radius:g} NM of its {where}",
    )


def _planned(
    inputs: _Inputs, tie: PathTie, d: FlightIn, prev: dict[str, Any] | None
) -> tuple[PlannedWindow, str, str | None, str, bool]:
    """(window, key, grib id, wind source, reused) - the previous version's if its key matches.

    Else planner.plan.eta_window on the path in the newest stored forecast that covers the
    flight from its entry to its still-air latest landing (+ a margin for the wind), or in calm
    air when none does. Raises PlannerError (e.g. an aircraft type openap does not know).
    """
    assert inputs.library is not None
    entry = d.entry_time
    key = _key(
        _WINDOW_MODEL,
        inputs.library_id,
        inputs.library_version,
        tie.path.id,
        d.aircraft_type.upper(),
        to_posix(entry),
        inputs.forecasts,
    )
    if prev is not None and prev.get("_window_key") == key:
        w = prev["_window"]
        return PlannedWindow.from_json(w), key, w.get("grib_id"), str(w["wind_source"]), True
    still = planned_window(tie.path, d.aircraft_type, entry, CALM, elevation=inputs.elevation)
    t1 = still.runway_latest + _FORECAST_MARGIN_S
    row = inputs.covering(tie.path, to_posix(entry), t1)
    if row is None:
        source = f"calm air, ISA: no stored forecast covers {entry.isoformat()} .. {_utc(t1)}"
        return still, key, None, source, False
    try:
        wind = inputs.wind(row.id)
        pw = planned_window(tie.path, d.aircraft_type, entry, wind, elevation=inputs.elevation)
    except (WeatherError, NotFound) as exc:
        reason = getattr(exc, "message", None) or getattr(exc, "detail", str(exc))
        return still, key, None, f"calm air, ISA: forecast {row.id} unusable ({reason})", False
    return pw, key, row.id, f"grib:{row.id}", False


def _window(
    inputs: _Inputs,
    airport: AirportIn,
    callsign: str,
    data: dict[str, Any],
    prev: dict[str, Any] | None,
) -> _Window:
    """The flight's window: the planner's on its path, else the record's (with the reason)."""
    d = FlightIn.model_validate(data)
    category = str(data["wake_category"])
    tie, note = _tie(inputs, airport, d)
    if tie is not None:
        try:
            pw, key, grib_id, source, reused = _planned(inputs, tie, d, prev)
        except PlannerError as exc:
            note = f"the planner cannot fly it: {exc.message}"
        else:
            k, runway, _ = _runway(airport, d)
            live = planned_flight(
                callsign,
                pw,
                runway=k,
                wake_category=category,
                final_groundspeed=_final_groundspeed(airport, d, category),
            )
            offset = None if np.isnan(tie.entry_offset) else round(tie.entry_offset / NM, 3)
            public = prev.get("eta_window") if reused and prev is not None else None
            if (
                public is None
                or public.get("path_match") != tie.method
                or public.get("entry_offset_nm") != offset
            ):
                public = {
                    "source": "planner",
                    "path_id": pw.path_id,
                    "path_match": tie.method,
                    "entry_offset_nm": offset,
                    "wind_source": source,
                    "gate_earliest": _utc(pw.gate_earliest),
                    "gate_nominal": _utc(pw.eta_gate),
                    "gate_latest": _utc(pw.gate_latest),
                    "runway_earliest": _utc(pw.runway_earliest),
                    "runway_nominal": _utc(pw.eta_runway),
                    "runway_latest": _utc(pw.runway_latest),
                    "note": None,
                }
            return _Window(live, runway.id, public, pw, key, grib_id, pw.path_id)
    flight, runway_id, public = _record_window(airport, callsign, category, d, note)
    return _Window(flight, runway_id, public)


# ---------------------------------------------------------------- live schedule: plans


def _plan(
    inputs: _Inputs,
    w: _Window,
    aircraft_type: str,
    sta_gate: float,
    sta_runway: float,
    upstream: float,
    tolerance: float,
    prev: dict[str, Any] | None,
) -> dict[str, Any]:
    """The entry's ``plan``, ``plan_note`` and what GET .../plan needs to fly it again.

    Reused from the previous version when neither its inputs nor its STA changed; else
    planner.scheduling.live.plan_to_meet (path + SAP meeting the STA at the threshold).
    """
    if w.planned is None or inputs.library is None:
        return {"plan": None, "plan_note": "not on a path of the airport's library", **_NO_PLAN}
    key = _key(w.key, round(sta_runway, 3), round(upstream, 3), tolerance)
    if prev is not None and prev.get("_plan_key") == key:
        return {k: prev.get(k) for k in ("plan", "plan_note", "_plan_key", "_plan_inputs")}
    source = w.public["wind_source"]
    entry = from_posix(w.planned.eta_feeder)
    try:
        fp = plan_to_meet(
            inputs.library,
            w.planned.path_id,
            aircraft_type,
            entry,
            inputs.wind(w.grib_id),
            sta_runway=from_posix(sta_runway),
            upstream_delay=upstream,
            tolerance=tolerance,
            elevation=inputs.elevation,
        )
    except (PlannerError, WeatherError) as exc:
        return {"plan": None, "plan_note": f"no plan meets the STA: {exc.message}", **_NO_PLAN}
    eta_r, eta_g = to_posix(fp.eta_runway), to_posix(fp.eta_gate)
    plan = {
        "path_id": fp.path_id,
        "sap": fp.sap.sap,
        "iterations": fp.sap.nit,
        "converged": fp.sap.success,
        "entry_time": _utc(to_posix(entry) + upstream),
        "eta_gate": _utc(eta_g),
        "eta_runway": _utc(eta_r),
        "time_error_s": eta_r - sta_runway,
        "gate_time_error_s": eta_g - sta_gate,
        "fuel_kg": fp.fuel,
        "wind_source": source,
    }
    replay = {
        "library_id": inputs.library_id,
        "library_version": inputs.library_version,
        "grib_id": w.grib_id,
        "wind_source": source,
        "aircraft_type": aircraft_type,
        "path_id": fp.path_id,
        "entry_time": _utc(to_posix(entry) + upstream),
        "sta": _utc(sta_runway),
        "tolerance_s": tolerance,
    }
    return {"plan": plan, "plan_note": None, "_plan_key": key, "_plan_inputs": replay}


_NO_PLAN = {"_plan_key": None, "_plan_inputs": None}


# ---------------------------------------------------------------- live schedule: versions


def _last_version(session: Session, icao: str) -> ScheduleVersion | None:
    return session.scalars(
        select(ScheduleVersion)
        .where(ScheduleVersion.airport_icao == icao)
        .order_by(ScheduleVersion.version.desc())
        .limit(1)
    ).first()


_LATEST = "schedule.latest"  # state.caches: {icao: (version, document)} of committed versions


def _last_document(
    session: Session, state: AppState | None, icao: str
) -> tuple[int, dict[str, Any]] | None:
    """(version, document) of the latest stored version, from the cache when it is current.

    A committed version is never changed and ``(airport, version)`` is unique, so a cached
    document is valid as long as it is still the latest: only the number is read then.
    """
    head = session.scalar(
        select(func.max(ScheduleVersion.version)).where(ScheduleVersion.airport_icao == icao)
    )
    if head is None:
        return None
    cached = state.caches.get(_LATEST, {}).get(icao) if state is not None else None
    if cached is not None and cached[0] == head:
        return int(cached[0]), dict(cached[1])
    doc: dict[str, Any] | None = session.scalar(
        select(ScheduleVersion.document).where(
            ScheduleVersion.airport_icao == icao, ScheduleVersion.version == head
        )
    )
    return (int(head), doc) if doc is not None else None


def remember_committed(state: AppState, stored: list[tuple[str, int, dict[str, Any]]]) -> None:
    """Cache versions the caller has just committed (see :func:`_last_document`)."""
    latest = state.caches.setdefault(_LATEST, {})
    for icao, version, doc in stored:
        latest[icao] = (version, doc)


def store_schedule(
    session: Session, icao: str, state: AppState | None = None
) -> tuple[str, int, dict[str, Any]]:
    """Reschedule every flight of ``icao`` and store the result as a new version.

    The caller holds the airport's lock (:func:`_lock_airports`) or is the demo loader. Each
    flight's window and plan are carried over from the previous version when their inputs
    (flight data, library version, stored forecasts, STA) are unchanged, so an update only
    flies the flights it touched. Returns (icao, version, document) for
    :func:`remember_committed` once the caller has committed.
    """
    airport = _airport(session, icao)
    rows = session.execute(
        select(Flight.callsign, Flight.data)
        .where(Flight.airport_icao == icao)
        .order_by(Flight.callsign)
    ).all()
    last = _last_document(session, state, icao)
    before: dict[str, dict[str, Any]] = {}
    prev: dict[str, tuple[float, float, bool]] = {}
    if last is not None:
        for e in last[1].get("sequence", []):
            before[e["callsign"]] = e
            prev[e["callsign"]] = (
                to_posix(_iso(e["sta_gate"])),
                to_posix(_iso(e["sta_runway"])),
                bool(e["frozen"]),
            )
    inputs = _Inputs(session, state, airport)
    rules = SeparationRules(airport.separation, gate_spacing=airport.gate_spacing_nm * NM)
    windows = [_window(inputs, airport, cs, data, before.get(cs)) for cs, data in rows]
    flights = [w.flight for w in windows]
    now = _now()
    live = reschedule(
        flights,
        rules,
        now=now,
        freeze_horizon=airport.freeze_horizon_s,
        previous=prev,
        max_path_stretch=airport.max_path_stretch_s,
    )
    r = live.result
    blocks: dict[tuple[str, float], float] = {}  # same-category runway block per (cat, gs)
    sequence = []
    order = np.lexsort((r.position, r.sta_runway)).tolist() if flights else []
    for i in order:
        f, w = flights[i], windows[i]
        old = before.get(f.callsign)
        upstream = float(r.path_stretch[i] + r.holding[i])
        times = (r.sta_gate[i], r.sta_runway[i], r.delay[i], r.speed[i], r.path_stretch[i])
        planned = _plan(
            inputs,
            w,
            str(rows[i][1]["aircraft_type"]),
            float(r.sta_gate[i]),
            float(r.sta_runway[i]),
            upstream,
            airport.plan_tolerance_s,
            old,
        )
        # an entry whose every input and result is unchanged is the previous one, as is
        sig = _key(
            w.key or sorted(w.public.items()),
            w.runway_id,
            int(r.position[i]),
            *(float(x) for x in times),
            float(r.holding[i]),
            bool(r.frozen[i]),
            planned["_plan_key"],
            f.gate_groundspeed,
            f.final_groundspeed,
            f.wake_category,
        )
        if old is not None and old.get("_sig") == sig:
            sequence.append(old)
            continue
        bk = (f.wake_category, f.final_groundspeed)
        if bk not in blocks:
            blocks[bk] = float(runway_separation([bk[0]] * 2, rules, [bk[1]] * 2)[0, 1])
        sequence.append(
            {
                "callsign": f.callsign,
                "runway": w.runway_id,
                "position": int(r.position[i]),
                "eta_gate": _utc(f.eta_gate),
                "sta_gate": _utc(r.sta_gate[i]),
                "eta_runway": _utc(f.eta_runway),
                "sta_runway": _utc(r.sta_runway[i]),
                "delay_s": float(r.delay[i]),
                "absorption": {
                    "speed_s": float(r.speed[i]),
                    "path_stretch_s": float(r.path_stretch[i]),
                    "holding_s": float(r.holding[i]),
                },
                "frozen": bool(r.frozen[i]),
                "eta_window": w.public,
                **planned,
                # for reuse by the next version
                "_sig": sig,
                "_window_key": w.key,
                "_window": (
                    None
                    if w.planned is None
                    else {
                        **w.planned.to_json(),
                        "grib_id": w.grib_id,
                        "wind_source": w.public["wind_source"],
                    }
                ),
                # for the time-distance diagram
                "_eta_feeder_s": f.eta_feeder,
                "_feeder_distance_m": f.feeder_distance,
                "_gate_distance_m": f.gate_distance,
                "_block_gate_s": rules.gate_spacing / f.gate_groundspeed,
                "_block_runway_s": blocks[bk],
            }
        )
    version = (last[0] + 1) if last is not None else 1
    doc = {
        "generated_at": _utc(now),
        "freeze_horizon_s": airport.freeze_horizon_s,
        "sequence": sequence,
    }
    session.add(ScheduleVersion(airport_icao=icao, version=version, document=doc))
    session.flush()
    return icao, version, doc


def _iso(s: str) -> Any:
    from datetime import datetime

    return datetime.fromisoformat(s)


def _latest(session: Session, icao: str) -> ScheduleVersion:
    code = icao.upper()
    _airport(session, code)
    last = _last_version(session, code)
    if last is None:
        raise NotFound(f"no schedule for {code} yet", loc=("path", "icao"))
    return last


@router.get(
    "/v1/airports/{icao}/schedule",
    summary="The latest schedule version of an airport",
    responses=responses(404),
)
def get_schedule(icao: IcaoPath, session: SessionDep, _: ReaderDep) -> ScheduleOut:
    """Sequence with gate/runway STAs, delay and its absorption, and the frozen flag."""
    last = _latest(session, icao)
    doc = last.document
    return ScheduleOut(
        airport_icao=last.airport_icao,
        version=last.version,
        generated_at=doc["generated_at"],
        freeze_horizon_s=doc["freeze_horizon_s"],
        sequence=[{k: v for k, v in e.items() if not k.startswith("_")} for e in doc["sequence"]],
    )


class _PlanCache:
    """Serialised plans by plan key, least recently used evicted beyond ``size``."""

    def __init__(self, size: int) -> None:
        self.size = size
        self._items: OrderedDict[str, PlanOut] = OrderedDict()
        self._lock = threading.Lock()  # handlers run in FastAPI's thread pool

    def get(self, key: str) -> PlanOut | None:
        with self._lock:
            out = self._items.get(key)
            if out is not None:
                self._items.move_to_end(key)
            return out

    def put(self, key: str, out: PlanOut) -> None:
        with self._lock:
            self._items[key] = out
            while len(self._items) > self.size:
                self._items.popitem(last=False)


def _plan_cache(state: AppState) -> _PlanCache:
    cache = state.caches.get(_PLAN_CACHE)
    if cache is None:
        cache = state.caches.setdefault(_PLAN_CACHE, _PlanCache(256))
    assert isinstance(cache, _PlanCache)
    return cache


_PLAN_CACHE = "schedule.plans"


@router.get(
    "/v1/flights/{callsign}/plan",
    summary="The 4-D plan that meets the flight's scheduled times",
    responses=responses(404, 409),
)
def get_flight_plan(
    callsign: CallsignPath, session: SessionDep, state: StateDep, _: ReaderDep
) -> PlanOut:
    """The plan of the latest schedule version, in the shape of ``POST /v1/plans``.

    It is that of ``POST /v1/plans`` with the flight's path (``path_id``), its entry time plus
    the delay absorbed upstream (path stretch + holding), ``sta`` = its STA at the threshold and
    the forecast its window was computed in: flown again from these inputs, which the schedule
    version keeps (not the trajectory). 404 when the flight has no plan (not on a library path,
    or no plan meets its STA: the schedule entry's ``plan_note`` says why); 409 when the library
    or the forecast changed since the version was stored (the next update replans).
    """
    row = session.get(Flight, callsign)
    if row is None:
        raise NotFound(f"no flight {callsign}", loc=("path", "callsign"))
    last = _last_version(session, row.airport_icao)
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
    updated = session.scalar(
        select(PathLibraryRow.updated_at).where(PathLibraryRow.id == p["library_id"])
    )
    if updated is None or updated.isoformat() != p["library_version"]:
        raise Conflict(
            f"path library {p['library_id']} changed since schedule version {last.version}; "
            "the next flight update replans"
        )
    if p["grib_id"] is not None and session.get(GribFile, p["grib_id"]) is None:
        raise Conflict(
            f"forecast {p['grib_id']} was deleted since schedule version {last.version}; "
            "the next flight update replans"
        )
    cache, key = _plan_cache(state), f"{callsign}:{entry['_plan_key']}"
    out = cache.get(key)  # the plan key covers the library version and the forecasts
    if out is not None:
        return out
    library = path_libraries.load_library(session, state, p["library_id"])
    body = PlanIn.model_construct(
        callsign=callsign,
        aircraft_type=p["aircraft_type"],
        path_library_id=p["library_id"],
        path_id=p["path_id"],
        entry_time=_iso(p["entry_time"]),
        sta=_iso(p["sta"]),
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
        field = weather_routes.load_wind(session, state, p["grib_id"])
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
    cache.put(key, out)
    return out


def _diagram(session: Session, icao: str, fmt: str) -> bytes:
    last = _latest(session, icao)
    entries = []
    for e in last.document["sequence"]:
        absorbed = e["absorption"]["path_stretch_s"] + e["absorption"]["holding_s"]
        entries.append(
            DiagramFlight(
                callsign=e["callsign"],
                t_feeder=e["_eta_feeder_s"] + absorbed,
                absorbed=absorbed,
                t_gate=to_posix(_iso(e["sta_gate"])),
                t_runway=to_posix(_iso(e["sta_runway"])),
                feeder_distance=e["_feeder_distance_m"],
                gate_distance=e["_gate_distance_m"],
                block_gate=e["_block_gate_s"],
                block_runway=e["_block_runway_s"],
                frozen=e["frozen"],
            )
        )
    t0 = min((f.t_feeder - f.absorbed for f in entries), default=0.0)
    title = f"{last.airport_icao} schedule v{last.version}"
    if entries:
        title += f", t0 = {from_posix(t0).strftime('%Y-%m-%d %H:%M:%SZ')}"
    return render(entries, fmt=fmt, title=title, t0=t0)


@router.get(
    "/v1/airports/{icao}/time-distance.svg",
    summary="Time-distance diagram of the latest schedule (SVG)",
    response_class=Response,
    responses={200: {"content": {"image/svg+xml": {}}}, **responses(404)},
)
def get_time_distance_svg(icao: IcaoPath, session: SessionDep, _: ReaderDep) -> Response:
    """One line per flight, blocked intervals shaded."""
    return Response(_diagram(session, icao, "svg"), media_type="image/svg+xml")


@router.get(
    "/v1/airports/{icao}/time-distance.png",
    summary="Time-distance diagram of the latest schedule (PNG)",
    response_class=Response,
    responses={200: {"content": {"image/png": {}}}, **responses(404)},
)
def get_time_distance_png(icao: IcaoPath, session: SessionDep, _: ReaderDep) -> Response:
    """One line per flight, blocked intervals shaded."""
    return Response(_diagram(session, icao, "png"), media_type="image/png")


# ---------------------------------------------------------------- demo


def load_demo(session: Session, demo_dir: Path) -> None:
    """ESGG runway 03 on the demo path library (``demo-esgg``) and the demo forecast's day.

    Eight flights of 2019-04-10 around 08:00Z: seven on the library's paths (tied by feeder
    fix, by ``path_id`` or by position), whose windows and plans come from the planner in the
    ERA5 winds, and one off every path (DEMO08), scheduled on its record's default window.
    """
    path = demo_dir / "schedule" / "esgg.json"
    if not path.exists():
        return
    demo = json.loads(path.read_text(encoding="utf-8"))
    airport = AirportIn.model_validate(demo["airport"])
    if session.get(PathLibraryRow, airport.path_library_id or "") is None:
        airport.path_library_id = None  # the library's demo was not loaded
    session.add(Airport(icao=demo["icao"], config=airport.model_dump(mode="json")))
    session.flush()
    for callsign, f in demo["flights"].items():
        body = FlightIn.model_validate(f)
        data = body.model_dump(mode="json")
        if body.wake_category is None:
            data["wake_category"] = wake_category(body.aircraft_type, airport.separation)
        session.add(Flight(callsign=callsign, airport_icao=demo["icao"], data=data))
    session.flush()
    store_schedule(session, demo["icao"])
