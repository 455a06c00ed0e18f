"""Generation of every feasible fly-around route with pseudo-waypoints (Grevtsov §5.2).

From the current point, tangents are drawn to the safety line (the nodes of level
``safety_level``) around the area blocking the way; at each contact point the normal to the
tangent is followed outwards to the corridor's outer boundary (level ``corridor_level``), which
gives a pseudo-waypoint. A leg to it that is blocked by another area is replaced by the tangents
around that area, from the same point. The construction repeats from each new waypoint until the
destination is in clear view; a branch whose next leg turns more than ``max_turn`` (120°) is
abandoned. Branches are expanded best-first (length so far + straight distance to go), so the
short routes come first and the search budget is spent where it matters.
"""

from __future__ import annotations

import heapq
import math
from dataclasses import dataclass, field

import numpy as np
import shapely
from numpy.typing import NDArray

from planner.flyaround.clearance import AreaSet, blocking_areas
from planner.flyaround.moving import moving_map
from planner.flyaround.params import FlyAroundParams
from planner.flyaround.safety_map import Grid, SafetyMap, make_grid
from planner.flyaround.timing import LegTimer

FloatArray = NDArray[np.float64]


def turn_angle(heading: FloatArray | None, p: FloatArray, q: FloatArray) -> float:
    """Change of direction [rad] at ``p`` from direction ``heading`` (a vector) to the leg
    ``p`` -> ``q`` [m]; 0 when there is no previous direction."""
    if heading is None:
        return 0.0
    d = q - p
    cross = heading[0] * d[1] - heading[1] * d[0]
    return abs(math.atan2(float(cross), float(heading @ d)))


@dataclass(order=True)
class _Branch:
    priority: float
    seq: int
    points: list[FloatArray] = field(compare=False)
    times: list[float] = field(compare=False)
    length: float = field(compare=False)

    @property
    def heading(self) -> FloatArray | None:
        if len(self.points) < 2:
            return None
        return self.points[-1] - self.points[-2]


@dataclass(frozen=True)
class Candidates:
    """Raw routes of the search, each as waypoints (n, 2) [m] and times (n,) [s]; ``grid``
    is the safety map's grid as finally extended."""

    routes: tuple[tuple[FloatArray, FloatArray], ...]
    grid: Grid
    expansions: int


def initial_bounds(
    origin: FloatArray, destination: FloatArray, areas: AreaSet, params: FlyAroundParams
) -> tuple[float, float, float, float]:
    """Map extent [m]: the origin, the destination and the areas with a margin beyond the
    corridor (§5.1); a moving area is covered from its position now to where it will be when
    the aircraft has flown 1.2 times the direct distance."""
    pts = [origin, destination]
    horizon = 1.2 * float(np.hypot(*(destination - origin))) / params.speed
    for k, g in enumerate(areas.geoms):
        xmin, ymin, xmax, ymax = g.bounds
        pts += [np.array([xmin, ymin]), np.array([xmax, ymax])]
        v = areas.velocity[k] * horizon
        pts += [np.array([xmin, ymin]) + v, np.array([xmax, ymax]) + v]
    allp = np.array(pts)
    margin = (params.corridor_level + 3) * params.grid_step
    lo = allp.min(axis=0) - margin
    hi = allp.max(axis=0) + margin
    return float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1])


