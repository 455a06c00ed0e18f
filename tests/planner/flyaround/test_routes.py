"""Route generation with pseudo-waypoints (Grevtsov §5.2), the paper's Fig. 5 setting."""

from __future__ import annotations

import math

import numpy as np
import shapely

from planner.flyaround import Area, FlyAroundParams, plan_local
from tests.planner.flyaround.helpers import KM, assert_route_invariants, box_km, poly_km, turns

# Fig. 5: safety distance 15 km on a 5 km grid (level 3), corridor 10 km (level 5).
FIG5 = FlyAroundParams(
    safety_distance=15 * KM, corridor_width=10 * KM, grid_step=5 * KM, speed=230.0
)
S = np.array([0.0, 0.0])
F = np.array([220 * KM, 0.0])
# Area 1 blocks the straight line S-F; it is concave (a pocket opens towards S). Area 2 lies
# where area 1's left (northern) fly-around meets it. Our own layout: the paper gives no
# coordinates for Fig. 5, only its settings.
AREA1 = Area(
    poly_km(
        [(90, -25), (130, -25), (130, 25), (90, 25), (90, 10), (110, 10), (110, -10), (90, -10)]
    ),
    name="1",
)
AREA2 = Area(box_km(10, 40, 40, 30), name="2")


def _y_at(points: np.ndarray, x: float) -> float:
    # Where the route crosses the vertical x (routes here run west to east once).
    cut = shapely.LineString(points).intersection(shapely.LineString([(x, -1e7), (x, 1e7)]))
    return float(shapely.get_coordinates(cut)[:, 1].mean())


def test_paper_levels() -> None:
    # §5.2: "nodes with the value 3 (15 km/5 km = 3)"; the corridor boundary passes value 5.
    assert FIG5.safety_level == 3
    assert FIG5.corridor_level == 5


def test_fig5_routes_around_area1_both_sides_and_area2_where_left_route_meets_it() -> None:
    plan = plan_local(S, F, [AREA1, AREA2], FIG5)
    assert plan.success
    assert_route_invariants(plan, S, F, [AREA1, AREA2], FIG5.safety_distance, FIG5.grid_step)
    at_area1 = [_y_at(r.points, 110 * KM) for r in plan.routes]
    left = [r for r, y in zip(plan.routes, at_area1, strict=True) if y > 25 * KM]
    right = [r for r, y in zip(plan.routes, at_area1, strict=True) if y < -25 * KM]
    assert left and right
    # Area 1's left route is blocked by area 2 (its straight tangent leg would cross it), so
    # the left routes go around area 2 both ways: between the areas (south of area 2, whose
    # bottom is y = 40 km) and north of it (its top is y = 70 km).
    at_area2 = [_y_at(r.points, 30 * KM) for r in left]
    assert any(y < 40 * KM for y in at_area2)
    assert any(y > 70 * KM for y in at_area2)
    # Each route keeps the exact safety distance (a bit more than the Δl/2 floor).
    assert all(r.min_clearance >= FIG5.safety_distance - 1e-6 for r in plan.routes)


def test_without_area2_the_left_route_is_direct_tangent() -> None:
    # Control for the test above: area 2 is what makes the left route bend around it.
    plan = plan_local(S, F, [AREA1], FIG5)
    left = [r for r in plan.routes if _y_at(r.points, 110 * KM) > 25 * KM]
    assert left and all(_y_at(r.points, 30 * KM) < 40 * KM for r in left)


def test_clear_direct_line_is_the_first_route() -> None:
    plan = plan_local(S, F, [Area(box_km(60, 40, 30, 30))], FIG5)
    assert len(plan.routes) == 1
    np.testing.assert_allclose(plan.routes[0].points, np.array([S, F]))
    assert plan.chosen_index == 0


def test_branch_turning_more_than_120_deg_is_abandoned() -> None:
    # The aircraft is inside the pocket of a U, heading into it (east): every way out starts
    # with a turn of more than 120°, so no route survives; without the initial heading the
    # same problem has routes, and none of them turns more than 120° at a waypoint.
    u = Area(
        poly_km([(0, 50), (100, 50), (100, -50), (0, -50), (0, -30), (70, -30), (70, 30), (0, 30)])
    )
    origin = np.array([20 * KM, 0.0])
    dest = np.array([160 * KM, 0.0])
    blocked = plan_local(origin, dest, [u], FIG5, initial_heading=np.array([1.0, 0.0]))
    assert not blocked.success and blocked.routes == ()
    free = plan_local(origin, dest, [u], FIG5)
    assert free.success
    for r in free.routes:
        assert max(turns(r.points)) <= math.radians(120.0) + 1e-9
    assert_route_invariants(free, origin, dest, [u], FIG5.safety_distance, FIG5.grid_step)
