"""4-D plans that meet a scheduled time: ETA windows, path selection, SAP iteration (Ma §2-§4).

For one arrival entering a path library's paths at their first waypoint:

1. :func:`prepare_path` turns a path into a flyable speed schedule: the nominal profile is the
   per-waypoint median ground speed and altitude (Ma §4.2), read as the still-air speed (the
   median over many days averages the winds out) and converted to CAS in the ISA; the SAP bounds
   come from the waypoints' ground-speed ranges (Ma eq. 6) intersected with the aircraft
   envelope (openap WRAP minimum approach CAS, VMO, MMO). A path that ends above the runway is
   extended by a straight 3° final approach along its last course, flown at WRAP approach
   speeds and not scaled by the SAP: the path's last waypoint is the gate, the end of the final
   the runway threshold.
2. :func:`eta_window` flies the nominal, fastest (SAP_max) and slowest (SAP_min) schedules
   through the wind field: earliest, nominal and latest times at the gate and at the runway.
3. :func:`select_path` (Ma §4.3): among the paths whose window contains the STA, the one whose
   nominal time is closest to it.
4. :func:`plan_flight`: the SAP iteration (:func:`planner.sap.solve_sap`) on the chosen path
   until the ETA meets the STA; the 4-D trajectory and the fuel burnt (openap fuel flow).

Scalars in and out are timezone-aware UTC datetimes; the trajectory's times are POSIX seconds.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass
from datetime import datetime
from functools import lru_cache
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray
from pyproj import Geod

from planner.aerodromes import RunwayEnd, UnknownRunwayError, runway_end
from planner.atmosphere import impact_factor, mach_to_tas, tas_to_cas
from planner.errors import InfeasibleTimeError, PathGeometryError, PlannerError
from planner.kinematics import (
    FlightGeometry,
    SampledPath,
    Trajectory,
    flight_geometry,
    flight_times,
    fly,
    sample_path,
    stack_paths,
)
from planner.paths import ApproachPath, PathLibrary, PathWaypoint
from planner.performance import AircraftPerformance, performance
from planner.sap import SapResult, solve_sap
from planner.units import FT, NM, from_posix, to_posix
from planner.wind import WindProvider, winds_at

FloatArray = NDArray[np.float64]
Target = Literal["runway", "gate"]

GLIDE_SLOPE = math.radians(3.0)  # final-approach path angle [rad]
THRESHOLD_CROSSING_HEIGHT = 50.0 * FT  # height over the threshold at the end of the final [m]
MIN_FINAL_HEIGHT = 1000.0 * FT  # a path ending lower than this above the field reaches the runway
# A final steeper than this is none: twice the steepest approaches flown (5.5° at London City).
MAX_FINAL_ANGLE = math.radians(11.0)
_GEOD = Geod(ellps="WGS84")


@dataclass(frozen=True, eq=False)
class PreparedPath:
    """A path sampled for flight, with its per-sample altitude [m] and CAS schedule [m/s].

    ``cas_nominal``, ``cas_min``, ``cas_max`` per sample; ``scaled`` marks the samples whose
    speed the SAP scales (entry to gate); ``gate`` and ``runway`` are sample indices;
    ``sap_min`` <= 0 <= ``sap_max`` [-] the SAP bounds (Ma eq. 6) beyond which no sample's
    speed changes any more.
    """

    path_id: str
    sampled: SampledPath
    altitude: FloatArray
    cas_nominal: FloatArray
    cas_min: FloatArray
    cas_max: FloatArray
    scaled: NDArray[np.bool_]
    gate: int
    runway: int
    sap_min: float
    sap_max: float
    path_length: float

    def cas(self, sap: float) -> FloatArray:
        """CAS schedule [m/s] for ``sap`` [-]: Ma eq. 5 on the scaled samples, clipped to bounds."""
        if sap >= 1.0:
            raise ValueError("SAP must be < 1")
        c = np.where(self.scaled, self.cas_nominal / (1.0 - sap), self.cas_nominal)
        return np.clip(c, self.cas_min, self.cas_max)

    def active(self, sap: float) -> NDArray[np.bool_]:
        """Samples whose speed still responds to the SAP (scaled and not at a bound)."""
        c = self.cas_nominal / (1.0 - sap)
        return self.scaled & (c > self.cas_min) & (c < self.cas_max)


@lru_cache(maxsize=256)
def field_elevation(airport_icao: str) -> float:
    """Airport elevation [m] from openap's airport table; 0 when unknown."""
    from openap import nav  # imported lazily: the airport table is read on first use

    try:
        ap = nav.airport(airport_icao)
    except Exception:  # openap raises bare exceptions for unknown codes
        return 0.0
    return float(ap["alt"]) * FT if ap and "alt" in ap else 0.0


