"""Horizontal path of lines and arcs through Erzberger waypoints (Erzberger eqs. 1–28).

The path is computed backwards from the last waypoint, as in the paper: each waypoint's turn is
built from the heading that leaves it (known from the later waypoints) and the position of the
previous waypoint. Ordinary waypoints round the corner with a tangent arc (eqs. 2–12);
final-heading waypoints are passed at the end of the turn, which goes the way whose centre is
nearer the previous waypoint (eqs. 13–28). The flight from the initial position and heading to
the first waypoint is the shortest turn–straight (first waypoint ordinary) or
turn–straight–turn (first waypoint final heading) path.

The tangent constructions of eqs. 19–26 are written once, for two circles with signed radii
(:func:`_tangent`): a point is a circle of radius 0, which gives eqs. 21–26 exactly. We
hand-write this (a few lines of trigonometry) because shapely has no tangent construction and
the per-waypoint code must stay fast (plain floats, no arrays).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from planner.synthesis.model import Diagnostic, Segment, Waypoint, WaypointKind
from planner.units import G0

TWO_PI = 2.0 * math.pi
_EPS_ANGLE = 1e-12  # [rad] turns smaller than this are no turn (round-off of aligned waypoints)
_EPS_LEN = 1e-6  # [m] straights shorter than this are dropped; overlaps beyond it are errors


def wrap_pi(a: float) -> float:
    """Angle [rad] wrapped to (-π, π] (the paper's ``mod 180°``, eqs. 3, 23, 24)."""
    a = math.fmod(a + math.pi, TWO_PI)
    if a <= 0.0:
        a += TWO_PI
    return a - math.pi


def directed_turn(heading_in: float, heading_out: float, sign: int) -> float:
    """Signed heading change [rad] from ``heading_in`` to ``heading_out`` turning right
    (``sign`` = +1) or left (-1), in [0, 2π) times ``sign``."""
    d = math.fmod(sign * (heading_out - heading_in), TWO_PI)
    if d < 0.0:
        d += TWO_PI
    if d < _EPS_ANGLE or d > TWO_PI - _EPS_ANGLE:
        return 0.0
    return sign * d


def turn_centre(
    x: float, y: float, heading: float, radius: float, sign: int
) -> tuple[float, float]:
    """Centre [m] of a turn of ``radius`` [m] through (x, y) [m] at ``heading`` [rad], to the
    right (``sign`` = +1, eqs. 13–14) or left (-1, eqs. 15–16)."""
    return x - sign * radius * math.sin(heading), y + sign * radius * math.cos(heading)


def min_turn_radius(max_groundspeed: float, max_bank: float) -> float:
    """Minimum turn radius R = Vg_max² / (g tan φ_max) [m] (Erzberger eq. 1).

    ``max_groundspeed`` [m/s] (maximum airspeed plus the wind speed), ``max_bank`` [rad].
    """
    return max_groundspeed**2 / (G0 * math.tan(max_bank))


def _tangent(
    cx1: float, cy1: float, sr1: float, cx2: float, cy2: float, sr2: float
) -> tuple[float, float] | None:
    """Heading [rad] and length [m] of the straight leaving circle 1 and joining circle 2.

    Circles are given by centre [m] and signed radius ``sr`` = sign·R [m] (sign +1 for a right
    turn, -1 left; 0 for a point). With ψ the heading of the straight, the departure point is
    C1 - sr1·n(ψ) and the arrival point C2 - sr2·n(ψ) (n = right normal), so
    C2 - C1 = L·u(ψ) + (sr2 - sr1)·n(ψ); for a point and a circle this is Erzberger eqs. 19–26.
    None when no such tangent exists (a point inside the circle, overlapping circles).
    """
    dx, dy = cx2 - cx1, cy2 - cy1
    k = sr2 - sr1
    d2 = dx * dx + dy * dy
    l2 = d2 - k * k
    if l2 < 0.0:
        return None
    length = math.sqrt(l2)
    heading = math.atan2(dy, dx) - math.atan2(k, length)
    return wrap_pi(heading), length


@dataclass(frozen=True, slots=True)
class _Turn:
    """A turn at a waypoint: start point, heading in, signed angle, radius."""

    xs: float
    ys: float
    heading_in: float
    turn: float
    radius: float


@dataclass(frozen=True, slots=True)
class HorizontalPath:
    """Segments in flight order, the path distance [m] at the end of each waypoint's turn
    (``leg_end_s[k]`` for waypoint k; ``leg_end_s[0]`` = 0) and the turns (waypoint index,
    signed angle [rad], radius [m])."""

    segments: tuple[Segment, ...]
    leg_end_s: tuple[float, ...]
    turns: tuple[tuple[int, float, float], ...]
    diagnostics: tuple[Diagnostic, ...]


def _arc_end(t: _Turn) -> tuple[float, float, float]:
    """End point [m] and heading [rad] of a turn."""
    if t.turn == 0.0:
        return t.xs, t.ys, t.heading_in
    sign = 1 if t.turn > 0 else -1
    cx, cy = turn_centre(t.xs, t.ys, t.heading_in, t.radius, sign)
    h1 = t.heading_in + t.turn
    return cx + sign * t.radius * math.sin(h1), cy - sign * t.radius * math.cos(h1), h1


def _final_heading_turn(
    wp: Waypoint, radius: float, heading_out: float, px: float, py: float, i: int
) -> tuple[_Turn, Diagnostic | None]:
    """Turn ending at final-heading waypoint ``wp`` with ``heading_out`` [rad], flown from the
    point (px, py) [m] (eqs. 13–28). The side whose centre is nearer (px, py) is chosen; on a
    tie (previous point on the line of the final heading) the smaller turn."""
    cands: list[tuple[float, float, int, float, float]] = []
    for sign in (1, -1):
        cx, cy = turn_centre(wp.x, wp.y, heading_out, radius, sign)
        d2 = (cx - px) ** 2 + (cy - py) ** 2  # eqs. 17-18
        cands.append((d2, 0.0, sign, cx, cy))
    d2r, d2l = cands[0][0], cands[1][0]
    if abs(d2r - d2l) <= 1e-9 * max(d2r, d2l, 1.0):
        # Tie: both trajectories have the same length; take the smaller heading change.
        best = None
        for _d2, _, sign, cx, cy in cands:
            tan = _tangent(px, py, 0.0, cx, cy, sign * radius)
            if tan is None:
                continue
            turn = directed_turn(tan[0], heading_out, sign)
            if best is None or abs(turn) < abs(best[1]):
                best = (sign, turn, cx, cy, tan)
        if best is None:
            return _bad_turn(wp, heading_out), _inside(i, radius)
        sign, turn, cx, cy, tan = best
    else:
        d2, _, sign, cx, cy = min(cands)
        if d2 < radius * radius:
            return _bad_turn(wp, heading_out), _inside(i, radius)
        tan = _tangent(px, py, 0.0, cx, cy, sign * radius)
        if tan is None:
            return _bad_turn(wp, heading_out), _inside(i, radius)
        turn = directed_turn(tan[0], heading_out, sign)
    heading_in, length = tan
    xs, ys = px + length * math.cos(heading_in), py + length * math.sin(heading_in)  # eqs. 27-28
    return _Turn(xs, ys, heading_in, turn, radius), None


def _bad_turn(wp: Waypoint, heading_out: float) -> _Turn:
    return _Turn(wp.x, wp.y, heading_out, 0.0, 0.0)


def _inside(i: int, radius: float) -> Diagnostic:
    return Diagnostic(
        "inside_turn_circle",
        f"waypoints {i - 1} and {i} are too close: waypoint {i - 1} lies inside the "
        f"{radius:.0f} m turn circle of waypoint {i}",
        (i - 1, i),
    )


def _ordinary_turn(
    wp: Waypoint, radius: float, heading_in: float, heading_out: float, i: int
) -> tuple[_Turn, Diagnostic | None]:
    """Tangent arc rounding the corner at ordinary waypoint ``wp`` (eqs. 3–4, 11–12)."""
    turn = wrap_pi(heading_out - heading_in)  # eq. 3
    if abs(turn) < _EPS_ANGLE:
        return _Turn(wp.x, wp.y, heading_in, 0.0, radius), None
    if abs(turn) > math.pi - 1e-6:
        return _bad_turn(wp, heading_out), Diagnostic(
            "reversal_at_ordinary_waypoint",
            f"the path reverses at ordinary waypoint {i}: make it a final-heading waypoint",
            (i,),
        )
    b = radius * math.tan(abs(turn) / 2.0)  # eq. 4
    xs, ys = wp.x - b * math.cos(heading_in), wp.y - b * math.sin(heading_in)  # eqs. 11-12
    return _Turn(xs, ys, heading_in, turn, radius), None


def _csc(
    x0: float, y0: float, h0: float, r0: float, wp: Waypoint, r1: float, heading_out: float
) -> tuple[_Turn, _Turn] | None:
    """Shortest turn–straight–turn from (x0, y0, h0) to final-heading ``wp`` (the paper's
    simplified solution, Refs. 3 and 6): the best of the four right/left combinations."""
    best: tuple[float, _Turn, _Turn] | None = None
    for s0 in (1, -1):
        c0x, c0y = turn_centre(x0, y0, h0, r0, s0)
        for s1 in (1, -1):
            c1x, c1y = turn_centre(wp.x, wp.y, heading_out, r1, s1)
            tan = _tangent(c0x, c0y, s0 * r0, c1x, c1y, s1 * r1)
            if tan is None:
                continue
            heading, length = tan
            a0 = directed_turn(h0, heading, s0)
            a1 = directed_turn(heading, heading_out, s1)
            total = r0 * abs(a0) + length + r1 * abs(a1)
            if best is None or total < best[0] - 1e-9:
                t0 = _Turn(x0, y0, h0, a0, r0)
                ex, ey, _ = _arc_end(t0)
                t1 = _Turn(
                    ex + length * math.cos(heading),
                    ey + length * math.sin(heading),
                    heading,
                    a1,
                    r1,
                )
                best = (total, t0, t1)
    return None if best is None else (best[1], best[2])


def build_path(
    waypoints: tuple[Waypoint, ...],
    radii: tuple[float, ...],
    initial_heading: float,
    final_heading: float,
) -> HorizontalPath:
    """Lines and arcs through ``waypoints`` (Erzberger eqs. 2–28), computed backwards.

    ``radii`` [m] the turn radius at each waypoint (already resolved, eq. 1);
    ``initial_heading`` [rad] at waypoint 0, ``final_heading`` [rad] at the last waypoint (the
    runway heading in the runway frame: 0). Diagnostics name the waypoints (0-based) as the
    paper's "waypoints i and i+1 are too close".
    """
    n = len(waypoints)
    turns: list[_Turn | None] = [None] * n
    diags: list[Diagnostic] = []
    heading_out = final_heading
    for i in range(n - 1, 1, -1):
        wp, prev = waypoints[i], waypoints[i - 1]
        if wp.kind is WaypointKind.ORDINARY:
            heading_in = math.atan2(wp.y - prev.y, wp.x - prev.x)  # eq. 2
            t, d = _ordinary_turn(wp, radii[i], heading_in, heading_out, i)
        else:
            t, d = _final_heading_turn(wp, radii[i], heading_out, prev.x, prev.y, i)
        if d is not None:
            # As in the paper, the computation stops at the first unflyable waypoint.
            return HorizontalPath((), (), (), (d,))
        turns[i] = t
        heading_out = t.heading_in
    # The flight from the initial position and heading to waypoint 1.
    w0, w1 = waypoints[0], waypoints[1]
    first: _Turn | None = None
    if w1.kind is WaypointKind.ORDINARY:
        best: tuple[float, _Turn] | None = None
        for sign in (1, -1):
            cx, cy = turn_centre(w0.x, w0.y, initial_heading, radii[0], sign)
            tan = _tangent(cx, cy, sign * radii[0], w1.x, w1.y, 0.0)
            if tan is None:
                continue
            a0 = directed_turn(initial_heading, tan[0], sign)
            total = radii[0] * abs(a0) + tan[1]
            if best is None or total < best[0] - 1e-9:
                best = (total, _Turn(w0.x, w0.y, initial_heading, a0, radii[0]))
        if best is None:
            diags.append(
                Diagnostic(
                    "inside_turn_circle",
                    "waypoints 0 and 1 are too close: waypoint 1 lies inside both initial "
                    "turn circles",
                    (0, 1),
                )
            )
        else:
            first = best[1]
            _, _, h = _arc_end(first)
            t, d = _ordinary_turn(w1, radii[1], h, heading_out, 1)
            if d is not None:
                diags.append(d)
            turns[1] = t
    else:
        csc = _csc(w0.x, w0.y, initial_heading, radii[0], w1, radii[1], heading_out)
        if csc is None:
            diags.append(
                Diagnostic(
                    "no_path_to_first_waypoint",
                    "waypoints 0 and 1 are too close: no turn–straight–turn path joins them",
                    (0, 1),
                )
            )
        else:
            first, turns[1] = csc
    if diags:
        return HorizontalPath((), (), (), tuple(diags))
    assert first is not None
    return _assemble(first, turns, diags)


def _assemble(first: _Turn, turns: list[_Turn | None], diags: list[Diagnostic]) -> HorizontalPath:
    """Forward list of segments; checks every straight for overlap of adjacent turns (eq. 5)."""
    segs: list[Segment] = []
    leg_end = [0.0]
    turn_list: list[tuple[int, float, float]] = []
    s = 0.0
    if first.turn != 0.0:
        segs.append(_arc_segment(1, s, first))
        s += first.radius * abs(first.turn)
    x, y, h = _arc_end(first)
    for i in range(1, len(turns)):
        t = turns[i]
        assert t is not None
        dx, dy = t.xs - x, t.ys - y
        length = dx * math.cos(h) + dy * math.sin(h)
        if length < -_EPS_LEN:
            diags.append(
                Diagnostic(
                    "turns_overlap",
                    f"waypoints {i - 1} and {i} are too close: their turns overlap by "
                    f"{-length:.1f} m",
                    (i - 1, i),
                )
            )
        if length > _EPS_LEN:
            segs.append(
                Segment(leg=i, s0=s, x0=x, y0=y, heading0=h, length=length, turn=0.0, radius=0.0)
            )
            s += length
        if t.turn != 0.0:
            segs.append(_arc_segment(i, s, t))
            s += t.radius * abs(t.turn)
            turn_list.append((i, t.turn, t.radius))
        x, y, h = _arc_end(t)
        leg_end.append(s)
    if diags:
        return HorizontalPath((), (), (), tuple(diags))
    return HorizontalPath(tuple(segs), tuple(leg_end), tuple(turn_list), ())


def _arc_segment(leg: int, s: float, t: _Turn) -> Segment:
    return Segment(
        leg=leg,
        s0=s,
        x0=t.xs,
        y0=t.ys,
        heading0=t.heading_in,
        length=t.radius * abs(t.turn),
        turn=t.turn,
        radius=t.radius,
    )


def position(seg: Segment, p: float) -> tuple[float, float, float]:
    """Position (x, y) [m] and ground heading [rad] at distance ``p`` [m] into ``seg``."""
    if seg.turn == 0.0:
        c, s_ = math.cos(seg.heading0), math.sin(seg.heading0)
        return seg.x0 + p * c, seg.y0 + p * s_, seg.heading0
    sign = 1 if seg.turn > 0 else -1
    cx, cy = turn_centre(seg.x0, seg.y0, seg.heading0, seg.radius, sign)
    h = seg.heading0 + sign * p / seg.radius
    return cx + sign * seg.radius * math.sin(h), cy - sign * seg.radius * math.cos(h), h
