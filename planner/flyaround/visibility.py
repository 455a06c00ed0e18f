"""A shortest-path safety net for the §5.2 routes: the tangent graph of the safety contours.

The tangent construction of Grevtsov §5.2 draws tangents to the safety line of one area at a
time and places each pseudo-waypoint on the corridor's outer boundary. Where the safety zones
of neighbouring areas leave a gap narrower than the corridor, no pseudo-waypoint lands in the
gap, so the short way through it is never generated: on five seeded sets of 300 random fields
of 1-4 areas, 62 of the 1500 best routes (3-5% per set) were more than 10% longer than the
true shortest path (worst 1.49x). Making the tangents gap-aware would shrink that share, not
remove it: the construction remains a heuristic on a grid, and a gap narrower than one grid
step holds no node to aim at. Instead, the shortest path around the safety zones is computed
exactly and offered as one more candidate, which goes through the same rectification (§5.3)
and the same exact clearance and 120°-turn checks as the paper's routes. The chosen shortest
route is then never longer than this one, while the paper's routes stay the alternatives
offered to the controller, as a real AMAN would keep them.

The safety zone of a polygon (the region inside its safety line, §5.1) is the polygon grown by
the safety distance r: straight edges offset by r joined by arcs of radius r around its convex
vertices. A shortest path around such zones is made of straight segments tangent to those arcs
and pieces of the arcs themselves, so the graph's nodes are the tangent points of the circles
of radius r around the convex vertices (between pairs of circles, and from the origin and the
destination) that fall on the arc a vertex actually contributes to its zone; its edges are the
tangent segments that keep r from every area, exactly (shapely distances on the original
polygons), and the arcs between neighbouring tangent points on one circle. A polygonal buffer
would be simpler but is wrong in one of two ways: inscribed, its chords cut inside the safety
distance; circumscribed, it closes gaps narrower than twice its excess (330 m for 15 km at 8
segments per quadrant): one random field in 900 had a 245 m gap and came out 1.28x. The arcs
are flown as polylines of legs tangent to the circle (at most :data:`ARC_STEP` of turn per
waypoint), which never come inside it and add 0.25% to an arc's length.

The graph only exists for areas that stay put: the shortest path around moving areas (§5.4)
depends on when each point is reached, which a static graph cannot express. With moving areas
the graph is built around the static ones only, and the route is kept only when the exact
time-dependent check finds that the moving areas leave it clear; otherwise the §5.2-§5.4
construction alone answers.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import shapely
from numpy.typing import NDArray
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra
from shapely.geometry.base import BaseGeometry
from shapely.geometry.polygon import orient

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]

ARC_STEP = math.radians(10.0)
"""Largest turn [rad] at one waypoint of a flown arc: 10° makes the tangent polyline 0.25%
longer than the arc and keeps the waypoint count low for the rectification."""

MARGIN = 1.0
"""Extra radius [m] of the circles over the safety distance, so that tangent legs pass the
exact clearance test despite rounding; a gap narrower than 2 m is treated as closed."""

_TOL = 1e-9  # angular tolerance [rad] of the sector test


@dataclass(frozen=True)
class _Circles:
    # One circle per convex vertex (or point area): centre (n, 2) [m]; the vertex contributes
    # the arc of outward directions start + [0, span] [rad] to its area's safety zone, from
    # the unit normal n1 (n, 2) to n2 (n, 2); a point area's arc is the full circle.
    centre: FloatArray
    start: FloatArray
    span: FloatArray
    n1: FloatArray
    n2: FloatArray

    def __len__(self) -> int:
        return len(self.centre)

    @property
    def full(self) -> NDArray[np.bool_]:
        """Whether each arc is the whole circle (a point area)."""
        out: NDArray[np.bool_] = self.span >= 2.0 * math.pi
        return out

    def contains(self, k: IntArray, n: FloatArray) -> NDArray[np.bool_]:
        """Whether each outward unit direction ``n`` (m, 2) lies on circle ``k``'s arc.

        A convex vertex turns by less than π, so its arc is the wedge left of n1 and right of
        n2: two cross products, no trigonometry (this runs over every pair of circles)."""
        n1, n2 = self.n1[k], self.n2[k]
        left = n1[:, 0] * n[:, 1] - n1[:, 1] * n[:, 0] >= -_TOL
        right = n[:, 0] * n2[:, 1] - n[:, 1] * n2[:, 0] >= -_TOL
        out: NDArray[np.bool_] = self.full[k] | (left & right)
        return out

    def offset(self, k: IntArray, n: FloatArray) -> FloatArray:
        """Where each outward direction ``n`` (m, 2) on circle ``k``'s arc lies along it
        [rad from the arc's start, within [0, span]]."""
        phi = np.arctan2(n[:, 1], n[:, 0])
        s = np.mod(phi - self.start[k], 2.0 * math.pi)
        # Just before the start by rounding: the start itself (not a full turn later).
        s = np.where(~self.full[k] & (s >= 2.0 * math.pi - 1e-6), 0.0, s)
        out: FloatArray = np.minimum(s, self.span[k])
        return out


def _circles(geometries: Sequence[BaseGeometry]) -> _Circles:
    # With shapely's orient(sign=1) every ring (exterior or hole) has its polygon on the left,
    # so a convex vertex is a left turn and its arc runs counter-clockwise from the outward
    # (right-hand) normal of the incoming edge to that of the outgoing edge.
    centres: list[FloatArray] = []
    starts: list[FloatArray] = []
    spans: list[FloatArray] = []
    for g in geometries:
        for part in getattr(g, "geoms", [g]):
            if part.is_empty:
                continue
            if part.geom_type == "Point":
                centres.append(np.asarray(part.coords, dtype=np.float64)[:1])
                starts.append(np.zeros(1))
                spans.append(np.full(1, 2.0 * math.pi))
                continue
            oriented = orient(part, sign=1.0)
            for ring in (oriented.exterior, *oriented.interiors):
                c = np.asarray(ring.coords, dtype=np.float64)[:-1]
                c = c[np.hypot(*(np.roll(c, -1, axis=0) - c).T) > 0.0]
                if len(c) < 3:
                    continue
                e1 = c - np.roll(c, 1, axis=0)
                e2 = np.roll(c, -1, axis=0) - c
                cross = e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]
                a1 = np.arctan2(-e1[:, 0], e1[:, 1])
                a2 = np.arctan2(-e2[:, 0], e2[:, 1])
                convex = cross > 0.0
                centres.append(c[convex])
                starts.append(a1[convex])
                spans.append(np.mod(a2 - a1, 2.0 * math.pi)[convex])
    if not centres:
        return _Circles(
            np.zeros((0, 2)), np.zeros(0), np.zeros(0), np.zeros((0, 2)), np.zeros((0, 2))
        )
    start = np.concatenate(starts)
    span = np.concatenate(spans)
    n1 = np.column_stack([np.cos(start), np.sin(start)])
    n2 = np.column_stack([np.cos(start + span), np.sin(start + span)])
    return _Circles(np.concatenate(centres), start, span, n1, n2)


