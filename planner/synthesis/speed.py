"""Wind-compensated airspeed profile along the path (Erzberger eqs. 33–41).

The airspeed is piecewise linear in time at the acceleration limit (eq. 34); in turns it
follows eq. 38, the form that makes the heading equation integrable, so that every piece has an
analytic time: eq. 37 on straights, eqs. 39–41 in turns. Ground speed is eq. 33 (the
(Vw/Va)² ≪ 1 approximation of eq. 32): Vg = Va + Vw cos ψw, ψw the angle from the direction
the wind blows towards to the ground track.

Placement of speed changes (the rules of ERZBERGER_EXAMPLE.md): the change from one leg's level
to the next ends exactly at the end of the turn closing the leg; its start is found by
integrating backwards from there (:func:`_ideal_start`). Where it cannot fit (it would start
before the interval or overlap the previous change) it starts as soon as possible and ends
where the new level is reached. The change to the first level of an interval always starts
as soon as possible (at the interval's start): the time-controlled waypoint before it has
already been met with the previous interval's levels.

Hand-written, scalar ``math`` code on purpose: an interval has a handful of pieces and the
speed-level iteration evaluates it a few dozen times per synthesis (benchmarks/synthesis.py).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from planner.synthesis.model import Segment

_EPS_S = 1e-7  # [m] position tolerance for events falling on a segment boundary
_EPS_V = 1e-9  # [m/s] level differences below this need no speed change

PieceTuple = tuple[int, float, float, float, float, float, float]  # seg, p0, p1, t0, t1, v0, a


@dataclass(frozen=True, slots=True)
class Kin:
    """Per-segment constants of the kinematics: ``wal`` [m/s] along-track wind on a straight,
    ``w`` [m/s] wind speed and ``psiw0`` [rad] wind angle at the start of an arc."""

    arc: bool
    s0: float
    length: float
    wal: float
    w: float
    psiw0: float
    sign: int
    radius: float


def kinematics(segments: Sequence[Segment]) -> tuple[Kin, ...]:
    """Precompute the per-segment wind quantities of eq. 33 from each segment's wind."""
    out = []
    for sg in segments:
        w = math.hypot(sg.wind_x, sg.wind_y)
        theta = math.atan2(sg.wind_y, sg.wind_x)  # direction the wind blows towards
        wal = sg.wind_x * math.cos(sg.heading0) + sg.wind_y * math.sin(sg.heading0)
        sign = 0 if sg.turn == 0.0 else (1 if sg.turn > 0 else -1)
        out.append(
            Kin(sg.turn != 0.0, sg.s0, sg.length, wal, w, sg.heading0 - theta, sign, sg.radius)
        )
    return tuple(out)


def _g(psi: float, c1: float, c2: float) -> float:
    """Continuous branch of atan((C2/C1) tan(ψ/2)) (the antiderivative in eqs. 39, 41)."""
    half = 0.5 * psi
    m = round(half / math.pi)
    r = half - m * math.pi
    return math.atan2(c2 * math.sin(r), c1 * math.cos(r)) + m * math.pi


def _g_inv(val: float, c1: float, c2: float) -> float:
    """Inverse of :func:`_g`: ψ [rad] with _g(ψ) = val (eq. 39 solved for ψw)."""
    m = round(val / math.pi)
    r = val - m * math.pi
    return 2.0 * (math.atan2(c1 * math.sin(r), c2 * math.cos(r)) + m * math.pi)


def straight_piece(v0: float, wal: float, d: float, a: float) -> tuple[float, float]:
    """Time [s] and final airspeed [m/s] over a straight of length ``d`` [m] starting at
    airspeed ``v0`` [m/s] with along-track wind ``wal`` [m/s] and acceleration ``a`` [m/s²]
    (Erzberger eq. 37)."""
    vg0 = v0 + wal
    if a == 0.0:
        return d / vg0, v0
    disc = vg0 * vg0 + 2.0 * a * d
    vg1 = math.sqrt(disc) if disc > 0.0 else 0.0
    dt = (vg1 - vg0) / a
    return dt, v0 + a * dt


def arc_tbar(v0: float, w: float, psiw0: float, dpsi: float, radius: float) -> float:
    """The time t̄ [s] of Erzberger eq. 41 (the turn time at constant airspeed ``v0`` [m/s])
    for a heading change ``dpsi`` [rad] (signed) from wind angle ``psiw0`` [rad], wind ``w``
    [m/s], ``radius`` [m]."""
    c1 = v0 + w
    c2 = math.sqrt(v0 * v0 - w * w)
    sign = 1.0 if dpsi > 0 else -1.0
    return 2.0 * radius * sign / c2 * (_g(psiw0 + dpsi, c1, c2) - _g(psiw0, c1, c2))


