"""Scheduling: stateless solver, airport configuration, flights and the live schedule."""

from __future__ import annotations

import json
import time
from pathlib import Path
from typing import Any

import numpy as np
from fastapi import APIRouter, Response
from sqlalchemy import select
from sqlalchemy.orm import Session

from app.auth import AdminDep, PlannerDep, ReaderDep, ViewerDep
from app.deps import SessionDep
from app.errors import NotFound, Unprocessable, responses
from app.schemas.schedule import (
    AirportIn,
    AirportOut,
    FlightIn,
    FlightList,
    FlightOut,
    Landing,
    ScheduleOut,
    SolveIn,
    SolveOut,
)
from app.store.models import Airport, Flight, ScheduleVersion
from planner.errors import UnknownAircraftError
from planner.scheduling.diagram import DiagramFlight, render
from planner.scheduling.live import LiveFlight, default_window, reschedule
from planner.scheduling.problem import make_problem
from planner.scheduling.separation import (
    SeparationRules,
    final_groundspeed,
    runway_separation,
    wake_category,
)
from planner.scheduling.solve import solve
from planner.units import KT, NM, from_posix, to_posix

router = APIRouter(tags=["scheduling"])

_UPSTREAM_GS = 250.0 * KT  # default ground speed feeder -> gate without a plan [m/s]
_GATE_GS = 180.0 * KT  # default ground speed at the gate [m/s]
_FINAL_GS = 150.0 * KT  # default mean ground speed gate -> threshold [m/s]
_DEFAULT_FEEDER_NM = 40.0


