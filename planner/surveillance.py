"""Live surveillance: screening a batch of position reports and a flight's state from its track.

What an ASTERIX / ADS-B feed adapter sends every few seconds is not clean: reports arrive late
(older than the flight's newest), twice (two sensors, a resend), with glitches (a position or
altitude that no aircraft could reach since its previous report), and for aircraft that are not
arrivals (departures, overflights, aircraft on the ground). :func:`screen_reports` decides per
report whether it is taken, and why not; :func:`flight_state` says from a flight's recent track
whether it is an inbound arrival, has landed, or has left.

Everything is SI (m, m/s, s, deg for lat/lon/track) and POSIX seconds; the thresholds are
:class:`SurveillanceLimits` (documented with their reasons).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import NDArray
from pyproj import Geod

from planner.units import FPM, FT, KT, NM

FloatArray = NDArray[np.float64]
_GEOD = Geod(ellps="WGS84")

#: Why a report is not taken, in the order they are tested.
DropReason = Literal["future", "outside_radius", "out_of_order", "duplicate", "impossible_jump"]
DROP_REASONS: tuple[DropReason, ...] = (
    "future",
    "outside_radius",
    "out_of_order",
    "duplicate",
    "impossible_jump",
)

FlightState = Literal["inbound", "landed", "left", "not_inbound", "undetermined"]


@dataclass(frozen=True)
class SurveillanceLimits:
    """Thresholds of the screening and of the flight states (SI).

    Attributes:
        max_groundspeed: fastest ground speed a report may imply since the flight's previous
            one [m/s]; 750 kt is a civil jet at high altitude with a 150 kt tailwind, well
            above anything inside a terminal area.
        max_vertical_rate: fastest climb or descent a report may imply [m/s] (12,000 ft/min:
            an emergency descent).
        position_noise: position error tolerated on top of the speed limit [m]; ADS-B NACp 8
            is ~0.05 NM, a secondary radar's error at 100 NM ~0.3 NM.
        altitude_noise: altitude error tolerated on top of the vertical rate [m] (Mode C's
            100 ft quantum, twice, and a margin).
        max_future: how far ahead of the receiving clock a report's time may be [s].
        landed_distance: a flight this close to a runway threshold [m] and lower than
            ``landed_height`` above it [m] has landed (the threshold is crossed at 50 ft;
            200 ft on a 3 deg slope is 0.6 NM before it).
        taxi_speed: below this ground speed near the airport a flight is on the ground [m/s].
        ground_radius: distance from the airport reference within which a slow flight is taken
            to be on the ground (taxiing, parked) [m].
        closing: how much nearer the airport a new flight must get over its recent track to be
            taken as inbound [m].
        heading_tolerance: a flight with a single report is inbound when its track points to
            within this of the airport [deg].
        leaving: a tracked flight that is this much farther from the airport than at its
            closest approach has left (an overflight that passed, a missed approach flown
            away) [m]; longer than a go-around's or a downwind leg's outbound stretch.
        climbing: a new flight climbing faster than this is not an arrival (a departure) [m/s].
    """

    max_groundspeed: float = 750.0 * KT
    max_vertical_rate: float = 12_000.0 * FPM
    position_noise: float = 0.5 * NM
    altitude_noise: float = 300.0 * FT
    max_future: float = 60.0
    landed_distance: float = 2.5 * NM
    landed_height: float = 200.0 * FT
    taxi_speed: float = 60.0 * KT
    ground_radius: float = 5.0 * NM
    closing: float = 0.3 * NM
    heading_tolerance: float = 90.0
    leaving: float = 15.0 * NM
    climbing: float = 1_000.0 * FPM


@dataclass(frozen=True)
class Reports:
    """A batch of position reports (arrays of one length, any order).

    Attributes:
        callsign: flight identifier per report.
        time: report time [POSIX s].
        lat, lon: position [deg WGS-84].
        altitude: pressure altitude [m].
        groundspeed: ground speed [m/s], NaN when not reported.
        track: true track [deg], NaN when not reported.
    """

    callsign: NDArray[np.str_]
    time: FloatArray
    lat: FloatArray
    lon: FloatArray
    altitude: FloatArray
    groundspeed: FloatArray
    track: FloatArray

    def __len__(self) -> int:
        return int(self.time.size)


@dataclass(frozen=True)
class Fix:
    """A flight's newest accepted report: time [POSIX s], lat/lon [deg], altitude [m]."""

    time: float
    lat: float
    lon: float
    altitude: float


