"""Rectification of fly-around routes (Grevtsov §5.3).

Building each leg as if from a new start leaves dispensable waypoints and needless turns
(S-WP1-WP11 in Fig. 5). Rectification removes every intermediate waypoint whose bypassing leg is
clear, merges waypoints that are very close, and re-checks every leg; when the result fails a
check (a moving area met at the new, earlier times), the unrectified route is kept.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from planner.flyaround.clearance import AreaSet, leg_distances
from planner.flyaround.routes import turn_angle
from planner.flyaround.timing import LegTimer

FloatArray = NDArray[np.float64]


def leg_times(points: FloatArray, timer: LegTimer) -> FloatArray:
    """Time [s] at each waypoint of ``points`` (n, 2) [m], leaving the first at 0."""
    t = np.zeros(len(points))
    for k in range(1, len(points)):
        t[k] = timer(points[k - 1], points[k], float(t[k - 1]))
    return t


def route_ok(
    points: FloatArray,
    times: FloatArray,
    areas: AreaSet,
    max_turn: float,
    initial_heading: FloatArray | None = None,
) -> bool:
    """Whether every leg keeps ``areas.clearance`` [m] and no turn exceeds ``max_turn`` [rad]."""
    if not np.all(np.isfinite(times)):
        return False
    heading = initial_heading
    for k in range(len(points) - 1):
        p, q = points[k], points[k + 1]
        if turn_angle(heading, p, q) > max_turn + 1e-9:
            return False
        d = leg_distances(areas, p, float(times[k]), q, float(times[k + 1]))
        if d.size and float(d.min()) < areas.clearance:
            return False
        heading = q - p
    return True


def _shortcut(points: FloatArray, areas: AreaSet, timer: LegTimer) -> FloatArray:
    # Greedy: from each kept waypoint jump to the farthest one whose direct leg is clear.
    keep = [0]
    t = 0.0
    i = 0
    n = len(points)
    while i < n - 1:
        j_next = i + 1
        for j in range(n - 1, i + 1, -1):
            t_j = timer(points[i], points[j], t)
            d = leg_distances(areas, points[i], t, points[j], t_j)
            if not d.size or float(d.min()) >= areas.clearance:
                j_next = j
                break
        t = timer(points[i], points[j_next], t)
        keep.append(j_next)
        i = j_next
    return points[keep]


def _merge(
    points: FloatArray, areas: AreaSet, timer: LegTimer, merge_distance: float
) -> FloatArray:
    # Replace two close intermediate waypoints by their midpoint when both new legs are clear.
    pts = [p for p in points]
    k = 1
    while k < len(pts) - 2:
        if float(np.hypot(*(pts[k + 1] - pts[k]))) < merge_distance:
            trial = np.array([*pts[:k], 0.5 * (pts[k] + pts[k + 1]), *pts[k + 2 :]])
            times = leg_times(trial, timer)
            ok = all(
                float(np.min(leg_distances(areas, trial[m], times[m], trial[m + 1], times[m + 1])))
                >= areas.clearance
                for m in (k - 1, k)
            )
            if ok:
                pts = list(trial)
                continue
        k += 1
    return np.array(pts)


def _leg_clear(areas: AreaSet, p: FloatArray, t0: float, q: FloatArray, t1: float) -> bool:
    d = leg_distances(areas, p, t0, q, t1)
    return not d.size or float(d.min()) >= areas.clearance


def _pull(points: FloatArray, areas: AreaSet, timer: LegTimer, sweeps: int = 3) -> FloatArray:
    # Our addition to §5.3: pseudo-waypoints lie on the corridor's outer boundary, a corridor
    # width beyond the safety line; pulling each one towards the chord of its neighbours
    # (bisection on the fraction, keeping both legs clear) tightens the route onto the safety
    # line, as a taut string around the areas.
    pts = points.copy()
    for _ in range(sweeps):
        times = leg_times(pts, timer)
        moved = False
        for k in range(1, len(pts) - 1):
            mid = 0.5 * (pts[k - 1] + pts[k + 1])
            lo, hi = 0.0, 1.0
            for _ in range(6):
                lam = hi if lo == 0.0 and hi == 1.0 else 0.5 * (lo + hi)
                trial = pts[k] + lam * (mid - pts[k])
                t_k = timer(pts[k - 1], trial, float(times[k - 1]))
                t_n = timer(trial, pts[k + 1], t_k)
                if _leg_clear(areas, pts[k - 1], float(times[k - 1]), trial, t_k) and _leg_clear(
                    areas, trial, t_k, pts[k + 1], t_n
                ):
                    lo = lam
                    if lam == 1.0:
                        break
                else:
                    hi = lam
            if lo > 0.0:
                pts[k] = pts[k] + lo * (mid - pts[k])
                times[k] = timer(pts[k - 1], pts[k], float(times[k - 1]))
                moved = True
        if not moved:
            break
    return pts


def rectify(
    points: FloatArray,
    times: FloatArray,
    areas: AreaSet,
    timer: LegTimer,
    max_turn: float,
    merge_distance: float,
    initial_heading: FloatArray | None = None,
) -> tuple[FloatArray, FloatArray]:
    """Rectified route (Grevtsov §5.3): ``points`` (n, 2) [m] with ``times`` (n,) [s] ->
    fewer waypoints and their new times. ``merge_distance`` [m]; ``max_turn`` [rad]."""
    if len(points) <= 2 or len(areas) == 0:
        out = points[[0, -1]]
        return out, leg_times(out, timer)
    out = _shortcut(points, areas, timer)
    out = _shortcut(_pull(out, areas, timer), areas, timer)
    out = _merge(out, areas, timer, merge_distance)
    new_times = leg_times(out, timer)
    if route_ok(out, new_times, areas, max_turn, initial_heading):
        return out, new_times
    return points, times