@router.post(
    "/v1/schedule/solve",
    summary="Solve a static landing problem (what-if, benchmarks)",
    responses=responses(401, 403, 422),
)
def solve_schedule(body: SolveIn, _: ViewerDep) -> SolveOut:
    """FCFS, CPS or the exact MILP (Beasley et al. 2000) for the given aircraft."""
    n = len(body.aircraft)
    if body.separation_s is not None:
        s = np.asarray(body.separation_s, dtype=np.float64)
        if s.shape != (n, n):
            raise Unprocessable(f"separation_s must be {n}x{n}", loc=("body", "separation_s"))
    else:
        rules = SeparationRules(scheme=body.separation or "icao")
        cats = []
        for i, a in enumerate(body.aircraft):
            if a.wake_category is None:
                raise Unprocessable(
                    "wake_category is needed without separation_s",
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


# ---------------------------------------------------------------- airports


def _airport(session: Session, icao: str) -> AirportIn:
    row = session.get(Airport, icao.upper())
    if row is None:
        raise NotFound(f"no airport {icao.upper()}", loc=("path", "icao"))
    return AirportIn.model_validate(row.config)


@router.put(
    "/v1/airports/{icao}",
    summary="Configure an airport (runways, feeder fixes, separation)",
    responses=responses(401, 403, 422),
)
def put_airport(icao: str, body: AirportIn, session: SessionDep, _: AdminDep) -> AirportOut:
    """Create or replace the configuration; the live schedule is recomputed."""
    code = icao.upper()
    row = session.get(Airport, code)
    if row is None:
        session.add(Airport(icao=code, config=body.model_dump(mode="json")))
    else:
        row.config = body.model_dump(mode="json")
    session.flush()
    store_schedule(session, code)
    session.commit()
    return AirportOut(icao=code, **body.model_dump())


@router.get("/v1/airports/{icao}", summary="An airport's configuration", responses=responses(404))
def get_airport(icao: str, session: SessionDep, _: ReaderDep) -> AirportOut:
    """The stored configuration."""
    return AirportOut(icao=icao.upper(), **_airport(session, icao).model_dump())


# ---------------------------------------------------------------- flights


def _flight_out(row: Flight) -> FlightOut:
    return FlightOut(callsign=row.callsign, **row.data)


@router.put(
    "/v1/flights/{callsign}",
    summary="Register or update a flight (reschedules its airport)",
    responses=responses(401, 403, 404, 422),
)
def put_flight(callsign: str, body: FlightIn, session: SessionDep, _: PlannerDep) -> FlightOut:
    """Store the flight and store a new schedule version of its airport."""
    code = body.airport_icao.upper()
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
    old_airport = None
    row = session.get(Flight, callsign)
    if row is None:
        session.add(Flight(callsign=callsign, airport_icao=code, data=data))
    else:
        old_airport = row.airport_icao if row.airport_icao != code else None
        row.airport_icao, row.data = code, data
    session.flush()
    store_schedule(session, code)
    if old_airport is not None:
        store_schedule(session, old_airport)
    session.commit()
    return FlightOut(callsign=callsign, **{**data, "airport_icao": code})


@router.get("/v1/flights", summary="All registered flights")
def list_flights(session: SessionDep, _: ReaderDep, airport_icao: str | None = None) -> FlightList:
    """Every flight (optionally of one airport)."""
    q = select(Flight).order_by(Flight.callsign)
    if airport_icao:
        q = q.where(Flight.airport_icao == airport_icao.upper())
    return FlightList(items=[_flight_out(r) for r in session.scalars(q)])


@router.get("/v1/flights/{callsign}", summary="One flight", responses=responses(404))
def get_flight(callsign: str, session: SessionDep, _: ReaderDep) -> FlightOut:
    """The stored flight."""
    row = session.get(Flight, callsign)
    if row is None:
        raise NotFound(f"no flight {callsign}", loc=("path", "callsign"))
    return _flight_out(row)


@router.delete(
    "/v1/flights/{callsign}",
    status_code=204,
    summary="Remove a flight (reschedules its airport)",
    responses=responses(401, 403, 404),
)
def delete_flight(callsign: str, session: SessionDep, _: PlannerDep) -> Response:
    """Delete the flight and store a new schedule version."""
    row = session.get(Flight, callsign)
    if row is None:
        raise NotFound(f"no flight {callsign}", loc=("path", "callsign"))
    code = row.airport_icao
    session.delete(row)
    session.flush()
    if session.get(Airport, code) is not None:
        store_schedule(session, code)
    session.commit()
    return Response(status_code=204)


# ---------------------------------------------------------------- live schedule


def _live_flight(airport: AirportIn, row: Flight) -> tuple[LiveFlight, str]:
    """The scheduler's view of a stored flight (window from the record until plans exist)."""
    d = FlightIn.model_validate(row.data)
    rw_ids = [r.id for r in airport.runways]
    fixes = {f.name: f for f in airport.feeder_fixes}
    fix = fixes.get(d.feeder_fix or "")
    rw_id = d.runway or (fix.runway if fix and fix.runway else None) or rw_ids[0]
    runway = airport.runways[rw_ids.index(rw_id)] if rw_id in rw_ids else airport.runways[0]
    feeder = (fix.distance_to_threshold_nm if fix else _DEFAULT_FEEDER_NM) * NM
    gate = min(runway.gate_distance_nm * NM, feeder)
    rules = SeparationRules(airport.separation)
    cat = str(row.data["wake_category"])
    gs_final = d.final_groundspeed_kt * KT if d.final_groundspeed_kt else rules.approach_speed(cat)
    t_feeder = to_posix(d.eta_feeder)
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
        callsign=row.callsign,
        runway=rw_ids.index(runway.id),
        wake_category=cat,
        eta_feeder=t_feeder,
        eta_gate=t_gate,
        eta_runway=t_runway,
        gate_earliest=g_lo,
        gate_latest=g_hi,
        final_min=f_lo,
        final_max=f_hi,
        final_groundspeed=gs_final,
        gate_groundspeed=_GATE_GS,
        feeder_distance=feeder,
        gate_distance=gate,
    )
    return flight, runway.id