class _Search:
    # Mutable search state (map caches, the grid that grows when a route leaves it); private
    # to generate_routes, so no state outlives one call.
    def __init__(
        self,
        origin: FloatArray,
        destination: FloatArray,
        areas: AreaSet,
        params: FlyAroundParams,
        timer: LegTimer,
        bounds: tuple[float, float, float, float],
    ) -> None:
        self.origin = origin
        self.destination = destination
        self.areas = areas
        self.params = params
        self.timer = timer
        self.grid = make_grid(bounds, params.grid_step, params.max_grid_nodes)
        self.extensions = 0
        self._static: dict[int, SafetyMap] = {}

    def _map(self, i: int, p: FloatArray, t: float) -> SafetyMap:
        area = self.areas.areas[i]
        if area.moving:
            return moving_map(self.grid, area, p, t, self.params.speed)
        if i not in self._static:
            self._static[i] = moving_map(self.grid, area, p, t, self.params.speed)
        return self._static[i]

    def _extend(self) -> bool:
        # §5.1: "if a fly-around trajectory comes out of these boundaries the dimensions of the
        # map should be extended". Grow by a quarter of the span on every side, twice at most.
        if self.extensions >= 2:
            return False
        xmin, ymin, xmax, ymax = self.grid.bounds
        gx = max(0.25 * (xmax - xmin), 4 * self.params.grid_step)
        gy = max(0.25 * (ymax - ymin), 4 * self.params.grid_step)
        self.grid = make_grid(
            (xmin - gx, ymin - gy, xmax + gx, ymax + gy),
            self.params.grid_step,
            self.params.max_grid_nodes,
        )
        self._static.clear()
        self.extensions += 1
        return True

    def pseudo_waypoints(self, i: int, p: FloatArray, t: float) -> list[FloatArray]:
        """Grevtsov §5.2: tangents from ``p`` to area ``i``'s safety line, normals at the
        contacts, pseudo-waypoints where they meet the corridor's outer boundary. One (3, 2)
        array per side: the pseudo-waypoint, then two fall-backs nearer the contact (3/4 and
        1/2 of the way), tried when the leg to the first is blocked (narrow gaps)."""
        while True:
            wps, left_map = self._pseudo_waypoints_once(i, p, t)
            if not left_map or not self._extend():
                return wps

    def _all_distance(self, p: FloatArray, t: float, x: FloatArray, y: FloatArray) -> FloatArray:
        # Distance [m] to the nearest of all areas along sample points (the corridor of §5.2
        # is bounded by the level line of the whole map, so a gap between areas caps it).
        d = np.full(np.shape(x), np.inf)
        for k in range(len(self.areas)):
            d = np.minimum(d, self._map(k, p, t).distance_at(x, y))
        return d

    def _contact_nodes(self, i: int, p: FloatArray, t: float, amap: SafetyMap) -> FloatArray:
        # Nodes inside area i's safety line (levels <= k_s), relative to p. When p itself lies
        # among them (it may be just outside the safety distance but within a grid step of the
        # line) the grid cannot give tangents from p; the exact safety zone's vertices do.
        region = amap.levels <= self.params.safety_level
        if amap.level_at(p[0:1], p[1:2])[0] > self.params.safety_level:
            xs, ys = self.grid.nodes()
            return np.column_stack([xs[region], ys[region]]) - p
        zone = self.areas.zones[i]
        area = self.areas.areas[i]
        if area.moving:
            centre = np.asarray(zone.centroid.coords[0])
            dt = float(np.hypot(*(centre - p))) / self.params.speed
            zone = shapely.affinity.translate(
                zone, area.velocity[0] * (t + dt), area.velocity[1] * (t + dt)
            )
        verts = shapely.get_coordinates(shapely.segmentize(zone, 0.5 * self.grid.step))
        return np.asarray(verts, dtype=np.float64) - p

    def _pseudo_waypoints_once(
        self, i: int, p: FloatArray, t: float
    ) -> tuple[list[FloatArray], bool]:
        amap = self._map(i, p, t)
        k_c = self.params.corridor_level
        region = amap.levels <= self.params.safety_level
        if region[0, :].any() or region[-1, :].any() or region[:, 0].any() or region[:, -1].any():
            return [], True
        if not region.any():
            return [], False  # the area is not on the map
        if float(shapely.distance(shapely.Point(p), self._zone_at(i, t))) <= 0.0:
            return [], False  # p inside the safety zone: no tangent exists
        nodes = self._contact_nodes(i, p, t, amap)
        ref = nodes.mean(axis=0)
        ang = np.arctan2(ref[0] * nodes[:, 1] - ref[1] * nodes[:, 0], nodes @ ref)
        step = self.grid.step
        s = np.arange(0.0, 4.0 * (k_c + 2) * step, 0.5 * step)
        wps: list[FloatArray] = []  # one (3, 2) array per side
        for k, side in ((int(np.argmax(ang)), 1.0), (int(np.argmin(ang)), -1.0)):
            c = nodes[k] + p
            u = nodes[k] / np.hypot(*nodes[k])
            # Outward normal: to the left of a left tangent, to the right of a right one.
            n = side * np.array([-u[1], u[0]])
            px, py = c[0] + s * n[0], c[1] + s * n[1]
            hit = np.flatnonzero(amap.level_at(px, py) >= k_c)
            end = int(hit[0]) if hit.size else len(s) - 1
            # Stop at the corridor's outer boundary, or earlier at the ridge between this area
            # and a neighbour when the gap is narrower than the corridor.
            d_all = self._all_distance(p, t, px[: end + 1], py[: end + 1])
            best = int(np.argmax(d_all)) if hit.size == 0 or d_all[-1] < d_all.max() else end
            q = np.array([px[best], py[best]])
            if not self.grid.inside(q[0:1], q[1:2])[0]:
                return [], True
            wps.append(np.array([c + f * (q - c) for f in (1.0, 0.75, 0.5)]))
        return wps, False

    def _zone_at(self, i: int, t: float) -> object:
        area = self.areas.areas[i]
        zone = self.areas.zones[i]
        if not area.moving:
            return zone
        return shapely.affinity.translate(zone, area.velocity[0] * t, area.velocity[1] * t)

    def candidates(
        self,
        p: FloatArray,
        t: float,
        heading: FloatArray | None,
        i: int,
        tried: frozenset[int],
    ) -> list[tuple[FloatArray, float]]:
        """Next waypoints (with arrival times [s]) from ``p`` around blocking area ``i``; a leg
        blocked by another area is replaced by the tangents around that one (§5.2, WP2/WP3)."""
        tried = tried | {i}
        out: list[tuple[FloatArray, float]] = []
        for options in self.pseudo_waypoints(i, p, t):
            first_block: int | None = None
            for wp in options:
                if np.hypot(*(wp - p)) < 0.5 * self.grid.step:
                    break
                if turn_angle(heading, p, wp) > self.params.max_turn + 1e-9:
                    break
                t_wp = self.timer(p, wp, t)
                if not math.isfinite(t_wp):
                    break
                blocked = blocking_areas(self.areas, p, t, wp, t_wp)
                if not blocked:
                    out.append((wp, t_wp))
                    first_block = None
                    break
                if first_block is None:
                    first_block = blocked[0]
            if first_block is not None and first_block != i and first_block not in tried:
                out.extend(self.candidates(p, t, heading, first_block, tried))
        return out


