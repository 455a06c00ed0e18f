"""Horizontal path (Erzberger eqs. 1–28) and altitude profile (eq. 29)."""

from __future__ import annotations

import dataclasses
import itertools
import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from planner.synthesis import Waypoint, WaypointKind
from planner.synthesis.geometry import build_path, min_turn_radius, position, turn_centre
from planner.units import DEG, FT
from tests.planner.synthesis.example import run, waypoints

# Table 2 of the paper (printed): row -> (x ft, y ft, heading deg) at command start.
ROW2 = (3249.6, 0.0, 0.0)  # start of the right turn at WP2
ROW3 = (6187.8, 1285.9, 47.3)  # end of that turn
ROW5 = (11091.6, 6594.7, 47.3)  # start of the left turn at WP3
ROW6 = (15000.0, 0.0, -166.0)  # WP3, end of the turn


def _rows_by_geometry():
    res = run()
    assert res.feasible, res.diagnostics
    out = {}
    for c in res.commands:
        out[(round(c.x / FT), round(c.y / FT))] = c
    return res


@pytest.mark.parametrize("row", [ROW2, ROW3, ROW5, ROW6])
def test_worked_example_turn_points(row):
    # Expected: printed Table 2 rows 2, 3, 5, 6 (unaffected by the paper's unconverged
    # iteration, ERZBERGER_EXAMPLE.md); tolerance 2 ft / 0.1° from the acceptance list.
    res = _rows_by_geometry()
    best = min(res.commands, key=lambda c: math.hypot(c.x / FT - row[0], c.y / FT - row[1]))
    assert math.hypot(best.x / FT - row[0], best.y / FT - row[1]) < 2.0
    assert abs(math.degrees(best.heading) - row[2]) < 0.1


def test_worked_example_flight_path_angles_and_altitudes():
    # Expected γ: printed Table 2 (6.2, 3.6, -2.0, -7.5 deg); WP altitudes at end of turns
    # (eq. 29 rule) exactly.
    res = run()
    fpa_by_leg = {sg.leg: math.degrees(sg.fpa) for sg in res.segments}
    assert fpa_by_leg[1] == pytest.approx(6.2, abs=0.1)
    assert fpa_by_leg[2] == pytest.approx(3.6, abs=0.1)
    assert fpa_by_leg[3] == pytest.approx(-2.0, abs=0.1)
    assert fpa_by_leg[6] == pytest.approx(-7.5, abs=0.1)
    wps = waypoints()
    for k in range(1, len(wps)):
        last = [sg for sg in res.segments if sg.leg == k][-1]
        h_end = last.h0 + last.length * math.tan(last.fpa)
        assert h_end == pytest.approx(wps[k].altitude, abs=1e-9)


def test_final_heading_turn_goes_the_way_of_the_nearer_centre():
    # WP3's left-turn centre (14032, 3881) ft is nearer WP2 than the right one (15968, -3881):
    # the paper prints "4000 l" for the turn ending at WP3.
    res = run()
    turn3 = next(t for t in res.turns if t.waypoint_index == 2)
    assert turn3.direction == "left"
    assert math.degrees(turn3.heading_change) == pytest.approx(-213.3, abs=0.1)


def test_min_turn_radius_eq1():
    # Eq. 1 by hand: (100 m/s)² / (9.80665 · tan 30°) = 1766.2 m.
    assert min_turn_radius(100.0, 30 * DEG) == pytest.approx(1766.2, abs=0.1)


def test_waypoint_close_to_previous_gives_too_close():
    # Acceptance: moving WP5 to within 1000 ft of WP4 -> "waypoints i and i+1 are too close".
    wps = waypoints()
    wps[4] = dataclasses.replace(wps[4], x=3000 * FT + 700 * FT, y=-3000 * FT + 600 * FT)
    res = run(wps)
    assert not res.feasible
    assert any({3, 4} <= set(d.waypoint_indices) for d in res.diagnostics), res.diagnostics
    assert "too close" in res.diagnostics[0].message


def test_overlapping_turns():
    # Shrinking the WP3 -> WP4 leg until the turns overlap: WP4 right next to WP3.
    wps = waypoints()
    wps[3] = dataclasses.replace(wps[3], x=14000 * FT, y=-1000 * FT)
    res = run(wps)
    assert not res.feasible
    d = res.diagnostics[0]
    assert d.code == "turns_overlap"
    assert d.waypoint_indices == (2, 3)


