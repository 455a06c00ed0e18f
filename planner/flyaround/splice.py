"""Replace the blocked part of an approach path with a fly-around route (Grevtsov §5, used by
the planner when ``/v1/plans`` carries ``no_go_areas``)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import replace

import numpy as np

from planner.errors import FlyAroundError
from planner.flyaround.areas import GeoArea, project_areas
from planner.flyaround.choose import Criterion
from planner.flyaround.clearance import AreaSet, leg_distances
from planner.flyaround.frame import LocalFrame
from planner.flyaround.params import FlyAroundParams
from planner.flyaround.plan import plan_reroutes
from planner.paths import ApproachPath, PathWaypoint, Range, SpeedProfile
from planner.wind import WindProvider


def _lerp_range(a: Range, b: Range, f: float) -> Range:
    # Linear interpolation keeps min <= median <= max.
    return Range(
        a.min + f * (b.min - a.min),
        a.median + f * (b.median - a.median),
        a.max + f * (b.max - a.max),
    )


def _blocked_span(
    path: ApproachPath, areas: Sequence[GeoArea], safety: float
) -> tuple[int, int] | None:
    # Indices (a, b) of the waypoints around the blocked legs: a is the last waypoint before
    # the first blocked leg, b the first after the last one. Moving areas are tested at the
    # nominal times along the path (distance over median ground speed).
    frame = LocalFrame(path.waypoints[0].lat, path.waypoints[0].lon)
    x, y = frame.to_xy(path.lat, path.lon)
    pts = np.column_stack([x, y])
    aset = AreaSet.build(project_areas(frame, areas), safety)
    t = [0.0]
    for k in range(1, len(pts)):
        gs = max(
            1.0,
            0.5 * (path.waypoints[k - 1].groundspeed.median + path.waypoints[k].groundspeed.median),
        )
        t.append(t[-1] + float(np.hypot(*(pts[k] - pts[k - 1]))) / gs)
    blocked = [
        k
        for k in range(len(pts) - 1)
        if float(np.min(leg_distances(aset, pts[k], t[k], pts[k + 1], t[k + 1]), initial=math.inf))
        < safety
    ]
    if not blocked:
        return None
    return blocked[0], blocked[-1] + 1


def _shift_profile(
    profile: SpeedProfile, dtg_a: float, dtg_b: float, new_span: float
) -> SpeedProfile:
    # Stretch the replaced section [dtg_b, dtg_a] of the profile linearly to its new length and
    # shift everything before it; time to go is re-integrated (trapezoid on 1/groundspeed).
    d = profile.distance_to_go
    old_span = dtg_a - dtg_b
    scale = new_span / old_span if old_span > 0 else 1.0
    new_d = np.where(
        d <= dtg_b, d, np.where(d >= dtg_a, d + new_span - old_span, dtg_b + (d - dtg_b) * scale)
    )
    gs = profile.groundspeed
    inv = 1.0 / np.maximum(gs, 1.0)
    # distance_to_go decreases along the arrays, time_to_go is 0 at the end.
    seg = 0.5 * (inv[:-1] + inv[1:]) * (new_d[:-1] - new_d[1:])
    ttg = np.concatenate([np.cumsum(seg[::-1])[::-1], [0.0]])
    return SpeedProfile(new_d, gs.copy(), ttg)


def splice_path(
    path: ApproachPath,
    areas: Sequence[GeoArea],
    params: FlyAroundParams,
    criterion: Criterion | str = Criterion.SHORTEST,
    wind: WindProvider | None = None,
) -> ApproachPath:
    """``path`` with its blocked legs replaced by the chosen fly-around route (Grevtsov §5).

    The route runs from the last waypoint before the first leg closer than
    ``params.safety_distance`` [m] to an area, to the first waypoint after the last such leg;
    the new waypoints (named ``FA1``, ``FA2``, ...) get altitude and ground-speed ranges
    interpolated along the route between those two; distances to go, the nominal time and the
    speed profile are stretched by the change of length. An unblocked path is returned as is.
    Raises :class:`FlyAroundError` when no route exists.
    """
    span = _blocked_span(path, areas, params.safety_distance)
    if span is None:
        return path
    a, b = span
    wa, wb = path.waypoints[a], path.waypoints[b]
    track = None
    if a > 0:
        prev = path.waypoints[a - 1]
        prev_frame = LocalFrame(prev.lat, prev.lon)
        x, y = prev_frame.to_xy(wa.lat, wa.lon)
        track = math.atan2(float(x), float(y))
    res = plan_reroutes((wa.lat, wa.lon), (wb.lat, wb.lon), areas, params, criterion, wind, track)
    if res.chosen_index is None:
        raise FlyAroundError(
            f"no fly-around route between waypoints {a} and {b} of path {path.id}",
            loc=("no_go_areas",),
        )
    route = res.routes[res.chosen_index]
    local = res.local.routes[res.chosen_index]
    legs = np.hypot(*np.diff(local.points, axis=0).T)
    along = np.concatenate([[0.0], np.cumsum(legs)])
    new_span = float(along[-1])
    old_span = wa.distance_to_go - wb.distance_to_go
    delta = new_span - old_span
    new_wps: list[PathWaypoint] = []
    for k in range(1, len(route.lat) - 1):
        f = float(along[k] / new_span)
        new_wps.append(
            PathWaypoint(
                float(route.lat[k]),
                float(route.lon[k]),
                _lerp_range(wa.altitude, wb.altitude, f),
                _lerp_range(wa.groundspeed, wb.groundspeed, f),
                wb.distance_to_go + new_span - float(along[k]),
                name=f"FA{k}",
            )
        )
    before = [replace(w, distance_to_go=w.distance_to_go + delta) for w in path.waypoints[: a + 1]]
    waypoints = (*before, *new_wps, *path.waypoints[b:])
    gs_mean = max(1.0, 0.5 * (wa.groundspeed.median + wb.groundspeed.median))
    profile = (
        _shift_profile(path.speed_profile, wa.distance_to_go, wb.distance_to_go, new_span)
        if path.speed_profile is not None
        else None
    )
    nominal = (
        float(profile.time_to_go[0]) if profile is not None else path.nominal_time + delta / gs_mean
    )
    return replace(
        path,
        waypoints=waypoints,
        distance=path.distance + delta,
        nominal_time=nominal,
        speed_profile=profile,
    )