def generate_routes(
    origin: FloatArray,
    destination: FloatArray,
    areas: AreaSet,
    params: FlyAroundParams,
    timer: LegTimer,
    initial_heading: FloatArray | None = None,
    map_bounds: tuple[float, float, float, float] | None = None,
) -> Candidates:
    """All fly-around routes found from ``origin`` to ``destination`` [m] (Grevtsov §5.2).

    ``areas`` carry the clearance every leg must keep; ``timer`` gives leg times;
    ``initial_heading`` (a direction vector) constrains the first turn; ``map_bounds``
    (xmin, ymin, xmax, ymax) [m] is the map's initial extent (default
    :func:`initial_bounds`), which must hold both end points; either way the map is extended
    when a route leaves it (§5.1). The direct route, when clear, is the first one returned.
    """
    if map_bounds is None:
        map_bounds = initial_bounds(origin, destination, areas, params)
    else:
        xmin, ymin, xmax, ymax = map_bounds
        for name, p in (("origin", origin), ("destination", destination)):
            if not (xmin <= p[0] <= xmax and ymin <= p[1] <= ymax):
                raise ValueError(f"the {name} {p.tolist()} m lies outside map_bounds {map_bounds}")
    search = _Search(origin, destination, areas, params, timer, map_bounds)
    direct = float(np.hypot(*(destination - origin)))
    budget = params.max_detour * direct
    static = not any(a.moving for a in areas.areas)
    best_at: dict[tuple[int, int], float] = {}
    routes: list[tuple[FloatArray, FloatArray]] = []
    seq = 0
    heap = [_Branch(direct, seq, [origin], [0.0], 0.0)]
    expansions = 0
    while heap and len(routes) < params.max_routes and expansions < params.max_expansions:
        br = heapq.heappop(heap)
        expansions += 1
        p, t = br.points[-1], br.times[-1]
        heading = br.heading if len(br.points) > 1 else initial_heading
        t_f = timer(p, destination, t)
        blocked = blocking_areas(areas, p, t, destination, t_f) if math.isfinite(t_f) else [-1]
        if not blocked:
            if turn_angle(heading, p, destination) <= params.max_turn + 1e-9:
                routes.append((np.array([*br.points, destination]), np.array([*br.times, t_f])))
            continue
        if len(br.points) >= params.max_waypoints or blocked[0] < 0:
            continue
        # Tangents around each area blocking the way, not only the first one met: the
        # shortest way round a cluster of areas often bends first around a farther one.
        cands: dict[tuple[int, int], tuple[FloatArray, float]] = {}
        for i in blocked:
            for wp, t_wp in search.candidates(p, t, heading, i, frozenset()):
                j, k = search.grid.nearest(wp[0:1], wp[1:2])
                cands.setdefault((int(j[0]), int(k[0])), (wp, t_wp))
        for wp, t_wp in cands.values():
            length = br.length + float(np.hypot(*(wp - p)))
            to_go = float(np.hypot(*(destination - wp)))
            if length + to_go > budget:
                continue
            if static:
                # Another branch reached this node no longer: with static areas it dominates.
                j, k = search.grid.nearest(wp[0:1], wp[1:2])
                key = (int(j[0]), int(k[0]))
                if best_at.get(key, math.inf) <= length + 1e-6:
                    continue
                best_at[key] = length
            seq += 1
            heapq.heappush(
                heap,
                _Branch(length + to_go, seq, [*br.points, wp], [*br.times, t_wp], length),
            )
    return Candidates(tuple(routes), search.grid, expansions)