@dataclass(frozen=True)
class Screening:
    """Which reports of a batch are taken.

    Attributes:
        reason: per report (input order), ``""`` when taken, else its :data:`DropReason`.
        order: the taken reports' indices, sorted by callsign then time.
    """

    reason: NDArray[np.str_]
    order: NDArray[np.int64]

    @property
    def accepted(self) -> NDArray[np.bool_]:
        """Mask of the taken reports (input order)."""
        return np.asarray(self.reason == "", dtype=np.bool_)

    def counts(self) -> dict[str, int]:
        """Number of dropped reports per reason (every reason present, 0 included)."""
        return {r: int(np.count_nonzero(self.reason == r)) for r in DROP_REASONS}


def distance_from(lat0: float, lon0: float, lat: FloatArray, lon: FloatArray) -> FloatArray:
    """Geodesic distance [m] from (lat0, lon0) to each (lat, lon) [deg] (WGS-84)."""
    n = lat.size
    _, _, d = _GEOD.inv(np.full(n, lon0), np.full(n, lat0), lon, lat)
    return np.asarray(d, dtype=np.float64).reshape(n)


def screen_reports(
    reports: Reports,
    last: Mapping[str, Fix],
    center: tuple[float, float],
    radius: float,
    *,
    received: float,
    limits: SurveillanceLimits | None = None,
) -> Screening:
    """Decide for each report whether it is taken, else why not (:data:`DROP_REASONS`).

    In order: later than ``received + max_future`` (``future``); farther than ``radius`` [m]
    from ``center`` (lat, lon) [deg] (``outside_radius``); older than the flight's newest
    accepted report, stored (``last``) or earlier in the batch (``out_of_order``); at the same
    time as one (``duplicate``: never stored twice); implying a ground speed or a vertical rate
    no aircraft has since the previous taken report, beyond the noise allowance
    (``impossible_jump``). A dropped report is never a reference for the next one, so a single
    glitch drops only itself.

    Args:
        reports: the batch.
        last: newest stored report per callsign.
        center: airport reference (lat, lon) [deg].
        radius: surveillance radius [m].
        received: the receiving clock [POSIX s].
        limits: thresholds (defaults: :class:`SurveillanceLimits`).
    """
    lim = limits or SurveillanceLimits()
    n = len(reports)
    reason = np.full(n, "", dtype="<U16")
    reason[reports.time > received + lim.max_future] = "future"
    far = distance_from(center[0], center[1], reports.lat, reports.lon) > radius
    reason[(reason == "") & far] = "outside_radius"
    order = np.lexsort((reports.time, reports.callsign))
    # Reference fix of each report: the stored newest, or the previous taken one of its flight.
    # Dropping a report changes the reference of the next, so repeat until nothing new drops
    # (each round drops at least one report or ends: at most n rounds, in practice one or two).
    while True:
        keep = order[reason[order] == ""]
        if keep.size == 0:
            break
        dropped = _screen_sorted(reports, keep, last, lim)
        if not dropped:
            break
        for i, r in dropped.items():
            reason[i] = r
    return Screening(reason, order[reason[order] == ""].astype(np.int64))


