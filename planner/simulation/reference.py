"""Reference trajectories to track: an E72 command table, a 4-D plan's samples, a circle.

A :class:`Reference` holds, for each of ``n`` aircraft, the reference aircraft's state every
``dt`` seconds from its start: position, ground velocity and ground acceleration (what E72's
"Reference States and Controls Generator" produces), the planned airspeed, the distance along
the path, and the distances/times of the gate and of the end (threshold). The guidance turns
ground velocity into reference airspeed and air heading with the *estimated* wind at run time
(E72: "by use of the measured wind vector, ground speed and ground heading are converted to
reference airspeed V_r and airspeed heading Psi_r").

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

Past the end the reference continues straight at its last velocity for ``tail`` seconds so a
late aircraft still has something to track until it crosses the threshold.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from pyproj import Transformer
from scipy.optimize import brentq

from planner.errors import OutOfEnvelopeError, PlannerError
from planner.kinematics import Trajectory, radii_of_curvature
from planner.synthesis import RunwayFrame, SynthesisResult
from planner.synthesis import sample as synthesis_sample
from planner.units import DEG, G0, KT

FloatArray = NDArray[np.float64]

# Columns of Reference.table (one gather per step in the runner).
LAT, LON, ALT, VN, VE, AN, AE, VZ, DIST, TAS = range(10)
N_COLUMNS = 10
DEFAULT_TURN_BANK = 20.0 * DEG  # fly-by turns of a rounded plan (transport practice 15-25 deg)
DEFAULT_TAIL = 180.0  # s of straight reference past the end
# m/s^2 airspeed rate of a plan's reference: below the 0.3 m/s^2 the aircraft model always
# has (planner.simulation.aircraft.DECEL_DEVICES), leaving margin for the feedback; a clean
# transport decelerates ~0.5 m/s^2 level at idle, about half that descending
DEFAULT_ACCEL = 0.25


@dataclass(frozen=True, eq=False)
class Reference:
    """Sampled reference trajectories of ``n`` aircraft, one row each.

    ``table`` (n, m, 10) holds per sample: lat, lon [deg], altitude [m], ground velocity north,
    east [m/s], ground acceleration north, east [m/s^2], vertical speed [m/s], distance along
    the path [m], planned true airspeed [m/s] (columns ``LAT`` ... ``TAS``). Sample ``j`` is at
    ``j * dt`` [s] after ``start_time`` [POSIX s]; rows shorter than ``m`` repeat their straight
    tail. ``gate_time``/``end_time`` [s after start] are the times the plan (or synthesis) is
    at the gate and the threshold, ``gate_distance``/``end_distance`` [m] where they are along
    the path (the gate is the end when there is none). ``gate_delay``/``end_delay`` [s] say how
    much later the reference itself passes them: 0 (to a microsecond) unless the plan asks for
    speed changes faster than the aircraft's airspeed rate and cannot be re-timed within its
    speeds (:func:`from_trajectory`); the simulation's arrival-time errors are against the
    plan's times.
    """

    dt: float
    start_time: FloatArray
    table: FloatArray
    gate_time: FloatArray
    gate_distance: FloatArray
    end_time: FloatArray
    end_distance: FloatArray
    gate_delay: FloatArray | None = None
    end_delay: FloatArray | None = None

    def __post_init__(self) -> None:
        for name in ("gate_delay", "end_delay"):
            if getattr(self, name) is None:
                object.__setattr__(self, name, np.zeros(self.table.shape[0]))

    @property
    def reached_gate(self) -> FloatArray:
        """Time [s after start] the reference itself passes the gate (``gate_time`` plus
        ``gate_delay``)."""
        assert self.gate_delay is not None
        return np.asarray(self.gate_time + self.gate_delay)

    @property
    def reached_end(self) -> FloatArray:
        """Time [s after start] the reference itself reaches the end."""
        assert self.end_delay is not None
        return np.asarray(self.end_time + self.end_delay)

    @property
    def n(self) -> int:
        """Number of aircraft."""
        return int(self.table.shape[0])

    @property
    def duration(self) -> float:
        """Time span of the samples [s] (tails included)."""
        return float((self.table.shape[1] - 1) * self.dt)

    def column(self, c: int) -> FloatArray:
        """One column (n, m) of the table."""
        return self.table[:, :, c]

    def bank(self) -> FloatArray:
        """Bank [rad] (n, m) a coordinated turn along the reference needs, ``atan(a_lat / g)``
        with ``a_lat`` the ground acceleration normal to the ground velocity (> 0 right)."""
        vn, ve = self.column(VN), self.column(VE)
        an, ae = self.column(AN), self.column(AE)
        gs = np.maximum(np.hypot(vn, ve), 1e-6)
        return np.arctan((vn * ae - ve * an) / gs / G0)


def from_states(
    t: FloatArray,
    lat: FloatArray,
    lon: FloatArray,
    altitude: FloatArray,
    airspeed: FloatArray,
    *,
    dt: float,
    start_time: float = 0.0,
    gate_time: float | None = None,
    tail: float = DEFAULT_TAIL,
) -> Reference:
    """One aircraft's reference from states at increasing times ``t`` [s from start].

    Positions are resampled every ``dt`` [s] (linear in time, in a local tangent plane);
    velocities and accelerations are central differences of the resampled positions.
    ``airspeed`` [m/s] is the planned TAS. ``gate_time`` [s]: None = the end.
    """
    t = np.asarray(t, dtype=np.float64)
    if t.size < 2 or np.any(np.diff(t) <= 0.0):
        raise PlannerError("a reference needs at least two samples at increasing times")
    if not dt > 0.0:
        raise PlannerError("the reference sample interval must be positive", loc=("dt",))
    proj = _local(float(np.mean(lat)), float(np.mean(lon)))
    e, n = proj.transform(np.asarray(lon, float), np.asarray(lat, float))
    end_t = float(t[-1] - t[0])
    grid = np.arange(0.0, end_t + tail + 0.5 * dt, dt)
    inside = grid <= end_t
    tg = np.where(inside, grid, end_t)
    rel = t - t[0]
    ge, gn = np.interp(tg, rel, e), np.interp(tg, rel, n)
    gh, gv = np.interp(tg, rel, altitude), np.interp(tg, rel, airspeed)
    # straight tail at the last velocity
    ve_end = (e[-1] - e[-2]) / (t[-1] - t[-2])
    vn_end = (n[-1] - n[-2]) / (t[-1] - t[-2])
    extra = np.maximum(grid - end_t, 0.0)
    ge, gn = ge + ve_end * extra, gn + vn_end * extra
    return _from_grid(proj, grid, ge, gn, gh, gv, dt, start_time, gate_time, end_t)


def _from_grid(
    proj: Transformer,
    grid: FloatArray,
    e: FloatArray,
    n: FloatArray,
    h: FloatArray,
    tas: FloatArray,
    dt: float,
    start_time: float,
    gate_time: float | None,
    end_time: float,
    *,
    gate_delay: float = 0.0,
    end_delay: float = 0.0,
) -> Reference:
    ve, vn = np.gradient(e, dt), np.gradient(n, dt)
    ae, an = np.gradient(ve, dt), np.gradient(vn, dt)
    vz = np.gradient(h, dt)
    dist = np.concatenate(([0.0], np.cumsum(np.hypot(np.diff(e), np.diff(n)))))
    lon, lat = proj.transform(e, n, direction="INVERSE")
    table = np.stack((lat, lon, h, vn, ve, an, ae, vz, dist, tas), axis=-1)[None]
    g_t = end_time if gate_time is None else float(gate_time)
    return Reference(
        dt=dt,
        start_time=np.array([start_time]),
        table=table,
        gate_time=np.array([g_t]),
        gate_distance=np.array([np.interp(g_t + gate_delay, grid, dist)]),
        end_time=np.array([end_time]),
        end_distance=np.array([np.interp(end_time + end_delay, grid, dist)]),
        gate_delay=np.array([gate_delay]),
        end_delay=np.array([end_delay]),
    )


def _local(lat0: float, lon0: float) -> Transformer:
    # azimuthal equidistant plane at the path's centre: distances from it exact, a few cm of
    # distortion over a 100-km terminal area
    proj = f"+proj=aeqd +lat_0={lat0!r} +lon_0={lon0!r} +datum=WGS84 +units=m +no_defs"
    return Transformer.from_crs("EPSG:4326", proj, always_xy=True)


def from_synthesis(
    result: SynthesisResult,
    frame: RunwayFrame | None = None,
    *,
    dt: float = 0.5,
    start_time: float = 0.0,
    tail: float = DEFAULT_TAIL,
) -> Reference:
    """The reference of an Erzberger synthesis (its command table evaluated every ``dt``).

    ``frame`` places the runway frame on the ellipsoid (None: threshold at 0 N 0 E, runway
    heading north, as the synthesis assumes without a frame). The gate is the first
    time-controlled waypoint when there are two or more (E72's WP6), else the end.
    """
    if not result.pieces:
        raise PlannerError("the synthesis has no trajectory to fly", loc=("reference",))
    frame = frame or RunwayFrame(0.0, 0.0, 0.0)
    states = synthesis_sample(result, dt)
    t = np.array([s.t for s in states])
    x, y = np.array([s.x for s in states]), np.array([s.y for s in states])
    lat, lon = frame.to_latlon(x, y)
    alt = np.array([s.altitude for s in states])
    # E72's airspeeds are horizontal (cos(gamma) ~ 1); the aircraft flies its TAS along the
    # path, so the planned TAS is the horizontal airspeed over cos(gamma)
    dist = np.array([s.distance for s in states])
    fpa = np.arctan(np.gradient(alt, np.maximum.accumulate(dist + 1e-9 * np.arange(dist.size))))
    tas = np.array([s.airspeed for s in states]) / np.cos(fpa)
    gate = None
    if len(result.time_windows) >= 2:
        gate = result.time_windows[0].t_achieved - t[0]
    return from_states(
        t, lat, lon, alt, tas, dt=dt, start_time=start_time, gate_time=gate, tail=tail
    )


def circle(
    radius: float,
    airspeed: float,
    *,
    turns: float = 1.0,
    right: bool = True,
    lat0: float = 0.0,
    lon0: float = 0.0,
    altitude: float = 300.0,
    dt: float = 0.1,
    tail: float = 30.0,
) -> Reference:
    """E72 Fig. 9's reference: ``turns`` full circles of ``radius`` [m] at ``airspeed`` [m/s]
    in still air, starting at ``lat0``, ``lon0`` heading north."""
    period = 2 * math.pi * radius / airspeed
    end_t = turns * period
    grid = np.arange(0.0, end_t + tail + 0.5 * dt, dt)
    ang = airspeed / radius * np.minimum(grid, end_t)
    sgn = 1.0 if right else -1.0
    e = sgn * radius * (1.0 - np.cos(ang))
    n = radius * np.sin(ang)
    extra = np.maximum(grid - end_t, 0.0)
    e = e + sgn * airspeed * math.sin(airspeed / radius * end_t) * extra
    n = n + airspeed * math.cos(airspeed / radius * end_t) * extra
    proj = _local(lat0, lon0)
    ref = _from_grid(
        proj, grid, e, n, np.full_like(grid, altitude), np.full_like(grid, airspeed),
        dt, 0.0, None, end_t,
    )  # fmt: skip
    # exact derivatives on the circle (finite differences smear the turn's start and end)
    table = ref.table.copy()
    inside = grid <= end_t
    w = airspeed / radius
    table[0, :, VN] = airspeed * np.cos(w * np.minimum(grid, end_t))
    table[0, :, VE] = sgn * airspeed * np.sin(w * np.minimum(grid, end_t))
    table[0, :, AN] = np.where(inside, -airspeed * w * np.sin(ang), 0.0)
    table[0, :, AE] = np.where(inside, sgn * airspeed * w * np.cos(ang), 0.0)
    table[0, :, DIST] = airspeed * grid
    return Reference(
        ref.dt, ref.start_time, table, ref.gate_time,
        np.array([airspeed * end_t]), ref.end_time, np.array([airspeed * end_t]),
    )  # fmt: skip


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
    proj = _local(float(np.mean(traj.lat)), float(np.mean(traj.lon)))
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
    return _from_grid(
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


def stack(refs: Sequence[Reference]) -> Reference:
    """Several references as one (rows in order); all must share ``dt``. Shorter rows are
    padded by continuing their straight tail."""
    if not refs:
        raise PlannerError("no reference to stack")
    dt = refs[0].dt
    if any(abs(r.dt - dt) > 1e-12 for r in refs):
        raise PlannerError("references to stack must share their sample interval")
    m = max(r.table.shape[1] for r in refs)
    rows = []
    for r in refs:
        tab = r.table
        k = m - tab.shape[1]
        if k:
            last = tab[:, -1:, :]
            j = np.arange(1, k + 1, dtype=np.float64)[None, :, None] * dt
            pad = np.repeat(last, k, axis=1).copy()
            lat, dist = last[..., LAT], last[..., DIST]
            r_m, r_t = radii_of_curvature(lat)
            pad[..., LAT] = lat + np.degrees(last[..., VN] * j[..., 0] / (r_m + last[..., ALT]))
            pad[..., LON] = last[..., LON] + np.degrees(
                last[..., VE] * j[..., 0] / ((r_t + last[..., ALT]) * np.cos(np.radians(lat)))
            )
            pad[..., ALT] = last[..., ALT] + last[..., VZ] * j[..., 0]
            pad[..., AN] = pad[..., AE] = 0.0
            pad[..., DIST] = dist + np.hypot(last[..., VN], last[..., VE]) * j[..., 0]
            tab = np.concatenate((tab, pad), axis=1)
        rows.append(tab)
    return Reference(
        dt=dt,
        start_time=np.concatenate([r.start_time for r in refs]),
        table=np.concatenate(rows, axis=0),
        gate_time=np.concatenate([r.gate_time for r in refs]),
        gate_distance=np.concatenate([r.gate_distance for r in refs]),
        end_time=np.concatenate([r.end_time for r in refs]),
        end_distance=np.concatenate([r.end_distance for r in refs]),
        gate_delay=np.concatenate([r.reached_gate - r.gate_time for r in refs]),
        end_delay=np.concatenate([r.reached_end - r.end_time for r in refs]),
    )


@dataclass(frozen=True)
class Violation:
    """Where a reference asks more than the aircraft can give: aircraft ``row``, ``time`` [s
    after its start], ``quantity`` ("bank" | "airspeed"), ``value`` and ``limit`` (SI)."""

    row: int
    time: float
    quantity: str
    value: float
    limit: float

    def message(self) -> str:
        """Human-readable reason, in the units pilots read."""
        if self.quantity == "bank":
            return (
                f"the reference needs {math.degrees(self.value):.1f} deg of bank at "
                f"t = {self.time:.1f} s, over the {math.degrees(self.limit):.1f} deg limit"
            )
        side = "below" if self.value < self.limit else "above"
        return (
            f"the reference airspeed {self.value / KT:.0f} kt TAS at t = {self.time:.1f} s "
            f"is {side} the aircraft's {self.limit / KT:.0f} kt"
        )


def violations(
    ref: Reference,
    bank_max: FloatArray,
    tas_min: FloatArray | None = None,
    tas_max: FloatArray | None = None,
    margin: float = 0.0,
) -> list[Violation]:
    """The first sample of each aircraft where the reference needs more bank than
    ``bank_max - margin`` [rad] or an airspeed outside ``tas_min``..``tas_max`` [m/s] (each
    (n,) or (n, m) to follow the altitude); only samples up to the end (no tail)."""
    m = ref.table.shape[1]
    t = np.arange(m) * ref.dt
    live = t[None, :] <= ref.reached_end[:, None] + 1e-9
    out: list[Violation] = []
    bank = np.abs(ref.bank())
    lim = np.broadcast_to(np.asarray(bank_max, float).reshape(ref.n, -1), (ref.n, m)) - margin
    checks = [("bank", bank, lim, bank > lim)]
    tas = ref.column(TAS)
    if tas_min is not None:
        lo = np.broadcast_to(np.asarray(tas_min, float).reshape(ref.n, -1), (ref.n, m))
        checks.append(("airspeed", tas, lo, tas < lo))
    if tas_max is not None:
        hi = np.broadcast_to(np.asarray(tas_max, float).reshape(ref.n, -1), (ref.n, m))
        checks.append(("airspeed", tas, hi, tas > hi))
    for name, val, limit, bad in checks:
        bad = bad & live
        for row in np.flatnonzero(bad.any(axis=1)):
            j = int(np.argmax(bad[row]))
            out.append(
                Violation(int(row), float(t[j]), name, float(val[row, j]), float(limit[row, j]))
            )
    return sorted(out, key=lambda v: (v.row, v.time))


def check_flyable(ref: Reference, bank_max: FloatArray, **kw: FloatArray | None) -> None:
    """Raise :class:`OutOfEnvelopeError` for the first :func:`violations` (loc ``reference``,
    row, ``extra`` with the time and values)."""
    bad = violations(ref, bank_max, **kw)  # type: ignore[arg-type]
    if bad:
        v = bad[0]
        raise OutOfEnvelopeError(
            v.message(),
            loc=("reference", v.row),
            extra={"time_s": v.time, "quantity": v.quantity, "value": v.value, "limit": v.limit},
        )
