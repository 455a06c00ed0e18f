"""``POST /v1/simulations`` orchestration and the advisory check of a flight's plan.

Builds the reference (a 4-D plan through planner.plan, or an Erzberger synthesis), checks that
the aircraft can fly it (bank, airspeed envelope: a 422 naming where), assembles the truth wind
(the reference's forecast or another stored one, plus uniform/random errors) and runs
planner.simulation. Compute-only: nothing is stored.
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
from sqlalchemy.orm import Session

from app.deps import AppState
from app.errors import NotFound, Unprocessable
from app.schemas.plans import AdvisoryOut
from app.schemas.simulations import SimulationIn, SimulationOut
from app.schemas.trajectories import http_loc
from app.services import path_library_store, weather_store
from planner.errors import OutOfEnvelopeError, PlannerError
from planner.plan import FlightPlan, plan_flight
from planner.simulation import (
    AircraftModel,
    CorrelatedWindError,
    Reference,
    SimulationConfig,
    UniformWindError,
    from_synthesis,
    from_trajectory,
    from_types,
    simulate,
    stol,
    violations,
)
from planner.simulation.advisory import RTA_TOLERANCE, check_plan
from planner.synthesis import SynthesisResult, synthesize
from planner.units import m_to_nm, ms_to_kt
from planner.wind import CALM, WindProvider
from weather.errors import OutsideGridError, WeatherError

MAX_STEPS = 6000  # a request's integration steps (compiled: milliseconds for one aircraft)
_PLAN = ("body", "reference", "plan")
_SYN = ("body", "reference", "synthesis")


def run_simulation(session: Session, state: AppState, body: SimulationIn) -> SimulationOut:
    """Fly the request's reference closed loop and report the errors (module docstring)."""
    kind: Literal["plan", "synthesis"]
    if body.reference.plan is not None:
        kind = "plan"
        ref, forecast, source, ac, model = _plan_reference(session, state, body)
        synthesis = None
    else:
        kind = "synthesis"
        ref, forecast, source, ac, model, synthesis = _synthesis_reference(body)
    _check_flyable(ref, ac, synthesis)
    if ref.duration / body.step_s > MAX_STEPS:
        raise Unprocessable(
            f"{ref.duration:.0f} s of reference at step_s {body.step_s} is more than "
            f"{MAX_STEPS} steps; use a larger step_s",
            loc=("body", "step_s"),
        )
    truth, truth_source = _truth(session, state, body, forecast, source, ref)
    record = max(1, round(body.output_interval_s / body.step_s))
    cfg = SimulationConfig(
        dt=body.step_s, time_control=body.time_control, wind_estimator=body.wind_estimator
    )
    try:
        res = simulate(ref, ac, truth, forecast, cfg, body.initial_offset.to_domain())
    except OutsideGridError as exc:
        raise OutsideGridError(
            f"the flight leaves the truth or forecast wind field: {exc.message}",
            loc=("body", "truth_wind", "grib_id"),
            extra=exc.extra,
        ) from None
    delays = (
        float(ref.reached_gate[0] - ref.gate_time[0]),
        float(ref.reached_end[0] - ref.end_time[0]),
    )
    return SimulationOut.from_domain(
        body, kind, model, truth_source, res, float(ac.bank_max[0]), record, delays
    )


def _plan_reference(
    session: Session, state: AppState, body: SimulationIn
) -> tuple[Reference, WindProvider, str, AircraftModel, str]:
    p = body.reference.plan
    assert p is not None
    try:
        library = path_library_store.load_library(session, state, p.path_library_id)
    except NotFound as exc:
        raise NotFound(exc.detail, loc=(*_PLAN, "path_library_id")) from None
    forecast: WindProvider = CALM
    source = "still air, ISA (no grib_id)"
    if p.grib_id is not None:
        try:
            forecast = weather_store.load_wind(session, state, p.grib_id)
        except NotFound as exc:
            raise NotFound(exc.detail, loc=(*_PLAN, "grib_id")) from None
        source = f"grib:{p.grib_id}"
    try:
        plan = plan_flight(
            library,
            p.aircraft_type,
            p.entry_time,
            forecast,
            sta=p.sta,
            sta_gate=p.sta_gate,
            path_id=p.path_id,
            tolerance=p.tolerance_s,
            max_iter=p.max_iterations,
            mass=p.mass_kg,
        )
        ac_type = body.aircraft_type or p.aircraft_type
        ac = from_types([ac_type], [body.mass_kg or p.mass_kg])
    except KeyError as exc:
        raise NotFound(f"no path {p.path_id} in library {p.path_library_id}",
                       loc=(*_PLAN, "path_id")) from exc  # fmt: skip
    except PlannerError as exc:
        raise _located(exc, _PLAN) from None
    except OutsideGridError as exc:
        raise OutsideGridError(exc.message, loc=(*_PLAN, "grib_id"), extra=exc.extra) from None
    return (
        from_trajectory(plan.trajectory, gate_index=plan.gate_index),
        forecast,
        source,
        ac,
        ac_type,
    )