def arc_piece(
    v0: float, w: float, psiw0: float, dpsi: float, radius: float, a: float
) -> tuple[float, float]:
    """Time [s] and final airspeed [m/s] over an arc of heading change ``dpsi`` [rad] with the
    airspeed of eq. 38 anchored at ``v0`` [m/s] (Erzberger eqs. 38, 41)."""
    tbar = arc_tbar(v0, w, psiw0, dpsi, radius)
    if a == 0.0:
        return tbar, v0
    disc = 1.0 + 2.0 * a * tbar / v0
    tau = v0 / a * (-1.0 + math.sqrt(disc)) if disc > 0.0 else -v0 / a
    return tau, v0 + a * (1.0 + w * math.cos(psiw0 + dpsi) / v0) * tau


def arc_airspeed(v0: float, w: float, psiw0: float, psiw: float, a: float, tau: float) -> float:
    """Airspeed [m/s] at ``tau`` [s] into a turn piece at wind angle ``psiw`` [rad] (eq. 38)."""
    return v0 + a * (1.0 + w * math.cos(psiw) / v0) * tau


def arc_wind_angle(
    v0: float, w: float, psiw0: float, sign: int, radius: float, a: float, tau: float
) -> float:
    """Wind angle ψw [rad] at ``tau`` [s] into a turn piece (Erzberger eq. 39)."""
    c1 = v0 + w
    c2 = math.sqrt(v0 * v0 - w * w)
    arg = _g(psiw0, c1, c2) + c2 / (2.0 * radius * sign) * (tau + a / (2.0 * v0) * tau * tau)
    return _g_inv(arg, c1, c2)


def _piece(k: Kin, p0: float, p1: float, v0: float, a: float) -> tuple[float, float]:
    if k.arc:
        return arc_piece(
            v0, k.w, k.psiw0 + k.sign * p0 / k.radius, k.sign * (p1 - p0) / k.radius, k.radius, a
        )
    return straight_piece(v0, k.wal, p1 - p0, a)


def _ideal_start(
    kins: Sequence[Kin], j_last: int, j_first: int, vf: float, vt: float, a: float
) -> float | None:
    """Path distance [m] where a change from ``vf`` to ``vt`` [m/s] at ``a`` [m/s²] must start
    to end exactly at the end of segment ``j_last``; None if it would start before segment
    ``j_first``. Integrates backwards: eq. 37 inverted on straights; in turns eq. 38 anchored
    at the turn's start (fixed point on the unknown entry airspeed) or, when the change starts
    inside the turn, eqs. 38–41 solved in closed form for the start angle."""
    v = vt
    for j in range(j_last, j_first - 1, -1):
        k = kins[j]
        if not k.arc:
            vge, vgf = v + k.wal, vf + k.wal
            need = (vge * vge - vgf * vgf) / (2.0 * a)
            if need <= k.length:
                return k.s0 + k.length - need
            v = math.sqrt(max(vge * vge - 2.0 * a * k.length, 0.0)) - k.wal
            continue
        dpsi = k.sign * k.length / k.radius
        psib = k.psiw0 + dpsi
        _, vend = arc_piece(vf, k.w, k.psiw0, dpsi, k.radius, a)
        if (vend - v) * a >= 0.0:
            # Starts inside this turn, at level vf: eq. 38 at the end gives τ, eq. 41 t̄,
            # eq. 39 the start angle.
            tau = (v - vf) / (a * (1.0 + k.w * math.cos(psib) / vf))
            tbar = tau + a * tau * tau / (2.0 * vf)
            c1, c2 = vf + k.w, math.sqrt(vf * vf - k.w * k.w)
            psis = _g_inv(_g(psib, c1, c2) - k.sign * c2 * tbar / (2.0 * k.radius), c1, c2)
            return k.s0 + k.radius * abs(psis - k.psiw0)
        v0 = v - a * arc_tbar(v, k.w, k.psiw0, dpsi, k.radius)
        for _ in range(30):
            tau, v1 = arc_piece(v0, k.w, k.psiw0, dpsi, k.radius, a)
            nv0 = v0 - (v1 - v)
            if abs(nv0 - v0) < 1e-10:
                v0 = nv0
                break
            v0 = nv0
        v = v0
    return None


def _arc_ramp_end(k: Kin, p: float, v: float, a: float, vt: float) -> float:
    """Distance [m] into arc ``k`` (after ``p``) where eq. 38 reaches ``vt`` [m/s]
    (Illinois regula falsi; the bracket [p, length] is known to contain it)."""
    lo, hi = p, k.length
    flo = v - vt
    fhi = _piece(k, p, hi, v, a)[1] - vt
    side = 0
    q = hi
    for _ in range(60):
        q = (lo * fhi - hi * flo) / (fhi - flo)
        fq = _piece(k, p, q, v, a)[1] - vt
        if abs(fq) < 1e-10 or hi - lo < 1e-9:
            break
        if fq * fhi > 0.0:
            hi, fhi = q, fq
            if side == -1:
                flo *= 0.5
            side = -1
        else:
            lo, flo = q, fq
            if side == 1:
                fhi *= 0.5
            side = 1
    return q


