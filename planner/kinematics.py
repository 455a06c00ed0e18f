"""Kinematic point-mass model (Ma eqs. 9-11) flown along a horizontal path through a wind field.

The path is sampled finely; at each sample the commanded CAS becomes a TAS with the forecast
temperature, the wind triangle gives the heading that holds the path's course and the ground
speed (Ma Fig. 1; the same relation as Grevtsov's ``V_g``), and the time follows from Ma eqs.
9-10 integrated over the sampled positions: the latitude and longitude rates are divided by
``R_M + h`` and ``cos(phi)(R_T + h)``, the WGS-84 meridional and transverse radii of curvature
at the flight altitude ``h``.

Simplifications (documented, deliberate - Ma's kinematic model does not use forces either):
the speed follows its schedule without acceleration lag (eq. 12 is not integrated), turns are
flown as course changes at the waypoints (eqs. 13-14 would add a turn radius of a few hundred
metres to a path of ~100 km), and the vertical wind ``W_h`` of eq. 11 is zero (GRIB forecasts
carry no usable vertical wind at these scales).

All inputs SI: lat/lon [deg], altitude [m], speeds [m/s], times [POSIX s].
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from planner.atmosphere import (
    impact_factor,
    isa_pressure,
    isa_temperature,
    tas_from_impact,
    tas_to_mach,
)
from planner.errors import PathGeometryError
from planner.wind import PointWinds, WindProvider, winds_at

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

WGS84_A = 6378137.0  # semi-major axis [m]
WGS84_E2 = 6.69437999014e-3  # first eccentricity squared [-]


def radii_of_curvature(lat: FloatArray) -> tuple[FloatArray, FloatArray]:
    """WGS-84 meridional ``R_M`` and transverse ``R_T`` radii of curvature [m] at ``lat`` [deg].

    The two radii of Ma eqs. 9-10. Two closed-form lines, so written out rather than taken
    from pyproj (which exposes geodesics, not the radii themselves).
    """
    s2 = np.sin(np.radians(lat)) ** 2
    w = 1.0 - WGS84_E2 * s2
    r_t = WGS84_A / np.sqrt(w)
    r_m = WGS84_A * (1.0 - WGS84_E2) / w**1.5
    return r_m, r_t


def _segment_lengths(
    lat: FloatArray, lon: FloatArray, altitude: FloatArray | float = 0.0
) -> tuple[FloatArray, FloatArray]:
    """Length [m] and course [rad from north, clockwise] of each segment between samples.

    The metric of Ma eqs. 9-10: ``ds^2 = ((R_M+h) dphi)^2 + ((R_T+h) cos(phi) dlambda)^2`` at
    the segment's mid-latitude and mid-altitude; exact to ~1e-6 for segments of a kilometre.
    """
    h = np.asarray(altitude, dtype=np.float64)
    h_mid = 0.5 * (h[..., 1:] + h[..., :-1]) if h.ndim else h
    lat_mid = 0.5 * (lat[..., 1:] + lat[..., :-1])
    r_m, r_t = radii_of_curvature(lat_mid)
    dn = (r_m + h_mid) * np.radians(np.diff(lat, axis=-1))
    de = (r_t + h_mid) * np.cos(np.radians(lat_mid)) * np.radians(np.diff(lon, axis=-1))
    return np.hypot(dn, de), np.arctan2(de, dn)


@dataclass(frozen=True)
class SampledPath:
    """A horizontal path resampled for integration.

    ``lat``, ``lon`` [deg] of the samples, ``distance`` [m] along the ground from the first
    sample, ``course`` [rad, from north clockwise] of the segment leaving each sample (the last
    repeats the previous), ``waypoint_index`` the sample index of each input vertex.
    """

    lat: FloatArray
    lon: FloatArray
    distance: FloatArray
    course: FloatArray
    waypoint_index: IntArray

    @property
    def length(self) -> float:
        """Ground length of the path [m]."""
        return float(self.distance[-1])


def sample_path(lat: FloatArray, lon: FloatArray, spacing: float = 1000.0) -> SampledPath:
    """Resample the polyline of vertices ``lat``, ``lon`` [deg] about every ``spacing`` [m].

    Each leg is divided into equal parts, linearly in lat/lon: over the few tens of kilometres of
    a terminal-area leg this departs from the geodesic by centimetres. Raises
    :class:`PathGeometryError` for fewer than two vertices or a zero-length leg.
    """
    lat = np.asarray(lat, dtype=np.float64)
    lon = np.asarray(lon, dtype=np.float64)
    if lat.size < 2:
        raise PathGeometryError("a path needs at least two waypoints", loc=("waypoints",))
    leg, _ = _segment_lengths(lat, lon)
    if np.any(leg <= 0.0):
        i = int(np.argmin(leg))
        raise PathGeometryError(f"waypoints {i} and {i + 1} coincide", loc=("waypoints", i + 1))
    n = np.maximum(1, np.ceil(leg / spacing).astype(np.int64))
    # fraction along each leg for every sample, vectorised over legs
    leg_of = np.repeat(np.arange(leg.size), n)
    start = np.concatenate(([0], np.cumsum(n)[:-1]))
    frac = (np.arange(int(n.sum())) - start[leg_of]) / n[leg_of]
    s_lat = np.concatenate((lat[leg_of] + frac * np.diff(lat)[leg_of], lat[-1:]))
    s_lon = np.concatenate((lon[leg_of] + frac * np.diff(lon)[leg_of], lon[-1:]))
    seg, course = _segment_lengths(s_lat, s_lon)
    return SampledPath(
        lat=s_lat,
        lon=s_lon,
        distance=np.concatenate(([0.0], np.cumsum(seg))),
        course=np.concatenate((course, course[-1:])),
        waypoint_index=np.concatenate(([0], np.cumsum(n))).astype(np.int64),
    )


def _cumulative(seg: FloatArray) -> FloatArray:
    """Running sum along the last axis, starting at 0 (one more element than ``seg``)."""
    zeros = np.zeros((*seg.shape[:-1], 1))
    return np.concatenate((zeros, np.cumsum(seg, axis=-1)), axis=-1)


def stack_paths(paths: list[SampledPath]) -> SampledPath:
    """Several sampled paths as one with a leading path axis, for one vectorised ``fly``.

    Shorter paths are padded by repeating their last sample (zero-length segments, which add
    no time); ``waypoint_index`` is that of the first path only and means nothing here.
    """
    n = max(p.lat.size for p in paths)

    def pad(a: FloatArray) -> FloatArray:
        return np.concatenate((a, np.full(n - a.size, a[-1])))

    return SampledPath(
        lat=np.stack([pad(p.lat) for p in paths]),
        lon=np.stack([pad(p.lon) for p in paths]),
        distance=np.stack([pad(p.distance) for p in paths]),
        course=np.stack([pad(p.course) for p in paths]),
        waypoint_index=paths[0].waypoint_index,
    )


@dataclass(frozen=True)
class Trajectory:
    """A 4-D trajectory sampled along its path; arrays of one shape (samples last).

    ``time`` [POSIX s], ``lat``/``lon`` [deg], ``altitude`` [m], ``distance`` [m] flown over the
    ground from the start, ``tas``/``cas``/``groundspeed`` [m/s], ``mach`` [-], ``heading`` and
    ``course`` [deg from north, clockwise], ``wind_u``/``wind_v`` [m/s towards east/north],
    ``temperature`` [K]; ``waypoint_index`` the sample index of each path vertex.
    """

    time: FloatArray
    lat: FloatArray
    lon: FloatArray
    altitude: FloatArray
    distance: FloatArray
    tas: FloatArray
    cas: FloatArray
    mach: FloatArray
    groundspeed: FloatArray
    heading: FloatArray
    course: FloatArray
    wind_u: FloatArray
    wind_v: FloatArray
    temperature: FloatArray
    waypoint_index: IntArray
    d_time_d_speed_scale: FloatArray

    @property
    def duration(self) -> FloatArray:
        """Time from the first to the last sample [s]."""
        return np.asarray(self.time[..., -1] - self.time[..., 0])


def _wind_triangle(
    vh: FloatArray,
    course: FloatArray,
    u: FloatArray,
    v: FloatArray,
    sin_cos: tuple[FloatArray, FloatArray] | None = None,
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Ground speed [m/s], heading [rad] and dGS/dV_h [-] holding ``course`` [rad].

    ``vh`` [m/s] horizontal airspeed; ``u``, ``v`` [m/s] wind. ``GS = w_a + sqrt(V_h^2 - w_x^2)``
    with ``w_a``/``w_x`` the along/cross-track wind (Ma Fig. 1; Grevtsov's ``V_g``).
    ``sin_cos``: the sine and cosine of ``course``, when known already.
    """
    sc, cc = sin_cos if sin_cos is not None else (np.sin(course), np.cos(course))
    w_along = u * sc + v * cc
    w_cross = u * cc - v * sc  # towards the right of the course
    root = np.sqrt(np.maximum(vh * vh - w_cross * w_cross, 1.0))
    gs = w_along + root
    heading = course + np.arctan2(-w_cross, root)
    return gs, heading, vh / root


