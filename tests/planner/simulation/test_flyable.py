"""Flyable plan references: the airspeed-rate envelope and the re-timing around the gate
(planner.simulation.flyable._envelope, _flyable_timing)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from planner.simulation.flyable import _envelope, _flyable_timing

ACCEL = 0.25


@settings(max_examples=60, deadline=None)
@given(
    st.lists(st.floats(30.0, 250.0), min_size=2, max_size=40),
    st.lists(st.floats(1.0, 2000.0), min_size=39, max_size=39),
    st.floats(0.05, 1.0),
)
def test_envelope_is_the_largest_profile_within_the_rate(
    speeds: list[float], steps: list[float], accel: float
) -> None:
    v = np.array(speeds)
    s = np.concatenate(([0.0], np.cumsum(steps[: v.size - 1])))
    out = _envelope(v, s, accel)
    assert np.all(out <= v + 1e-9)  # only ever lowered
    # v^2 changes by at most 2 a ds between neighbours: |dv/dt| <= a
    assert np.all(np.abs(np.diff(out**2)) <= 2 * accel * np.diff(s) * (1 + 1e-9) + 1e-6)
    # speeds already within the rate are kept, so applying it twice changes nothing
    assert np.allclose(_envelope(out, s, accel), out, rtol=1e-12, atol=1e-9)


def _plan(v_before: float, v_final: float, n: int = 301, gate: int = 200):
    """A level plan every 200 m: ``v_before`` [m/s] up to the gate, then ``v_final`` (the
    planner's step at the gate), in still air (CAS = TAS)."""
    s = np.arange(n) * 200.0
    tas = np.where(np.arange(n) < gate, v_before, v_final)
    seg = 0.5 * (tas[1:] + tas[:-1])
    t = np.concatenate(([0.0], np.cumsum(np.diff(s) / seg)))
    return s, t, tas, tas.copy(), np.zeros(n), gate


def test_a_step_at_the_gate_keeps_both_times_when_the_speeds_allow() -> None:
    s, t, tas, cas, wind, g = _plan(120.0, 80.0)
    tt, v = _flyable_timing(s, t, tas, cas, wind, ACCEL, g, cas_max=150.0)
    assert tt[g] == pytest.approx(t[g], abs=1e-3)
    assert tt[-1] == pytest.approx(t[-1], abs=1e-3)
    rate = np.diff(v) / np.diff(tt)
    assert rate.min() >= -ACCEL * 1.01
    assert v[g - 1] < 120.0 - 10.0  # slowing down before the gate
    assert v.max() > 120.0  # ... made up by flying the first section faster


def test_a_step_the_speeds_cannot_absorb_keeps_the_threshold_and_passes_the_gate_late() -> None:
    s, t, tas, cas, wind, g = _plan(120.0, 70.0)
    # no faster than the plan's own 120 m/s: the deceleration runs past the gate
    tt, v = _flyable_timing(s, t, tas, cas, wind, ACCEL, g, cas_max=None)
    assert v.max() <= 120.0 + 1e-6
    assert tt[-1] == pytest.approx(t[-1], abs=1e-3)
    late = tt[g] - t[g]
    assert late > 5.0
    rate = np.diff(v) / np.diff(tt)
    assert rate.min() >= -ACCEL * 1.01
    assert v[g] > 70.0 + 5.0  # still slowing down at the gate