def _unit(v: FloatArray) -> FloatArray:
    out: FloatArray = v / np.hypot(v[:, 0], v[:, 1])[:, None]
    return out


def _rotate(v: FloatArray, angle: FloatArray) -> FloatArray:
    c, s = np.cos(angle), np.sin(angle)
    return np.column_stack([c * v[:, 0] - s * v[:, 1], s * v[:, 0] + c * v[:, 1]])


@dataclass
class _Tangents:
    # Candidate tangent segments: circle index at each end (-1 for an end point, then ``node``
    # says which), outward direction and arc offset at each circle end, and the end points.
    ka: IntArray
    kb: IntArray
    na: FloatArray
    nb: FloatArray
    pa: FloatArray
    pb: FloatArray


def _on_both_arcs(
    circles: _Circles, i: IntArray, j: IntArray, ni: FloatArray, nj: FloatArray
) -> tuple[IntArray, IntArray, FloatArray, FloatArray]:
    # The tangents whose points lie on both circles' arcs; the second end is tested only for
    # those passing the first (most fail it: an arc spans a few degrees on a many-sided area).
    ok = np.flatnonzero(circles.contains(i, ni))
    ok = ok[circles.contains(j[ok], nj[ok])]
    return i[ok], j[ok], ni[ok], nj[ok]


_CHUNK = 1 << 18  # pairs of circles per vectorised block (bounds the working memory)


