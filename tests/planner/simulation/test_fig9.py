"""E72 Fig. 9: a 360 deg circle (R = 1220 ft, 135 ft/s, 56.7 s) flown from two initial offsets,
and with an unestimated 5 kt wind error."""

from __future__ import annotations

import math

import numpy as np
import pytest

from planner.simulation import (
    InitialOffset,
    SimulationConfig,
    circle,
    simulate,
    stack,
    stol,
)
from planner.units import DEG, FT, uv_from_wind
from planner.wind import CALM, SteadyWind

# the two initial conditions used throughout (benchmarks/simulation.py draws them): 250 ft
# outside the circle converging at 10 deg; 200 ft behind, 250 ft inside, diverging at 10 deg
OFFSETS = InitialOffset(
    along=np.array([0.0, -200.0]) * FT,
    cross=np.array([-250.0, 250.0]) * FT,
    heading=np.array([10.0, -10.0]) * DEG,
)
DT = 0.1


def _circle():  # type: ignore[no-untyped-def]
    return circle(1220.0 * FT, 135.0 * FT, dt=DT)


def test_reference_is_the_papers_circle() -> None:
    ref = _circle()
    assert ref.end_time[0] == pytest.approx(56.7, abs=0.1)
    bank = np.degrees(ref.bank()[0, : int(50 / DT)])
    assert bank.min() == pytest.approx(24.9, abs=0.2)  # "a reference bank angle of 25 deg"


def test_locks_on_within_30_s() -> None:
    ref = _circle()
    res = simulate(
        stack([ref, ref]), stol(2), CALM, CALM, SimulationConfig(dt=DT, duration=56.7), OFFSETS
    )
    err = res.position_error() / FT
    assert err[:, 0].min() > 240.0  # they do start off the reference
    after = res.time >= 30.0
    assert err[:, after].max() < 50.0
    assert np.isfinite(err).all()


@pytest.mark.parametrize("direction", [0.0, 90.0, 225.0])
def test_unestimated_wind_error_leaves_an_error_of_the_papers_order(direction: float) -> None:
    ref = _circle()
    u, v = uv_from_wind(8.45 * FT, direction)
    res = simulate(ref, stol(1), SteadyWind(u, v), CALM, SimulationConfig(dt=DT, duration=56.7))
    final = res.position_error()[0, -1] / FT
    # E72: 180 ft; a proportional law leaves about dw / k_vx along track (211 ft)
    assert 100.0 < final < 260.0
    # the estimator removes it
    est = simulate(
        ref,
        stol(1),
        SteadyWind(u, v),
        CALM,
        SimulationConfig(dt=DT, duration=56.7, wind_estimator=True, estimator_time_constant=5.0),
    )
    assert est.position_error()[0, -1] / FT < 0.5 * final
    assert math.isfinite(final)
