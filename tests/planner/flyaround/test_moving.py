"""Moving areas (Grevtsov §5.4), the Fig. 7 setting: a 200 km x 200 km map on a 2 km grid,
10 km dangerous proximity, an intruder crossing the aircraft's way (issue 8, acceptance 4)."""

from __future__ import annotations

import numpy as np
import shapely

from planner.flyaround import Area, FlyAroundParams, plan_local
from tests.planner.flyaround.helpers import KM, box_km

FIG7 = FlyAroundParams(
    safety_distance=10 * KM, corridor_width=6 * KM, grid_step=2 * KM, speed=230.0
)
ORIGIN = np.array([0.0, 100 * KM])
DEST = np.array([200 * KM, 100 * KM])
# The intruder starts 100 km south of the midpoint, flying north at our speed: on the direct
# line both reach the midpoint at the same time (100 km / 230 m/s = 435 s). Our layout; the
# paper gives only the map size, grid and proximity radius.
INTRUDER = Area(shapely.Point(100 * KM, 0.0), velocity=(0.0, 230.0), name="intruder")
# A weather cell drifting east at 15 m/s north of the way.
CELL = Area(box_km(60, 125, 30, 25), velocity=(15.0, -5.0), name="cell")


def _positions(points: np.ndarray, times: np.ndarray, t: np.ndarray) -> np.ndarray:
    # The aircraft flies each leg at constant speed between its waypoint times.
    return np.column_stack([np.interp(t, times, points[:, 0]), np.interp(t, times, points[:, 1])])


def _min_distance_to_intruder(points: np.ndarray, times: np.ndarray) -> float:
    t = np.arange(0.0, times[-1], 0.5)
    ac = _positions(points, times, t)
    intr = np.array([100 * KM, 0.0]) + np.outer(t, INTRUDER.velocity)
    return float(np.hypot(*(ac - intr).T).min())


def test_direct_route_would_meet_the_intruder() -> None:
    # Control: flown straight, the aircraft passes right over the intruder.
    direct = np.array([ORIGIN, DEST])
    times = np.array([0.0, 200 * KM / FIG7.speed])
    assert _min_distance_to_intruder(direct, times) < 1 * KM


def test_simulated_along_time_no_route_comes_within_10_km_of_the_intruder() -> None:
    plan = plan_local(ORIGIN, DEST, [INTRUDER, CELL], FIG7)
    assert plan.success
    for r in plan.routes:
        assert _min_distance_to_intruder(r.points, r.times) >= 10 * KM
        # The drifting cell too, where it is at each time, sampled every 0.5 s.
        t = np.arange(0.0, r.times[-1], 0.5)
        ac = _positions(r.points, r.times, t)
        d = [
            CELL.at(float(tk)).distance(shapely.Point(*p))
            for tk, p in zip(t[::20], ac[::20], strict=True)
        ]
        assert min(d) >= 10 * KM - 1e-6
        assert r.min_clearance >= 10 * KM - 1e-6
    # The map is about the paper's 200 km x 200 km (plus the corridor margin).
    xmin, ymin, xmax, ymax = plan.bounds
    assert xmax - xmin <= 300 * KM and ymax - ymin <= 300 * KM


def test_static_treatment_of_the_intruder_would_not_be_safe() -> None:
    # Planning as if the intruder stayed where it is now gives the straight line (it is 100 km
    # away), which the moving check shows to be unsafe: the time-dependent map is what helps.
    frozen = Area(INTRUDER.geometry, name="frozen")
    plan = plan_local(ORIGIN, DEST, [frozen], FIG7)
    first = plan.routes[0]
    assert len(first.points) == 2
    assert _min_distance_to_intruder(first.points, first.times) < 10 * KM
