"""Speed profile (Erzberger eqs. 33–41), time windows and the speed-level iteration."""

from __future__ import annotations

import dataclasses
import itertools
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from planner.synthesis import (
    SpeedChangeRule,
    SynthesisParams,
    Waypoint,
    WaypointKind,
    WindProfile,
    reference_state,
    sample,
    synthesize,
)
from planner.synthesis.speed import arc_piece, straight_piece
from planner.units import DEG, FT, uv_from_wind
from planner.wind import SteadyWind
from tests.planner.synthesis.example import run, waypoints


def test_worked_example_meets_assigned_times():
    # Assigned 300 s at WP6 and 350 s at touchdown (Table 1); acceptance ±0.5 s, our
    # iteration tolerance is 0.01 s.
    res = run()
    assert res.feasible, res.diagnostics
    w6, w7 = res.time_windows
    assert (w6.waypoint_index, w7.waypoint_index) == (5, 6)
    assert w6.t_achieved == pytest.approx(300.0, abs=0.01)
    assert w7.t_achieved == pytest.approx(350.0, abs=0.01)
    assert res.commands[-1].t == pytest.approx(350.0, abs=0.01)


def test_worked_example_windows():
    # Tmax: printed 324/376 s (acceptance ±2 s). Tmin: the stated rules give ≈262/305 s, the
    # printed 252/295 s needs the extra within-leg rule (≈249/292 s), ERZBERGER_EXAMPLE.md;
    # acceptance windows [248, 264] and [291, 307].
    for rule, tmin6, tmin7 in [
        (SpeedChangeRule.ANYWHERE, 262.0, 305.0),
        (SpeedChangeRule.WITHIN_LEG, 249.3, 292.1),
    ]:
        w6, w7 = run(rule=rule).time_windows
        assert w6.t_max == pytest.approx(324.0, abs=2.0)
        assert w7.t_max == pytest.approx(376.0, abs=2.0)
        assert w6.t_min == pytest.approx(tmin6, abs=0.5)
        assert w7.t_min == pytest.approx(tmin7, abs=0.5)
        assert 248.0 <= w6.t_min <= 264.0
        assert 291.0 <= w7.t_min <= 307.0


def test_worked_example_speeds():
    # Table 2: Va on the WP3 leg 227.9-228.2 ft/s (±1 ft/s); Vg = Va - 25 ft/s on heading 0
    # (eq. 33); first row 110/135 ft/s; touchdown 85/110 ft/s.
    res = run()
    cruise = [c for c in res.commands if c.accel == 0.0 and 40.0 < c.t < 150.0]
    assert cruise
    for c in cruise:
        assert 227.9 - 1.0 <= c.airspeed / FT <= 228.2 + 1.0
    first, last = res.commands[0], res.commands[-1]
    assert (first.groundspeed / FT, first.airspeed / FT) == pytest.approx((110.0, 135.0), abs=1e-9)
    assert (last.groundspeed / FT, last.airspeed / FT) == pytest.approx((85.0, 110.0), abs=1e-6)
    # Row 6 (WP3, heading -166°): Vg = 227.8 + 25 cos 14° = 252.1 ft/s printed.
    row6 = min(res.commands, key=lambda c: math.hypot(c.x / FT - 15000.0, c.y / FT))
    assert row6.groundspeed / FT == pytest.approx(252.1, abs=1.0)
    # 17 command times, as the paper's table.
    assert len(res.commands) == 17


def test_worked_example_airspeed_in_range_and_rate_limited():
    res = run()
    wps = waypoints()
    states = sample(res, 0.25)
    lo = min(w.speed_min for w in wps)
    for a, b in itertools.pairwise(states):
        # |dVa/dt| <= 1.5 ft/s² up to the eq. 38 factor (1 + Vw cos ψw / Va) in turns.
        rate = abs(b.airspeed - a.airspeed) / (b.t - a.t)
        assert rate <= 1.5 * FT * (1.0 + 25.0 / 110.0) + 1e-9
    for s in states:
        assert lo - 1e-9 <= s.airspeed <= max(w.speed_max for w in wps) + 1e-9
    # On the final leg (after WP6) the airspeed is within WP6's range 110-135 ft/s.
    for s in states:
        if s.t > 300.0:
            assert 110.0 * FT - 1e-9 <= s.airspeed <= 135.0 * FT + 1e-9