MAX_AIM_DISTANCE = 30.0 * NM  # a gate farther from the airport than this is not on final


@lru_cache(maxsize=256)
def field_position(airport_icao: str) -> tuple[float, float] | None:
    """Airport reference point (lat, lon) [deg] from openap's airport table, or ``None``."""
    from openap import nav

    try:
        ap = nav.airport(airport_icao)
    except Exception:  # openap raises bare exceptions for unknown codes
        return None
    if not ap or "lat" not in ap or "lon" not in ap:
        return None
    return float(ap["lat"]), float(ap["lon"])


def _cas_limit(perf: AircraftPerformance, altitude: FloatArray) -> FloatArray:
    # the lower of VMO and the CAS of MMO at this altitude (ISA)
    mmo_cas = tas_to_cas(mach_to_tas(perf.envelope.mmo, altitude), altitude)
    return np.minimum(perf.envelope.vmo, mmo_cas)


def runway_threshold(airport_icao: str | None, runway: str | None) -> RunwayEnd | None:
    """The landing threshold of ``runway`` at ``airport_icao`` (OurAirports, see
    :mod:`planner.aerodromes`), or None when either is unknown."""
    if not airport_icao or not runway:
        return None
    return _runway_threshold(airport_icao.upper(), runway.strip().upper())


@lru_cache(maxsize=256)
def _runway_threshold(airport_icao: str, runway: str) -> RunwayEnd | None:
    try:
        return runway_end(airport_icao, runway)
    except UnknownRunwayError:
        return None


def prepare_path(
    path: ApproachPath,
    perf: AircraftPerformance,
    *,
    elevation: float = 0.0,
    spacing: float = 1000.0,
    aim: tuple[float, float] | None = None,
    threshold: RunwayEnd | None = None,
) -> PreparedPath:
    """Sample ``path`` every ``spacing`` [m] and build its speed schedule for ``perf``.

    ``elevation`` [m] is the runway threshold's elevation (for the final-approach extension);
    ``aim`` (lat, lon) [deg] the airport the final heads for (else it continues the last leg,
    which need not be aligned with the runway when the path ends before the turn to final).
    Nominal and bounding speeds per waypoint follow the module docstring (Ma §4.2, eq. 6);
    between waypoints altitude and CAS are linear in distance. The result is cached (its
    arrays are read-only; it compares by identity): a live AMAN plans the same few paths for
    every arrival.

    A path ending above the field but so close to ``aim`` that no final fits (it would be
    steeper than :data:`MAX_FINAL_ANGLE`, e.g. a last waypoint at the reference point 3000 ft
    up) gets its final from the runway's ``threshold`` when one is given (the path's runway):
    a level leg from the path's end to the point of the extended centre line where the 3°
    glide from the path's altitude begins, then that glide to the threshold. Without a
    threshold it is a :class:`~planner.errors.PathGeometryError` naming the path and its last
    waypoint.
    """
    if len(path.waypoints) < 2:
        raise PlannerError(f"path {path.id!r} has fewer than two waypoints", loc=("path_id",))
    return _prepare(path.id, path.waypoints, perf, elevation, spacing, aim, threshold)


