"""Input validation of planner.synthesis.synthesize (core._validate): out-of-envelope values
are PlannerErrors naming the argument, never NaN or a crash further down."""

from __future__ import annotations

import dataclasses
import math

import pytest

from planner.errors import PlannerError
from planner.synthesis import SynthesisParams, synthesize
from planner.synthesis.model import ACCEL_MAX, ACCEL_MIN
from planner.units import FT, KT_S
from tests.planner.synthesis.example import run, waypoints


def _synth(accel: float = 1.5 * FT, wps: list | None = None):  # type: ignore[type-arg]
    return synthesize(
        wps or waypoints(),
        initial_heading=0.0,
        final_heading=0.0,
        initial_airspeed=135.0 * FT,
        params=SynthesisParams(accel=accel),
    )


@pytest.mark.parametrize("accel", [5e-324, 1e-6, 0.0, -1.0, 1e300, math.inf, math.nan])
def test_acceleration_outside_the_envelope_is_refused(accel: float) -> None:
    # fuzz regression: accel_kt_s 5e-324 gave NaN in the turn pieces (speed.py, eq. 39)
    with pytest.raises(PlannerError) as info:
        _synth(accel)
    assert info.value.loc == ("accel",)


def test_envelope_holds_the_api_range() -> None:
    # the API accepts 0.05..20 kt/s (app/schemas/trajectories.py): inside the library's range
    assert ACCEL_MIN <= 0.05 * KT_S and 20 * KT_S <= ACCEL_MAX
    for accel in (ACCEL_MIN, ACCEL_MAX):
        res = _synth(accel)
        assert res.segments  # a result (feasible or with diagnostics), not an error


@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("x", math.nan),
        ("y", math.inf),
        ("altitude", math.nan),
        ("speed_max", math.inf),
        ("time", math.nan),
        ("turn_radius", math.inf),
    ],
)
def test_non_finite_waypoint_values_are_refused(field: str, value: float) -> None:
    wps = waypoints()
    wps[5] = dataclasses.replace(wps[5], **{field: value})
    with pytest.raises(PlannerError) as info:
        _synth(wps=wps)
    assert info.value.loc is not None and info.value.loc[:2] == ("waypoints", 5)


def test_worked_example_still_valid() -> None:
    assert run().feasible
