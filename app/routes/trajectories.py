"""Erzberger 4-D trajectory synthesis: ``POST /v1/trajectories/synthesize``."""

from __future__ import annotations

from fastapi import APIRouter

from app.auth import ViewerDep
from app.errors import responses
from app.routing import AmanRoute
from app.schemas.trajectories import SynthesisIn, SynthesisOut, http_loc
from planner.errors import PlannerError
from planner.synthesis import sample, synthesize

router = APIRouter(prefix="/v1/trajectories", tags=["trajectories"], route_class=AmanRoute)


@router.post(
    "/synthesize",
    summary="Synthesise a 4-D trajectory (path, altitude, wind-compensated speed, times)",
    responses=responses(401, 403, 422),
)
def synthesize_trajectory(body: SynthesisIn, _: ViewerDep) -> SynthesisOut:
    """Erzberger & Pecsvaradi (1972): lines and arcs through the waypoints, constant
    flight-path angles, an airspeed profile meeting the assigned times, the command table and
    the time windows. Infeasible inputs answer 200 with ``feasible: false`` and diagnostics
    naming the waypoints; malformed ones are a 422. Compute-only: nothing is stored."""
    args = body.to_domain()
    try:
        result = synthesize(**args)
    except PlannerError as exc:
        exc.loc = http_loc(exc.loc)
        raise
    samples = None
    if body.sample_interval_s is not None and result.pieces:
        samples = sample(result, body.sample_interval_s)
    return SynthesisOut.from_domain(result, args["frame"], samples)
