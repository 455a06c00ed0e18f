"""The visibility-graph safety net beside the §5.2 routes (planner.flyaround.visibility)."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely

from planner.flyaround import Area, plan_local
from planner.flyaround.visibility import ARC_STEP, MARGIN, visibility_route
from tests.planner.flyaround.helpers import KM, assert_route_invariants, box_km, turns
from tests.planner.flyaround.test_moving import CELL, FIG7, INTRUDER
from tests.planner.flyaround.test_moving import DEST as DEST7
from tests.planner.flyaround.test_moving import ORIGIN as O7
from tests.planner.flyaround.test_optimality import visibility_shortest
from tests.planner.flyaround.test_properties import DEST, ORIGIN, PARAMS
from tests.planner.flyaround.test_routes import AREA1, FIG5, F, S

SAFETY = PARAMS.safety_distance


def _length(points: np.ndarray) -> float:
    return float(np.hypot(*np.diff(points, axis=0).T).sum())


def test_point_area_matches_the_analytic_shortest_path() -> None:
    # A static point area (another aircraft at rest) midway on the 200 km line, 15 km
    # clearance: the shortest path is two tangents to the 15 km circle and the arc between
    # them, 2 sqrt(L² - r²) + r (π - 2 acos(r / L)), L = 100 km (plane geometry). The route
    # flies the arc on tangent legs turning at most 10° each (0.25% longer than the arc).
    point = shapely.Point(100 * KM, 100 * KM)
    rad, half = SAFETY, 100 * KM
    exact = 2 * math.sqrt(half**2 - rad**2) + rad * (math.pi - 2 * math.acos(rad / half))
    pts = visibility_route(ORIGIN, DEST, [point], SAFETY)
    assert pts is not None
    assert exact <= _length(pts) <= 1.0025 * exact
    assert point.distance(shapely.LineString(pts)) >= SAFETY
    assert max(turns(pts)) <= ARC_STEP + 1e-9
    plan = plan_local(ORIGIN, DEST, [Area(point)], PARAMS)
    best = plan.routes[plan.chosen_index]
    assert best.method == "visibility"
    assert exact <= best.length <= 1.0025 * exact
    assert best.min_clearance >= SAFETY


def test_concave_area_route_is_tangent_to_its_safety_line() -> None:
    # Fig. 5's concave area 1 (a pocket towards S): the shortest way round keeps exactly the
    # safety distance (plus the 1 m margin) at its closest, and is no longer than the
    # independent polygonal reference allows.
    plan = plan_local(S, F, [AREA1], FIG5)
    best = plan.routes[plan.chosen_index]
    true = visibility_shortest(S, F, [AREA1.geometry], FIG5.safety_distance)
    assert best.method == "visibility"
    assert true <= best.length <= 1.003 * true
    assert FIG5.safety_distance <= best.min_clearance <= FIG5.safety_distance + MARGIN + 1.0


def test_channel_narrower_than_a_polygonal_buffer_excess_is_found() -> None:
    # Two 40 km boxes whose safety zones leave a 250 m channel: narrower than the 5 km grid
    # step (no pseudo-waypoint of §5.2 lands in it, the tangent routes go round the outside,
    # measured 1.29x the optimum), and narrower than twice the 164 m excess of a polygonal
    # 15 km buffer circumscribed at 8 segments per quadrant, which would close it. The
    # tangent graph of the exact safety contours flies through it, keeping 15 km from both.
    lo, hi = box_km(60, 57, 40, 30), box_km(60, 117.25, 40, 30)
    areas = [Area(lo), Area(hi)]
    true = visibility_shortest(ORIGIN, DEST, [lo, hi], SAFETY)
    plan = plan_local(ORIGIN, DEST, areas, PARAMS)
    assert_route_invariants(plan, ORIGIN, DEST, areas, SAFETY, PARAMS.grid_step)
    tangents = [r.length for r in plan.routes if r.method == "tangents"]
    assert tangents and min(tangents) > 1.2 * true
    best = plan.routes[plan.chosen_index]
    assert best.method == "visibility"
    assert best.length <= 1.001 * true
    assert best.min_clearance >= SAFETY
    # Through the channel: between the boxes' zones (y = 102 to 102.25 km) at x = 80 km.
    cut = shapely.LineString(best.points).intersection(
        shapely.LineString([(80 * KM, 0.0), (80 * KM, 200 * KM)])
    )
    y = float(shapely.get_coordinates(cut)[:, 1].mean())
    assert 102 * KM <= y <= 102.25 * KM


def test_closed_off_destination_has_no_visibility_route() -> None:
    # The destination sits in the middle of a ring-shaped area, 30 km from its inner edge:
    # no way in keeps 15 km, so there is no visibility route and no route at all.
    ring = shapely.Point(*DEST).buffer(60 * KM).difference(shapely.Point(*DEST).buffer(30 * KM))
    assert visibility_route(ORIGIN, DEST, [ring], SAFETY) is None
    plan = plan_local(ORIGIN, DEST, [Area(ring)], PARAMS)
    assert not plan.success and plan.routes == ()


def test_clear_direct_line_needs_no_extra_route() -> None:
    # With the direct line clear the visibility route is that line: one route, the direct one.
    area = box_km(60, 140, 30, 30)
    pts = visibility_route(ORIGIN, DEST, [area], SAFETY)
    assert pts is not None and len(pts) == 2
    plan = plan_local(ORIGIN, DEST, [Area(area)], PARAMS)
    assert len(plan.routes) == 1 and plan.routes[0].method == "tangents"


def test_moving_areas_are_left_to_the_time_dependent_map() -> None:
    # §5.4: a static graph cannot say where a moving area will be; with only moving areas
    # there is no visibility route, the §5.2-§5.4 routes answer alone.
    plan = plan_local(O7, DEST7, [INTRUDER, CELL], FIG7)
    assert plan.success
    assert all(r.method == "tangents" for r in plan.routes)


def test_static_and_moving_areas_visibility_route_checked_against_both() -> None:
    # A static box across the way and the Fig. 7 intruder: the visibility route is built
    # around the box only, then kept only if the exact time-dependent check clears it of the
    # intruder too (here it is: south of the box, the intruder crosses ahead of the aircraft).
    # Every route keeps 10 km from both, the intruder where it is when the aircraft passes.
    box = Area(box_km(60, 80, 30, 40), name="box")
    plan = plan_local(O7, DEST7, [box, INTRUDER], FIG7)
    assert plan.success
    assert plan.routes[plan.chosen_index].method == "visibility"
    assert all(r.min_clearance >= FIG7.safety_distance for r in plan.routes)
    for r in plan.routes:
        assert box.geometry.distance(shapely.LineString(r.points)) >= FIG7.safety_distance
        t = np.arange(0.0, r.times[-1], 0.5)
        ac = np.column_stack([np.interp(t, r.times, r.points[:, k]) for k in (0, 1)])
        intr = np.array([100 * KM, 0.0]) + np.outer(t, INTRUDER.velocity)
        assert float(np.hypot(*(ac - intr).T).min()) >= FIG7.safety_distance - 1.0


def test_explicit_map_bounds_fix_the_map_size() -> None:
    # §5.1: the map may be given (the area observed from the aircraft); it is kept as given
    # when every route fits, and refused when it does not hold the end points.
    square = (0.0, 0.0, 200 * KM, 200 * KM)
    areas = [Area(box_km(80, 85, 40, 30))]
    plan = plan_local(ORIGIN, DEST, areas, PARAMS, map_bounds=square)
    assert plan.bounds == square
    assert_route_invariants(plan, ORIGIN, DEST, areas, SAFETY, PARAMS.grid_step)
    # A map too tight for the way round: it grows (by whole grid steps) to hold every route.
    tight = (0.0, 75 * KM, 200 * KM, 125 * KM)
    plan = plan_local(ORIGIN, DEST, areas, PARAMS, map_bounds=tight)
    assert plan.success
    assert plan.bounds[1] < tight[1] or plan.bounds[3] > tight[3]
    assert_route_invariants(plan, ORIGIN, DEST, areas, SAFETY, PARAMS.grid_step)
    with pytest.raises(ValueError, match="origin"):
        plan_local(ORIGIN, DEST, areas, PARAMS, map_bounds=(10 * KM, 0.0, 200 * KM, 200 * KM))