def _circle_pairs(circles: _Circles, r: float) -> _Tangents:
    # The four common tangents of every pair of circles of radius r, kept when the tangent
    # point falls on the arc each vertex contributes to its zone: two outer tangents (the same
    # outward normal ±w at both ends), two inner ones when the circles are more than 2r apart
    # (normals m and -m). Blocks of pairs keep the memory bounded for areas with many vertices.
    iu, ju = np.triu_indices(len(circles), k=1)
    parts: list[tuple[IntArray, IntArray, FloatArray, FloatArray]] = []
    for lo in range(0, len(iu), _CHUNK):
        i, j = iu[lo : lo + _CHUNK], ju[lo : lo + _CHUNK]
        d = circles.centre[j] - circles.centre[i]
        length = np.hypot(d[:, 0], d[:, 1])
        keep = length > 0.0
        i, j, d, length = i[keep], j[keep], d[keep], length[keep]
        u = d / length[:, None]
        w = np.column_stack([-u[:, 1], u[:, 0]])
        for n in (w, -w):
            parts.append(_on_both_arcs(circles, i, j, n, n))
        far = length > 2.0 * r
        i, j, u, length = i[far], j[far], u[far], length[far]
        alpha = np.arccos(2.0 * r / length)
        for sign in (1.0, -1.0):
            m = _rotate(u, sign * alpha)
            parts.append(_on_both_arcs(circles, i, j, m, -m))
    if not parts:
        e, z = np.zeros(0, dtype=np.intp), np.zeros((0, 2))
        return _Tangents(e, e, z, z, z, z)
    ka = np.concatenate([p[0] for p in parts])
    kb = np.concatenate([p[1] for p in parts])
    na = np.concatenate([p[2] for p in parts])
    nb = np.concatenate([p[3] for p in parts])
    return _Tangents(ka, kb, na, nb, circles.centre[ka] + r * na, circles.centre[kb] + r * nb)


def _point_tangents(circles: _Circles, q: FloatArray, r: float) -> tuple[IntArray, FloatArray]:
    # The two tangents from the point q to every circle it lies outside of, kept when the
    # tangent point is on the circle's arc: (circle index, outward direction) per tangent.
    v = q[None, :] - circles.centre
    rho = np.hypot(v[:, 0], v[:, 1])
    k = np.flatnonzero(rho > r)
    gamma = np.arccos(r / rho[k])
    u = v[k] / rho[k, None]
    ks = np.concatenate([k, k])
    ns = np.concatenate([_rotate(u, gamma), _rotate(u, -gamma)])
    ok = circles.contains(ks, ns)
    return ks[ok], ns[ok]


@dataclass(frozen=True)
class _Clearance:
    # The exact test on the original polygons (``geoms``): keeps ``clearance`` [m]. ``inner``
    # (prepared) is the union of inscribed buffers 1 m short of the clearance: every point of
    # it is closer than the clearance to an area, so a segment meeting it fails without the
    # costlier exact distances, which areas with hundreds of vertices make dominant.
    geoms: NDArray[np.object_]
    inner: BaseGeometry
    clearance: float

    @classmethod
    def build(cls, geoms: NDArray[np.object_], clearance: float) -> _Clearance:
        inner = shapely.union_all(shapely.buffer(geoms, max(0.0, clearance - 1.0), quad_segs=8))
        shapely.prepare(inner)
        return cls(geoms, inner, clearance)

    def keeps(self, shapes: NDArray[np.object_]) -> NDArray[np.bool_]:
        """Whether each shapely geometry (segments, points) keeps the clearance."""
        ok = ~shapely.intersects(self.inner, shapes)
        idx = np.flatnonzero(ok)
        if idx.size:
            d = shapely.distance(shapes[idx][:, None], self.geoms[None, :]).min(axis=1)
            ok[idx] = d >= self.clearance
        out: NDArray[np.bool_] = ok
        return out

    def segments(self, segments: FloatArray) -> NDArray[np.bool_]:
        """Whether each segment (m, 2, 2) [m] keeps the clearance."""
        if len(segments) == 0:
            return np.zeros(0, dtype=bool)
        return self.keeps(shapely.linestrings(segments))


def _arc_points(centre: FloatArray, radius: float, theta0: float, delta: float) -> FloatArray:
    # Waypoints flying the arc theta0 -> theta0 + delta [rad] of the circle: legs tangent to it
    # (each vertex at radius r / cos(h), h half the turn), so no leg comes inside the circle.
    m = max(1, math.ceil(abs(delta) / ARC_STEP - 1e-9))
    h = 0.5 * delta / m
    ang = theta0 + h * (2.0 * np.arange(m) + 1.0)
    rad = radius / math.cos(h)
    return centre[None, :] + rad * np.column_stack([np.cos(ang), np.sin(ang)])


