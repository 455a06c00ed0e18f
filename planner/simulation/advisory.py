"""Advisory check: does a flight flying its 4-D plan meet its STA?

The plan (planner.plan.FlightPlan) is turned into a reference (fly-by turns, flyable speed
ramps; planner.simulation.flyable.from_trajectory) and flown closed loop with E72's time
control by the aircraft of the plan's type through ``truth`` (the forecast itself when nothing
better is known: the check is then whether the plan can be *flown*, turns and decelerations
included, not only computed). The answer says whether the threshold (or gate, for a gate
target) is crossed within ``tolerance`` of the STA.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from planner.plan import FlightPlan
from planner.simulation.aircraft import from_types
from planner.simulation.flyable import DEFAULT_ACCEL, from_trajectory
from planner.simulation.reference import violations
from planner.simulation.runner import SimulationConfig, simulate
from planner.units import to_posix
from planner.wind import WindProvider

RTA_TOLERANCE = 10.0  # s: what FMS required-time-of-arrival functions hold


@dataclass(frozen=True)
class PlanCheck:
    """Outcome of :func:`check_plan`. Errors [s] are flown minus STA (late > 0), None when the
    point was not reached; ``flyable`` False with ``reason`` when the reference asks for more
    bank or speed than the aircraft has, or when the plan's speed changes, flown at the
    airspeed-rate limit, make it late at its target point; ``max_cross_track`` [m], ``fuel`` [kg],
    ``speed_limited`` [s] flown with the airspeed rate at a limit."""

    meets_sta: bool
    tolerance: float
    target: str
    time_error: float | None
    gate_time_error: float | None
    threshold_time_error: float | None
    flyable: bool
    reason: str | None
    max_cross_track: float
    fuel: float
    speed_limited: float


def _finite(x: float) -> float | None:
    return float(x) if math.isfinite(x) else None


def check_plan(
    plan: FlightPlan,
    aircraft_type: str,
    truth: WindProvider,
    forecast: WindProvider,
    *,
    tolerance: float = RTA_TOLERANCE,
    mass: float | None = None,
    dt: float = 1.0,
) -> PlanCheck:
    """Fly ``plan`` (made in ``forecast``) through ``truth`` with time control; compare the
    crossing of the plan's target point with its STA."""
    ref = from_trajectory(plan.trajectory, gate_index=plan.gate_index)
    ac = from_types([aircraft_type], [mass])
    tas_lo, tas_hi = ac.tas_limits(ref.table[0, :, 2])
    bad = violations(ref, ac.bank_max, tas_lo[None, :] * 0.98, tas_hi[None, :] * 1.02)
    res = simulate(ref, ac, truth, forecast, SimulationConfig(dt=dt, time_control=True))
    # the plan's own times where its speed changes are flown at the airspeed-rate limit
    if plan.target == "runway":
        delay = float(ref.reached_end[0] - ref.end_time[0])
    else:
        delay = float(ref.reached_gate[0] - ref.gate_time[0])
    reason = bad[0].message() if bad else None
    if reason is None and delay > 1.0:
        point = "threshold" if plan.target == "runway" else "gate"
        reason = (
            f"the plan changes speed faster than {DEFAULT_ACCEL:g} m/s^2 (its final starts at "
            f"the approach speed): flown at that rate it reaches the {point} {delay:.0f} s "
            "late"
        )
    start = float(ref.start_time[0])
    # errors against the STA rather than the plan's own ETA (they differ by the SAP tolerance)
    sta = to_posix(plan.sta)
    plan_end = start + float(ref.end_time[0])
    plan_gate = start + float(ref.gate_time[0])
    end_err = _finite(float(res.end_time_error[0]))
    gate_err = _finite(float(res.gate_time_error[0]))
    if plan.target == "runway":
        err = None if end_err is None else end_err + plan_end - sta
    else:
        err = None if gate_err is None else gate_err + plan_gate - sta
    return PlanCheck(
        meets_sta=err is not None and abs(err) <= tolerance and not bad,
        tolerance=tolerance,
        target=plan.target,
        time_error=err,
        gate_time_error=gate_err,
        threshold_time_error=end_err,
        flyable=not bad and delay <= 1.0,
        reason=reason,
        max_cross_track=float(np.abs(res.cross_error[0]).max()),
        fuel=float(res.fuel[0]),
        speed_limited=float(res.speed_limited[0]),
    )
