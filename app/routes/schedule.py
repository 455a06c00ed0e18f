"""Scheduling: stateless solver, airport configuration, flights and the live schedule.

Every PUT or DELETE of a flight (and every PUT of its airport) stores a new schedule version
of the airport (app/services/schedule_updates.py through the live write path,
app/services/airport_updates.py); how a version is computed - path tie, ETA window, schedule,
plan and the reuse of the previous version's - is in app/services/live_schedule.py. The
answer's ``AMAN-Schedule-Version`` header names the version that contains the change (a burst
of changes may share one).
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

from fastapi import APIRouter, Response
from sqlalchemy import select
from sqlalchemy.orm import Session

from app.auth import AdminDep, PlannerDep, ReaderDep, ViewerDep
from app.deps import SessionDep, StateDep
from app.errors import responses
from app.routing import AmanRoute
from app.schemas.ids import CallsignPath, IcaoPath, IcaoQuery
from app.schemas.plans import PlanOut
from app.schemas.schedule import (
    AirportIn,
    AirportOut,
    FlightList,
    FlightOut,
    FlightPut,
    ScheduleOut,
    SolveIn,
    SolveOut,
)
from app.services import (
    flight_plans,
    pending_plans,
    runways_in_use,
    schedule_store,
    schedule_updates,
)
from app.services.time_distance import time_distance
from app.store.models import Flight
from app.store.repo import get_or_404
from planner.scheduling.solve import solve

router = APIRouter(tags=["scheduling"], route_class=AmanRoute)

VERSION_HEADER = "AMAN-Schedule-Version"  # the schedule version that contains a change


def _with_version(status: int) -> dict[int | str, dict[str, Any]]:
    """The OpenAPI entry of a success that names its schedule version in a header."""
    header = {
        "description": "The airport's schedule version that contains this change (changes "
        "arriving together may share one)",
        "schema": {"type": "integer"},
    }
    return {status: {"headers": {VERSION_HEADER: header}}}


@router.post(
    "/v1/schedule/solve",
    summary="Solve a static landing problem (what-if, benchmarks)",
    responses=responses(401, 403, 422),
)
def solve_schedule(body: SolveIn, _: ViewerDep) -> SolveOut:
    """FCFS, CPS or the exact MILP (Beasley et al. 2000) for the given aircraft."""
    problem = body.to_domain()
    t0 = time.perf_counter()
    res = solve(problem, body.method, time_limit=body.time_limit_s, k=body.max_shift)
    return SolveOut.from_domain(problem, res, time.perf_counter() - t0)


# ---------------------------------------------------------------- airports


@router.put(
    "/v1/airports/{icao}",
    summary="Configure an airport (runways, feeder fixes, separation)",
    responses={**_with_version(200), **responses(401, 403, 409, 422)},
)
def put_airport(
    icao: IcaoPath, body: AirportIn, response: Response, state: StateDep, _: AdminDep
) -> AirportOut:
    """Create or replace the configuration; the live schedule is recomputed. Without
    `runways` the airport's runway ends come from the registry data set (OurAirports)."""
    body = runways_in_use.with_registry_runways(icao, body)
    version = schedule_updates.configure_airport(state, icao, body)
    response.headers[VERSION_HEADER] = str(version)
    return AirportOut(icao=icao.upper(), **body.model_dump())


@router.get("/v1/airports/{icao}", summary="An airport's configuration", responses=responses(404))
def get_airport(icao: IcaoPath, session: SessionDep, _: ReaderDep) -> AirportOut:
    """The stored configuration."""
    config = schedule_store.airport_config(session, icao)
    return AirportOut(icao=icao.upper(), **config.model_dump())


# ---------------------------------------------------------------- flights


def _flight_out(row: Flight) -> FlightOut:
    return FlightOut(callsign=row.callsign, **row.data)


