"""``POST /v1/descents/cas-mach-cas``: idle CAS - M* - CAS descent meeting a time (Grevtsov §4)."""

from __future__ import annotations

from fastapi import APIRouter

from app.auth import ViewerDep
from app.errors import responses
from app.routes.plans import body_loc
from app.routing import AmanRoute
from app.schemas.plans import DescentIn, DescentOut
from planner.descent import solve_descent
from planner.errors import PlannerError
from planner.performance import performance
from planner.units import NM

router = APIRouter(prefix="/v1/descents", tags=["planning"], route_class=AmanRoute)


@router.post(
    "/cas-mach-cas",
    summary="CAS - Mach - CAS descent: M*, top of descent and time window",
    responses=responses(401, 403, 422),
)
def plan_cas_mach_cas_descent(body: DescentIn, _: ViewerDep) -> DescentOut:
    """T_des(M*) and R_des(M*) on openap's drag and idle thrust; M* from Grevtsov eq. 24.

    With ``required_time_s`` and ``distance_to_go_nm`` eq. 24 is solved; with only the time,
    ``T_des(M*) = T``. Outside the window M* stops at a bound and the cruise-speed correction
    is reported.
    """
    try:
        perf = performance(body.aircraft_type)
        cond = body.to_domain(perf)
        sol = solve_descent(
            cond,
            mach_min=body.mach_min,
            mach_max=body.mach_max,
            required_time=body.required_time_s,
            distance_to_go=None if body.distance_to_go_nm is None else body.distance_to_go_nm * NM,
        )
    except PlannerError as exc:
        raise body_loc(exc) from None
    return DescentOut.from_domain(sol, cond.mass)
