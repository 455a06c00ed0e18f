"""The visibility-graph safety net beside the §5.2 routes (planner.flyaround.visibility)."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely

from planner.flyaround import Area, plan_local
from planner.flyaround.visibility import QUAD_SEGS, visibility_route, zone_radius
from tests.planner.flyaround.helpers import KM, assert_route_invariants, box_km, poly_km
from tests.planner.flyaround.test_moving import CELL, FIG7, INTRUDER
from tests.planner.flyaround.test_moving import DEST as DEST7
from tests.planner.flyaround.test_moving import ORIGIN as O7
from tests.planner.flyaround.test_optimality import visibility_shortest
from tests.planner.flyaround.test_properties import DEST, ORIGIN, PARAMS

SAFETY = PARAMS.safety_distance


def _length(points: np.ndarray) -> float:
    return float(np.hypot(*np.diff(points, axis=0).T).sum())


def test_zone_contour_keeps_the_clearance_everywhere() -> None:
    # The polygonal contour of radius zone_radius must lie outside the true 15 km offset
    # curve, chords included (a plain shapely buffer of 15 km dips inside it between its
    # vertices). Sampled every 100 m along the contour of a box, a star and a point.
    star = poly_km(
        [
            (100 + r * math.cos(a), 100 + r * math.sin(a))
            for a, r in zip(np.arange(10) * math.pi / 5, [20, 8] * 5, strict=True)
        ]
    )
    for geom in (box_km(80, 80, 40, 25), star, shapely.Point(100 * KM, 100 * KM)):
        zone = geom.buffer(zone_radius(SAFETY), quad_segs=QUAD_SEGS)
        samples = shapely.points(shapely.get_coordinates(shapely.segmentize(zone, 100.0)))
        d = shapely.distance(geom, samples)
        assert float(d.min()) >= SAFETY
        # ... and not much outside it: within the 1.1% bound of zone_radius's docstring.
        assert float(d.max()) <= zone_radius(SAFETY) + 1e-6 <= 1.012 * SAFETY
        plain = geom.buffer(SAFETY, quad_segs=QUAD_SEGS)
        inside = shapely.distance(
            geom, shapely.points(shapely.get_coordinates(shapely.segmentize(plain, 100.0)))
        )
        assert float(inside.min()) < SAFETY - 10.0  # the control: a plain buffer dips inside


def test_single_circle_matches_the_analytic_shortest_path() -> None:
    # A 20 km circle midway on the 200 km line, 15 km clearance: the shortest path is two
    # tangents to the 35 km circle and the arc between them,
    # 2 sqrt(L² - ρ²) + ρ (π - 2 acos(ρ / L)), L = 100 km, ρ = 35 km (plane geometry).
    circle = shapely.Point(100 * KM, 100 * KM).buffer(20 * KM, quad_segs=64)
    rho, half = 35 * KM, 100 * KM
    exact = 2 * math.sqrt(half**2 - rho**2) + rho * (math.pi - 2 * math.acos(rho / half))
    pts = visibility_route(ORIGIN, DEST, [circle], SAFETY)
    assert pts is not None
    assert exact <= _length(pts) <= 1.011 * exact
    plan = plan_local(ORIGIN, DEST, [Area(circle)], PARAMS)
    best = plan.routes[plan.chosen_index]
    assert best.method == "visibility"
    assert exact - 1.0 <= best.length <= 1.011 * exact
    assert best.min_clearance >= SAFETY


def test_channel_narrower_than_a_grid_step_is_found() -> None:
    # Two 40 km boxes whose safety zones leave a 2 km channel, narrower than the 5 km grid
    # step and far narrower than the 10 km corridor: no pseudo-waypoint of §5.2 lands in it,
    # so the tangent routes go round the outside (measured 1.29x the optimum); the
    # visibility route goes through the channel, keeping 15 km from both boxes exactly.
    lo, hi = box_km(60, 57, 40, 30), box_km(60, 119, 40, 30)
    areas = [Area(lo), Area(hi)]
    true = visibility_shortest(ORIGIN, DEST, [lo, hi], SAFETY)
    plan = plan_local(ORIGIN, DEST, areas, PARAMS)
    assert_route_invariants(plan, ORIGIN, DEST, areas, SAFETY, PARAMS.grid_step)
    tangents = [r.length for r in plan.routes if r.method == "tangents"]
    assert tangents and min(tangents) > 1.2 * true
    best = plan.routes[plan.chosen_index]
    assert best.method == "visibility"
    assert best.length <= 1.01 * true
    assert best.min_clearance >= SAFETY
    # Through the channel: between the boxes' zones (y = 102 to 104 km) at x = 80 km.
    cut = shapely.LineString(best.points).intersection(
        shapely.LineString([(80 * KM, 0.0), (80 * KM, 200 * KM)])
    )
    y = float(shapely.get_coordinates(cut)[:, 1].mean())
    assert 102 * KM <= y <= 104 * KM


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
    # §5.4: a static graph cannot say where a moving area will be, so no visibility route.
    plan = plan_local(O7, DEST7, [INTRUDER, CELL], FIG7)
    assert plan.success
    assert all(r.method == "tangents" for r in plan.routes)


def test_explicit_map_bounds_fix_the_map_size() -> None:
    # §5.1: the map may be given (the area observed from the aircraft); it is kept as given
    # when every route fits, and refused when it does not hold the end points.
    square = (0.0, 0.0, 200 * KM, 200 * KM)
    areas = [Area(box_km(80, 85, 40, 30))]
    plan = plan_local(ORIGIN, DEST, areas, PARAMS, map_bounds=square)
    assert plan.bounds == square
    assert_route_invariants(plan, ORIGIN, DEST, areas, SAFETY, PARAMS.grid_step)
    with pytest.raises(ValueError, match="origin"):
        plan_local(ORIGIN, DEST, areas, PARAMS, map_bounds=(10 * KM, 0.0, 200 * KM, 200 * KM))
