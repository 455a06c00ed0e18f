"""planner.fuel.suboptimal: GD §3's law flown on a point mass stays near the optimum."""

from __future__ import annotations

import numpy as np
import pytest

from planner.fuel.model import energy_model
from planner.fuel.optimum import MinFuelProblem, default_limits, solve
from planner.fuel.suboptimal import calibrated_offset, fly, physics_tables

M = energy_model("A320")
P = MinFuelProblem(M, 65000.0, 900e3, default_limits(M))


def test_law_flies_climb_cruise_descent_close_to_the_optimum():
    opt = solve(P)
    off = calibrated_offset(P, 0.0)
    f = fly(P, 0.0, descent_offset=off)
    assert f.distance[-1] == pytest.approx(P.range, abs=300.0)  # one 1-s step
    assert set(np.unique(f.phase)) == {0.0, 1.0, 2.0}
    assert np.all(np.diff(f.phase) >= 0)  # climb, then cruise, then descent
    assert f.level_distance < 5e3  # the calibrated descent ends at the range
    # the law is a sub-optimal control: it cannot beat the optimum by more than the energy
    # approximation's idealisation, nor lose much to it
    assert -0.5 < 100 * (f.fuel / opt.fuel - 1) < 2.0
    assert f.time == pytest.approx(opt.time, rel=0.03)
    assert abs(f.altitude.max() - opt.cruise_altitude) < 600.0


def test_tables_follow_openap():
    ph = physics_tables(M.model)
    for v, h in [(120.0, 1000.0), (230.0, 11000.0), (180.0, 6000.0)]:
        assert ph.max_thrust(v, h) == pytest.approx(float(M.max_thrust(v, h)), rel=2e-3)
        assert ph.drag(60000.0, v, h) == pytest.approx(float(M.drag(60000.0, v, h)), rel=1e-2)
    assert ph.fuel_flow(50e3) == pytest.approx(float(M.fuel_flow(50e3)), rel=1e-3)