def test_time_outside_window_is_reported_not_clipped():
    wps = waypoints()
    wps[5] = dataclasses.replace(wps[5], time=200.0)  # below Tmin ≈ 262 s
    res = run(wps)
    assert not res.feasible
    d = next(d for d in res.diagnostics if d.code == "time_outside_window")
    assert d.waypoint_indices == (5,)
    w6 = res.time_windows[0]
    assert w6.t_assigned == 200.0
    assert not w6.feasible
    assert w6.t_achieved == pytest.approx(w6.t_min_given_previous, abs=1e-9)
    assert w6.t_achieved > 250.0  # flown at the bound, the assigned time is not claimed


def test_straight_piece_eq37_against_kinematics():
    # Eq. 37 by hand: Vg0 = 100 - 10 = 90 m/s, a = 1, d = 1000 m:
    # t = -90 + sqrt(8100 + 2000) = 10.4988 s; Va1 = 110.4988 m/s.
    dt, v1 = straight_piece(100.0, -10.0, 1000.0, 1.0)
    assert dt == pytest.approx(-90.0 + math.sqrt(10100.0), rel=1e-12)
    assert v1 == pytest.approx(100.0 + dt, rel=1e-12)


def test_arc_piece_eq41_against_numerical_integration():
    # Eqs. 38-41 vs. scipy integrating dψw/dt = Vg/R with Va from eq. 38 (independent check).
    v0, w, psiw0, dpsi, radius, a = 80.0, 12.0, 0.4, 2.5, 1500.0, 0.7
    tau, v1 = arc_piece(v0, w, psiw0, dpsi, radius, a)

    def rhs(t, y):
        va = v0 + a * (1.0 + w * math.cos(y[0]) / v0) * t
        return [(va + w * math.cos(y[0])) / radius]

    sol = solve_ivp(
        rhs,
        (0.0, 200.0),
        [psiw0],
        rtol=1e-11,
        atol=1e-12,
        dense_output=True,
        events=lambda t, y: y[0] - (psiw0 + dpsi),
    )
    t_num = sol.t_events[0][0]
    assert tau == pytest.approx(t_num, abs=1e-6)
    assert v1 == pytest.approx(v0 + a * (1.0 + w * math.cos(psiw0 + dpsi) / v0) * t_num, abs=1e-6)


def test_wind_profile_taken_per_segment():
    # A profile equal to the steady wind at every altitude reproduces the steady result
    # exactly; a stronger headwind aloft makes the slowest profile slower.
    same = WindProfile((0.0, 1000.0), (25 * FT, 25 * FT), (0.0, 0.0))
    base = run()
    res = synthesize(
        waypoints(),
        initial_heading=0.0,
        final_heading=0.0,
        initial_airspeed=135 * FT,
        params=SynthesisParams(accel=1.5 * FT),
        wind=same,
    )
    assert res.time_windows[1].t_max == pytest.approx(base.time_windows[1].t_max, abs=1e-9)
    calm_low = WindProfile((0.0, 300.0, 600.0), (0.0, 0.0, 20.0), (0.0, 0.0, 180.0))
    res2 = synthesize(
        waypoints(),
        initial_heading=0.0,
        final_heading=0.0,
        initial_airspeed=135 * FT,
        params=SynthesisParams(accel=1.5 * FT),
        wind=calm_low,
    )
    assert res2.segments
    winds = {round(sg.wind_x, 6) for sg in res2.segments}
    assert len(winds) > 1  # the wind differs between segments at different altitudes


# --- property tests: random feasible routes, re-flown numerically ---------------------------


