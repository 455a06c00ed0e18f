"""``POST /v1/trajectories/min-fuel``: the wind along the route, then planner.fuel."""

from __future__ import annotations

from sqlalchemy.orm import Session

from app.deps import AppState
from app.schemas.fuel import MinFuelIn, MinFuelOut
from app.services.weather_store import load_wind
from planner.fuel.model import energy_model
from planner.fuel.optimum import solve


def min_fuel(session: Session, state: AppState, body: MinFuelIn) -> MinFuelOut:
    """The minimum-fuel flight of ``body`` (planner errors propagate: 422 with their ``loc``).

    A required time outside the reachable window is the planner's InfeasibleTimeError, whose
    ``window`` (``earliest_s``, ``latest_s``) the problem body carries.
    """
    provider = None if body.grib_id is None else load_wind(session, state, body.grib_id)
    m = energy_model(body.aircraft_type)
    p = body.to_domain(m, body.route_wind(provider))
    r = solve(p, required_time=body.required_time_s, lambda_t=body.lambda_t_kg_s)
    return MinFuelOut.from_domain(body, p, r)
