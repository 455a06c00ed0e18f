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
DEFAULT_ACCEL = 0.3  # m/s^2 speed ramps of a plan: what a clean transport decelerates level


@dataclass(frozen=True, eq=False)
class Reference:
    """Sampled reference trajectories of ``n`` aircraft, one row each.

    ``table`` (n, m, 10) holds per sample: lat, lon [deg], altitude [m], ground velocity north,
    east [m/s], ground acceleration north, east [m/s^2], vertical speed [m/s], distance along
    the path [m], planned true airspeed [m/s] (columns ``LAT`` ... ``TAS``). Sample ``j`` is at
    ``j * dt`` [s] after ``start_time`` [POSIX s]; rows shorter than ``m`` repeat their straight
    tail. ``gate_time``/``end_time`` [s after start] and ``gate_distance``/``end_distance`` [m]
    mark the gate and the threshold (the gate is the end when there is none).
    """

    dt: float
    start_time: FloatArray
    table: FloatArray
    gate_time: FloatArray
    gate_distance: FloatArray
    end_time: FloatArray
    end_distance: FloatArray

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
        gate_distance=np.array([np.interp(g_t, grid, dist)]),
        end_time=np.array([end_time]),
        end_distance=np.array([np.interp(end_time, grid, dist)]),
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
    tail: float = DEFAULT_TAIL,
) -> Reference:
    """The reference of a 4-D plan's trajectory (planner.kinematics.Trajectory, one path).

    Corners are rounded by fly-by arcs (module docstring) and the result re-timed so the gate
    (sample ``gate_index``) and the end keep the plan's times. ``turn_bank`` [rad] sets the
    arc radii; where two corners leave no room for such arcs the radius shrinks (the bank
    check of :func:`violations` then reports it). The plan's speed steps (its kinematic model
    changes speed at a sample, e.g. to the approach speed at the gate) become ramps of at most
    ``accel`` [m/s^2], placed before a deceleration and after an acceleration, and each section
    (entry->gate, gate->end) is then re-timed to keep the plan's gate and end times.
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
    t_new, tas = _rate_limited(s_new, t_new, tas, accel, int(np.searchsorted(s_new, s_gate_new)))
    end_t = float(t_new[-1])
    grid = np.arange(0.0, end_t + tail + 0.5 * dt, dt)
    sg = np.interp(np.minimum(grid, end_t), t_new, s_new)
    ge, gn = np.interp(sg, s_new, pe), np.interp(sg, s_new, pn)
    gh, gv = np.interp(sg, s_new, alt), np.interp(sg, s_new, tas)
    ve_end = (pe[-1] - pe[-2]) / max(t_new[-1] - t_new[-2], 1e-9)
    vn_end = (pn[-1] - pn[-2]) / max(t_new[-1] - t_new[-2], 1e-9)
    extra = np.maximum(grid - end_t, 0.0)
    ge, gn = ge + ve_end * extra, gn + vn_end * extra
    gate_t = float(np.interp(s_gate_old, s_old, t_old))
    return _from_grid(
        proj, grid, ge, gn, gh, gv, dt, float(traj.time[0]), gate_t, end_t
    )  # fmt: skip


def _rate_limited(
    s: FloatArray, t: FloatArray, tas: FloatArray, accel: float, gate: int
) -> tuple[FloatArray, FloatArray]:
    """Times [s] and TAS [m/s] along distances ``s`` with the speed changes limited to
    ``accel`` [m/s^2] (a backward pass for decelerations, a forward one for accelerations: the
    ``v^2 = v0^2 + 2 a ds`` envelope, on the ground speed for the times and on the TAS for the
    airspeed), each section before/after sample ``gate`` rescaled in time to keep its end
    time (its speeds scaled by the same factor)."""
    ds = np.diff(s)
    ok = ds > 0
    gs_seg = np.where(ok, ds / np.maximum(np.diff(t), 1e-9), 0.0)
    v = _at_points(np.maximum(gs_seg, 1.0))
    lim = _envelope(v, ds, accel)
    tas_lim = _envelope(np.asarray(tas, float), ds, accel)
    seg_v = 0.5 * (lim[1:] + lim[:-1])
    tf = np.concatenate(([0.0], np.cumsum(np.where(ok, ds / np.maximum(seg_v, 1.0), 0.0))))
    gate = int(min(max(gate, 1), len(s) - 1))
    out = tf.copy()
    scale = np.ones_like(tf)
    if tf[gate] > 0:
        f = (t[gate] - t[0]) / tf[gate]
        out[: gate + 1] = tf[: gate + 1] * f + t[0]
        scale[: gate + 1] = 1.0 / f
    if tf[-1] > tf[gate]:
        f = (t[-1] - t[gate]) / (tf[-1] - tf[gate])
        out[gate:] = t[gate] + (tf[gate:] - tf[gate]) * f
        scale[gate + 1 :] = 1.0 / f
    return out, tas_lim * scale


def _envelope(v: FloatArray, ds: FloatArray, accel: float) -> FloatArray:
    """``v`` per point lowered so that it changes by at most ``accel`` [m/s^2] along the
    distances ``ds`` between points (decelerations end where the slower speed starts)."""
    lim = v.copy()
    for i in range(len(lim) - 2, -1, -1):
        lim[i] = min(lim[i], math.sqrt(lim[i + 1] ** 2 + 2 * accel * ds[i]))
    for i in range(1, len(lim)):
        lim[i] = min(lim[i], math.sqrt(lim[i - 1] ** 2 + 2 * accel * ds[i - 1]))
    return lim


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
    live = t[None, :] <= ref.end_time[:, None] + 1e-9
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