@st.composite
def timed_routes(draw):
    n = draw(st.integers(3, 6))
    r = draw(st.floats(1000.0, 2500.0))
    x, y, heading = 0.0, 0.0, draw(st.floats(-math.pi, math.pi))
    pts = [(x, y)]
    for _ in range(n - 1):
        length = draw(st.floats(5.0, 9.0)) * r
        heading += draw(st.floats(-100.0, 100.0)) * DEG
        x, y = x + length * math.cos(heading), y + length * math.sin(heading)
        pts.append((x, y))
    kinds = (
        [WaypointKind.INITIAL]
        + [
            draw(st.sampled_from([WaypointKind.ORDINARY, WaypointKind.FINAL_HEADING]))
            for _ in range(n - 2)
        ]
        + [WaypointKind.FINAL_HEADING]
    )
    wps = []
    for (px, py), k in zip(pts, kinds, strict=True):
        vmin = draw(st.floats(60.0, 110.0))
        vmax = vmin + draw(st.floats(0.0, 40.0))
        wps.append(Waypoint(px, py, draw(st.floats(300.0, 1500.0)), k, vmin, vmax, r))
    wind = uv_from_wind(draw(st.floats(0.0, 12.0)), draw(st.floats(0.0, 360.0)))
    frac = draw(st.floats(0.05, 0.95))
    mid = draw(
        st.sampled_from(
            [i for i, k in enumerate(kinds) if k is WaypointKind.FINAL_HEADING and 0 < i < n - 1]
            or [None]
        )
    )
    return wps, draw(st.floats(-math.pi, math.pi)), heading, wind, frac, mid


def _synth(wps, h0, hf, wind, v0):
    return synthesize(
        wps,
        initial_heading=h0,
        final_heading=hf,
        initial_airspeed=v0,
        params=SynthesisParams(accel=0.8, fpa_min=-0.5, fpa_max=0.5),
        wind=SteadyWind(*wind),
    )


def _with_times(route):
    """Assign times inside the windows: probe with impossible times, then pick inside."""
    wps, h0, hf, wind, frac, mid = route
    v0 = wps[0].speed_min
    wps = list(wps)
    for idx in [i for i in (mid, len(wps) - 1) if i is not None]:
        wps[idx] = dataclasses.replace(wps[idx], time=1e7)
        probe = _synth(wps, h0, hf, wind, v0)
        if not probe.segments:
            return None, None
        win = next(w for w in probe.time_windows if w.waypoint_index == idx)
        t = win.t_min_given_previous + frac * (win.t_max_given_previous - win.t_min_given_previous)
        wps[idx] = dataclasses.replace(wps[idx], time=t)
    return wps, _synth(wps, h0, hf, wind, v0)


def _refly(res, wind):
    """Integrate x, y, heading and airspeed with solve_ivp under the command table's controls
    (eq. 38 airspeed law in turns), continuing the state across commands."""
    wx_, wy_ = wind  # east/north = +y/+x in the frame without a runway (x is north)
    wx, wy = wy_, wx_
    wspeed, theta = math.hypot(wx, wy), math.atan2(wy, wx)
    c0 = res.commands[0]
    y = np.array([c0.x, c0.y, c0.heading, c0.airspeed])
    errs = []
    for c, nxt in zip(res.commands, res.commands[1:], strict=False):
        errs.append(math.hypot(y[0] - c.x, y[1] - c.y))
        sign = 0 if c.turn is None else (1 if c.turn == "right" else -1)
        v0, t0 = y[3], c.t

        def rhs(t, s, c=c, sign=sign, v0=v0, t0=t0):
            psiw = s[2] - theta
            vg = s[3] + wspeed * math.cos(psiw)
            dpsi = sign * vg / c.turn_radius if sign else 0.0
            if sign:
                tau = t - t0
                dva = c.accel * (1 + wspeed * math.cos(psiw) / v0) - (
                    c.accel * tau * wspeed * math.sin(psiw) * dpsi / v0
                )
            else:
                dva = c.accel
            return [vg * math.cos(s[2]), vg * math.sin(s[2]), dpsi, dva]

        sol = solve_ivp(rhs, (c.t, nxt.t), y, rtol=1e-10, atol=1e-7)
        y = sol.y[:, -1]
    last = res.commands[-1]
    errs.append(math.hypot(y[0] - last.x, y[1] - last.y))
    return max(errs), y


