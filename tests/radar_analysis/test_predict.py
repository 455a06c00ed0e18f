"""radar_analysis.predict helpers: the flight's own speed on the final leg."""

from __future__ import annotations

import math

from hypothesis import given
from hypothesis import strategies as st

from planner.units import NM
from radar_analysis.predict import end_speed_factor
from radar_analysis.time_to_go import TimeToGoModel

MODEL = TimeToGoModel(speed_decay=20.0 * NM)


def test_near_the_end_the_flight_keeps_its_own_speed_far_out_the_flows() -> None:
    assert end_speed_factor(1.2, 0.0, MODEL) == 1.2
    assert math.isclose(end_speed_factor(1.2, 20.0 * NM, MODEL), 1.0 + 0.2 / math.e)
    assert abs(end_speed_factor(1.2, 200.0 * NM, MODEL) - 1.0) < 1e-4
    assert end_speed_factor(1.2, 5.0 * NM, TimeToGoModel(speed_decay=0.0)) == 1.0
    assert end_speed_factor(float("nan"), 5.0 * NM, MODEL) == 1.0


@given(rho=st.floats(0.7, 1.4), d1=st.floats(0.0, 1e5), d2=st.floats(0.0, 1e5))
def test_the_factor_lies_between_the_flights_ratio_and_one_and_fades_with_distance(
    rho: float, d1: float, d2: float
) -> None:
    f1, f2 = end_speed_factor(rho, d1, MODEL), end_speed_factor(rho, d2, MODEL)
    assert min(rho, 1.0) - 1e-12 <= f1 <= max(rho, 1.0) + 1e-12
    if d1 <= d2:
        assert abs(f1 - 1.0) >= abs(f2 - 1.0) - 1e-12
