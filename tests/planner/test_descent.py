"""Tests of the CAS - M* - CAS descent (planner.descent, Grevtsov & Dymchenko §4)."""

from __future__ import annotations

import numpy as np
import pytest

from planner.atmosphere import tas_to_cas, tas_to_mach
from planner.descent import (
    DescentConditions,
    default_mach_bounds,
    descent_profile,
    min_drag_cas,
    solve_descent,
    speed_law,
)
from planner.errors import OutOfEnvelopeError, PlannerError
from planner.performance import performance
from planner.units import FT, KT, NM


def a320(**kw: float) -> DescentConditions:
    p = performance("A320")
    args = {"cruise_altitude": 37000 * FT, "cruise_mach": 0.78, "end_altitude": 10000 * FT,
            "cas": 250 * KT, "mass": p.masses.typical_landing}  # fmt: skip
    args.update(kw)
    return DescentConditions(p, **args)


def test_descent_time_decreases_monotonically_with_mach() -> None:
    # Acceptance 6 (Grevtsov Fig. 3): T_des falls as M* rises
    c = a320()
    machs = np.linspace(0.44, 0.77, 12)
    times = np.array([descent_profile(c, float(m)).time for m in machs])
    assert np.all(np.diff(times) < 0.0)
    # the A320 figures, FL370 -> FL100 at 250 kt, reported in the closing note; here only
    # their order of magnitude: an idle descent of 27 000 ft takes 15-35 min
    assert 15 * 60 < times[-1] < times[0] < 35 * 60


def test_speed_law_shape() -> None:
    # CAS1 (minimum-drag) high up, then M*, then the end CAS: Mach constant in the middle
    c = a320()
    h = np.linspace(c.cruise_altitude, c.end_altitude, 400)
    v = speed_law(c, 0.6, h)
    m = tas_to_mach(v, h)
    c_cas = tas_to_cas(v, h)
    assert c_cas[0] == pytest.approx(min_drag_cas(c), rel=1e-6)
    assert c_cas[-1] == pytest.approx(250 * KT, rel=1e-6)
    assert np.any(np.abs(m - 0.6) < 1e-9)
    assert np.all(c_cas <= 250 * KT + 1e-6)


def test_tail_wind_adds_wind_times_time_to_range() -> None:
    # Grevtsov eqs. 1-3 are written in the air mass: a tail wind W leaves T_des unchanged
    # and adds W * T_des to R_des (x' = V_g = V + W).
    calm, tail = a320(), a320(wind_along=20.0)
    p0, p1 = descent_profile(calm, 0.7), descent_profile(tail, 0.7)
    assert p1.time == pytest.approx(p0.time, rel=1e-12)
    assert p1.distance - p0.distance == pytest.approx(20.0 * p0.time, rel=1e-9)


def test_eq24_solution_meets_required_time() -> None:
    # eq. 24: T_des(M*) + (R - R_des(M*)) / V_cr = T; pick T inside the window
    c = a320()
    r = 200 * NM
    lo, hi = default_mach_bounds(c)
    t_mid = 0.5 * sum(
        descent_profile(c, m).time + (r - descent_profile(c, m).distance) / c.cruise_groundspeed
        for m in (lo, hi)
    )
    s = solve_descent(c, required_time=t_mid, distance_to_go=r)
    assert s.success
    assert lo < s.mach < hi
    arrival = s.descent_time + (r - s.top_of_descent_distance) / c.cruise_groundspeed
    assert arrival == pytest.approx(t_mid, abs=0.5)
    assert s.arrival_window is not None
    assert s.arrival_window[0] <= t_mid <= s.arrival_window[1]
    assert s.window[0] < s.window[1]


def test_cruise_speed_correction_outside_window() -> None:
    c = a320()
    r = 200 * NM
    s_late = solve_descent(c, required_time=4000.0, distance_to_go=r)
    assert not s_late.success and "decrease" in s_late.message
    assert s_late.mach == pytest.approx(s_late.mach_min)
    # the corrected cruise speed closes the gap exactly
    t = s_late.descent_time + (r - s_late.top_of_descent_distance) / s_late.cruise_groundspeed
    assert t == pytest.approx(4000.0, abs=1e-6)
    assert s_late.cruise_speed_change < 0.0
    s_early = solve_descent(c, required_time=1700.0, distance_to_go=r)
    assert not s_early.success and s_early.cruise_speed_change > 0.0


def test_only_time_given_and_no_time() -> None:
    c = a320()
    s = solve_descent(c, required_time=21 * 60.0)
    assert s.success and s.descent_time == pytest.approx(21 * 60.0, abs=0.5)
    d = solve_descent(c)
    assert d.success and d.mach == pytest.approx(0.77)  # WRAP default descent Mach (A320)


def test_invalid_descents() -> None:
    with pytest.raises(PlannerError):
        a320(end_altitude=40000 * FT)
    with pytest.raises(PlannerError):
        descent_profile(a320(), 0.80)  # above the cruise Mach


@pytest.mark.parametrize("mass", [5e-324, 1000.0, 699999.0])
def test_mass_outside_the_type_range_is_refused(mass: float) -> None:
    # fuzz regression: 5e-324 kg overflowed n_xa = (P - D) / (m g) (descent.py, divide)
    with pytest.raises(OutOfEnvelopeError) as info:
        a320(mass=mass)
    assert info.value.loc == ("mass_kg",)
    assert info.value.extra["mass_range_kg"]["max"] == pytest.approx(78000.0)


def test_wind_leaving_no_ground_speed_is_refused() -> None:
    # a 150 m/s head wind against ~130 m/s TAS at FL100: R_des used to come out negative
    c = a320(wind_along=-150.0)
    with pytest.raises(PlannerError) as info:
        solve_descent(c, required_time=1900.0, distance_to_go=200 * NM)
    assert info.value.loc == ("wind",)
    with pytest.raises(PlannerError):
        descent_profile(a320(wind_cross=200.0), 0.7)  # cross wind above every airspeed
