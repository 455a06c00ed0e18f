"""Fly-around of no-go areas: ``POST /v1/reroutes`` (Grevtsov §5)."""

from __future__ import annotations

from fastapi import APIRouter

from app.auth import ViewerDep
from app.errors import responses
from app.routing import AmanRoute
from app.schemas.reroutes import RerouteIn, RerouteOut, http_loc
from planner.errors import FlyAroundError
from planner.flyaround import plan_reroutes

router = APIRouter(prefix="/v1/reroutes", tags=["fly-around"], route_class=AmanRoute)


@router.post(
    "",
    summary="Fly-around routes around static and moving no-go areas (GeoJSON in and out)",
    responses=responses(401, 403, 422),
)
def create_reroutes(body: RerouteIn, _: ViewerDep) -> RerouteOut:
    """Every feasible fly-around route from ``origin`` to ``destination`` keeping
    ``safety_distance_nm`` from every area (checked exactly on the polygons, moving areas where
    they will be), with its length, time and least clearance, and the one chosen by
    ``criterion``. Self-intersecting polygons are repaired with shapely ``make_valid`` (said in
    ``notes``); an origin or destination inside (or within the safety distance of) an area, or
    a safety map over the memory bound, is a 422 naming the field. No route: 200 with
    ``routes: []`` and ``chosen_index: null``. Compute-only: nothing is stored."""
    areas = body.areas()
    try:
        result = plan_reroutes(
            (body.origin.lat_deg, body.origin.lon_deg),
            (body.destination.lat_deg, body.destination.lon_deg),
            areas,
            body.params(),
            body.criterion_enum(),
            body.wind_provider(),
        )
    except FlyAroundError as err:
        err.loc = http_loc(err)
        raise
    return RerouteOut.from_domain(result)
