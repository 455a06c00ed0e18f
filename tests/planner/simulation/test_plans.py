"""4-D plans flown closed loop: Ma's example (Table 2 paths, STA 1410 s) through the ERA5 field
of 2019-04-10, planned in that field plus a random error, and the reference built from a plan."""

from __future__ import annotations

from datetime import UTC, datetime, timedelta
from pathlib import Path

import numpy as np
import pytest

import weather
from benchmarks.plans import table2_library
from planner.plan import plan_flight
from planner.simulation import (
    CorrelatedWindError,
    SimulationConfig,
    WindErrorSpec,
    check_flyable,
    from_trajectory,
    from_types,
    simulate,
    stack,
    violations,
)
from planner.simulation.advisory import check_plan
from planner.simulation.reference import TAS
from planner.units import DEG

DATA = Path(__file__).resolve().parents[2] / "data"
ENTRY = datetime(2019, 4, 10, 13, 0, tzinfo=UTC)


@pytest.fixture(scope="module")
def era5() -> weather.WindField:
    return weather.load(DATA / "weather" / "esgg_weather_190410.nc")


@pytest.fixture(scope="module")
def case(era5):  # type: ignore[no-untyped-def]
    forecast = CorrelatedWindError(era5, WindErrorSpec(sigma=3.0, seed=1, lat0=58.5, lon0=11.5))
    plan = plan_flight(
        table2_library(), "A320", ENTRY, forecast, sta=ENTRY + timedelta(seconds=1410)
    )
    return forecast, plan, from_trajectory(plan.trajectory, gate_index=plan.gate_index)


def test_reference_keeps_the_plans_times_and_is_flyable(case) -> None:  # type: ignore[no-untyped-def]
    _, plan, ref = case
    t0 = plan.trajectory.time[0]
    assert ref.end_time[0] == pytest.approx(plan.trajectory.time[-1] - t0, abs=0.01)
    assert ref.gate_time[0] == pytest.approx(plan.trajectory.time[plan.gate_index] - t0, abs=0.01)
    # rounded corners at 20 deg of bank (< 25 deg with the re-timing), within the 30 deg limit
    assert np.degrees(np.abs(ref.bank()).max()) < 25.0
    check_flyable(ref, np.array([30.0 * DEG]))
    # the plan's final starts at approach speed: its CAS drops ~50 m/s at the gate
    g = plan.gate_index
    assert plan.trajectory.cas[g - 1] - plan.trajectory.cas[g + 1] > 40.0
    # the reference slows down at 0.25 m/s^2 (plus what the wind's change along the path adds
    # to the airspeed at a steady ground-speed rate) and keeps the threshold time; the part
    # of the deceleration the entry->gate section cannot absorb puts it at the gate late
    m = int(ref.reached_end[0] / ref.dt)
    rate = np.diff(ref.column(TAS)[0, :m]) / ref.dt
    assert rate.min() > -0.35 and rate.max() < 0.35
    assert abs(ref.end_delay[0]) < 1e-3
    assert 5.0 < ref.gate_delay[0] < 20.0


def test_time_control_meets_the_sta_in_the_truth_wind(era5, case) -> None:  # type: ignore[no-untyped-def]
    forecast, _, ref = case
    cfg = SimulationConfig(time_control=(True, False), wind_estimator=False)
    res = simulate(stack([ref, ref]), from_types(["A320", "A320"]), era5, forecast, cfg)
    closed, open_ = res.end_time_error
    assert abs(closed) < 3.0
    assert abs(open_) > 2 * abs(closed)  # the speed schedule alone drifts with the wind error
    assert np.abs(res.cross_error).max() < 300.0
    assert np.abs(res.altitude_error).max() < 60.0
    assert np.all((res.fuel > 300.0) & (res.fuel < 2000.0))  # an A320 over ~190 km at 1 km
    assert np.isfinite(res.throttle).all() and (res.throttle >= 0).all()
    # the gate is passed late by the reference itself (the plan's speed drop at the gate
    # flown at 0.25 m/s^2), the threshold on time; figures pinned (regression)
    assert res.gate_time_error[0] == pytest.approx(ref.gate_delay[0], abs=1.0)
    assert res.end_time_error == pytest.approx([0.7388303639984315, 20.34285185112026], abs=1e-6)
    assert res.gate_time_error == pytest.approx([12.149625722778183, 26.711597173487462], abs=1e-6)
    assert res.fuel == pytest.approx([858.7597583564243, 862.6732489435649], abs=1e-6)
    assert res.steps == 1441


def test_violations_name_time_and_quantity(case) -> None:  # type: ignore[no-untyped-def]
    _, _, ref = case
    bad = violations(ref, np.array([10.0 * DEG]), tas_max=np.array([100.0]))
    kinds = {v.quantity for v in bad}
    assert kinds == {"bank", "airspeed"}
    assert all(0.0 <= v.time <= ref.end_time[0] for v in bad)
    assert "deg of bank" in next(v for v in bad if v.quantity == "bank").message()


def test_advisory_names_a_gate_time_the_aircraft_cannot_meet(era5, case) -> None:  # type: ignore[no-untyped-def]
    forecast, plan, _ = case
    # the same flight planned for its gate time: the planner's speed drop at the gate cannot
    # be flown at the airspeed-rate limit without passing the gate late
    at_gate = plan_flight(table2_library(), "A320", ENTRY, forecast, sta_gate=plan.eta_gate)
    check = check_plan(at_gate, "A320", forecast, forecast)
    assert check.flyable is False
    assert check.reason is not None and "reaches the gate" in check.reason
    assert check.time_error is not None and check.time_error > 5.0
    assert check.meets_sta is False
    # for its runway STA the same plan is flown on time
    ok = check_plan(plan, "A320", forecast, forecast)
    assert ok.flyable is True and ok.meets_sta is True and ok.reason is None


def test_reference_without_a_gate_keeps_the_end_time(case) -> None:  # type: ignore[no-untyped-def]
    _, plan, _ = case
    ref = from_trajectory(plan.trajectory)  # no gate: the end is the only time to keep
    t0 = plan.trajectory.time[0]
    assert ref.gate_time[0] == ref.end_time[0] == pytest.approx(plan.trajectory.time[-1] - t0)
    assert abs(ref.reached_end[0] - ref.end_time[0]) < 1e-3
    m = int(ref.reached_end[0] / ref.dt)
    assert np.abs(np.diff(ref.column(TAS)[0, :m])).max() / ref.dt < 0.35
