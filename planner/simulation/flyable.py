"""Flyable references of 4-D plans (planner.plan): fly-by turns and the airspeed-rate limit.

A 4-D plan (planner.plan) is a polyline: its turns are course changes at the waypoints. To be
flyable it is rounded here by tangent arcs (fly-by turns) of the radius a turn at
``turn_bank`` needs at the local ground speed, ``R = Vg^2 / (g tan(bank))`` (E72 eq. 1's
relation), and re-timed so the reference still passes the gate and the end at the plan's
times (the arcs shorten the path by a few hundred metres; that time is spread evenly over the
entry->gate and gate->end sections, a ground-speed change of ~1 %).

A plan's speeds also have to be flyable: the kinematic planner changes speed from one sample
to the next without an acceleration limit - in particular its final starts at the approach
speed, so at the gate the speed drops by up to ~50 m/s (100 kt) at once. The reference limits
the airspeed rate to ``accel`` (0.25 m/s^2: the aircraft model always has 0.3 m/s^2 of
deceleration, speedbrakes included, and the feedback needs the rest), decelerating early
enough and re-timing each section to keep the plan's times where its speeds allow; where they
do not, the reference keeps the threshold time (the STA) and passes the gate late, by
``Reference.gate_delay`` (:func:`from_trajectory`).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import brentq

from planner.errors import PlannerError
from planner.kinematics import Trajectory
from planner.simulation.reference import DEFAULT_TAIL, Reference, from_grid, local_plane
from planner.units import DEG, G0

FloatArray = NDArray[np.float64]

DEFAULT_TURN_BANK = 20.0 * DEG  # fly-by turns of a rounded plan (transport practice 15-25 deg)
# m/s^2 airspeed rate of a plan's reference: below the 0.3 m/s^2 the aircraft model always
# has (planner.simulation.aircraft.DECEL_DEVICES), leaving margin for the feedback; a clean
# transport decelerates ~0.5 m/s^2 level at idle, about half that descending
DEFAULT_ACCEL = 0.25


def from_trajectory(
    traj: Trajectory,
    *,
    gate_index: int | None = None,
    dt: float = 1.0,
    turn_bank: float = DEFAULT_TURN_BANK,
    accel: float = DEFAULT_ACCEL,
    cas_max: float | None = None,
    tail: float = DEFAULT_TAIL,
) -> Reference:
    """The reference of a 4-D plan's trajectory (planner.kinematics.Trajectory, one path).

    Corners are rounded by fly-by arcs (module docstring) and the result re-timed so the gate
    (sample ``gate_index``) and the end keep the plan's times. ``turn_bank`` [rad] sets the
    arc radii; where two corners leave no room for such arcs the radius shrinks (the bank
    check of :func:`violations` then reports it). The plan's speed steps (its kinematic model
    changes speed at a sample, e.g. to the approach speed at the gate) become ramps of at most
    ``accel`` [m/s^2], placed before a deceleration and after an acceleration, and each section
    (entry->gate, gate->end) flies the plan's airspeeds times a factor that keeps its time,
    at most ``cas_max`` [m/s] CAS (None: the plan's own highest CAS in that section, which the
    planner keeps within the type's VMO/MMO). A deceleration into the gate that the first
    section cannot make up for continues past the gate so that the threshold time holds; the
    gate is then passed ``gate_delay`` late (:func:`_flyable_timing`). ``gate_time`` and
    ``end_time`` stay the plan's.
    """
    if traj.time.ndim != 1:
        raise PlannerError("from_trajectory takes one trajectory (1-D arrays)")
    t_old = traj.time - traj.time[0]
    proj = local_plane(float(np.mean(traj.lat)), float(np.mean(traj.lon)))
    e, n = proj.transform(traj.lon, traj.lat)
    e, n = np.asarray(e, float), np.asarray(n, float)
    s_old = np.concatenate(([0.0], np.cumsum(np.hypot(np.diff(e), np.diff(n)))))
    keep = np.concatenate(([True], np.diff(s_old) > 1.0))
    gi = len(s_old) - 1 if gate_index is None else int(gate_index)
    s_gate_old = s_old[min(gi, len(s_old) - 1)]
    e, n, s_k, t_k = e[keep], n[keep], s_old[keep], t_old[keep]
    # the polyline's vertices: samples where the course changes (the plan samples every ~1 km
    # along straight legs); ground speed per vertex from the whole legs around it
    head = np.arctan2(np.diff(e), np.diff(n))
    turn = np.abs((np.diff(head) + math.pi) % (2 * math.pi) - math.pi)
    vert = np.concatenate(([0], 1 + np.flatnonzero(turn > 0.05 * DEG), [len(e) - 1]))
    gs = np.interp(s_k[vert], s_k[1:], np.diff(s_k) / np.maximum(np.diff(t_k), 1e-9))
    pe, pn = _rounded(e[vert], n[vert], gs, turn_bank)
    s_new = np.concatenate(([0.0], np.cumsum(np.hypot(np.diff(pe), np.diff(pn)))))
    s_gate_new = _project_distance(pe, pn, s_new, e[0], n[0], *_point_at(e, n, s_k, s_gate_old))
    # distance along the rounded path -> distance along the plan: linear on entry..gate and
    # gate..end, so the gate and the end keep their times
    knots_new = np.array([0.0, s_gate_new, s_new[-1]])
    knots_old = np.array([0.0, s_gate_old, s_k[-1]])
    if not np.all(np.diff(knots_new) > 0.0):
        knots_new, knots_old = knots_new[[0, 2]], knots_old[[0, 2]]
    s_map = np.interp(s_new, knots_new, knots_old)
    t_new = np.interp(s_map, s_old, t_old)
    alt = np.interp(s_map, s_old, traj.altitude)
    tas = np.interp(s_map, s_old, traj.tas)
    cas = np.interp(s_map, s_old, traj.cas)
    wind = np.interp(s_map, s_old, traj.groundspeed - traj.tas)
    g_new = int(np.searchsorted(s_new, s_gate_new))
    t_ref, tas = _flyable_timing(s_new, t_new, tas, cas, wind, accel, g_new, cas_max)
    end_t = float(t_ref[-1])
    grid = np.arange(0.0, end_t + tail + 0.5 * dt, dt)
    sg = np.interp(np.minimum(grid, end_t), t_ref, s_new)
    ge, gn = np.interp(sg, s_new, pe), np.interp(sg, s_new, pn)
    gh, gv = np.interp(sg, s_new, alt), np.interp(sg, s_new, tas)
    ve_end = (pe[-1] - pe[-2]) / max(t_ref[-1] - t_ref[-2], 1e-9)
    vn_end = (pn[-1] - pn[-2]) / max(t_ref[-1] - t_ref[-2], 1e-9)
    extra = np.maximum(grid - end_t, 0.0)
    ge, gn = ge + ve_end * extra, gn + vn_end * extra
    gate_t = float(np.interp(s_gate_old, s_old, t_old))
    end_plan = float(t_old[-1])
    gate_delay = float(np.interp(s_gate_new, s_new, t_ref)) - gate_t
    return from_grid(
        proj, grid, ge, gn, gh, gv, dt, float(traj.time[0]), gate_t, end_plan,
        gate_delay=gate_delay, end_delay=end_t - end_plan,
    )  # fmt: skip


def _flyable_timing(
    s: FloatArray,
    t: FloatArray,
    tas: FloatArray,
    cas: FloatArray,
    wind: FloatArray,
    accel: float,
    gate: int,
    cas_max: float | None,
) -> tuple[FloatArray, FloatArray]:
    """Times [s] and TAS [m/s] at the distances ``s`` [m] of a plan (its times ``t``, ``tas``,
    ``cas`` [m/s] and ground speed minus TAS ``wind`` [m/s] there) flown with the airspeed
    changing by at most ``accel`` [m/s^2]; point ``gate`` starts the final section.

    Each section (entry->gate, gate->end) flies the plan's TAS times a factor (the plan's
    wind kept), capped at ``cas_max`` CAS (None: the plan's highest CAS in the section), held
    within the ``v^2 = v0^2 + 2 a ds`` envelope of the ground speed (decelerations start
    early enough, accelerations end late enough); the factors are found so both sections
    keep their durations. When the entry->gate section cannot (the plan's speed drops at the
    gate - the planner's final starts at approach speed - faster than ``accel`` allows, and
    the time the earlier deceleration loses cannot be made up below the cap), part of the
    deceleration moves past the gate: the gate is passed at the ground speed ``v_g`` that
    keeps the threshold time, decelerating at ``accel`` on both sides of it, and the gate is
    passed late (the threshold, where the STA is, takes precedence).
    """
    ds = np.diff(s)
    ok = ds > 0
    g = int(min(max(gate, 1), len(s) - 1))
    sec = np.arange(len(s)) >= g
    ratio = tas / np.maximum(cas, 1.0)
    cap = np.empty_like(tas)
    for k in (False, True):
        c = float(np.max(cas[sec == k])) if cas_max is None else cas_max
        cap[sec == k] = np.maximum(c * ratio[sec == k], tas[sec == k])
    top = [max(1.0, float(np.max((cap / np.maximum(tas, 1.0))[sec == k]))) for k in (0, 1)]
    target = (t[g] - t[0], t[-1] - t[g])
    two_a = 2.0 * accel
    d_gate = s - s[g]

    def flown(f0: float, f1: float, v_g: float | None) -> tuple[FloatArray, FloatArray]:
        v = np.minimum(np.where(sec, f1, f0) * tas, cap) + wind
        if v_g is not None:
            ramp = np.sqrt(np.maximum(v_g * v_g - two_a * d_gate, 0.0))
            v = np.where(sec, np.maximum(v, ramp), np.minimum(v, ramp))
        v = _envelope(np.maximum(v, 1.0), s, accel)
        seg_v = 0.5 * (v[1:] + v[:-1])
        return np.concatenate(([0.0], np.cumsum(np.where(ok, ds / seg_v, 0.0)))), v

    def late(f: list[float], k: int, v_g: float | None) -> float:
        tt = flown(f[0], f[1], v_g)[0]
        return float(tt[g] - target[0] if k == 0 else tt[-1] - tt[g] - target[1])

    def solve(f: list[float], k: int, v_g: float | None) -> None:
        """Factor of section ``k`` keeping its duration (the cap when none does)."""

        def of(x: float) -> float:
            trial = [x, f[1]] if k == 0 else [f[0], x]
            return late(trial, k, v_g)

        if of(top[k]) >= 0.0:
            f[k] = top[k]
        elif of(0.25) <= 0.0:
            f[k] = 0.25
        else:
            f[k] = float(brentq(of, 0.25, top[k], xtol=1e-10))

    f = [1.0, 1.0]
    for _ in range(3):  # the sections meet at the gate: alternate until both settle
        solve(f, 1, None)
        solve(f, 0, None)
    v_g: float | None = None
    if late(f, 0, None) > 1e-3:
        # the gate cannot be kept: find the gate speed that keeps the threshold
        lo = float(flown(f[0], f[1], None)[1][g])
        hi = float((np.minimum(top[0] * tas, cap) + wind)[g - 1])
        f_pre = f[0]

        def end_late(x: float) -> float:
            trial = [f_pre, f[1]]
            solve(trial, 0, x)
            tt = flown(trial[0], trial[1], x)[0]
            return float(tt[-1] - (target[0] + target[1]))

        if hi > lo and end_late(lo) > 0.0:
            v_g = hi if end_late(hi) >= 0.0 else float(brentq(end_late, lo, hi, xtol=1e-6))
            solve(f, 0, v_g)
    tt, v = flown(f[0], f[1], v_g)
    return tt + t[0], v - wind


def _envelope(v: FloatArray, s: FloatArray, accel: float) -> FloatArray:
    """``v`` per point lowered so that it changes by at most ``accel`` [m/s^2] along the
    distances ``s`` [m] (``v^2`` within ``2 accel`` per metre: decelerations end where the
    slower speed starts, accelerations start where the faster one ends). The backward pass
    is ``min_j>=i (v_j^2 + 2 a (s_j - s_i))``, a reversed running minimum; the forward pass
    likewise."""
    two_a = 2.0 * accel
    back = np.minimum.accumulate((v * v + two_a * s)[::-1])[::-1] - two_a * s
    v2 = np.minimum.accumulate(back - two_a * s) + two_a * s
    return np.sqrt(np.maximum(v2, 0.0))


def _at_points(seg: FloatArray) -> FloatArray:
    """Per-point values of per-segment ones: the mean of the two adjacent segments."""
    return np.concatenate((seg[:1], 0.5 * (seg[1:] + seg[:-1]), seg[-1:]))


def _point_at(e: FloatArray, n: FloatArray, s: FloatArray, d: float) -> tuple[float, float]:
    return float(np.interp(d, s, e)), float(np.interp(d, s, n))


def _project_distance(
    pe: FloatArray, pn: FloatArray, s: FloatArray, _e0: float, _n0: float, qe: float, qn: float
) -> float:
    """Distance along the polyline (pe, pn) of the point nearest to (qe, qn)."""
    de, dn = np.diff(pe), np.diff(pn)
    l2 = np.maximum(de * de + dn * dn, 1e-12)
    u = np.clip(((qe - pe[:-1]) * de + (qn - pn[:-1]) * dn) / l2, 0.0, 1.0)
    d2 = (pe[:-1] + u * de - qe) ** 2 + (pn[:-1] + u * dn - qn) ** 2
    i = int(np.argmin(d2))
    return float(s[i] + u[i] * math.sqrt(l2[i]))


def _rounded(
    e: FloatArray,
    n: FloatArray,
    gs: FloatArray,
    bank: float,
    step: float = 0.25 * DEG,
    spacing: float = 200.0,
) -> tuple[FloatArray, FloatArray]:
    """The polyline (e, n) with each corner replaced by a tangent arc (fly-by turn).

    Radius ``gs^2 / (g tan(bank))`` at the corner's ground speed, shrunk so that the arc's
    tangent points stay within half of each adjacent leg. Arcs are sampled every ``step``
    [rad] of heading, straights every ``spacing`` [m] at most.
    """
    head = np.arctan2(np.diff(e), np.diff(n))
    turn = (np.diff(head) + math.pi) % (2 * math.pi) - math.pi
    legs = np.hypot(np.diff(e), np.diff(n))
    out_e, out_n = [e[0]], [n[0]]
    for j in range(1, len(e) - 1):
        dpsi = float(turn[j - 1])
        if abs(dpsi) < 0.1 * DEG:
            out_e.append(e[j])
            out_n.append(n[j])
            continue
        r = gs[j] ** 2 / (G0 * math.tan(bank))
        tan_half = math.tan(abs(dpsi) / 2)
        d = min(r * tan_half, 0.5 * legs[j - 1], 0.5 * legs[j])
        r = d / tan_half
        h0 = head[j - 1]
        t1e, t1n = e[j] - d * math.sin(h0), n[j] - d * math.cos(h0)
        sgn = 1.0 if dpsi > 0 else -1.0
        # centre to the right (sgn>0) of the incoming heading
        ce, cn = t1e + sgn * r * math.cos(h0), t1n - sgn * r * math.sin(h0)
        k = max(2, math.ceil(abs(dpsi) / step))
        psi = h0 + np.linspace(0.0, dpsi, k + 1)
        out_e.extend(ce - sgn * r * np.cos(psi))
        out_n.extend(cn + sgn * r * np.sin(psi))
    out_e.append(e[-1])
    out_n.append(n[-1])
    pe, pn = np.asarray(out_e, float), np.asarray(out_n, float)
    keep = np.concatenate(([True], np.hypot(np.diff(pe), np.diff(pn)) > 1e-6))
    pe, pn = pe[keep], pn[keep]
    # densify the straights so that times, altitudes and speeds mapped onto these points keep
    # the plan's profile (its samples are ~1 km apart)
    seg = np.hypot(np.diff(pe), np.diff(pn))
    cnt = np.maximum(1, np.ceil(seg / spacing).astype(np.intp))
    idx = np.repeat(np.arange(seg.size), cnt)
    frac = (np.arange(int(cnt.sum())) - np.repeat(np.cumsum(cnt) - cnt, cnt)) / cnt[idx]
    de, dn = np.diff(pe), np.diff(pn)
    return (
        np.concatenate((pe[idx] + frac * de[idx], pe[-1:])),
        np.concatenate((pn[idx] + frac * dn[idx], pn[-1:])),
    )