def _drop_collinear(points: FloatArray) -> FloatArray:
    # A tangent point between a tangent leg and the first leg of an arc is on one straight
    # line: it is no turn, only one more leg to check.
    if len(points) <= 2:
        return points
    a, b, c = points[:-2], points[1:-1], points[2:]
    u, v = b - a, c - b
    cross = np.abs(u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0])
    dot = (u * v).sum(axis=1)
    straight = (cross <= 1e-9 * np.hypot(*u.T) * np.hypot(*v.T)) & (dot > 0.0)
    keep = np.concatenate([[True], ~straight, [True]])
    out: FloatArray = points[keep]
    return out


@dataclass(frozen=True)
class _Graph:
    # Nodes: 0 and 1 are the end points, then one node per tangent point, with its circle
    # (``k``, -1 for an end point) and outward direction ``n``; edges (``src``, ``dst``,
    # ``length`` [m]); ``arcs`` maps an arc edge (from, to) to its signed angle [rad].
    xy: FloatArray
    k: IntArray
    n: FloatArray
    src: IntArray
    dst: IntArray
    length: FloatArray
    arcs: dict[tuple[int, int], float]


def _graph(ends: FloatArray, circles: _Circles, r: float, check: _Clearance) -> _Graph:
    # Tangent segments between circles, then from each end point, kept when clear; then the
    # arcs joining neighbouring tangent points of a circle.
    pair = _circle_pairs(circles, r)
    keep = check.segments(np.stack([pair.pa, pair.pb], axis=1))
    m = int(keep.sum())
    xy = [ends, pair.pa[keep], pair.pb[keep]]
    kk = [np.array([-1, -1]), pair.ka[keep], pair.kb[keep]]
    nn = [np.zeros((2, 2)), pair.na[keep], pair.nb[keep]]
    src = [2 + np.arange(m)]
    dst = [2 + m + np.arange(m)]
    count = 2 + 2 * m
    for e in (0, 1):
        ks, ns = _point_tangents(circles, ends[e], r)
        pts = circles.centre[ks] + r * ns
        ok = check.segments(np.stack([np.broadcast_to(ends[e], pts.shape), pts], axis=1))
        n_ok = int(ok.sum())
        xy.append(pts[ok])
        kk.append(ks[ok])
        nn.append(ns[ok])
        src.append(np.full(n_ok, e, dtype=np.intp))
        dst.append(count + np.arange(n_ok))
        count += n_ok
    xy_, k_, n_ = np.concatenate(xy), np.concatenate(kk), np.concatenate(nn)
    s_src, s_dst = np.concatenate(src), np.concatenate(dst)
    a_src, a_dst, a_delta = _arcs(circles, k_, n_, r, check)
    arcs = {(int(a), int(b)): float(d) for a, b, d in zip(a_src, a_dst, a_delta, strict=True)}
    length = np.concatenate([np.hypot(*(xy_[s_src] - xy_[s_dst]).T), np.abs(a_delta) * r])
    return _Graph(
        xy_,
        k_,
        n_,
        np.concatenate([s_src, a_src]),
        np.concatenate([s_dst, a_dst]),
        length,
        arcs,
    )


def _shortest(graph: _Graph) -> list[int] | None:
    # Dijkstra from node 0 to node 1; a tiny floor keeps zero-length edges (coincident
    # tangent points) as edges of the sparse matrix.
    count = len(graph.xy)
    w = np.maximum(graph.length, 1e-6)
    matrix = csr_matrix((w, (graph.src, graph.dst)), shape=(count, count))
    dist, pred = dijkstra(matrix, directed=False, indices=0, return_predecessors=True)
    if not math.isfinite(float(dist[1])):
        return None
    path = [1]
    while path[-1] != 0:
        path.append(int(pred[path[-1]]))
    return path[::-1]


def _polyline(graph: _Graph, path: list[int], circles: _Circles, r: float) -> FloatArray:
    # The node path as waypoints, each arc edge flown on tangent legs.
    out = [graph.xy[0]]
    for a, b in itertools.pairwise(path):
        delta = graph.arcs.get((a, b))
        if delta is None and (b, a) in graph.arcs:
            delta = -graph.arcs[(b, a)]
        if delta is not None:
            theta0 = math.atan2(float(graph.n[a, 1]), float(graph.n[a, 0]))
            out.extend(_arc_points(circles.centre[int(graph.k[a])], r, theta0, delta))
        out.append(graph.xy[b])
    return _drop_collinear(np.array(out))