def _final_leg(
    path_id: str,
    wps: tuple[PathWaypoint, ...],
    elevation: float,
    aim: tuple[float, float] | None,
    threshold: RunwayEnd | None,
) -> tuple[FloatArray, FloatArray]:
    """The points (lat, lon) [deg] after the path's last waypoint that carry its final."""
    last = wps[-1]
    height = last.altitude.median - elevation - THRESHOLD_CROSSING_HEIGHT
    final_len = height / math.tan(GLIDE_SLOPE)
    course, _, to_airport = (
        _GEOD.inv(last.lon, last.lat, aim[1], aim[0]) if aim is not None else (0.0, 0.0, 1e12)
    )
    if to_airport > MAX_AIM_DISTANCE:
        # Continue along the last leg: the back azimuth at the gate, turned round.
        course = (_GEOD.inv(wps[-2].lon, wps[-2].lat, last.lon, last.lat)[1] + 180.0) % 360.0
    elif height > to_airport * math.tan(MAX_FINAL_ANGLE):
        # No final fits between the path's end and the airport it heads for.
        if threshold is None:
            raise _no_final(path_id, wps, elevation, to_airport, final_len)
        back = math.degrees(threshold.heading) + 180.0
        lon_f, lat_f, _ = _GEOD.fwd(threshold.lon, threshold.lat, back, final_len)
        return np.array([lat_f, threshold.lat]), np.array([lon_f, threshold.lon])
    else:
        # Head for the airport: learnt paths end on final but their last simplified leg
        # may still be the base leg. Never fly past the reference point.
        final_len = min(final_len, max(to_airport, 1.0))
    lon_t, lat_t, _ = _GEOD.fwd(last.lon, last.lat, course, final_len)
    return np.array([lat_t]), np.array([lon_t])


def _no_final(
    path_id: str,
    wps: tuple[PathWaypoint, ...],
    elevation: float,
    to_airport: float,
    final_len: float,
) -> PathGeometryError:
    last, i = wps[-1], len(wps) - 1
    name = f" {last.name!r}" if last.name else ""
    height = last.altitude.median - elevation
    return PathGeometryError(
        f"path {path_id!r} ends at its last waypoint{name} (index {i}, {last.lat:.4f}, "
        f"{last.lon:.4f}) {to_airport / NM:.1f} NM from the airport it heads for but "
        f"{height / FT:.0f} ft above the field: no final approach fits (a 3° final from there "
        f"needs {final_len / NM:.1f} NM). End the path on final, or give the path (or its "
        "library) its runway, whose threshold the final is then built from.",
        loc=("path_id",),
        extra={
            "path_id": path_id,
            "last_waypoint": {"index": i, "name": last.name, "lat_deg": last.lat,
                              "lon_deg": last.lon},
        },
    )  # fmt: skip


@lru_cache(maxsize=1024)
def _prepare(
    path_id: str,
    wps: tuple[PathWaypoint, ...],
    perf: AircraftPerformance,
    elevation: float,
    spacing: float,
    aim: tuple[float, float] | None = None,
    threshold: RunwayEnd | None = None,
) -> PreparedPath:
    lat = np.array([w.lat for w in wps])
    lon = np.array([w.lon for w in wps])
    alt_wp = np.array([w.altitude.median for w in wps])
    gs = np.array([[w.groundspeed.min, w.groundspeed.median, w.groundspeed.max] for w in wps])
    cas_wp = tas_to_cas(gs, alt_wp[:, None])
    limit = _cas_limit(perf, alt_wp)
    floor = perf.envelope.cas_min
    cas_max_wp = np.clip(cas_wp[:, 2], floor, limit)
    cas_min_wp = np.clip(cas_wp[:, 0], floor, cas_max_wp)
    cas_nom_wp = np.clip(cas_wp[:, 1], cas_min_wp, cas_max_wp)

    tch = elevation + THRESHOLD_CROSSING_HEIGHT
    has_final = alt_wp[-1] - elevation > MIN_FINAL_HEIGHT
    if has_final:
        lat_f, lon_f = _final_leg(path_id, wps, elevation, aim, threshold)
        lat = np.append(lat, lat_f)
        lon = np.append(lon, lon_f)
    sampled = sample_path(lat, lon, spacing)
    s = sampled.distance
    gate = int(sampled.waypoint_index[len(wps) - 1])
    s_wp = s[sampled.waypoint_index[: len(wps)]]
    on_path = np.arange(s.size) <= gate
    s_path = np.minimum(s, s_wp[-1])
    altitude = np.interp(s_path, s_wp, alt_wp)
    cas_nom = np.interp(s_path, s_wp, cas_nom_wp)
    cas_min = np.interp(s_path, s_wp, cas_min_wp)
    cas_max = np.interp(s_path, s_wp, cas_max_wp)
    if has_final:
        # Final approach: glide slope down to the threshold; CAS from the gate's nominal speed
        # (but not above the WRAP final-approach maximum) to the WRAP landing speed. A final
        # built from the runway threshold starts with a level leg to the glide's start.
        final = ~on_path
        glide_start = s[sampled.waypoint_index[-2]] if lat.size > len(wps) + 1 else s_wp[-1]
        frac = np.clip((s - glide_start) / (s[-1] - glide_start), 0.0, 1.0)
        altitude = np.where(final, alt_wp[-1] + frac * (tch - alt_wp[-1]), altitude)
        v0 = min(cas_nom_wp[-1], perf.envelope.final_approach_cas.max)
        v1 = perf.envelope.landing_cas.default
        v_final = v0 + frac * (v1 - v0)
        cas_nom = np.where(final, v_final, cas_nom)
        cas_min = np.where(final, v_final, cas_min)
        cas_max = np.where(final, v_final, cas_max)
    with np.errstate(divide="ignore"):
        sap_lo = 1.0 - cas_nom[on_path] / cas_min[on_path]
        sap_hi = 1.0 - cas_nom[on_path] / cas_max[on_path]
    for arr in (altitude, cas_nom, cas_min, cas_max, on_path):
        arr.flags.writeable = False
    return PreparedPath(
        path_id=path_id,
        sampled=sampled,
        altitude=altitude,
        cas_nominal=cas_nom,
        cas_min=cas_min,
        cas_max=cas_max,
        scaled=on_path,
        gate=gate,
        runway=int(s.size - 1),
        sap_min=float(np.min(sap_lo)),
        sap_max=float(np.max(sap_hi)),
        path_length=float(s_wp[-1]),
    )