def _screen_sorted(
    reports: Reports, keep: NDArray[np.intp], last: Mapping[str, Fix], lim: SurveillanceLimits
) -> dict[int, str]:
    """Reports of ``keep`` (sorted by callsign, time) that their previous fix disqualifies."""
    cs = reports.callsign[keep]
    t, lat, lon, alt = (a[keep] for a in (reports.time, reports.lat, reports.lon, reports.altitude))
    first = np.ones(keep.size, dtype=bool)
    first[1:] = cs[1:] != cs[:-1]
    # previous fix: the previous report of the same flight, or the stored one for the first
    pt, plat, plon, palt = (np.roll(a, 1) for a in (t, lat, lon, alt))
    has_prev = ~first
    for j in np.flatnonzero(first):
        fix = last.get(str(cs[j]))
        if fix is not None:
            pt[j], plat[j], plon[j], palt[j] = fix.time, fix.lat, fix.lon, fix.altitude
            has_prev[j] = True
    dt = t - pt
    _, _, dist = _GEOD.inv(plon, plat, lon, lat)
    jump = (np.asarray(dist) > lim.max_groundspeed * np.maximum(dt, 0.0) + lim.position_noise) | (
        np.abs(alt - palt) > lim.max_vertical_rate * np.maximum(dt, 0.0) + lim.altitude_noise
    )
    out: dict[int, str] = {}
    for mask, why in ((dt < 0, "out_of_order"), (dt == 0, "duplicate"), (dt > 0, "")):
        hit = has_prev & mask & (jump if why == "" else True)
        for j in np.flatnonzero(hit):
            out[int(keep[j])] = why or "impossible_jump"
    return out


def flight_state(
    time: FloatArray,
    lat: FloatArray,
    lon: FloatArray,
    altitude: FloatArray,
    groundspeed: FloatArray,
    track: FloatArray,
    *,
    center: tuple[float, float],
    thresholds: FloatArray,
    tracked: bool,
    limits: SurveillanceLimits | None = None,
) -> FlightState:
    """What a flight's recent track (time order, newest last) says about it.

    - ``landed``: its newest point lies within ``landed_distance`` of a runway threshold and
      less than ``landed_height`` above it, or it moves slower than ``taxi_speed`` within
      ``ground_radius`` of the airport (on the ground).
    - ``left`` (a ``tracked`` flight only): it is ``leaving`` farther from the airport than at
      its closest point of the track (an overflight that passed, a missed approach flown away).
    - ``inbound`` (a new flight): not climbing faster than ``climbing`` and either its distance
      to the airport shrank by ``closing`` over the track or, with a single point, its reported
      track points to within ``heading_tolerance`` of the airport.
    - ``not_inbound``: a new flight moving away or climbing out; ``undetermined``: a single
      point without a track (the next report decides).

    Args:
        time: [POSIX s]; lat, lon: [deg]; altitude: [m]; groundspeed: [m/s] (NaN unknown);
        track: [deg] (NaN unknown).
        center: airport reference (lat, lon) [deg].
        thresholds: (k, 3) runway thresholds: lat [deg], lon [deg], elevation [m].
        tracked: the flight is in the schedule already (tests ``left``, not ``inbound``).
        limits: thresholds (defaults: :class:`SurveillanceLimits`).
    """
    lim = limits or SurveillanceLimits()
    if _landed(lat[-1], lon[-1], altitude[-1], groundspeed[-1], center, thresholds, lim):
        return "landed"
    dist = distance_from(center[0], center[1], lat, lon)
    if tracked:
        return "left" if dist[-1] - dist.min() > lim.leaving else "inbound"
    if time.size >= 2:
        span = time[-1] - time[0]
        if span > 0 and (altitude[-1] - altitude[0]) / span > lim.climbing:
            return "not_inbound"
        return "inbound" if dist.max() - dist[-1] >= lim.closing else "not_inbound"
    if not np.isfinite(track[-1]):
        return "undetermined"
    bearing, _, _ = _GEOD.inv(lon[-1], lat[-1], center[1], center[0])
    off = abs((float(bearing) - float(track[-1]) + 180.0) % 360.0 - 180.0)
    return "inbound" if off <= lim.heading_tolerance else "not_inbound"


def _landed(
    lat: float,
    lon: float,
    altitude: float,
    groundspeed: float,
    center: tuple[float, float],
    thresholds: FloatArray,
    lim: SurveillanceLimits,
) -> bool:
    """The point is low over a threshold, or slow near the airport (module doc)."""
    if thresholds.size:
        d = distance_from(lat, lon, thresholds[:, 0], thresholds[:, 1])
        near = d <= lim.landed_distance
        if np.any(near & (altitude - thresholds[:, 2] <= lim.landed_height)):
            return True
    if np.isfinite(groundspeed) and groundspeed < lim.taxi_speed:
        (d0,) = distance_from(center[0], center[1], np.array([lat]), np.array([lon]))
        return bool(d0 <= lim.ground_radius)
    return False
