"""Reference trajectories to track: an E72 command table, a 4-D plan's samples, a circle.

A :class:`Reference` holds, for each of ``n`` aircraft, the reference aircraft's state every
``dt`` seconds from its start: position, ground velocity and ground acceleration (what E72's
"Reference States and Controls Generator" produces), the planned airspeed, the distance along
the path, and the distances/times of the gate and of the end (threshold). The guidance turns
ground velocity into reference airspeed and air heading with the *estimated* wind at run time
(E72: "by use of the measured wind vector, ground speed and ground heading are converted to
reference airspeed V_r and airspeed heading Psi_r").

A 4-D plan's reference (fly-by turns, flyable speeds) is built by
:mod:`planner.simulation.flyable`.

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
from planner.kinematics import radii_of_curvature
from planner.synthesis import RunwayFrame, SynthesisResult
from planner.synthesis import sample as synthesis_sample
from planner.units import G0, KT

FloatArray = NDArray[np.float64]

# Columns of Reference.table (one gather per step in the runner).
LAT, LON, ALT, VN, VE, AN, AE, VZ, DIST, TAS = range(10)
N_COLUMNS = 10
DEFAULT_TAIL = 180.0  # s of straight reference past the end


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
    speeds (planner.simulation.flyable.from_trajectory); the simulation's arrival-time errors
    are against the plan's times.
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
    proj = local_plane(float(np.mean(lat)), float(np.mean(lon)))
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
    return from_grid(proj, grid, ge, gn, gh, gv, dt, start_time, gate_time, end_t)


def from_grid(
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
    """One aircraft's reference from positions ``e``, ``n`` [m] in the plane ``proj``,
    altitudes ``h`` [m] and TAS [m/s] at the times ``grid`` (every ``dt`` s): velocities and
    accelerations by central differences, distances along the path; ``gate_time``,
    ``end_time`` [s] the plan's, ``gate_delay``/``end_delay`` [s] the reference's own
    lateness there (:class:`Reference`)."""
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


def local_plane(lat0: float, lon0: float) -> Transformer:
    """WGS-84 (lon, lat) -> azimuthal equidistant (east, north) [m] about ``lat0``, ``lon0``."""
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
    proj = local_plane(lat0, lon0)
    ref = from_grid(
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