@dataclass(frozen=True)
class EtaWindow:
    """Earliest, nominal and latest achievable times at the gate and at the runway.

    Earliest = every speed at its upper bound (SAP_max), latest = at its lower bound (SAP_min),
    nominal = SAP 0 (Ma Table 2's nominal time, in the forecast wind). UTC datetimes.
    """

    path_id: str
    entry_time: datetime
    gate_earliest: datetime
    gate_nominal: datetime
    gate_latest: datetime
    runway_earliest: datetime
    runway_nominal: datetime
    runway_latest: datetime
    sap_min: float
    sap_max: float

    def at(self, target: Target) -> tuple[datetime, datetime, datetime]:
        """(earliest, nominal, latest) at ``target``."""
        if target == "gate":
            return self.gate_earliest, self.gate_nominal, self.gate_latest
        return self.runway_earliest, self.runway_nominal, self.runway_latest

    def contains(self, t: datetime, target: Target = "runway", tolerance: float = 0.0) -> bool:
        """Whether ``t`` is achievable at ``target`` (within ``tolerance`` [s])."""
        e, _, lt = self.at(target)
        return to_posix(e) - tolerance <= to_posix(t) <= to_posix(lt) + tolerance


def _window(
    prepared: PreparedPath, entry: float, wind: WindProvider, passes: int = 1
) -> tuple[EtaWindow, Any]:
    cas = np.stack(
        [prepared.cas(0.0), prepared.cas(prepared.sap_max), prepared.cas(prepared.sap_min)]
    )
    # One pass: the winds are read at the still-air times. Those are off by at most the wind's
    # effect (a minute or two on a TMA path), over which a forecast's wind changes by a few
    # cm/s: < 0.2 s on the window. The chosen path's SAP iteration re-reads the winds at its
    # own times, so the plan's ETA carries no such error.
    # only the times are read: the rest of a trajectory is not assembled
    time = flight_times(
        prepared.sampled,
        prepared.altitude,
        cas,
        entry,
        wind,
        passes=passes,
        geometry=_geometry((prepared,)),
    )
    return _window_from_times(prepared, entry, time), time


def _window_from_times(prepared: PreparedPath, entry: float, t: FloatArray) -> EtaWindow:
    g, r = prepared.gate, prepared.runway
    return EtaWindow(
        path_id=prepared.path_id,
        entry_time=from_posix(entry),
        gate_earliest=from_posix(t[1, g]),
        gate_nominal=from_posix(t[0, g]),
        gate_latest=from_posix(t[2, g]),
        runway_earliest=from_posix(t[1, r]),
        runway_nominal=from_posix(t[0, r]),
        runway_latest=from_posix(t[2, r]),
        sap_min=prepared.sap_min,
        sap_max=prepared.sap_max,
    )


