"""A shortest-path safety net for the §5.2 routes: the visibility graph of the safety zones.

The tangent construction of Grevtsov §5.2 draws tangents to the safety line of one area at a
time and places each pseudo-waypoint on the corridor's outer boundary. Where the safety zones
of neighbouring areas leave a gap narrower than the corridor, no pseudo-waypoint lands in the
gap, so the short way through it is never generated: on 300-field seeded sets of random fields
of 1-4 areas, 3-5% of the best routes were more than 10% longer than the true shortest path
(worst 1.38x). Making the tangents gap-aware would shrink that share, not remove it: the
construction remains a heuristic on a grid, and a gap narrower than one grid step holds no node
to aim at. Instead, the shortest path around the safety zones is computed exactly, with the
visibility graph of their polygonal contours, and offered as one more candidate that goes
through the same rectification (§5.3) and the same exact clearance and 120°-turn checks as the
paper's routes. The chosen shortest route is then never longer than this one (within about 1%
of the true optimum, see :func:`zone_radius`), while the paper's routes stay the alternatives
offered to the controller, as a real AMAN would keep them.

The graph only exists for areas that stay put: the shortest path around moving areas (§5.4)
depends on when each point is reached, which a static graph cannot express, so problems with
a moving area are left to the §5.2-§5.4 construction.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import shapely
from numpy.typing import NDArray
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra
from shapely.geometry.base import BaseGeometry
from shapely.geometry.polygon import orient

FloatArray = NDArray[np.float64]

QUAD_SEGS = 8
"""Segments per quarter circle of the zone contours: 8 keeps the polygonal zones within 1.1%
of the true offset curve with about 35 contour vertices per area."""


def zone_radius(clearance: float, quad_segs: int = QUAD_SEGS) -> float:
    """Buffer radius [m] whose polygonal contour lies outside the true ``clearance`` [m] offset.

    A shapely (GEOS) buffer is inscribed: its vertices lie on the offset curve and its chords
    cut inside it. GEOS splits a corner arc of angle A into round(A / q) chords of
    q = π / (2 ``quad_segs``), so one chord spans less than 1.5 q and dips at most
    r (1 - cos(3q / 4)) below the radius r. Dividing by that cosine (plus 1 m against rounding)
    keeps every chord at least ``clearance`` from the area, at a cost in length of at most
    1 / cos(3q / 4) - 1 (1.1% for 8 segments) along the arcs.
    """
    half = 0.75 * math.pi / (2.0 * quad_segs)
    return clearance / math.cos(half) + 1.0


def _corners(zone: BaseGeometry) -> tuple[FloatArray, FloatArray, FloatArray]:
    # Convex corners of the zone's contour (the only places a shortest path bends), with their
    # two neighbours on the ring: with shapely's orient(sign=1) the zone lies to the left of
    # every ring, exteriors and holes alike, so a convex corner is a left turn.
    pts: list[FloatArray] = []
    prv: list[FloatArray] = []
    nxt: list[FloatArray] = []
    for poly in getattr(zone, "geoms", [zone]):
        if poly.is_empty:
            continue
        oriented = orient(poly, sign=1.0)
        for ring in (oriented.exterior, *oriented.interiors):
            c = np.asarray(ring.coords, dtype=np.float64)[:-1]
            if len(c) < 3:
                continue
            a, b = np.roll(c, 1, axis=0), np.roll(c, -1, axis=0)
            u, v = c - a, b - c
            convex = u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0] > 0.0
            pts.append(c[convex])
            prv.append(a[convex])
            nxt.append(b[convex])
    if not pts:
        empty = np.zeros((0, 2))
        return empty, empty, empty
    return np.concatenate(pts), np.concatenate(prv), np.concatenate(nxt)


def _tangent(u: FloatArray, a: FloatArray, b: FloatArray, v: FloatArray) -> NDArray[np.bool_]:
    # Whether the line u -> v leaves both contour neighbours a, b of the convex corner u on
    # one side: only such edges can be part of a shortest path (the reduced visibility graph),
    # which prunes most pairs before the costlier geometric test.
    d = v - u
    sa = d[:, 0] * (a - u)[:, 1] - d[:, 1] * (a - u)[:, 0]
    sb = d[:, 0] * (b - u)[:, 1] - d[:, 1] * (b - u)[:, 0]
    scale = np.hypot(*d.T) * np.maximum(np.hypot(*(a - u).T), np.hypot(*(b - u).T))
    out: NDArray[np.bool_] = sa * sb >= -1e-9 * scale**2
    return out


def visibility_route(
    origin: FloatArray,
    destination: FloatArray,
    geometries: Sequence[BaseGeometry],
    clearance: float,
    quad_segs: int = QUAD_SEGS,
) -> FloatArray | None:
    """Shortest polyline [m] from ``origin`` to ``destination`` keeping ``clearance`` [m] from
    the static ``geometries`` [m], or ``None`` when the zones leave no way through.

    The nodes are the two end points and the convex corners of the areas' safety zones
    (shapely buffers of radius :func:`zone_radius`, the polygonal version of the safety line of
    Grevtsov §5.1-§5.2); an edge joins two nodes when the segment is tangent to the contour at
    its corners and does not enter the zones (tested against zones 0.5 m thinner, so that
    edges along a contour count as clear); edges from an end point are tested with exact
    shapely distances instead, since the end point itself may lie within ``zone_radius`` of an
    area. The shortest path is found with ``scipy.sparse.csgraph.dijkstra``. Returns the
    waypoints (n, 2) including both end points.
    """
    o = np.asarray(origin, dtype=np.float64)
    f = np.asarray(destination, dtype=np.float64)
    geoms = np.array(list(geometries), dtype=object)
    if geoms.size == 0:
        return np.array([o, f])
    radius = zone_radius(clearance, quad_segs)
    zone = shapely.union_all(shapely.buffer(geoms, radius, quad_segs=quad_segs))
    inner = shapely.union_all(shapely.buffer(geoms, radius - 0.5, quad_segs=quad_segs))
    shapely.prepare(inner)
    shapely.prepare(geoms)
    c, a, b = _corners(zone)
    n = len(c)
    nodes = np.concatenate([[o, f], c])

    # Corner-to-corner edges: bitangent, then clear of the (slightly thinner) zones.
    i, j = np.triu_indices(n, k=1)
    ok = _tangent(c[i], a[i], b[i], c[j]) & _tangent(c[j], a[j], b[j], c[i])
    i, j = i[ok], j[ok]
    segs = shapely.linestrings(np.stack([c[i], c[j]], axis=1))
    clear = ~shapely.intersects(inner, segs)
    src = [i[clear] + 2]
    dst = [j[clear] + 2]

    # Edges from the end points (and the direct one): tangent at the corner, exact clearance.
    ends = np.repeat([0, 1], n)
    k = np.tile(np.arange(n), 2)
    ok = _tangent(c[k], a[k], b[k], nodes[ends])
    ends, k = ends[ok], k[ok]
    e_src = np.concatenate([ends, [0]])
    e_dst = np.concatenate([k + 2, [1]])
    e_segs = shapely.linestrings(np.stack([nodes[e_src], nodes[e_dst]], axis=1))
    d = shapely.distance(e_segs[:, None], geoms[None, :]).min(axis=1)
    e_clear = d >= clearance
    src.append(e_src[e_clear])
    dst.append(e_dst[e_clear])

    s = np.concatenate(src)
    t = np.concatenate(dst)
    w = np.hypot(*(nodes[s] - nodes[t]).T)
    graph = csr_matrix((w, (s, t)), shape=(n + 2, n + 2))
    dist, pred = dijkstra(graph, directed=False, indices=0, return_predecessors=True)
    if not math.isfinite(float(dist[1])):
        return None
    path = [1]
    while path[-1] != 0:
        path.append(int(pred[path[-1]]))
    return nodes[path[::-1]]
