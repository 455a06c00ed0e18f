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

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Literal

import numpy as np
from numpy.typing import NDArray
from pyproj import Geod

from planner.units import DEG, FPM, FT, KT, NM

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
            within this of the airport [rad].
        leaving: a tracked flight that is this much farther from the airport than at its
            closest approach has left (an overflight that passed, a missed approach flown
            away) [m]; longer than a go-around's or a downwind leg's outbound stretch.
        climbing: a new flight climbing faster than this is not an arrival (a departure) [m/s].
        reanchor: this many consecutive dropped jumps that agree with each other replace the
            flight's reference (25 s of a 5-s feed; longer than the 4-report altitude spike
            of an ESGG arrival of 2019-04-10, which must stay dropped).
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
    heading_tolerance: float = 90.0 * DEG
    leaving: float = 15.0 * NM
    climbing: float = 1_000.0 * FPM
    reanchor: int = 5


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
        pending: per callsign, its current run of consistent dropped jumps (for the next
            batch's ``pending``).
    """

    reason: NDArray[np.str_]
    order: NDArray[np.int64]
    pending: dict[str, tuple[Fix, ...]] = field(default_factory=dict)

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
    pending: Mapping[str, Sequence[Fix]] | None = None,
    seen: Mapping[str, FloatArray] | None = None,
    limits: SurveillanceLimits | None = None,
) -> Screening:
    """Decide for each report whether it is taken, else why not (:data:`DROP_REASONS`).

    In order: later than ``received + max_future`` (``future``); farther than ``radius`` [m]
    from ``center`` (lat, lon) [deg] (``outside_radius``); then, per flight in time order,
    against its newest taken report (stored: ``last``, or earlier in the batch): older
    (``out_of_order``), at the same time (``duplicate``: never stored twice), or implying a
    ground speed or vertical rate no aircraft has, beyond the noise allowance
    (``impossible_jump``). A dropped report is never the reference of the next one, so a
    glitch drops only itself.

    When it is the reference that was wrong (real feeds hold stale altitudes that then snap to
    the true one, e.g. an ESGG arrival of 2019-04-10 reported 36,971 ft for a minute and then
    15,072 ft), every later report would be a jump. So ``reanchor`` consecutive dropped jumps
    that agree with each other (none a jump from its predecessor) replace the reference: the
    ones of this batch among them are taken. The flights' current runs of such reports are
    ``pending`` (from earlier batches, time order) and come back in :attr:`Screening.pending`.
    A report older than the newest at the time of one already stored (``seen``) or taken
    earlier in the batch is a ``duplicate`` too (a resend), not ``out_of_order``.

    Args:
        reports: the batch.
        last: newest stored report per callsign.
        center: airport reference (lat, lon) [deg].
        radius: surveillance radius [m].
        received: the receiving clock [POSIX s].
        pending: per callsign, its run of consistent dropped jumps so far.
        seen: per callsign, times of its stored reports [POSIX s] (its recent track).
        limits: thresholds (defaults: :class:`SurveillanceLimits`).
    """
    lim = limits or SurveillanceLimits()
    pend: dict[str, tuple[Fix, ...]] = {c: tuple(v) for c, v in (pending or {}).items()}
    n = len(reports)
    reason = np.full(n, "", dtype="<U16")
    reason[reports.time > received + lim.max_future] = "future"
    far = distance_from(center[0], center[1], reports.lat, reports.lon) > radius
    reason[(reason == "") & far] = "outside_radius"
    order = np.lexsort((reports.time, reports.callsign))
    keep = order[reason[order] == ""]
    if keep.size:
        # Vectorised first pass: each report against its predecessor (or the stored fix). Only
        # the flights where something fails (or with a pending run) need the exact sequential
        # pass, in which the reference is the newest *taken* report.
        cs = reports.callsign[keep]
        bad = ~_follows(reports, keep, last, lim)
        suspect = set(cs[bad].tolist()) | (set(pend) & set(cs.tolist()))
        for c in suspect:
            idx = keep[cs == c]
            run, out = _sequential(reports, idx, last.get(c), pend.get(c, ()), lim)
            reason[idx] = out
            if run:
                pend[c] = run
            else:
                pend.pop(c, None)
    late = np.flatnonzero(reason == "out_of_order")
    if late.size:
        taken_t = {
            c: reports.time[(reports.callsign == c) & (reason == "")]
            for c in set(reports.callsign[late].tolist())
        }
        for i in late.tolist():
            c = str(reports.callsign[i])
            known = np.concatenate([(seen or {}).get(c, np.empty(0)), taken_t[c]])
            if np.any(known == reports.time[i]):
                reason[i] = "duplicate"
    taken = order[reason[order] == ""]
    return Screening(reason, taken.astype(np.int64), pend)


def _fix(r: Reports, i: int) -> Fix:
    return Fix(float(r.time[i]), float(r.lat[i]), float(r.lon[i]), float(r.altitude[i]))


def _possible(a: Fix, b: Fix, lim: SurveillanceLimits) -> bool:
    """``b`` can follow ``a`` (later): its distance and height change are reachable."""
    dt = b.time - a.time
    _, _, d = _GEOD.inv(a.lon, a.lat, b.lon, b.lat)
    return bool(
        dt > 0
        and d <= lim.max_groundspeed * dt + lim.position_noise
        and abs(b.altitude - a.altitude) <= lim.max_vertical_rate * dt + lim.altitude_noise
    )


def _follows(
    reports: Reports, keep: NDArray[np.intp], last: Mapping[str, Fix], lim: SurveillanceLimits
) -> NDArray[np.bool_]:
    """Per report of ``keep`` (sorted by callsign, time): later than its predecessor (the
    previous report of its flight, else its stored fix) and reachable from it."""
    cs = reports.callsign[keep]
    t, lat, lon, alt = (a[keep] for a in (reports.time, reports.lat, reports.lon, reports.altitude))
    first = np.ones(keep.size, dtype=bool)
    first[1:] = cs[1:] != cs[:-1]
    pt, plat, plon, palt = (np.roll(a, 1) for a in (t, lat, lon, alt))
    has_prev = ~first
    for j in np.flatnonzero(first):
        fix = last.get(str(cs[j]))
        if fix is not None:
            pt[j], plat[j], plon[j], palt[j] = fix.time, fix.lat, fix.lon, fix.altitude
            has_prev[j] = True
    dt = t - pt
    _, _, dist = _GEOD.inv(plon, plat, lon, lat)
    reach = (np.asarray(dist) <= lim.max_groundspeed * np.maximum(dt, 0.0) + lim.position_noise) & (
        np.abs(alt - palt) <= lim.max_vertical_rate * np.maximum(dt, 0.0) + lim.altitude_noise
    )
    return np.asarray(~has_prev | ((dt > 0) & reach), dtype=np.bool_)


def _sequential(
    reports: Reports,
    idx: NDArray[np.intp],
    ref: Fix | None,
    run: Sequence[Fix],
    lim: SurveillanceLimits,
) -> tuple[tuple[Fix, ...], list[str]]:
    """One flight's reports ``idx`` (time order) against its newest taken one: the reasons
    and the run of consistent dropped jumps left pending (see :func:`screen_reports`)."""
    out: list[str] = []
    chain: list[tuple[Fix, int | None]] = [(f, None) for f in run]  # (fix, batch position)
    for pos, i in enumerate(idx.tolist()):
        f = _fix(reports, i)
        if ref is not None and f.time < ref.time:
            out.append("out_of_order")
            continue
        if ref is not None and f.time == ref.time:
            out.append("duplicate")
            continue
        if ref is None or _possible(ref, f, lim):
            out.append("")
            ref, chain = f, []
            continue
        out.append("impossible_jump")
        if chain and not _possible(chain[-1][0], f, lim):
            chain = []
        chain.append((f, pos))
        if len(chain) >= lim.reanchor:
            for _, p in chain:
                if p is not None:
                    out[p] = ""
            ref, chain = f, []
    return tuple(c[0] for c in chain), out


@dataclass(frozen=True)
class Track:
    """A flight's recent track, time order, newest last (SI).

    Attributes:
        time: [POSIX s]; lat, lon: [deg]; altitude: [m]; groundspeed: [m/s] (NaN unknown);
        track: [deg] (NaN unknown).
    """

    time: FloatArray
    lat: FloatArray
    lon: FloatArray
    altitude: FloatArray
    groundspeed: FloatArray
    track: FloatArray


def flight_states(
    tracks: Sequence[Track],
    tracked: Sequence[bool],
    *,
    center: tuple[float, float],
    thresholds: FloatArray,
    limits: SurveillanceLimits | None = None,
    distances: Sequence[FloatArray] | None = None,
) -> list[FlightState]:
    """What each flight's recent track says about it (all flights at once).

    - ``landed``: its newest point lies within ``landed_distance`` of a runway threshold and
      less than ``landed_height`` above it, or it moves slower than ``taxi_speed`` within
      ``ground_radius`` of the airport (on the ground).
    - ``left`` (a ``tracked`` flight only): it is ``leaving`` farther from the airport than at
      its closest point of the track (an overflight that passed, a missed approach flown away).
    - ``inbound`` (a new flight): not climbing faster than ``climbing`` and either its distance
      to the airport shrank by ``closing`` over the track or, with a single point, its reported
      track points to within ``heading_tolerance`` of the airport. A tracked flight that is
      neither landed nor left stays ``inbound``.
    - ``not_inbound``: a new flight moving away or climbing out; ``undetermined``: a single
      point without a track (the next report decides).

    Args:
        tracks: one non-empty track per flight.
        tracked: per flight, whether it is in the schedule already (tests ``left``, not
            ``inbound``).
        center: airport reference (lat, lon) [deg].
        thresholds: (k, 3) runway thresholds: lat [deg], lon [deg], elevation [m].
        limits: thresholds (defaults: :class:`SurveillanceLimits`).
        distances: per track, :func:`distance_from` ``center`` of each of its points [m], if
            the caller keeps them (a live track gains a point per report: the older ones'
            distances need not be computed again); computed here when None.
    """
    lim = limits or SurveillanceLimits()
    if not tracks:
        return []
    size = np.array([t.time.size for t in tracks])
    start = np.concatenate([[0], np.cumsum(size)[:-1]])
    end = start + size - 1
    lat = np.concatenate([t.lat for t in tracks])
    lon = np.concatenate([t.lon for t in tracks])
    alt = np.concatenate([t.altitude for t in tracks])
    time = np.concatenate([t.time for t in tracks])
    if distances is None:
        dist = distance_from(center[0], center[1], lat, lon)
    else:
        dist = np.concatenate([np.asarray(d, dtype=np.float64) for d in distances])
        if dist.shape != lat.shape:
            raise ValueError("one distance per track point is needed")
    landed = _landed(lat[end], lon[end], alt[end], dist[end], tracks, thresholds, lim)
    d_min = np.minimum.reduceat(dist, start)
    d_max = np.maximum.reduceat(dist, start)
    span = time[end] - time[start]
    climb = np.where(span > 0, (alt[end] - alt[start]) / np.where(span > 0, span, 1.0), 0.0)
    heading = np.array([t.track[-1] for t in tracks])
    bearing, _, _ = _GEOD.inv(
        lon[end], lat[end], np.full(end.size, center[1]), np.full(end.size, center[0])
    )
    off = np.abs((np.asarray(bearing) - heading + 180.0) % 360.0 - 180.0)
    out: list[FlightState] = []
    for i, is_tracked in enumerate(tracked):
        if landed[i]:
            out.append("landed")
        elif is_tracked:
            out.append("left" if dist[end[i]] - d_min[i] > lim.leaving else "inbound")
        elif size[i] >= 2:
            closing = d_max[i] - dist[end[i]] >= lim.closing
            out.append("inbound" if closing and climb[i] <= lim.climbing else "not_inbound")
        elif not np.isfinite(heading[i]):
            out.append("undetermined")
        else:
            out.append("inbound" if off[i] * DEG <= lim.heading_tolerance else "not_inbound")
    return out


def _landed(
    lat: FloatArray,
    lon: FloatArray,
    altitude: FloatArray,
    dist: FloatArray,
    tracks: Sequence[Track],
    thresholds: FloatArray,
    lim: SurveillanceLimits,
) -> NDArray[np.bool_]:
    """Per flight: its newest point is low over a threshold, or slow near the airport."""
    n = lat.size
    low = np.zeros(n, dtype=bool)
    for t_lat, t_lon, t_elev in thresholds.reshape(-1, 3):
        d = distance_from(float(t_lat), float(t_lon), lat, lon)
        low |= (d <= lim.landed_distance) & (altitude - t_elev <= lim.landed_height)
    gs = np.array([t.groundspeed[-1] for t in tracks])
    slow = np.isfinite(gs) & (np.nan_to_num(gs, nan=np.inf) < lim.taxi_speed)
    return np.asarray(low | (slow & (dist <= lim.ground_radius)), dtype=np.bool_)