@lru_cache(maxsize=256)
def _geometry(prepared: tuple[PreparedPath, ...]) -> FlightGeometry:
    """:func:`flight_geometry` of one prepared path, or of several stacked for one flight."""
    if len(prepared) == 1:
        return flight_geometry(prepared[0].sampled, prepared[0].altitude)
    stacked, _, alt = _stacked(prepared)
    return flight_geometry(stacked, alt)


@lru_cache(maxsize=256)
def _stacked(
    prepared: tuple[PreparedPath, ...],
) -> tuple[SampledPath, FloatArray, FloatArray]:
    """Several prepared paths as one flight: the stacked samples (path, 1, sample), the CAS of
    their nominal, fastest and slowest schedules (path, 3, sample) and the altitudes
    (path, 1, sample), shorter paths padded by repeating their last sample."""
    n = max(pp.sampled.lat.size for pp in prepared)

    def pad(a: FloatArray) -> FloatArray:
        return np.concatenate((a, np.full((*a.shape[:-1], n - a.shape[-1]), a[..., -1:])), -1)

    stacked = stack_paths([pp.sampled for pp in prepared])
    stacked = dataclasses.replace(
        stacked,
        lat=stacked.lat[:, None, :],
        lon=stacked.lon[:, None, :],
        distance=stacked.distance[:, None, :],
        course=stacked.course[:, None, :],
    )
    cas = np.stack(
        [pad(np.stack([pp.cas(0.0), pp.cas(pp.sap_max), pp.cas(pp.sap_min)])) for pp in prepared]
    )
    alt = np.stack([pad(pp.altitude) for pp in prepared])[:, None, :]
    for a in (cas, alt):
        a.flags.writeable = False
    return stacked, cas, alt


@lru_cache(maxsize=256)
def _impact(prepared: tuple[PreparedPath, ...]) -> FloatArray:
    """:func:`impact_factor` of the stacked schedules of ``_stacked`` (fixed per path)."""
    _, cas, _ = _stacked(prepared)
    pressure = _geometry(prepared).pressure
    out = impact_factor(cas, np.broadcast_to(pressure, cas.shape))
    out.flags.writeable = False
    return out


def _windows(
    prepared: Sequence[PreparedPath], entry: float, wind: WindProvider
) -> list[tuple[EtaWindow, Any]]:
    """``_window`` of several paths in one vectorised flight (one wind query for all)."""
    if len(prepared) == 1:
        return [_window(prepared[0], entry, wind)]
    key = tuple(prepared)
    stacked, cas, alt = _stacked(key)
    geometry = _geometry(key)
    time = flight_times(
        stacked, alt, cas, entry, wind, passes=1, geometry=geometry, impact=_impact(key)
    )
    out = []
    for k, pp in enumerate(prepared):
        t = time[k, :, : pp.sampled.lat.size]
        out.append((_window_from_times(pp, entry, t), t))
    return out


def eta_window(
    path: ApproachPath,
    aircraft_type: str,
    entry_time: datetime,
    wind: WindProvider,
    *,
    elevation: float | None = None,
    airport_icao: str | None = None,
) -> EtaWindow:
    """ETA window at gate and runway for ``aircraft_type`` entering ``path`` at ``entry_time``.

    ``wind`` any :class:`~planner.wind.WindProvider`; ``elevation`` [m] of the runway threshold,
    else that of ``airport_icao`` (:func:`field_elevation`), else 0 - give one of them so that
    the runway times agree with :func:`plan_flight`'s. The scheduler's entry point: one call
    per flight (or :func:`eta_windows` for all paths of a library at once).
    """
    elev = _elevation(elevation, airport_icao)
    aim = field_position(airport_icao) if airport_icao else None
    end = runway_threshold(airport_icao, path.runway)
    prepared = prepare_path(
        path, performance(aircraft_type), elevation=elev, aim=aim, threshold=end
    )
    return _window(prepared, to_posix(entry_time), wind)[0]


def eta_windows(
    library: PathLibrary,
    aircraft_type: str,
    entry_time: datetime,
    wind: WindProvider,
    *,
    elevation: float | None = None,
) -> list[EtaWindow]:
    """:func:`eta_window` of every path of ``library`` in one vectorised flight.

    ``elevation`` [m] defaults to the library airport's (openap's airport table).
    """
    elev = _elevation(elevation, library.airport_icao)
    aim = field_position(library.airport_icao)
    perf = performance(aircraft_type)
    prepared = [
        prepare_path(p, perf, elevation=elev, aim=aim, threshold=_threshold_of(library, p))
        for p in library.paths
    ]
    return [w for w, _ in _windows(prepared, to_posix(entry_time), wind)]