def _synthesis_reference(
    body: SimulationIn,
) -> tuple[Reference, WindProvider, str, AircraftModel, str, SynthesisResult]:
    s = body.reference.synthesis
    assert s is not None
    args = s.to_domain()
    try:
        result = synthesize(**args)
    except PlannerError as exc:
        exc.loc = (*_SYN, *http_loc(exc.loc)[1:])
        raise
    if not result.feasible:
        d = result.diagnostics[0]
        raise Unprocessable(
            f"the synthesis is not feasible: {d.message}",
            loc=(*_SYN, "waypoints", d.waypoint_index),
            extra={
                "diagnostics": [{"code": x.code, "message": x.message} for x in result.diagnostics]
            },
        )
    ref = from_synthesis(result, args["frame"], dt=min(0.5, body.step_s))
    if body.aircraft_type is None:
        ac, model = stol(1), "E72 STOL autopilot model (no forces)"
    else:
        try:
            ac = from_types([body.aircraft_type], [body.mass_kg])
        except PlannerError as exc:
            exc.loc = ("body", "aircraft_type") if "type" in exc.message else ("body", "mass_kg")
            raise
        model = body.aircraft_type.upper()
    wind = args["wind"]
    source = "still air" if wind is CALM else "the synthesis' wind"
    return ref, wind, source, ac, model, result


def _check_flyable(ref: Reference, ac: AircraftModel, synthesis: SynthesisResult | None) -> None:
    """422 for a reference over the bank limit or outside the airspeed envelope, located at
    the waypoint (synthesis) or the plan, with the time and the values."""
    tas_lo, tas_hi = ac.tas_limits(ref.table[0, :, 2])
    # 2 % of slack: the envelope's CAS->TAS conversion uses the ISA, the plan the forecast
    bad = violations(ref, ac.bank_max, tas_lo[None, :] * 0.98, tas_hi[None, :] * 1.02)
    if not bad:
        return
    v = bad[0]
    if synthesis is not None:
        loc: tuple[str | int, ...] = (*_SYN, "waypoints", _waypoint_at(synthesis, v.time))
    else:
        loc = _PLAN
    unit = "deg" if v.quantity == "bank" else "kt"
    conv = math.degrees if v.quantity == "bank" else ms_to_kt
    raise OutOfEnvelopeError(
        f"the aircraft cannot fly this reference: {v.message()}",
        loc=loc,
        extra={
            "time_s": round(v.time, 1),
            "quantity": v.quantity,
            f"value_{unit}": round(conv(v.value), 1),
            f"limit_{unit}": round(conv(v.limit), 1),
        },
    )


def _waypoint_at(result: SynthesisResult, t: float) -> int:
    """The waypoint whose leg is flown at time ``t`` [s] (the one the leg ends at)."""
    for pc in result.pieces:
        if pc.t0 <= t <= pc.t1:
            return int(result.segments[pc.segment].leg)
    return len(result.leg_end_s) - 1 if result.leg_end_s else 0


def _truth(
    session: Session,
    state: AppState,
    body: SimulationIn,
    forecast: WindProvider,
    source: str,
    ref: Reference,
) -> tuple[WindProvider, str]:
    tw = body.truth_wind
    truth, desc = forecast, source
    if tw.grib_id is not None:
        try:
            truth = weather_store.load_wind(session, state, tw.grib_id)
        except NotFound as exc:
            raise NotFound(exc.detail, loc=("body", "truth_wind", "grib_id")) from None
        desc = f"grib:{tw.grib_id}"
    uv = tw.uniform_uv()
    if uv is not None:
        truth = UniformWindError(truth, *uv)
        e = tw.uniform_error
        assert e is not None
        desc += f" + {e.speed_kt:g} kt from {e.direction_from_deg:g} deg"
    if tw.random_error is not None:
        lat0 = float(np.mean(ref.table[0, :, 0]))
        lon0 = float(np.mean(ref.table[0, :, 1]))
        truth = CorrelatedWindError(truth, tw.random_error.to_domain(lat0, lon0))
        r = tw.random_error
        desc += (
            f" + random error {r.sigma_kt:g} kt RMS, {r.correlation_length_nm:g} NM, seed {r.seed}"
        )
    return truth, desc


def _located(exc: PlannerError, prefix: tuple[str, ...]) -> PlannerError:
    exc.loc = (*prefix, *(exc.loc or ()))
    return exc


def advisory(
    plan: FlightPlan,
    aircraft_type: str,
    wind: WindProvider,
    tolerance: float,
    mass: float | None = None,
) -> AdvisoryOut | None:
    """Whether the flight flying ``plan`` meets its STA within ``max(tolerance, 10 s)`` (FMS
    RTA accuracy), flown through the plan's own forecast; None when it cannot be simulated."""
    tol = max(tolerance, RTA_TOLERANCE)
    try:
        c = check_plan(plan, aircraft_type, wind, wind, tolerance=tol, mass=mass)
    except (PlannerError, WeatherError):
        return None
    return AdvisoryOut(
        meets_sta=c.meets_sta,
        tolerance_s=c.tolerance,
        target=c.target,
        time_error_s=c.time_error,
        gate_time_error_s=c.gate_time_error,
        threshold_time_error_s=c.threshold_time_error,
        flyable=c.flyable,
        reason=c.reason,
        max_cross_track_error_nm=round(m_to_nm(c.max_cross_track), 4),
        fuel_kg=round(c.fuel, 1),
        speed_limited_s=round(c.speed_limited, 1),
        method="planner.simulation: E72 4-D guidance with time control through the plan's forecast",
    )