def test_previous_waypoint_inside_turn_circle():
    # WP5 placed 1000 ft from WP6, inside WP6's 1500 ft turn circle on the left side.
    wps = waypoints()
    wps[4] = dataclasses.replace(wps[4], x=-4500 * FT + 300 * FT, y=1000 * FT)
    res = run(wps)
    assert not res.feasible
    d = res.diagnostics[0]
    assert d.code == "inside_turn_circle"
    assert d.waypoint_indices == (4, 5)


def test_fpa_limit_reported():
    wps = waypoints()
    wps[1] = dataclasses.replace(wps[1], altitude=3000 * FT)  # 3000 ft in ~5550 ft: 28°
    res = run(wps)
    assert not res.feasible
    assert any(
        d.code == "fpa_out_of_range" and d.waypoint_indices == (0, 1) for d in res.diagnostics
    )


# Joints match to 10 µm: pieces shorter than 1e-6 m (or turns below 1e-12 rad) are dropped.
JOINT_TOL = 1e-5  # [m]


# --- property tests -------------------------------------------------------------------------


@st.composite
def routes(draw):
    """Waypoint chains with legs of 4–8 turn radii and heading changes up to 120°."""
    n = draw(st.integers(3, 7))
    r = draw(st.floats(800.0, 3000.0))
    x, y = 0.0, 0.0
    heading = draw(st.floats(-math.pi, math.pi))
    pts = [(x, y)]
    for _ in range(n - 1):
        length = draw(st.floats(4.0, 8.0)) * r
        heading += draw(st.floats(-120.0, 120.0)) * DEG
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
    wps = [
        Waypoint(px, py, 1000.0, k, 80.0, 120.0, r) for (px, py), k in zip(pts, kinds, strict=True)
    ]
    h0 = draw(st.floats(-math.pi, math.pi))
    hf = draw(st.floats(-math.pi, math.pi))
    return wps, h0, hf, r


@settings(max_examples=150, deadline=None)
@given(routes())
def test_path_is_continuous_and_arcs_have_their_radius(route):
    wps, h0, hf, r = route
    path = build_path(tuple(wps), tuple(w.turn_radius for w in wps), h0, hf)
    if path.diagnostics:
        # A generated chain may still be unflyable (e.g. a final-heading circle around the
        # previous waypoint); the diagnostic must then name existing waypoints.
        assert all(0 <= i < len(wps) for d in path.diagnostics for i in d.waypoint_indices)
        return
    segs = path.segments
    x, y, h = position(segs[0], 0.0)
    assert (x, y) == pytest.approx((wps[0].x, wps[0].y), abs=JOINT_TOL)
    assert math.cos(h - h0) == pytest.approx(1.0, abs=1e-9)
    for a, b in itertools.pairwise(segs):
        xa, ya, ha = position(a, a.length)
        assert (xa, ya) == pytest.approx((b.x0, b.y0), abs=JOINT_TOL)
        assert math.sin(ha - b.heading0) == pytest.approx(0.0, abs=1e-9)
        assert math.cos(ha - b.heading0) == pytest.approx(1.0, abs=1e-9)
        assert b.s0 == pytest.approx(a.s0 + a.length, abs=JOINT_TOL)
    for sg in segs:
        if sg.turn == 0.0:
            continue
        sign = 1 if sg.turn > 0 else -1
        assert sg.radius == r
        cx, cy = turn_centre(sg.x0, sg.y0, sg.heading0, sg.radius, sign)
        for f in (0.0, 0.3, 0.7, 1.0):
            px, py, _ = position(sg, f * sg.length)
            assert math.hypot(px - cx, py - cy) == pytest.approx(r, rel=1e-9)
    # The path ends at the last waypoint with the final heading; final-heading waypoints
    # are passed at the end of their turn.
    xe, ye, he = position(segs[-1], segs[-1].length)
    assert (xe, ye) == pytest.approx((wps[-1].x, wps[-1].y), abs=JOINT_TOL)
    assert math.cos(he - hf) == pytest.approx(1.0, abs=1e-9)
    for k, w in enumerate(wps):
        if k > 0 and w.kind is WaypointKind.FINAL_HEADING:
            s_end = path.leg_end_s[k]
            seg = next(sg for sg in segs if abs(sg.s0 + sg.length - s_end) < 1e-6)
            px, py, _ = position(seg, seg.length)
            assert (px, py) == pytest.approx((w.x, w.y), abs=JOINT_TOL)