def _threshold_of(library: PathLibrary, path: ApproachPath) -> RunwayEnd | None:
    return runway_threshold(library.airport_icao, path.runway or library.runway)


def _elevation(elevation: float | None, airport_icao: str | None) -> float:
    if elevation is not None:
        return elevation
    return field_elevation(airport_icao) if airport_icao else 0.0


@dataclass(frozen=True)
class Candidate:
    """A path considered by the selection: window, nominal time error [s] (nominal - STA)."""

    path_id: str
    window: EtaWindow
    feasible: bool
    nominal_time_error: float


def select_path(
    windows: Sequence[EtaWindow], sta: datetime, target: Target = "runway", tolerance: float = 0.0
) -> tuple[int | None, tuple[Candidate, ...]]:
    """Ma §4.3: index of the feasible window whose nominal time is closest to ``sta``.

    A window is feasible when it contains ``sta`` at ``target`` (within ``tolerance`` [s]).
    Returns (index or None when no window contains the STA, the candidates).
    """
    t = to_posix(sta)
    cands = tuple(
        Candidate(
            path_id=w.path_id,
            window=w,
            feasible=w.contains(sta, target, tolerance),
            nominal_time_error=to_posix(w.at(target)[1]) - t,
        )
        for w in windows
    )
    feasible = [i for i, c in enumerate(cands) if c.feasible]
    if not feasible:
        return None, cands
    return min(feasible, key=lambda i: abs(cands[i].nominal_time_error)), cands


@dataclass(frozen=True)
class FlightPlan:
    """A 4-D plan meeting an STA.

    ``target`` says where the STA applies; ``sap`` the iteration's result (its ``eta``/
    ``time_error`` in POSIX s / s at the target); ``trajectory`` the flown 4-D trajectory
    (1-D arrays) from entry to the runway; ``eta_gate``/``eta_runway`` its times there;
    ``window`` the chosen path's ETA window; ``candidates`` the selection; ``fuel`` [kg] burnt
    from entry to the runway; ``mass`` [kg] the mass assumed; ``gate_index`` the trajectory
    sample at the gate; ``path_length`` [m] the path's ground length from entry to gate.
    """

    path_id: str
    target: Target
    sta: datetime
    sap: SapResult
    trajectory: Trajectory
    eta_gate: datetime
    eta_runway: datetime
    window: EtaWindow
    candidates: tuple[Candidate, ...]
    fuel: float
    mass: float
    gate_index: int
    path_length: float


def _window_extra(windows: Sequence[EtaWindow], target: Target) -> dict[str, Any]:
    early = min(w.at(target)[0] for w in windows)
    late = max(w.at(target)[2] for w in windows)
    return {
        "eta_window": {
            "earliest": early.isoformat().replace("+00:00", "Z"),
            "latest": late.isoformat().replace("+00:00", "Z"),
            "target": target,
        },
        "candidates": [
            {
                "path_id": w.path_id,
                "earliest": w.at(target)[0].isoformat().replace("+00:00", "Z"),
                "latest": w.at(target)[2].isoformat().replace("+00:00", "Z"),
            }
            for w in windows
        ],
    }


def fuel_burnt(traj: Trajectory, perf: AircraftPerformance, mass: float) -> float:
    """Fuel [kg] burnt along ``traj`` at constant ``mass`` [kg] (openap enroute fuel flow)."""
    t = traj.time
    dt = np.diff(t)
    vs = np.diff(traj.altitude) / np.maximum(dt, 1e-9)
    tas = 0.5 * (traj.tas[1:] + traj.tas[:-1])
    alt = 0.5 * (traj.altitude[1:] + traj.altitude[:-1])
    ff = perf.fuel_flow(mass, tas, alt, vs)
    return float(np.sum(ff * dt))