@settings(
    max_examples=25,
    deadline=None,
    suppress_health_check=[HealthCheck.filter_too_much, HealthCheck.too_slow],
)
@given(timed_routes())
def test_random_routes_meet_times_and_refly(route):
    wps, res = _with_times(route)
    assume(res is not None and res.feasible)
    wind = route[3]
    # Tmin <= assigned <= Tmax, and met within 0.05 s.
    for w in res.time_windows:
        assert w.t_min_given_previous - 0.01 <= w.t_assigned <= w.t_max_given_previous + 0.01
        assert (
            w.t_min <= w.t_min_given_previous + 1e-6
            or w.waypoint_index != res.time_windows[0].waypoint_index
        )
        assert abs(w.t_achieved - w.t_assigned) <= 0.05
        # The reference state at the assigned time is at the waypoint's end of turn.
        st_ = reference_state(res, w.t_assigned)
        assert abs(st_.distance - res.leg_end_s[w.waypoint_index]) <= 0.05 * st_.groundspeed
    # Airspeed inside the active range: the hull of the ranges of the leg, the previous and
    # the next leg (speed changes run between neighbouring levels), plus the initial speed.
    for s in sample(res, 2.0):
        leg = next(k for k in range(1, len(wps)) if s.distance <= res.leg_end_s[k] + 1e-6)
        near = [wps[i] for i in range(max(0, leg - 2), min(len(wps), leg + 1))]
        lo = min([w.speed_min for w in near] + [wps[0].speed_min])
        hi = max(w.speed_max for w in near)
        assert lo - 1e-6 <= s.airspeed <= hi + 1e-6
    # Re-flying the command table numerically reproduces it within 1 ft.
    err, y_end = _refly(res, wind)
    assert err <= 1.0 * FT
    last = res.commands[-1]
    assert math.hypot(y_end[0] - wps[-1].x, y_end[1] - wps[-1].y) / last.groundspeed <= 0.05


def test_bank_angle_in_turns_and_limit():
    # The WP3 turn (left from 47.3° to -166°) is flown at constant airspeed; its largest ground
    # speed is at the end, Va + 25 cos 14° ft/s (wind towards 180°), so by hand
    # φ = atan(Vg² / (g R)) with R = 4000 ft.
    res = run()
    va = next(c.airspeed for c in res.commands if c.turn == "left" and c.t > 70.0)
    vg = va + 25.0 * FT * math.cos(14.0 * DEG)
    turn = next(t for t in res.turns if t.waypoint_index == 2)
    assert turn.max_bank == pytest.approx(math.atan(vg**2 / (9.80665 * 4000 * FT)), abs=0.2 * DEG)
    limited = synthesize(
        waypoints(),
        initial_heading=0.0,
        final_heading=0.0,
        initial_airspeed=135 * FT,
        params=SynthesisParams(accel=1.5 * FT, max_bank=20 * DEG),
        wind=SteadyWind(*uv_from_wind(25 * FT, 0.0)),
    )
    assert not limited.feasible
    assert any(
        d.code == "bank_exceeds_limit" and d.waypoint_indices == (2,) for d in limited.diagnostics
    )