@dataclass(frozen=True, slots=True)
class Flight:
    """Result of flying one interval: end time [s], end airspeed [m/s], the pieces (when
    recorded) and whether a speed change was left unfinished at the interval's end."""

    t: float
    v: float
    pieces: tuple[PieceTuple, ...]
    incomplete: bool


def fly_interval(
    kins: Sequence[Kin],
    leg_seg_end: Sequence[int],
    leg_end_s: Sequence[float],
    leg_lo: int,
    leg_hi: int,
    levels: Sequence[float],
    v_final: float | None,
    v_in: float,
    t_in: float,
    accel: float,
    within_leg: bool,
    record: bool,
) -> Flight:
    """Fly legs ``leg_lo``..``leg_hi`` at the airspeed ``levels`` [m/s] (one per leg) from
    airspeed ``v_in`` [m/s] at time ``t_in`` [s]; ``v_final`` [m/s] is the airspeed to reach
    at the end (the last interval only). ``leg_seg_end[k]`` is the index after the last
    segment of leg k, ``leg_end_s[k]`` [m] the path distance at its end; ``accel`` [m/s²]."""
    j_lo = leg_seg_end[leg_lo - 1]
    j_hi = leg_seg_end[leg_hi]
    s_lo = leg_end_s[leg_lo - 1]
    # Ramps: (v_from, v_to, ideal_start or None, ideal_end, min_start).
    ramps: list[tuple[float, float, float | None, float, float]] = []
    if abs(levels[0] - v_in) > _EPS_V:
        ramps.append((v_in, levels[0], None, 0.0, s_lo))
    targets = [
        (levels[k - leg_lo - 1], levels[k - leg_lo], k - 1) for k in range(leg_lo + 1, leg_hi + 1)
    ]
    if v_final is not None:
        targets.append((levels[-1], v_final, leg_hi))
    for vf, vt, kend in targets:
        if abs(vt - vf) <= _EPS_V:
            continue
        a = accel if vt > vf else -accel
        first = leg_seg_end[kend - 1] if within_leg and kend - 1 >= leg_lo else j_lo
        min_start = leg_end_s[kend - 1] if within_leg and kend - 1 >= leg_lo else s_lo
        st = _ideal_start(kins, leg_seg_end[kend] - 1, first, vf, vt, a)
        ramps.append((vf, vt, st, leg_end_s[kend], min_start))

    pieces: list[PieceTuple] = []
    t, v = t_in, v_in
    ri, nr = 0, len(ramps)
    active = False
    end_known: float | None = None
    a = 0.0
    vt = 0.0
    prev_end = s_lo
    for j in range(j_lo, j_hi):
        k = kins[j]
        p, length = 0.0, k.length
        while p < length - _EPS_S:
            if active:
                if end_known is not None:
                    e = end_known - k.s0
                    if e <= length + _EPS_S:
                        e = min(e, length)
                        dt, _ = _piece(k, p, e, v, a)
                        if record:
                            pieces.append((j, p, e, t, t + dt, v, a))
                        t += dt
                        v, p, active, prev_end = vt, e, False, k.s0 + e
                        ri += 1
                        continue
                    dt, v1 = _piece(k, p, length, v, a)
                else:
                    dt, v1 = _piece(k, p, length, v, a)
                    if (v1 - vt) * a >= 0.0:
                        if k.arc:
                            e = _arc_ramp_end(k, p, v, a, vt)
                        else:
                            vg0, vg1 = v + k.wal, vt + k.wal
                            e = p + (vg1 * vg1 - vg0 * vg0) / (2.0 * a)
                        e = min(e, length)
                        dt, _ = _piece(k, p, e, v, a)
                        if record:
                            pieces.append((j, p, e, t, t + dt, v, a))
                        t += dt
                        v, p, active, prev_end = vt, e, False, k.s0 + e
                        ri += 1
                        continue
                if record:
                    pieces.append((j, p, length, t, t + dt, v, a))
                t += dt
                v = v1
                break
            if ri < nr:
                vf, vt, ideal, iend, min_start = ramps[ri]
                start = max(prev_end, min_start)
                if ideal is not None and ideal >= start - _EPS_S:
                    start, end_known = max(ideal, start), iend
                else:
                    end_known = None
                rel = start - k.s0
                if rel < length - _EPS_S:
                    if rel > p + _EPS_S:
                        dt, _ = _piece(k, p, rel, v, 0.0)
                        if record:
                            pieces.append((j, p, rel, t, t + dt, v, 0.0))
                        t += dt
                        p = rel
                    a = accel if vt > vf else -accel
                    v = vf if abs(v - vf) < 1e-6 else v
                    active = True
                    continue
            dt, _ = _piece(k, p, length, v, 0.0)
            if record:
                pieces.append((j, p, length, t, t + dt, v, 0.0))
            t += dt
            break
    return Flight(t, v, tuple(pieces), active or ri < nr)
