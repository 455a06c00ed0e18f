"""Live surveillance in and the runways in use of an airport.

``POST /v1/airports/{icao}/surveillance`` takes a batch of position reports (what an ASTERIX /
ADS-B feed adapter sends every few seconds): app/services/surveillance.py. ``PUT
/v1/airports/{icao}/runways-in-use`` is a planner's change of the runway configuration (the
rest of the airport configuration is the admin's ``PUT /v1/airports/{icao}``): each change is
a new schedule version.
"""

from __future__ import annotations

from fastapi import APIRouter

from app.auth import PlannerDep, ReaderDep
from app.deps import SessionDep, StateDep
from app.errors import responses
from app.routing import AmanRoute
from app.schemas.ids import IcaoPath
from app.schemas.schedule import RunwaysInUseIn, RunwaysInUseOut
from app.schemas.surveillance import SurveillanceIn, SurveillanceOut
from app.services import runways_in_use, surveillance

router = APIRouter(tags=["scheduling"], route_class=AmanRoute)


@router.post(
    "/v1/airports/{icao}/surveillance",
    summary="Take a batch of position reports (live tracks, flights, ETAs, schedule)",
    responses=responses(401, 403, 404, 409, 422),
)
def post_surveillance(
    icao: IcaoPath, body: SurveillanceIn, state: StateDep, _: PlannerDep
) -> SurveillanceOut:
    """Screen the reports (future, outside the radius, out of order, duplicate, impossible
    jump: dropped and counted), append the others to the flights' live tracks, add the
    inbound flights inside the radius, update the others and remove those that landed, left
    or went silent; predict path, runway and ETA (P50 and 80% interval) from the library's
    paths of the runways in use, and store a new schedule version (freeze rules unchanged,
    the batch's newest report time as "now"). One transaction: a failed batch stores nothing."""
    return surveillance.ingest(state, icao, body)


@router.put(
    "/v1/airports/{icao}/runways-in-use",
    summary="Change the runways in use (a new schedule version)",
    responses=responses(401, 403, 404, 409, 422),
)
def put_runways_in_use(
    icao: IcaoPath, body: RunwaysInUseIn, state: StateDep, _: PlannerDep
) -> RunwaysInUseOut:
    """The runways arrivals land on from now; an unknown runway is a 422 naming it."""
    return runways_in_use.set_runways_in_use(state, icao, body)


@router.get(
    "/v1/airports/{icao}/runways-in-use",
    summary="The runways in use",
    responses=responses(404),
)
def get_runways_in_use(icao: IcaoPath, session: SessionDep, _: ReaderDep) -> RunwaysInUseOut:
    """The runways in use (every runway when none was set) and the latest schedule version."""
    return runways_in_use.runways_in_use(session, icao)
