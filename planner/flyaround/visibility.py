"""A shortest-path safety net for the §5.2 routes: the tangent graph of the safety contours.

The tangent construction of Grevtsov §5.2 draws tangents to the safety line of one area at a
time and places each pseudo-waypoint on the corridor's outer boundary. Where the safety zones
of neighbouring areas leave a gap narrower than the corridor, no pseudo-waypoint lands in the
gap, so the short way through it is never generated: on 300-field seeded sets of random fields
of 1-4 areas, 3-5% of the best routes were more than 10% longer than the true shortest path
(worst 1.38x). Making the tangents gap-aware would shrink that share, not remove it: the
construction remains a heuristic on a grid, and a gap narrower than one grid step holds no node
to aim at. Instead, the shortest path around the safety zones is computed exactly and offered
as one more candidate, which goes through the same rectification (§5.3) and the same exact
clearance and 120°-turn checks as the paper's routes. The chosen shortest route is then never
longer than this one, while the paper's routes stay the alternatives offered to the
controller, as a real AMAN would keep them.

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
segments per quadrant), which one field in 300 had. The arcs are flown as polylines of legs
tangent to the circle (at most :data:`ARC_STEP` of turn per waypoint), which never come inside
it and add 0.25% to an arc's length.

The graph only exists for areas that stay put: the shortest path around moving areas (§5.4)
depends on when each point is reached, which a static graph cannot express, so problems with
a moving area are left to the §5.2-§5.4 construction.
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
    # the arc of outward directions start + [0, span] [rad] to its area's safety zone.
    centre: FloatArray
    start: FloatArray
    span: FloatArray

    def __len__(self) -> int:
        return len(self.centre)

    def offset(self, k: IntArray, direction: FloatArray) -> tuple[NDArray[np.bool_], FloatArray]:
        """Whether each outward ``direction`` (m, 2) lies on circle ``k``'s arc, and where
        along it [rad from the arc's start]."""
        phi = np.arctan2(direction[:, 1], direction[:, 0])
        s = np.mod(phi - self.start[k], 2.0 * math.pi)
        full = self.span[k] >= 2.0 * math.pi
        wrap = s >= 2.0 * math.pi - _TOL
        s = np.where(wrap & ~full, 0.0, s)
        ok = full | (s <= self.span[k] + _TOL)
        return ok, np.minimum(s, self.span[k])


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
        return _Circles(np.zeros((0, 2)), np.zeros(0), np.zeros(0))
    return _Circles(np.concatenate(centres), np.concatenate(starts), np.concatenate(spans))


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


def _circle_pairs(circles: _Circles, r: float) -> _Tangents:
    # The four common tangents of every pair of circles of radius r: two outer ones (same
    # outward normal at both ends), two inner ones when the circles are apart by more than 2r.
    i, j = np.triu_indices(len(circles), k=1)
    d = circles.centre[j] - circles.centre[i]
    length = np.hypot(d[:, 0], d[:, 1])
    keep = length > 0.0
    i, j, d, length = i[keep], j[keep], d[keep], length[keep]
    u = d / length[:, None]
    w = np.column_stack([-u[:, 1], u[:, 0]])
    ka, kb, na, nb = [i, i], [j, j], [w, -w], [w, -w]
    far = length > 2.0 * r
    alpha = np.arccos(2.0 * r / length[far])
    for sign in (1.0, -1.0):
        m = _rotate(u[far], sign * alpha)
        ka.append(i[far])
        kb.append(j[far])
        na.append(m)
        nb.append(-m)
    ka_, kb_ = np.concatenate(ka), np.concatenate(kb)
    na_, nb_ = np.concatenate(na), np.concatenate(nb)
    ok_a, _ = circles.offset(ka_, na_)
    ok_b, _ = circles.offset(kb_, nb_)
    ok = ok_a & ok_b
    ka_, kb_, na_, nb_ = ka_[ok], kb_[ok], na_[ok], nb_[ok]
    return _Tangents(
        ka_,
        kb_,
        na_,
        nb_,
        circles.centre[ka_] + r * na_,
        circles.centre[kb_] + r * nb_,
    )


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
    ok, _ = circles.offset(ks, ns)
    return ks[ok], ns[ok]


def _clear(segments: FloatArray, geoms: NDArray[np.object_], clearance: float) -> NDArray[np.bool_]:
    # Exact test on the original polygons: every segment (m, 2, 2) keeps ``clearance``.
    if len(segments) == 0:
        return np.zeros(0, dtype=bool)
    lines = shapely.linestrings(segments)
    d = shapely.distance(lines[:, None], geoms[None, :]).min(axis=1)
    out: NDArray[np.bool_] = d >= clearance
    return out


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


def visibility_route(
    origin: FloatArray,
    destination: FloatArray,
    geometries: Sequence[BaseGeometry],
    clearance: float,
) -> FloatArray | None:
    """Shortest polyline [m] from ``origin`` to ``destination`` keeping ``clearance`` [m] from
    the static ``geometries`` [m], or ``None`` when the safety zones leave no way through.

    The tangent graph of the safety contours (Grevtsov §5.1's safety line, exactly): circles
    of radius ``clearance`` + :data:`MARGIN` around every convex vertex, tangent segments
    between them and from the end points that keep ``clearance`` from every area (exact
    shapely distances), arcs between neighbouring tangent points on a circle (checked every
    2°), and ``scipy.sparse.csgraph.dijkstra``. The arcs are returned as waypoints every
    :data:`ARC_STEP` at most, on legs tangent to the circle. Returns the waypoints (n, 2)
    including both end points.
    """
    o = np.asarray(origin, dtype=np.float64)
    f = np.asarray(destination, dtype=np.float64)
    geoms = np.array(list(geometries), dtype=object)
    ends = np.array([o, f])
    if geoms.size == 0 or _clear(ends[None], geoms, clearance)[0]:
        return ends
    r = clearance + MARGIN
    circles = _circles(list(geoms))
    pair = _circle_pairs(circles, r)
    keep = _clear(np.stack([pair.pa, pair.pb], axis=1), geoms, clearance)
    # Node table: 0 and 1 are the end points, then one node per tangent point on a circle.
    node_xy = [ends]
    node_k = [np.array([-1, -1])]
    node_n = [np.zeros((2, 2))]
    src: list[IntArray] = []
    dst: list[IntArray] = []
    count = 2
    m = int(keep.sum())
    node_xy += [pair.pa[keep], pair.pb[keep]]
    node_k += [pair.ka[keep], pair.kb[keep]]
    node_n += [pair.na[keep], pair.nb[keep]]
    src.append(count + np.arange(m))
    dst.append(count + m + np.arange(m))
    count += 2 * m
    for e in (0, 1):
        ks, ns = _point_tangents(circles, ends[e], r)
        pts = circles.centre[ks] + r * ns
        ok = _clear(np.stack([np.broadcast_to(ends[e], pts.shape), pts], axis=1), geoms, clearance)
        n_ok = int(ok.sum())
        node_xy.append(pts[ok])
        node_k.append(ks[ok])
        node_n.append(ns[ok])
        src.append(np.full(n_ok, e, dtype=np.intp))
        dst.append(count + np.arange(n_ok))
        count += n_ok
    xy = np.concatenate(node_xy)
    kk = np.concatenate(node_k)
    nn = np.concatenate(node_n)
    s_src, s_dst = np.concatenate(src), np.concatenate(dst)
    weights = [np.hypot(*(xy[s_src] - xy[s_dst]).T)]
    a_src, a_dst, a_len = _arcs(circles, kk, nn, r, geoms, clearance)
    arc_delta = dict(zip(zip(a_src.tolist(), a_dst.tolist(), strict=True), a_len, strict=True))
    weights.append(np.abs(a_len) * r)
    s = np.concatenate([s_src, a_src])
    t = np.concatenate([s_dst, a_dst])
    # A tiny floor keeps zero-length edges (coincident tangent points) as edges.
    w = np.maximum(np.concatenate(weights), 1e-6)
    graph = csr_matrix((w, (s, t)), shape=(count, count))
    dist, pred = dijkstra(graph, directed=False, indices=0, return_predecessors=True)
    if not math.isfinite(float(dist[1])):
        return None
    path = [1]
    while path[-1] != 0:
        path.append(int(pred[path[-1]]))
    path.reverse()
    out = [xy[0]]
    for a, b in itertools.pairwise(path):
        if (a, b) in arc_delta or (b, a) in arc_delta:
            delta = arc_delta[(a, b)] if (a, b) in arc_delta else -arc_delta[(b, a)]
            k = int(kk[a])
            theta0 = math.atan2(float(nn[a, 1]), float(nn[a, 0]))
            out.extend(_arc_points(circles.centre[k], r, theta0, float(delta)))
        out.append(xy[b])
    return _drop_collinear(np.array(out))


def _arcs(
    circles: _Circles,
    node_k: IntArray,
    node_n: FloatArray,
    r: float,
    geoms: NDArray[np.object_],
    clearance: float,
) -> tuple[IntArray, IntArray, FloatArray]:
    # Arc edges between neighbouring tangent points of each circle, as (from, to, signed angle
    # [rad]); an arc is kept when sample points every 2° along it keep ``clearance`` (another
    # area may cover part of the arc). A full circle (a point area) also joins its last
    # tangent point to its first.
    on = np.flatnonzero(node_k >= 0)
    _, s = circles.offset(node_k[on], node_n[on])
    order = np.lexsort((s, node_k[on]))
    nodes, ks, ss = on[order], node_k[on][order], s[order]
    same = ks[1:] == ks[:-1]
    a, b = nodes[:-1][same], nodes[1:][same]
    delta = (ss[1:] - ss[:-1])[same]
    k_arc = ks[:-1][same]
    full = circles.span >= 2.0 * math.pi
    if full.any():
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
    d = shapely.distance(shapely.points(pts)[:, None], geoms[None, :]).min(axis=1)
    ok = np.ones(len(a), dtype=bool)
    np.logical_and.at(ok, owner, d >= clearance)
    return a[ok], b[ok], delta[ok]