@router.put(
    "/v1/flights/{callsign}",
    summary="Register or update a flight (reschedules its airport)",
    responses={**_with_version(200), **responses(401, 403, 404, 409, 422)},
)
def put_flight(
    callsign: CallsignPath, body: FlightPut, response: Response, state: StateDep, _: PlannerDep
) -> FlightOut:
    """Store the flight and store a new schedule version of its airport (its STAs at once;
    the plans of the flights whose STAs moved follow: their `plan_note` says `pending:`)."""
    data, version = schedule_updates.register_flight(state, callsign, body)
    response.headers[VERSION_HEADER] = str(version)
    return FlightOut(callsign=callsign, **data)


@router.get("/v1/flights", summary="All registered flights")
def list_flights(session: SessionDep, _: ReaderDep, airport_icao: IcaoQuery = None) -> FlightList:
    """Every flight (optionally of one airport)."""
    q = select(Flight).order_by(Flight.callsign)
    if airport_icao:
        q = q.where(Flight.airport_icao == airport_icao.upper())
    return FlightList(items=[_flight_out(r) for r in session.scalars(q)])


@router.get("/v1/flights/{callsign}", summary="One flight", responses=responses(404))
def get_flight(callsign: CallsignPath, session: SessionDep, _: ReaderDep) -> FlightOut:
    """The stored flight."""
    row = get_or_404(session, Flight, callsign, what="flight", loc=("path", "callsign"))
    return _flight_out(row)


@router.delete(
    "/v1/flights/{callsign}",
    status_code=204,
    summary="Remove a flight (reschedules its airport)",
    responses={**_with_version(204), **responses(401, 403, 404, 409)},
)
def delete_flight(callsign: CallsignPath, state: StateDep, _: PlannerDep) -> Response:
    """Delete the flight and store a new schedule version."""
    version = schedule_updates.remove_flight(state, callsign)
    headers = {} if version is None else {VERSION_HEADER: str(version)}
    return Response(status_code=204, headers=headers)


# ---------------------------------------------------------------- live schedule


@router.get(
    "/v1/airports/{icao}/schedule",
    summary="The latest schedule version of an airport",
    responses=responses(404),
)
def get_schedule(icao: IcaoPath, session: SessionDep, state: StateDep, _: ReaderDep) -> ScheduleOut:
    """Sequence with gate/runway STAs, delay and its absorption, and the frozen flag. A plan
    still being flown after a change has `plan` null and a `plan_note` starting `pending:`."""
    last = schedule_store.latest_version(session, icao)
    doc = pending_plans.with_plans(state, last.airport_icao, last.document)
    return ScheduleOut.from_document(last.airport_icao, last.version, doc)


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
    return flight_plans.flight_plan(session, state, callsign)


@router.get(
    "/v1/airports/{icao}/time-distance.svg",
    summary="Time-distance diagram of the latest schedule (SVG)",
    response_class=Response,
    responses={200: {"content": {"image/svg+xml": {}}}, **responses(404)},
)
def get_time_distance_svg(icao: IcaoPath, session: SessionDep, _: ReaderDep) -> Response:
    """One line per flight, blocked intervals shaded."""
    return Response(time_distance(session, icao, "svg"), media_type="image/svg+xml")


@router.get(
    "/v1/airports/{icao}/time-distance.png",
    summary="Time-distance diagram of the latest schedule (PNG)",
    response_class=Response,
    responses={200: {"content": {"image/png": {}}}, **responses(404)},
)
def get_time_distance_png(icao: IcaoPath, session: SessionDep, _: ReaderDep) -> Response:
    """One line per flight, blocked intervals shaded."""
    return Response(time_distance(session, icao, "png"), media_type="image/png")


# ---------------------------------------------------------------- demo


def load_demo(session: Session, demo_dir: Path) -> None:
    """The demo airport ESGG and its flights (app/demo/schedule/esgg.json), not committed."""
    schedule_updates.load_demo(session, demo_dir)