def test_reference_state_is_continuous_at_command_times():
    # The analytic state just before each command time equals the row (eqs. 36, 38-40 in the
    # previous interval reach the next row's state).
    res = run()
    for c in res.commands[1:]:
        before = reference_state(res, c.t - 1e-7)
        assert math.hypot(before.x - c.x, before.y - c.y) < 1e-3
        assert before.airspeed == pytest.approx(c.airspeed, abs=1e-4)
        assert before.altitude == pytest.approx(c.altitude, abs=1e-3)
    states = sample(res, 10.0)
    assert [s.t for s in states[:3]] == [0.0, 10.0, 20.0]
    assert states[-1].t == pytest.approx(350.0, abs=0.01)


class _ShearByLatitude:
    """A test wind field: westerly wind growing northwards (u = 2 m/s per 0.01° of latitude
    north of 57.6°), to check that a WindProvider is read per segment through the frame."""

    def wind(self, lat, lon, altitude, time):
        lat = np.asarray(lat, dtype=float)
        return np.maximum(lat - 57.6, 0.0) * 200.0, np.zeros_like(lat)

    def temperature(self, lat, lon, altitude, time):
        return np.full(np.shape(lat), 288.15)


def test_wind_field_through_a_frame():
    from planner.errors import PlannerError
    from planner.synthesis import RunwayFrame

    frame = RunwayFrame(57.66, 12.28, 0.0)  # x north, y east
    res = synthesize(
        waypoints(),
        initial_heading=0.0,
        final_heading=0.0,
        initial_airspeed=135 * FT,
        params=SynthesisParams(accel=1.5 * FT),
        wind=_ShearByLatitude(),
        frame=frame,
        reference_time=1.8e9,
    )
    assert res.segments
    # A westerly (towards east = +y here) wind, stronger on segments further north (+x).
    north = max(res.segments, key=lambda s: s.x0)
    south = min(res.segments, key=lambda s: s.x0)
    assert north.wind_y > south.wind_y >= 0.0
    assert all(abs(s.wind_x) < 1e-9 for s in res.segments)
    with pytest.raises(PlannerError):
        synthesize(
            waypoints(),
            initial_heading=0.0,
            final_heading=0.0,
            initial_airspeed=135 * FT,
            params=SynthesisParams(accel=1.5 * FT),
            wind=_ShearByLatitude(),
        )


def test_wind_stronger_than_airspeed_is_a_diagnostic():
    # Eq. 32 / C2 = sqrt(Va² - Vw²) need Va > Vw: an initial airspeed below the wind speed
    # (25 ft/s here) is reported on the first leg, not raised.
    res = synthesize(
        waypoints(),
        initial_heading=0.0,
        final_heading=0.0,
        initial_airspeed=20 * FT,
        params=SynthesisParams(accel=1.5 * FT),
        wind=SteadyWind(*uv_from_wind(25 * FT, 0.0)),
    )
    assert not res.feasible
    assert res.diagnostics[-1].code == "wind_exceeds_airspeed"
    assert res.diagnostics[-1].waypoint_indices == (0, 1)


def test_untimed_legs_fly_the_free_level_or_the_last_solved_one():
    # No assigned time: every leg at params.free_speed_level (1.0 = fastest), so the touchdown
    # time equals the unconditional Tmin of the timed example (≈305 s, same rules).
    wps = [dataclasses.replace(w, time=None) for w in waypoints()]
    res = run(wps)
    assert res.feasible and res.time_windows == ()
    assert res.commands[-1].t == pytest.approx(run().time_windows[1].t_min, abs=1e-6)
    assert res.commands[-1].airspeed == pytest.approx(110 * FT, abs=1e-9)
    # Only WP6 timed: the last leg keeps WP6's interval level λ (both ranges are 110-135 ft/s,
    # so the WP6 row holds that level until the final deceleration to 110 ft/s).
    wps6 = waypoints()
    wps6[6] = dataclasses.replace(wps6[6], time=None)
    res6 = run(wps6)
    lam = res6.time_windows[0].speed_level
    last_leg = next(c for c in res6.commands if abs(c.t - 300.0) < 0.01)
    assert last_leg.accel == 0.0
    assert last_leg.airspeed == pytest.approx((110 + lam * 25) * FT, abs=1e-6)