def plan_flight(
    library: PathLibrary,
    aircraft_type: str,
    entry_time: datetime,
    wind: WindProvider,
    *,
    sta: datetime | None = None,
    sta_gate: datetime | None = None,
    path_id: str | None = None,
    paths: Sequence[ApproachPath] | None = None,
    tolerance: float = 1.0,
    max_iter: int = 20,
    mass: float | None = None,
    elevation: float | None = None,
) -> FlightPlan:
    """Plan a 4-D trajectory meeting ``sta`` at the runway or ``sta_gate`` at the gate.

    ``library`` the airport's paths (or ``paths`` to consider other ones, e.g. a fly-around
    splice); ``path_id`` forces a path, else Ma §4.3 selects one; ``wind`` any WindProvider;
    ``tolerance`` [s] on |ETA - STA| (Ma used 3 s); ``mass`` [kg] for the fuel (default: the
    type's typical landing mass); ``elevation`` [m] of the threshold (default: openap's airport
    table). Raises :class:`InfeasibleTimeError` (``extra["eta_window"]``) when no considered
    path can meet the STA, :class:`~planner.errors.OutOfEnvelopeError` (``loc=("mass_kg",)``)
    for a mass outside the type's OEW..MTOW, ``KeyError`` for an unknown ``path_id``.
    """
    if (sta is None) == (sta_gate is None):
        raise PlannerError("give exactly one of sta and sta_gate", loc=("sta",))
    target: Target = "runway" if sta is not None else "gate"
    goal = sta if sta is not None else sta_gate
    assert goal is not None
    loc_name = "sta" if target == "runway" else "sta_gate"
    perf = performance(aircraft_type)
    m = perf.masses.typical_landing if mass is None else perf.check_mass(mass, loc=("mass_kg",))
    elev = _elevation(elevation, library.airport_icao)
    pool = tuple(paths) if paths is not None else library.paths
    if path_id is not None:
        pool = tuple(p for p in pool if p.id == path_id)
        if not pool:
            raise KeyError(path_id)
    entry = to_posix(entry_time)
    aim = field_position(library.airport_icao)
    prepared = [
        prepare_path(p, perf, elevation=elev, aim=aim, threshold=_threshold_of(library, p))
        for p in pool
    ]
    flown = _windows(prepared, entry, wind)
    windows = [w for w, _ in flown]
    idx, cands = select_path(windows, goal, target, tolerance)
    if idx is None:
        raise InfeasibleTimeError(
            f"{loc_name} {goal.isoformat()} is outside every candidate path's ETA window",
            loc=(loc_name,),
            extra=_window_extra(windows, target),
        )
    chosen = prepared[idx]
    times0 = flown[idx][1]
    k = chosen.gate if target == "gate" else chosen.runway
    state: dict[str, Trajectory] = {}
    guess = {"time": times0[0]}
    geometry = _geometry((chosen,))
    winds = winds_at(wind, geometry.lat, geometry.lon, geometry.altitude)

    def eta_of(sap: float) -> tuple[float, float]:
        traj = fly(
            chosen.sampled,
            chosen.altitude,
            chosen.cas(sap),
            entry,
            wind,
            speed_scaled=chosen.active(sap),
            time_guess=guess["time"],
            passes=1,
            geometry=geometry,
            winds=winds,
        )
        state["traj"] = traj
        guess["time"] = traj.time
        return float(traj.time[k]), float(traj.d_time_d_speed_scale[k]) / (1.0 - sap)

    t_goal = to_posix(goal)
    late, early = times0[2, k], times0[1, k]
    res = solve_sap(
        eta_of,
        t_goal,
        chosen.sap_min,
        chosen.sap_max,
        tolerance=tolerance,
        max_iter=max_iter,
        eta_at_bounds=(float(late), float(early)),
    )
    if not res.success and "achievable" in res.message:
        raise InfeasibleTimeError(
            f"{loc_name} {goal.isoformat()}: {res.message}",
            loc=(loc_name,),
            extra=_window_extra([windows[idx]], target),
        )
    traj = state["traj"]
    return FlightPlan(
        path_id=chosen.path_id,
        target=target,
        sta=goal,
        sap=res,
        trajectory=traj,
        eta_gate=from_posix(traj.time[chosen.gate]),
        eta_runway=from_posix(traj.time[chosen.runway]),
        window=windows[idx],
        candidates=cands,
        fuel=fuel_burnt(traj, perf, m),
        mass=m,
        gate_index=chosen.gate,
        path_length=chosen.path_length,
    )
