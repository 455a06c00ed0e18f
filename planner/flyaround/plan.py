"""The fly-around pipeline: validate, generate (§5.2, plus the visibility-graph safety net),
rectify (§5.3), check, measure, choose."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np
import shapely
from numpy.typing import NDArray

from planner.errors import FlyAroundError
from planner.flyaround.areas import Area, GeoArea, project_areas, validate_area
from planner.flyaround.choose import Criterion, choose
from planner.flyaround.clearance import AreaSet, leg_distances
from planner.flyaround.frame import LocalFrame
from planner.flyaround.params import FlyAroundParams
from planner.flyaround.rectify import leg_times, rectify, route_ok
from planner.flyaround.routes import generate_routes, turn_angle
from planner.flyaround.timing import CalmTimer, LegTimer, WindTimer
from planner.flyaround.visibility import visibility_route
from planner.wind import WindProvider

FloatArray = NDArray[np.float64]

RouteMethod = Literal["tangents", "visibility"]
"""How a route was generated: ``"tangents"``, the pseudo-waypoints of Grevtsov §5.2;
``"visibility"``, the shortest path over the safety zones' visibility graph (the safety net of
:mod:`planner.flyaround.visibility`)."""


@dataclass(frozen=True)
class LocalRoute:
    """A fly-around route in the local plane.

    ``points`` (n, 2) [m] from the origin to the destination, ``times`` (n,) [s] at each;
    ``length`` [m], ``time`` [s]; ``min_clearance`` [m]: least exact distance to any area over
    the whole route (inf without areas); ``n_turns`` intermediate waypoints, ``max_turn`` [rad];
    ``method`` how it was generated (:data:`RouteMethod`).
    """

    points: FloatArray
    times: FloatArray
    length: float
    time: float
    min_clearance: float
    n_turns: int
    max_turn: float
    method: RouteMethod = "tangents"


@dataclass(frozen=True)
class LocalPlan:
    """Result in the local plane: ``routes`` (the direct one first when clear),
    ``chosen_index`` (None when no route was found), the map ``bounds`` (xmin, ymin, xmax,
    ymax) [m] as finally extended, ``notes`` on repaired input, ``success`` and ``message``."""

    routes: tuple[LocalRoute, ...]
    chosen_index: int | None
    criterion: Criterion
    bounds: tuple[float, float, float, float]
    notes: tuple[str, ...]
    success: bool
    message: str
    expansions: int


def _measure(
    points: FloatArray, times: FloatArray, areas: AreaSet, method: RouteMethod
) -> LocalRoute:
    legs = np.hypot(*np.diff(points, axis=0).T)
    clearance = math.inf
    max_turn = 0.0
    for k in range(len(points) - 1):
        d = leg_distances(areas, points[k], float(times[k]), points[k + 1], float(times[k + 1]))
        if d.size:
            clearance = min(clearance, float(d.min()))
        if k > 0:
            turn = turn_angle(points[k] - points[k - 1], points[k], points[k + 1])
            max_turn = max(max_turn, turn)
    return LocalRoute(
        points,
        times,
        float(legs.sum()),
        float(times[-1]),
        clearance,
        len(points) - 2,
        max_turn,
        method,
    )


def _check_endpoint(name: str, p: FloatArray, areas: Sequence[Area], safety: float) -> None:
    pt = shapely.Point(p[0], p[1])
    for k, a in enumerate(areas):
        if name == "destination" and a.moving:
            continue  # where a moving area is at arrival depends on the route
        d = float(a.geometry.distance(pt))
        label = f"area {k}" + (f" ({a.name})" if a.name else "")
        if d == 0.0:
            raise FlyAroundError(
                f"the {name} lies inside no-go {label}", loc=(name,), extra={"area_index": k}
            )
        if d < safety:
            raise FlyAroundError(
                f"the {name} lies {d:.0f} m from no-go {label}, inside the safety distance "
                f"of {safety:.0f} m",
                loc=(name,),
                extra={"area_index": k},
            )


def _visibility_candidate(
    origin: FloatArray,
    destination: FloatArray,
    areas: Sequence[Area],
    params: FlyAroundParams,
    timer: LegTimer,
) -> tuple[FloatArray, FloatArray] | None:
    # The safety net of planner.flyaround.visibility: the §5.2 construction can miss a way
    # through a gap narrower than the corridor, so the true shortest path around the static
    # areas is added as one more candidate, within the same detour budget as the §5.2
    # branches. A static graph cannot say where a moving area will be (§5.4): moving areas
    # are left out of it, and the exact time-dependent check in plan_local keeps the route
    # only when they happen to leave it clear; with no static area there is nothing to add.
    static = [a.geometry for a in areas if not a.moving]
    if not static:
        return None
    pts = visibility_route(origin, destination, static, params.safety_distance)
    if pts is None:
        return None
    length = float(np.hypot(*np.diff(pts, axis=0).T).sum())
    if length > params.max_detour * float(np.hypot(*(destination - origin))):
        return None
    return pts, leg_times(pts, timer)


def _covering_bounds(
    bounds: tuple[float, float, float, float], step: float, routes: Sequence[LocalRoute]
) -> tuple[float, float, float, float]:
    # §5.1: the map is extended when a route leaves it. The §5.2 search extends its grid as it
    # goes; a visibility route around areas near the edge of a map given by the caller may
    # still leave it, so the reported map grows by whole grid steps to cover every route.
    xmin, ymin, xmax, ymax = bounds
    for r in routes:
        lo, hi = r.points.min(axis=0), r.points.max(axis=0)
        xmin -= step * math.ceil(max(0.0, xmin - float(lo[0])) / step)
        ymin -= step * math.ceil(max(0.0, ymin - float(lo[1])) / step)
        xmax += step * math.ceil(max(0.0, float(hi[0]) - xmax) / step)
        ymax += step * math.ceil(max(0.0, float(hi[1]) - ymax) / step)
    return xmin, ymin, xmax, ymax


def plan_local(
    origin: FloatArray,
    destination: FloatArray,
    areas: Sequence[Area],
    params: FlyAroundParams,
    criterion: Criterion | str = Criterion.SHORTEST,
    timer: LegTimer | None = None,
    initial_heading: FloatArray | None = None,
    map_bounds: tuple[float, float, float, float] | None = None,
) -> LocalPlan:
    """Every fly-around route from ``origin`` to ``destination`` [m] around ``areas``, each
    keeping ``params.safety_distance`` [m] exactly (Grevtsov §5.2-§5.4).

    The routes of the §5.2 tangent construction come first (the direct one first when clear);
    the shortest path around the static areas' safety zones follows (``method="visibility"``,
    see :mod:`planner.flyaround.visibility`) unless it duplicates one of them or a moving area
    blocks it. Every route is rectified (§5.3) and keeps the clearance exactly and turns at most
    ``params.max_turn``. ``timer`` gives leg times (default: constant ``params.speed``);
    ``initial_heading`` (a direction vector) constrains the first turn; ``map_bounds``
    (xmin, ymin, xmax, ymax) [m] fixes the map's initial extent (§5.1: the area observed from
    the aircraft; default: the end points and areas with a margin). Raises
    :class:`FlyAroundError` for an empty area, or an origin/destination inside (or within the
    safety distance of) an area.
    """
    origin = np.asarray(origin, dtype=np.float64)
    destination = np.asarray(destination, dtype=np.float64)
    checked: list[Area] = []
    notes: list[str] = []
    for k, a in enumerate(areas):
        fixed, note = validate_area(a, k)
        checked.append(fixed)
        if note:
            notes.append(note)
    _check_endpoint("origin", origin, checked, params.safety_distance)
    _check_endpoint("destination", destination, checked, params.safety_distance)
    aset = AreaSet.build(checked, params.safety_distance)
    timer = timer or CalmTimer(params.speed)
    cands = generate_routes(origin, destination, aset, params, timer, initial_heading, map_bounds)
    raw: list[tuple[FloatArray, FloatArray, RouteMethod]] = [
        (pts, times, "tangents") for pts, times in cands.routes
    ]
    net = _visibility_candidate(origin, destination, checked, params, timer)
    if net is not None:
        raw.append((net[0], net[1], "visibility"))
    routes: list[LocalRoute] = []
    for pts, times, method in raw:
        rp, rt = rectify(pts, times, aset, timer, params.max_turn, params.merge, initial_heading)
        # The §5.2 legs were checked as they were built; the visibility path was not, so it
        # must pass the same exact clearance and turn checks here (rectify falls back on the
        # unrectified route, which may itself break the 120° rule after an initial heading).
        if method == "visibility" and not route_ok(rp, rt, aset, params.max_turn, initial_heading):
            continue
        if any(
            len(r.points) == len(rp) and np.allclose(r.points, rp, atol=0.5 * params.grid_step)
            for r in routes
        ):
            continue
        routes.append(_measure(rp, rt, aset, method))
    crit = Criterion(criterion)
    idx = choose(routes, crit)
    msg = f"{len(routes)} route(s)" if routes else "no feasible fly-around route found"
    return LocalPlan(
        tuple(routes),
        idx,
        crit,
        _covering_bounds(cands.grid.bounds, params.grid_step, routes),
        tuple(notes),
        bool(routes),
        msg,
        cands.expansions,
    )


@dataclass(frozen=True)
class GeoRoute:
    """A fly-around route in WGS-84: ``lat``, ``lon`` [deg] of the waypoints, ``length`` [m],
    ``time`` [s], ``min_clearance`` [m] (inf without areas), ``n_turns``, ``max_turn`` [rad],
    ``method`` how it was generated (:data:`RouteMethod`)."""

    lat: FloatArray
    lon: FloatArray
    length: float
    time: float
    min_clearance: float
    n_turns: int
    max_turn: float
    method: RouteMethod = "tangents"


@dataclass(frozen=True)
class RerouteResult:
    """Fly-around routes (the direct one first when clear) and the chosen one's index
    (None when there is none); ``frame`` is the local plane the map was built in, ``local``
    the same result in that plane."""

    routes: tuple[GeoRoute, ...]
    chosen_index: int | None
    criterion: Criterion
    notes: tuple[str, ...]
    success: bool
    message: str
    frame: LocalFrame
    local: LocalPlan


def plan_reroutes(
    origin: tuple[float, float],
    destination: tuple[float, float],
    areas: Sequence[GeoArea],
    params: FlyAroundParams,
    criterion: Criterion | str = Criterion.SHORTEST,
    wind: WindProvider | None = None,
    initial_track: float | None = None,
) -> RerouteResult:
    """Fly-around routes between ``origin`` and ``destination`` (lat, lon) [deg] around
    WGS-84 ``areas`` (Grevtsov §5). The safety map lies in the plane tangent at the origin
    (§5.1). With ``wind``, ``params.speed`` is the true airspeed and times follow the wind
    triangle; ``initial_track`` [rad, clockwise from north] constrains the first turn."""
    frame = LocalFrame(origin[0], origin[1])
    local_areas = project_areas(frame, areas)
    ox, oy = frame.to_xy(origin[0], origin[1])
    dx, dy = frame.to_xy(destination[0], destination[1])
    timer: LegTimer | None = None
    if wind is not None:
        timer = WindTimer(params.speed, wind, frame, params.altitude, params.start_time)
    heading = None
    if initial_track is not None:
        heading = np.array([math.sin(initial_track), math.cos(initial_track)])
    plan = plan_local(
        np.array([float(ox), float(oy)]),
        np.array([float(dx), float(dy)]),
        local_areas,
        params,
        criterion,
        timer,
        heading,
    )
    geo = []
    for r in plan.routes:
        lat, lon = frame.to_latlon(r.points[:, 0], r.points[:, 1])
        geo.append(
            GeoRoute(lat, lon, r.length, r.time, r.min_clearance, r.n_turns, r.max_turn, r.method)
        )
    return RerouteResult(
        tuple(geo),
        plan.chosen_index,
        plan.criterion,
        plan.notes,
        plan.success,
        plan.message,
        frame,
        plan,
    )