def visibility_route(
    origin: FloatArray,
    destination: FloatArray,
    geometries: Sequence[BaseGeometry],
    clearance: float,
) -> FloatArray | None:
    """Shortest polyline [m] from ``origin`` to ``destination`` keeping ``clearance`` [m] from
    the static ``geometries`` [m], or ``None`` when the safety zones leave no way through.

    The tangent graph of the safety contours (Grevtsov §5.1's safety line, exactly): circles
    of radius ``clearance`` + :data:`MARGIN` around every convex vertex, the tangent segments
    between them and from the end points that keep ``clearance`` from every area (exact
    shapely distances on the original polygons), the arcs between neighbouring tangent
    points on a circle (sampled every 2°), and ``scipy.sparse.csgraph.dijkstra``. The arcs are
    returned as waypoints every :data:`ARC_STEP` at most, on legs tangent to the circle; the
    caller checks the finished route exactly, as every other. Returns the waypoints (n, 2)
    including both end points. The cost grows with the square of the number of convex
    vertices (~2 ms for four 10-vertex areas, ~100 ms for ten 64-gon circles).
    """
    o = np.asarray(origin, dtype=np.float64)
    f = np.asarray(destination, dtype=np.float64)
    geoms = np.array(list(geometries), dtype=object)
    ends = np.array([o, f])
    direct = shapely.LineString(ends)
    if geoms.size == 0 or float(shapely.distance(direct, geoms).min()) >= clearance:
        return ends
    r = clearance + MARGIN
    circles = _circles(list(geoms))
    graph = _graph(ends, circles, r, _Clearance.build(geoms, clearance))
    path = _shortest(graph)
    return None if path is None else _polyline(graph, path, circles, r)


def _arcs(
    circles: _Circles,
    node_k: IntArray,
    node_n: FloatArray,
    r: float,
    check: _Clearance,
) -> tuple[IntArray, IntArray, FloatArray]:
    # Arc edges between neighbouring tangent points of each circle, as (from, to, signed angle
    # [rad]); an arc is kept when sample points every 2° along it keep ``clearance`` (another
    # area may cover part of the arc). A full circle (a point area) also joins its last
    # tangent point to its first.
    on = np.flatnonzero(node_k >= 0)
    s = circles.offset(node_k[on], node_n[on])
    order = np.lexsort((s, node_k[on]))
    nodes, ks, ss = on[order], node_k[on][order], s[order]
    same = ks[1:] == ks[:-1]
    a, b = nodes[:-1][same], nodes[1:][same]
    delta = (ss[1:] - ss[:-1])[same]
    k_arc = ks[:-1][same]
    full = circles.full
    if full.any() and len(ks):
        first = np.flatnonzero(np.concatenate([[True], ks[1:] != ks[:-1]]))
        last = np.concatenate([first[1:] - 1, [len(ks) - 1]])
        wrap = full[ks[first]] & (last > first)
        a = np.concatenate([a, nodes[last[wrap]]])
        b = np.concatenate([b, nodes[first[wrap]]])
        delta = np.concatenate([delta, 2.0 * math.pi - (ss[last[wrap]] - ss[first[wrap]])])
        k_arc = np.concatenate([k_arc, ks[first[wrap]]])
    if len(a) == 0:
        return a, b, delta
    n_samples = np.maximum(1, np.ceil(delta / math.radians(2.0))).astype(np.intp)
    owner = np.repeat(np.arange(len(a)), n_samples)
    frac = np.arange(owner.size) - np.repeat(np.cumsum(n_samples) - n_samples, n_samples) + 0.5
    theta0 = np.arctan2(node_n[a, 1], node_n[a, 0])
    ang = theta0[owner] + delta[owner] * frac / n_samples[owner]
    pts = circles.centre[k_arc[owner]] + r * np.column_stack([np.cos(ang), np.sin(ang)])
    ok = np.ones(len(a), dtype=bool)
    np.logical_and.at(ok, owner, check.keeps(shapely.points(pts)))
    return a[ok], b[ok], delta[ok]
