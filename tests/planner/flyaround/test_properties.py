"""Property tests on random fields of convex and concave polygons (issue 8, acceptance 2)."""

from __future__ import annotations

import math

import numpy as np
import shapely
from hypothesis import HealthCheck, assume, event, given, settings
from hypothesis import strategies as st

from planner.flyaround import Area, FlyAroundParams, plan_local
from tests.planner.flyaround.helpers import KM, assert_route_invariants

PARAMS = FlyAroundParams(
    safety_distance=15 * KM, corridor_width=10 * KM, grid_step=5 * KM, speed=230.0
)
ORIGIN = np.array([0.0, 100 * KM])
DEST = np.array([200 * KM, 100 * KM])


@st.composite
def polygon(draw: st.DrawFn) -> shapely.Polygon:
    """A convex polygon (hull of random points) or a concave star, 5-30 km across, centred in
    the band of the 200 km x 200 km box around the direct line."""
    cx = draw(st.floats(40.0, 160.0)) * KM
    cy = draw(st.floats(50.0, 150.0)) * KM
    n = draw(st.integers(5, 10))
    radius = draw(st.floats(5.0, 30.0)) * KM
    angles = np.sort(np.array(draw(st.lists(st.floats(0, 2 * math.pi), min_size=n, max_size=n))))
    if draw(st.booleans()):
        pts = np.column_stack([cx + radius * np.cos(angles), cy + radius * np.sin(angles)])
        geom = shapely.MultiPoint(pts).convex_hull
    else:
        # Star: alternate long and short spokes at evenly spaced angles -> concave.
        k = np.arange(2 * n)
        r = np.where(k % 2 == 0, radius, radius * draw(st.floats(0.3, 0.7)))
        a = k * math.pi / n + draw(st.floats(0, math.pi))
        geom = shapely.Polygon(np.column_stack([cx + r * np.cos(a), cy + r * np.sin(a)]))
    assume(geom.geom_type == "Polygon" and geom.area > 1e6)
    return geom


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(polygon(), min_size=1, max_size=4))
def test_every_route_keeps_clearance_stays_in_map_and_turns_at_most_120(
    polys: list[shapely.Polygon],
) -> None:
    areas = [Area(p) for p in polys]
    for p in (ORIGIN, DEST):
        pt = shapely.Point(p)
        assume(all(a.geometry.distance(pt) > PARAMS.safety_distance for a in areas))
    plan = plan_local(ORIGIN, DEST, areas, PARAMS)
    event(f"{min(len(plan.routes), 3)} route(s) (3 = 3 or more)")
    assert_route_invariants(plan, ORIGIN, DEST, areas, PARAMS.safety_distance, PARAMS.grid_step)
    direct = shapely.LineString([ORIGIN, DEST])
    if all(a.geometry.distance(direct) >= PARAMS.safety_distance for a in areas):
        event("direct line clear")
        np.testing.assert_allclose(plan.routes[0].points, np.array([ORIGIN, DEST]))
    for r in plan.routes:
        # Reported figures agree with the geometry.
        seg = np.hypot(*np.diff(r.points, axis=0).T).sum()
        assert math.isclose(r.length, seg, rel_tol=1e-9)
        assert math.isclose(r.time, r.length / PARAMS.speed, rel_tol=1e-9)
    if plan.routes:
        assert plan.chosen_index == int(np.argmin([r.length for r in plan.routes]))