@dataclass(frozen=True)
class FlightGeometry:
    """What :func:`fly` needs of a path flown at an altitude profile, whatever the speeds and
    the wind.

    ``lat``, ``lon``, ``altitude``, ``course`` [deg, deg, m, rad] per sample, broadcast to one
    shape (a leading path axis when several paths are flown at once); ``seg_air`` [m] the
    segment lengths at altitude (``R + h`` in Ma eqs. 9-10), ``seg_ground`` [m] along the
    ground, ``cos_gamma`` [-] per sample from the altitude profile, ``pressure`` [Pa] and
    ``isa_temperature`` [K] the ISA at each sample's (pressure) altitude; ``course_sin``,
    ``course_cos`` [-] the course's sine and cosine (once per geometry, not per flight).
    """

    lat: FloatArray
    lon: FloatArray
    altitude: FloatArray
    course: FloatArray
    seg_air: FloatArray
    seg_ground: FloatArray
    cos_gamma: FloatArray
    pressure: FloatArray
    isa_temperature: FloatArray
    course_sin: FloatArray
    course_cos: FloatArray


def flight_geometry(path: SampledPath, altitude: FloatArray) -> FlightGeometry:
    """The speed- and wind-independent part of flying ``path`` at ``altitude`` [m]."""
    alt = np.asarray(altitude, dtype=np.float64)
    shape = np.broadcast_shapes(alt.shape, path.lat.shape)
    alt = np.broadcast_to(alt, shape)
    seg_air, _ = _segment_lengths(path.lat, path.lon, alt)
    d_h = np.diff(alt, axis=-1)
    # flight-path angle from the altitude profile (zero-length padding segments: level)
    hyp = np.hypot(seg_air, d_h)
    cos_gamma = np.where(hyp > 0.0, seg_air / np.where(hyp > 0.0, hyp, 1.0), 1.0)
    cos_gamma = np.concatenate((cos_gamma, cos_gamma[..., -1:]), axis=-1)
    return FlightGeometry(
        lat=np.broadcast_to(path.lat, shape),
        lon=np.broadcast_to(path.lon, shape),
        altitude=alt,
        course=np.broadcast_to(path.course, shape),
        seg_air=seg_air,
        seg_ground=np.diff(np.broadcast_to(path.distance, shape), axis=-1),
        cos_gamma=cos_gamma,
        pressure=isa_pressure(alt),
        isa_temperature=isa_temperature(alt),
        course_sin=np.broadcast_to(np.sin(path.course), shape),
        course_cos=np.broadcast_to(np.cos(path.course), shape),
    )


