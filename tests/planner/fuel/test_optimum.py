"""planner.fuel.optimum: GD's decomposed minimum-fuel flight (eqs. 4, 8-10) on openap."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from planner.errors import InfeasibleTimeError, PlannerError
from planner.fuel.model import energy_model, specific_energy
from planner.fuel.optimum import MinFuelProblem, default_limits, reachable_window, solve
from planner.fuel.wind import RouteWind

M = energy_model("A320")


def _problem(rng: float = 1000e3, wind: float = 0.0, mass: float = 65000.0) -> MinFuelProblem:
    return MinFuelProblem(M, mass, rng, default_limits(M), RouteWind.uniform(along=wind))


@pytest.fixture(scope="module")
def free():
    return solve(_problem())


def test_free_flight_meets_the_range_and_reports_its_parts(free):
    assert free.lambda_t == 0.0
    assert free.distance[-1] == pytest.approx(1000e3)
    assert np.all(np.diff(free.distance) >= -1e-6)
    assert np.all(np.diff(free.t) >= -1e-6)
    assert free.fuel == pytest.approx(free.climb_fuel + free.cruise_fuel + free.descent_fuel)
    assert free.time == pytest.approx(free.climb_time + free.cruise_time + free.descent_time)
    assert free.mass[0] - free.mass[-1] == pytest.approx(free.fuel)
    # lambda_x = -min (f + lambda_t)/V_g (eq. 10): the cruise costs |lambda_x| kg per metre
    assert free.lambda_x == pytest.approx(
        -free.cruise_fuel / (free.top_of_descent - free.top_of_climb), rel=0.02
    )
    assert free.window[0] < free.time < free.window[1]
    # an airliner's figures: 0.5-1.2 kg/s on average, cruising at Mach 0.7-0.82, FL300+
    assert 0.5 < free.fuel / free.time < 1.2
    assert 0.7 < free.cruise_mach <= M.mmo + 1e-9
    assert free.cruise_altitude > 9000.0


def test_required_time_is_met_and_the_free_flight_is_the_cheapest(free):
    lo, hi = free.window
    fuels = []
    for t in np.linspace(lo + 60, hi - 60, 5):
        r = solve(_problem(), required_time=float(t))
        assert r.time == pytest.approx(t, abs=1.0)
        assert r.time_error == 0.0
        fuels.append(r.fuel)
        assert r.fuel >= free.fuel * (1 - 2e-3)  # lambda_t = 0 is the minimum of fuel(T)
    # faster than free needs a positive time price, slower a negative one
    assert solve(_problem(), required_time=lo + 60).lambda_t > 0
    assert solve(_problem(), required_time=hi - 60).lambda_t < 0


def test_time_outside_the_window_raises_with_the_window(free):
    with pytest.raises(InfeasibleTimeError) as e:
        solve(_problem(), required_time=free.window[0] - 600)
    w = e.value.extra["window"]
    assert w["earliest_s"] < w["latest_s"]
    assert e.value.loc == ("required_time_s",)
    assert reachable_window(_problem())[0] == pytest.approx(w["earliest_s"])


def test_tail_wind_saves_fuel_and_time(free):
    tail = solve(_problem(wind=25.0))
    head = solve(_problem(wind=-25.0))
    assert tail.fuel < free.fuel < head.fuel
    assert tail.time < free.time < head.time


def test_short_flight_without_cruise_fills_the_range():
    r = solve(_problem(rng=250e3))
    assert r.cruise_time == pytest.approx(0.0, abs=1e-6)
    assert r.distance[-1] == pytest.approx(250e3)
    assert r.altitude.max() < M.ceiling


def test_bad_inputs_are_planner_errors():
    with pytest.raises(PlannerError):
        _problem(mass=1e6)
    with pytest.raises(PlannerError):
        _problem(rng=-1.0)
    with pytest.raises(PlannerError):
        solve(_problem(), required_time=5000.0, lambda_t=0.1)


@settings(max_examples=8, deadline=None)
@given(st.floats(400e3, 1600e3), st.floats(-20.0, 20.0))
def test_profile_invariants(rng, wind):
    r = solve(_problem(rng=rng, wind=wind))
    assert r.distance[-1] == pytest.approx(rng)
    assert np.all(np.isfinite(r.altitude)) and np.all(r.altitude <= M.ceiling + 1e-6)
    assert np.all(np.diff(r.mass) <= 1e-9)
    e = specific_energy(r.altitude, r.tas)
    assert np.all(e <= specific_energy(M.ceiling, M.mmo * 295.1) + 1.0)


def test_flight_keeps_between_its_end_altitudes_floor_and_the_altitude_limit():
    lim = default_limits(M)
    low = type(lim)(lim.mach_min, lim.mach_max, lim.altitude_min, 9000.0)
    p = MinFuelProblem(M, 65000.0, 800e3, low, initial_altitude=900.0, final_altitude=600.0)
    r = solve(p)
    assert r.altitude.max() <= 9000.0 + 1e-6  # GD's given flight level (h_max1)
    assert r.altitude.min() >= 600.0 - 1e-6  # GD's h_min1: no dip below the lower end state
    assert r.cruise_altitude <= 9000.0 + 1e-6


@settings(max_examples=10, deadline=None)
@given(st.floats(0.02, 0.95))
def test_any_time_in_the_window_is_met_exactly(share):
    # the grids make the flight time a staircase of lambda_t; the mix of the programmes on
    # either side of a step meets any time (range and fuel stay consistent)
    p = _problem(rng=600e3)
    lo, hi = solve(p).window
    t = lo + share * (hi - lo)
    r = solve(p, required_time=t)
    assert r.time == pytest.approx(t, abs=1e-3)
    assert r.distance[-1] == pytest.approx(600e3)
    assert r.fuel == pytest.approx(r.climb_fuel + r.cruise_fuel + r.descent_fuel)
    assert r.mass[0] - r.mass[-1] == pytest.approx(r.fuel, rel=1e-9)
