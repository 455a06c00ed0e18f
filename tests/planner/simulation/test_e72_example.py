"""The E72 worked example (Table 1/2) flown closed loop through its 25 ft/s headwind."""

from __future__ import annotations

import numpy as np
import pytest

from planner.simulation import (
    SimulationConfig,
    UniformWindError,
    from_synthesis,
    simulate,
    stack,
    stol,
)
from planner.units import FT, KT, uv_from_wind
from planner.wind import SteadyWind
from tests.planner.synthesis.example import run

DT = 0.5


@pytest.fixture(scope="module")
def reference():  # type: ignore[no-untyped-def]
    return from_synthesis(run(), dt=DT)


def _forecast() -> SteadyWind:
    return SteadyWind(*uv_from_wind(25.0 * FT, 0.0))


def test_touchdown_on_time_in_the_known_wind(reference) -> None:  # type: ignore[no-untyped-def]
    assert reference.end_time[0] == pytest.approx(350.0, abs=0.5)
    assert reference.gate_time[0] == pytest.approx(300.0, abs=0.5)  # WP6
    res = simulate(reference, stol(1), _forecast(), _forecast(), SimulationConfig(dt=DT))
    assert abs(res.end_time_error[0]) <= 0.5
    assert abs(res.gate_time_error[0]) <= 0.5
    assert np.abs(res.cross_error).max() < 100.0 * FT
    assert np.isfinite(res.position_error()).all()


def test_wind_estimate_error_with_and_without_time_control(reference) -> None:  # type: ignore[no-untyped-def]
    # 10 kt more headwind than the synthesis and the guidance believe
    du, dv = uv_from_wind(10.0 * KT, 0.0)
    truth = UniformWindError(_forecast(), du, dv)
    cfg = SimulationConfig(
        dt=DT, time_control=(True, False, True), wind_estimator=(False, False, True)
    )
    res = simulate(stack([reference] * 3), stol(3), truth, _forecast(), cfg)
    closed, open_, estimated = res.end_time_error
    assert open_ > 10.0  # flying the speed schedule into 10 kt more headwind: late
    # proportional time control leaves about dw / (k_vx * Vg) ~ 4-5 s at touchdown
    assert 0.0 < closed < 0.5 * open_
    assert abs(estimated) < 1.0