def _broadcast(a: FloatArray, shape: tuple[int, ...]) -> FloatArray:
    """``np.broadcast_to(a, shape)``, or ``a`` itself when it has that shape already (a plan
    flies the same shapes many times; the call costs more than the arithmetic on them). The
    results here are only read."""
    return a if a.shape == shape else np.broadcast_to(a, shape)


@dataclass(frozen=True)
class _Flown:
    """The pass loop's state after its last pass (see :func:`fly`)."""

    shape: tuple[int, ...]
    time: FloatArray
    cas: FloatArray
    alt: FloatArray
    lat: FloatArray
    lon: FloatArray
    course: FloatArray
    seg_air: FloatArray
    seg_ground: FloatArray
    cos_gamma: FloatArray
    u: FloatArray
    v: FloatArray
    temp: FloatArray
    tas: FloatArray
    gs: FloatArray
    heading: FloatArray
    dgs_dvh: FloatArray
    inv: FloatArray


def _integrate(
    path: SampledPath,
    altitude: FloatArray,
    cas: FloatArray,
    entry_time: float,
    wind: WindProvider,
    *,
    time_guess: FloatArray | None,
    passes: int,
    geometry: FlightGeometry | None,
    winds: PointWinds | None,
    impact: FloatArray | None,
) -> _Flown:
    """:func:`fly`'s passes: the winds at the sample times, the airspeeds, ground speeds and
    the times they give, ``passes`` times."""
    if passes < 1:
        raise ValueError("passes must be >= 1")
    geo = geometry if geometry is not None else flight_geometry(path, altitude)
    if winds is None:
        winds = winds_at(wind, geo.lat, geo.lon, geo.altitude)
    cas = np.asarray(cas, dtype=np.float64)
    shape = np.broadcast_shapes(cas.shape, geo.lat.shape)
    seg_shape = (*shape[:-1], shape[-1] - 1)
    cas = _broadcast(cas, shape)
    alt = _broadcast(geo.altitude, shape)
    lat = _broadcast(geo.lat, shape)
    lon = _broadcast(geo.lon, shape)
    course = _broadcast(geo.course, shape)
    seg_air = _broadcast(geo.seg_air, seg_shape)
    seg_ground = _broadcast(geo.seg_ground, seg_shape)
    cos_gamma = _broadcast(geo.cos_gamma, shape)
    if impact is None:
        impact = impact_factor(cas, _broadcast(geo.pressure, shape))

    if time_guess is None:
        tas0 = tas_from_impact(impact, geo.isa_temperature)
        dt0 = seg_air * 0.5 * (1.0 / tas0[..., 1:] + 1.0 / tas0[..., :-1])
        time = entry_time + np.concatenate((np.zeros((*shape[:-1], 1)), np.cumsum(dt0, -1)), -1)
    else:
        time = _broadcast(np.asarray(time_guess, dtype=np.float64), shape)

    sin_cos = (_broadcast(geo.course_sin, shape), _broadcast(geo.course_cos, shape))
    for _ in range(passes):
        u, v, temp = winds(time)
        tas = tas_from_impact(impact, temp)
        gs, heading, dgs_dvh = _wind_triangle(tas * cos_gamma, course, u, v, sin_cos)
        if np.any(gs <= 1.0):
            i = int(np.argmin(gs.reshape(-1)) % shape[-1])
            raise PathGeometryError(
                f"no ground speed at sample {i}: the wind exceeds the airspeed",
                loc=("wind",),
            )
        inv = 1.0 / gs
        # Ground-projected rate (eqs. 9-10): along the sampled segment at altitude h the
        # aircraft covers seg_air metres at the ground speed measured at h.
        dt = seg_air * 0.5 * (inv[..., 1:] + inv[..., :-1])
        time = entry_time + np.concatenate((np.zeros((*shape[:-1], 1)), np.cumsum(dt, -1)), -1)

    return _Flown(shape, time, cas, alt, lat, lon, course, seg_air, seg_ground, cos_gamma,
                  u, v, temp, tas, gs, heading, dgs_dvh, inv)  # fmt: skip