def store_schedule(session: Session, icao: str) -> dict[str, Any]:
    """Reschedule every flight of ``icao`` and store the result as a new version."""
    airport = _airport(session, icao)
    rows = list(session.scalars(select(Flight).where(Flight.airport_icao == icao)))
    last = session.scalars(
        select(ScheduleVersion)
        .where(ScheduleVersion.airport_icao == icao)
        .order_by(ScheduleVersion.version.desc())
        .limit(1)
    ).first()
    prev: dict[str, tuple[float, float, bool]] = {}
    if last is not None:
        for e in last.document.get("sequence", []):
            prev[e["callsign"]] = (
                to_posix(_iso(e["sta_gate"])),
                to_posix(_iso(e["sta_runway"])),
                bool(e["frozen"]),
            )
    pairs = [_live_flight(airport, r) for r in rows]
    flights = [p[0] for p in pairs]
    rules = SeparationRules(airport.separation, gate_spacing=airport.gate_spacing_nm * NM)
    now = time.time()
    live = reschedule(
        flights,
        rules,
        now=now,
        freeze_horizon=airport.freeze_horizon_s,
        previous=prev,
        max_path_stretch=airport.max_path_stretch_s,
    )
    r = live.result
    sequence = []
    order = np.lexsort((r.position, r.sta_runway)).tolist() if flights else []
    for i in order:
        f = flights[i]
        sequence.append(
            {
                "callsign": f.callsign,
                "runway": pairs[i][1],
                "position": int(r.position[i]),
                "eta_gate": from_posix(f.eta_gate).isoformat(),
                "sta_gate": from_posix(r.sta_gate[i]).isoformat(),
                "eta_runway": from_posix(f.eta_runway).isoformat(),
                "sta_runway": from_posix(r.sta_runway[i]).isoformat(),
                "delay_s": float(r.delay[i]),
                "absorption": {
                    "speed_s": float(r.speed[i]),
                    "path_stretch_s": float(r.path_stretch[i]),
                    "holding_s": float(r.holding[i]),
                },
                "frozen": bool(r.frozen[i]),
                "plan": None,
                # for the time-distance diagram
                "_eta_feeder_s": f.eta_feeder,
                "_feeder_distance_m": f.feeder_distance,
                "_gate_distance_m": f.gate_distance,
                "_block_gate_s": rules.gate_spacing / f.gate_groundspeed,
                "_block_runway_s": float(
                    runway_separation([f.wake_category] * 2, rules, [f.final_groundspeed] * 2)[0, 1]
                ),
            }
        )
    version = (last.version + 1) if last is not None else 1
    doc = {
        "generated_at": from_posix(now).isoformat(),
        "freeze_horizon_s": airport.freeze_horizon_s,
        "sequence": sequence,
    }
    session.add(ScheduleVersion(airport_icao=icao, version=version, document=doc))
    session.flush()
    return doc


def _iso(s: str) -> Any:
    from datetime import datetime

    return datetime.fromisoformat(s)


def _latest(session: Session, icao: str) -> ScheduleVersion:
    code = icao.upper()
    _airport(session, code)
    last = session.scalars(
        select(ScheduleVersion)
        .where(ScheduleVersion.airport_icao == code)
        .order_by(ScheduleVersion.version.desc())
        .limit(1)
    ).first()
    if last is None:
        raise NotFound(f"no schedule for {code} yet", loc=("path", "icao"))
    return last


@router.get(
    "/v1/airports/{icao}/schedule",
    summary="The latest schedule version of an airport",
    responses=responses(404),
)
def get_schedule(icao: str, session: SessionDep, _: ReaderDep) -> ScheduleOut:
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
def get_time_distance_svg(icao: str, session: SessionDep, _: ReaderDep) -> Response:
    """One line per flight, blocked intervals shaded."""
    return Response(_diagram(session, icao, "svg"), media_type="image/svg+xml")


@router.get(
    "/v1/airports/{icao}/time-distance.png",
    summary="Time-distance diagram of the latest schedule (PNG)",
    response_class=Response,
    responses={200: {"content": {"image/png": {}}}, **responses(404)},
)
def get_time_distance_png(icao: str, session: SessionDep, _: ReaderDep) -> Response:
    """One line per flight, blocked intervals shaded."""
    return Response(_diagram(session, icao, "png"), media_type="image/png")


# ---------------------------------------------------------------- demo


def load_demo(session: Session, demo_dir: Path) -> None:
    """ESGG runway 03 with a handful of flights, so /schedule and the diagram show something."""
    path = demo_dir / "schedule" / "esgg.json"
    if not path.exists():
        return
    demo = json.loads(path.read_text(encoding="utf-8"))
    airport = AirportIn.model_validate(demo["airport"])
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
