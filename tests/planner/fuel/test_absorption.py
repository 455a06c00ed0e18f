"""planner.fuel.absorption: each mechanism's fuel and the cheapest mix within the windows."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from planner.errors import PlannerError
from planner.fuel.absorption import ArrivalSetting, advise, mechanisms


def test_curves_start_at_zero_and_are_convex():
    for c in mechanisms("A320", ArrivalSetting()).curves.values():
        assert c.time[0] == 0.0 and c.fuel[0] == 0.0
        assert c.window > 0
        if c.time.size > 2:
            slope = (c.fuel[1:] - c.fuel[:-1]) / (c.time[1:] - c.time[:-1])
            assert np.all(np.diff(slope) >= -1e-9)


@settings(max_examples=25, deadline=None)
@given(
    st.floats(0.0, 1800.0),
    st.floats(0.0, 600.0),
    st.floats(0.0, 300.0),
    st.sampled_from(["A320", "B738"]),
)
def test_advice_absorbs_the_delay_within_windows_and_is_cheapest(delay, speed, stretch, ac):
    hold = max(delay - speed - stretch, 0.0)
    a = advise(ac, delay, (speed, stretch, hold))
    assert sum(p.time for p in a.parts) == pytest.approx(delay, abs=1e-6)
    for p in a.parts:
        assert 0.0 < p.time <= a.windows[p.kind] + 1e-6
    assert sum(p.fuel for p in a.parts) == pytest.approx(a.fuel, abs=1e-6)
    # never dearer than holding it all (holding is always feasible), nor than the rule when
    # the rule's split is the same delay
    assert a.fuel <= a.holding_fuel + 1e-6
    if speed + stretch + hold == pytest.approx(delay):
        assert a.fuel <= a.rule_fuel + 1e-6
    assert len({p.kind for p in a.parts} & {"cruise_speed", "descent_mach"}) <= 1


def test_long_delays_end_in_holding_and_zero_delay_costs_nothing():
    assert advise("A320", 0.0).parts == ()
    a = advise("A320", 3600.0)
    assert any(p.kind == "holding" for p in a.parts)
    assert a.holding_fuel > 1000.0  # an hour's holding burns over a tonne


def test_bad_delay_or_type():
    with pytest.raises(PlannerError):
        advise("A320", -5.0)
    with pytest.raises(PlannerError):
        advise("ZZZZ", 60.0)


def test_the_costly_curves_are_shared_by_every_path_stretch_window():
    from planner.fuel import absorption

    absorption.prepare("A320")
    before = absorption._core.cache_info().misses
    a = advise("A320", 400.0, (0.0, 0.0, 400.0), ArrivalSetting(path_stretch_window=60.0))
    b = advise("A320", 400.0, (0.0, 0.0, 400.0), ArrivalSetting(path_stretch_window=300.0))
    assert absorption._core.cache_info().misses == before
    assert a.windows["path_stretch"] == 60.0 and b.windows["path_stretch"] == 300.0
    assert b.fuel <= a.fuel + 1e-9  # a wider window can only help
