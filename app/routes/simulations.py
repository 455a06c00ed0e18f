"""Fast-time closed-loop simulation: ``POST /v1/simulations``."""

from __future__ import annotations

from fastapi import APIRouter

from app.auth import ViewerDep
from app.deps import SessionDep, StateDep
from app.errors import responses
from app.routing import AmanRoute
from app.schemas.simulations import SimulationIn, SimulationOut
from app.services.simulations import run_simulation

router = APIRouter(prefix="/v1/simulations", tags=["trajectories"], route_class=AmanRoute)


@router.post(
    "",
    summary="Fly a 4-D plan or a synthesised trajectory closed loop in fast time",
    responses=responses(401, 403, 404, 422),
)
def create_simulation(
    body: SimulationIn, session: SessionDep, state: StateDep, _: ViewerDep
) -> SimulationOut:
    """Erzberger & Pecsvaradi (1972) 4-D guidance (control law eqs. 45-50, autopilot eqs.
    47-48) flying the reference - a plan request or a synthesis request - with Ma's point-mass
    model (eqs. 9-14, openap forces) through the truth wind (the reference's forecast or
    another stored one, plus a uniform and/or random error), from the initial offsets. Returns
    the flown trajectory, the errors against the reference, the arrival-time errors at gate
    and threshold, bank/throttle activity and fuel. A reference the aircraft cannot fly (bank
    over the limit, airspeed outside the envelope) is a 422 naming the waypoint or the plan.
    Compute-only: nothing is stored."""
    return run_simulation(session, state, body)