def flight_times(
    path: SampledPath,
    altitude: FloatArray,
    cas: FloatArray,
    entry_time: float,
    wind: WindProvider,
    *,
    time_guess: FloatArray | None = None,
    passes: int = 2,
    geometry: FlightGeometry | None = None,
    winds: PointWinds | None = None,
    impact: FloatArray | None = None,
) -> FloatArray:
    """The sample times [POSIX s] of :func:`fly` (same arguments), without the rest of the
    trajectory (for ETA windows: several paths and schedules of which only times are read)."""
    return _integrate(
        path, altitude, cas, entry_time, wind, time_guess=time_guess, passes=passes,
        geometry=geometry, winds=winds, impact=impact,
    ).time  # fmt: skip


def fly(
    path: SampledPath,
    altitude: FloatArray,
    cas: FloatArray,
    entry_time: float,
    wind: WindProvider,
    *,
    speed_scaled: NDArray[np.bool_] | FloatArray | None = None,
    time_guess: FloatArray | None = None,
    passes: int = 2,
    geometry: FlightGeometry | None = None,
    winds: PointWinds | None = None,
    impact: FloatArray | None = None,
) -> Trajectory:
    """Fly ``path`` at the commanded ``cas`` [m/s] and ``altitude`` [m] (one per sample).

    ``cas`` may carry leading dimensions (several speed schedules flown at once, e.g. the
    nominal, fastest and slowest). ``entry_time`` [POSIX s] is the time at the first sample.
    The wind is looked up at each sample's time; those times depend on the winds, so the
    integration is repeated ``passes`` times starting from ``time_guess`` [POSIX s] (or the
    still-air times) - the wind changes over hours, so two passes leave errors of milliseconds.

    ``speed_scaled`` (bool-like, per sample) marks the samples whose speed scales with the SAP;
    the result's ``d_time_d_speed_scale`` [s] is the time's sensitivity to a relative change of
    those speeds, the sum over legs of ``-LegTime / GndSpd * dGndSpd`` of Ma eq. 4 (per unit
    relative airspeed change), accumulated along the path.

    ``geometry`` (:func:`flight_geometry` of this path and altitude) and ``winds``
    (:func:`planner.wind.winds_at` of ``wind`` at its samples) save recomputing them when the
    same path is flown several times; ``impact`` (:func:`planner.atmosphere.impact_factor` of
    ``cas`` at the geometry's pressures) when the same speed schedule is.
    """
    f = _integrate(
        path, altitude, cas, entry_time, wind, time_guess=time_guess, passes=passes,
        geometry=geometry, winds=winds, impact=impact,
    )  # fmt: skip
    shape, time, cas, alt, lat, lon = f.shape, f.time, f.cas, f.alt, f.lat, f.lon
    course, seg_air, seg_ground, cos_gamma = f.course, f.seg_air, f.seg_ground, f.cos_gamma
    u, v, temp, tas, gs, heading, dgs_dvh, inv = (
        f.u, f.v, f.temp, f.tas, f.gs, f.heading, f.dgs_dvh, f.inv
    )  # fmt: skip

    # Ma eq. 4: dETA = -sum LegTime/GndSpd * dGndSpd; here dGndSpd = dGS/dV_h * V_h per unit
    # relative change of the airspeed on the scaled samples.
    scaled = (
        np.zeros(shape) if speed_scaled is None else np.broadcast_to(speed_scaled, shape)
    ).astype(np.float64)
    sens = -(dgs_dvh * tas * cos_gamma) * inv * scaled
    d_dt = seg_air * 0.5 * (inv[..., 1:] * sens[..., 1:] + inv[..., :-1] * sens[..., :-1])
    d_time = np.concatenate((np.zeros((*shape[:-1], 1)), np.cumsum(d_dt, -1)), -1)

    return Trajectory(
        time=time,
        lat=np.array(lat),
        lon=np.array(lon),
        altitude=np.array(alt),
        distance=np.broadcast_to(_cumulative(seg_ground), shape).copy(),
        tas=tas,
        cas=np.array(cas),
        mach=tas_to_mach(tas, alt, temp),
        groundspeed=gs,
        heading=np.mod(np.degrees(heading), 360.0),
        course=np.mod(np.degrees(course), 360.0),
        wind_u=u,
        wind_v=v,
        temperature=temp,
        waypoint_index=path.waypoint_index,
        d_time_d_speed_scale=d_time,
    )
