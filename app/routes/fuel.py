"""``POST /v1/trajectories/min-fuel``: the minimum-fuel flight within a given time (Grevtsov §2)."""

from __future__ import annotations

from fastapi import APIRouter

from app.auth import ViewerDep
from app.deps import SessionDep, StateDep
from app.errors import responses
from app.routes.plans import body_loc
from app.routing import AmanRoute
from app.schemas.fuel import MinFuelIn, MinFuelOut
from app.services.min_fuel import min_fuel
from planner.errors import PlannerError

router = APIRouter(prefix="/v1/trajectories", tags=["planning"], route_class=AmanRoute)


@router.post(
    "/min-fuel",
    summary="Minimum-fuel flight of given range within a given time",
    responses=responses(401, 403, 404, 422),
)
def plan_min_fuel(
    body: MinFuelIn, session: SessionDep, state: StateDep, _: ViewerDep
) -> MinFuelOut:
    """Grevtsov & Dymchenko's energy-state optimum on openap (eqs. 1-10): lambda_t and the top
    of descent meeting the range and the required time (eq. 4), the profile, its fuel and the
    reachable window. A required time outside the window is a 422 carrying ``window``."""
    try:
        return min_fuel(session, state, body)
    except PlannerError as exc:
        raise body_loc(exc) from None
