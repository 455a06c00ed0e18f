"""``POST /v1/plans``: a 4-D plan meeting an STA (Ma: path selection + SAP iteration)."""

from __future__ import annotations

from fastapi import APIRouter, Request
from fastapi.responses import Response
from sqlalchemy.orm import Session

from app.auth import ViewerDep
from app.deps import AppState, app_state
from app.errors import NotFound, responses
from app.routing import AmanRoute
from app.schemas.plan_json import plan_json, sample_indices
from app.schemas.plans import FlyAroundIn, PlanIn, PlanOut, geo_areas
from app.services import path_library_store, weather_store
from planner.errors import FlyAroundError, PlannerError
from planner.flyaround.splice import splice_path
from planner.paths import ApproachPath, PathLibrary
from planner.performance import performance
from planner.plan import plan_flight
from planner.wind import CALM, WindProvider
from weather.errors import OutsideGridError

router = APIRouter(prefix="/v1/plans", tags=["planning"], route_class=AmanRoute)


def _library(session: Session, state: AppState, library_id: str) -> PathLibrary:
    # path_library_store owns the store and the parse cache; the id is a body field here
    try:
        return path_library_store.load_library_recent(session, state, library_id)
    except NotFound as exc:
        raise NotFound(exc.detail, loc=("body", "path_library_id")) from None


def _wind(session: Session, state: AppState, grib_id: str | None) -> tuple[WindProvider, str]:
    # weather_store owns the decoded-field cache (LRU by size)
    if grib_id is None:
        return CALM, "still air, ISA (no grib_id)"
    return weather_store.load_wind(session, state, grib_id), f"grib:{grib_id}"


def body_loc(exc: PlannerError) -> PlannerError:
    """The domain error with its ``loc`` prefixed by ``body``."""
    # domain errors name the library argument; at the HTTP edge the field sits in the body
    if exc.loc and exc.loc[0] != "body":
        exc.loc = ("body", *exc.loc)
    return exc


@router.post(
    "",
    summary="Plan a 4-D trajectory that meets an STA",
    response_model=PlanOut,
    responses=responses(401, 403, 404, 422),
)
def create_plan(body: PlanIn, request: Request, _: ViewerDep) -> Response:
    """Select a path (Ma §4.3) and iterate the SAP (Ma eqs. 1-8) until the ETA meets the STA.

    The flight enters the library's paths at their first waypoint at ``entry_time``; winds and
    temperatures come from ``grib_id``. An STA outside every candidate's ETA window is a 422
    whose body carries ``eta_window`` (and each candidate's window).
    """
    state = app_state(request)
    # a session of the handler's own (not the session dependency): the reads are done and the
    # read transaction ended here, in the worker thread, rather than in a hop of its own
    with state.sessions() as session:
        library = _library(session, state, body.path_library_id)
        wind, source = _wind(session, state, body.grib_id)
    paths: tuple[ApproachPath, ...] | None = None
    applied = False
    if body.no_go_areas is not None:
        paths, applied = _fly_around(library, body)
    try:
        perf = performance(body.aircraft_type)
        plan = plan_flight(
            library,
            body.aircraft_type,
            body.entry_time,
            wind,
            sta=body.sta,
            sta_gate=body.sta_gate,
            path_id=body.path_id,
            paths=paths,
            tolerance=body.tolerance_s,
            max_iter=body.max_iterations,
            mass=body.mass_kg,
        )
    except KeyError as exc:
        raise NotFound(f"no path {body.path_id} in library {body.path_library_id}",
                       loc=("body", "path_id")) from exc  # fmt: skip
    except PlannerError as exc:
        raise body_loc(exc) from None
    except OutsideGridError as exc:
        raise _outside_forecast(exc, body) from None
    out = PlanOut.from_domain(body, plan, perf, source, applied, with_trajectory=False)
    index = sample_indices(plan.trajectory.time, body.trajectory_interval_s, (plan.gate_index,))
    # written directly (app.schemas.plan_json): per-sample models cost more than the planning
    return Response(plan_json(out, plan.trajectory, index), media_type="application/json")


def _outside_forecast(exc: OutsideGridError, body: PlanIn) -> OutsideGridError:
    """The forecast's refusal located in this body: the flight's times (``entry_time``) or
    its paths (outside the forecast's area: ``grib_id``) rather than a trajectory point."""
    coord = exc.extra.get("coordinate")
    if coord == "time":
        when = body.entry_time.isoformat()
        msg = f"the flight from {when} is outside forecast {body.grib_id}'s time range"
        loc: tuple[str | int, ...] = ("body", "entry_time")
    else:
        msg = f"the paths leave forecast {body.grib_id}'s area ({exc.message})"
        loc = ("body", "grib_id")
    return OutsideGridError(msg, loc=loc, extra=exc.extra)


def _fly_around(library: PathLibrary, body: PlanIn) -> tuple[tuple[ApproachPath, ...], bool]:
    """The library's paths with the no-go areas flown around (planner.flyaround.splice_path).

    A path for which no fly-around route exists is left out; if none is left, the first
    path's FlyAroundError is the answer (a 422).
    """
    assert body.no_go_areas is not None
    areas = geo_areas(body.no_go_areas)
    params = body.fly_around or FlyAroundIn()
    paths: list[ApproachPath] = []
    first_error: FlyAroundError | None = None
    changed = False
    for p in library.paths:
        try:
            new = splice_path(p, areas, params.to_domain(p, body.entry_time))
        except FlyAroundError as exc:
            first_error = first_error or exc
            continue
        changed = changed or new is not p
        paths.append(new)
    if not paths:
        assert first_error is not None
        raise body_loc(first_error)
    return tuple(paths), changed
