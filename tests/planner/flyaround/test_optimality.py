"""Optimality of the best route (issue 8, acceptance 3): within 10% of the true shortest path
around the buffered areas, which the test computes independently from a visibility graph."""

from __future__ import annotations

import math

import numpy as np
import shapely
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra

from planner.flyaround import Area, plan_local
from tests.planner.flyaround.test_properties import DEST, ORIGIN, PARAMS
from tests.planner.flyaround.test_routes import AREA1, AREA2, FIG5, F, S


def visibility_shortest(
    origin: np.ndarray, dest: np.ndarray, polys: list[shapely.Polygon], clearance: float
) -> float:
    """Shortest path [m] from origin to dest avoiding the polygons buffered by ``clearance``.

    The shortest path around polygonal obstacles runs along the visibility graph of their
    vertices. The buffer's arcs are approximated by inscribed chords (quad_segs=16), which
    makes this reference marginally shorter than the true one, i.e. the test stricter.
    """
    zone = shapely.union_all([p.buffer(clearance, quad_segs=16) for p in polys])
    # Segments may run along the zone's edges but not through it: test against a zone shrunk
    # by 1 m.
    inner = zone.buffer(-1.0)
    shapely.prepare(inner)
    rings = [zone] if zone.geom_type == "Polygon" else list(zone.geoms)
    verts = [origin, dest]
    for r in rings:
        verts.extend(np.asarray(r.exterior.coords)[:-1])
    pts = np.array(verts)
    n = len(pts)
    i, j = np.triu_indices(n, k=1)
    segs = shapely.linestrings(np.stack([pts[i], pts[j]], axis=1))
    ok = ~shapely.intersects(inner, segs)
    w = np.hypot(*(pts[i] - pts[j]).T)
    graph = csr_matrix((w[ok], (i[ok], j[ok])), shape=(n, n))
    dist = dijkstra(graph, directed=False, indices=0)
    return float(dist[1])


def test_fig5_best_route_within_10_percent_of_visibility_graph() -> None:
    plan = plan_local(S, F, [AREA1, AREA2], FIG5)
    best = plan.routes[plan.chosen_index].length
    true = visibility_shortest(S, F, [AREA1.geometry, AREA2.geometry], FIG5.safety_distance)
    assert best <= 1.10 * true
    # Sanity of the reference: it is no shorter than the clearance allows (S-F is 220 km).
    assert true > 220e3


def _random_polygon(rng: np.random.Generator) -> shapely.Polygon:
    # Same family as the property tests' strategy: convex hulls and concave stars, 5-30 km.
    cx, cy = rng.uniform(40, 160) * 1e3, rng.uniform(50, 150) * 1e3
    n, radius = int(rng.integers(5, 11)), rng.uniform(5, 30) * 1e3
    if rng.random() < 0.5:
        a = np.sort(rng.uniform(0, 2 * math.pi, n))
        return shapely.MultiPoint(
            np.column_stack([cx + radius * np.cos(a), cy + radius * np.sin(a)])
        ).convex_hull
    k = np.arange(2 * n)
    r = np.where(k % 2 == 0, radius, radius * rng.uniform(0.3, 0.7))
    a = k * math.pi / n + rng.uniform(0, math.pi)
    return shapely.Polygon(np.column_stack([cx + r * np.cos(a), cy + r * np.sin(a)]))


def test_random_fields_best_route_within_10_percent() -> None:
    # 80 seeded random fields of 1-4 areas, every one of them: the best route within 10% of
    # the visibility-graph optimum computed above. The §5.2 tangents alone miss a way through
    # a gap narrower than the corridor on 3-5% of such fields (worst 1.49x in 1500); the
    # planner's own visibility-graph candidate (planner.flyaround.visibility, built
    # independently of this reference) closes that, so the bound holds for each field.
    rng = np.random.default_rng(20260101)
    ratios = []
    while len(ratios) < 80:
        polys = [_random_polygon(rng) for _ in range(int(rng.integers(1, 5)))]
        areas = [Area(p) for p in polys]
        if not all(
            a.geometry.distance(shapely.Point(p)) > PARAMS.safety_distance
            for a in areas
            for p in (ORIGIN, DEST)
        ):
            continue
        true = visibility_shortest(ORIGIN, DEST, polys, PARAMS.safety_distance)
        direct = float(np.hypot(*(DEST - ORIGIN)))
        # Beyond the search's detour budget no route is sought.
        if not (math.isfinite(true) and true < 0.8 * PARAMS.max_detour * direct):
            continue
        plan = plan_local(ORIGIN, DEST, areas, PARAMS)
        assert plan.success, "a path exists around the buffered areas but no route was found"
        # The paper's routes stay on offer: the safety net adds a route, it replaces none.
        assert any(r.method == "tangents" for r in plan.routes)
        ratios.append(plan.routes[plan.chosen_index].length / true)
    r = np.array(ratios)
    worst = int(np.argmax(r))
    assert np.all(r <= 1.10), f"field {worst}: best route {r[worst]:.3f}x the optimum"
    # Measured: median 1.0001, worst 1.0004 (arcs are flown on tangent legs, 0.25% longer).
    assert float(np.median(r)) <= 1.005
    assert float(r.max()) <= 1.01
