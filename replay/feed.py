"""The flights of a track file and the radar scans a replay sends (what a radar saw by then).

A surveillance radar (or an ADS-B feed adapter) reports each aircraft once per scan. A replay
therefore sends, every ``period`` [s] of replay time, one report per flight: its latest point
inside that scan ``(t - period, t]``; a flight without a point in the scan is not reported
(no coasting). Files sampled every second (EIDW) are thinned to one point per scan; files
sampled every 5 s (ESGG) are sent whole.
"""

from __future__ import annotations

import hashlib
import re
from collections.abc import Iterator, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from pyproj import Geod

from radar_analysis.segment import Track

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]
_GEOD = Geod(ellps="WGS84")
# The real files key flights as <yymmdd><callsign> (190410AFL2180, 220708EIN104).
_DATE_PREFIX = re.compile(r"^\d{6}(?=[A-Z])")


@dataclass(frozen=True)
class ReplayFlight:
    """One flight of the replay: its track in SI and the identity it is reported under.

    ``time`` [POSIX s], ``lat``/``lon`` [deg], ``altitude`` [m], ``groundspeed`` [m/s],
    ``course`` [deg true, clockwise from north] (from consecutive positions).
    """

    id: str
    callsign: str
    icao24: str
    time: FloatArray
    lat: FloatArray
    lon: FloatArray
    altitude: FloatArray
    groundspeed: FloatArray
    course: FloatArray

    def __len__(self) -> int:
        """Number of points."""
        return int(self.time.size)


def callsign_of(flight_id: str) -> str:
    """The callsign a flight is reported under: the file's key without its date prefix.

    ``190410AFL2180`` -> ``AFL2180``; a segment suffix ``#k`` becomes ``K<k>`` appended (a
    second segment of one flight id is another flight), cut to 8 characters.
    """
    base, _, seg = flight_id.partition("#")
    cs = _DATE_PREFIX.sub("", base.split("-")[-1] or base)
    cs = re.sub(r"[^A-Z0-9]", "", cs.upper()) or "X"
    if seg:
        cs = (cs[: 8 - 1 - len(seg)] + "K" + seg)[:8]
    return cs[:8]


def synthetic_icao24(flight_id: str) -> str:
    """A stable 24-bit address (6 hex digits) for files that carry none (ESGG, EIDW)."""
    return hashlib.sha256(flight_id.encode()).hexdigest()[:6]


def course_of(lat: FloatArray, lon: FloatArray) -> FloatArray:
    """Course over ground [deg, 0..360) at each point: the forward azimuth to the next point
    (the last point repeats the previous course)."""
    if lat.size < 2:
        return np.zeros(lat.size)
    az, _, _ = _GEOD.inv(lon[:-1], lat[:-1], lon[1:], lat[1:])
    az = np.mod(np.asarray(az, dtype=np.float64), 360.0)
    return np.append(az, az[-1])


def replay_flights(
    tracks: Sequence[Track], icao24: Sequence[str] | None = None
) -> list[ReplayFlight]:
    """The replay's flights from segmented tracks, with callsigns made unique among flights
    whose tracks overlap in time (a suffix letter), and a synthetic icao24 where none is given.
    """
    out: list[ReplayFlight] = []
    for k, t in enumerate(tracks):
        given = icao24[k] if icao24 is not None else ""
        out.append(
            ReplayFlight(
                id=t.id,
                callsign=callsign_of(t.id),
                icao24=given or synthetic_icao24(t.id),
                time=t.time,
                lat=t.lat,
                lon=t.lon,
                altitude=t.altitude,
                groundspeed=t.groundspeed,
                course=course_of(t.lat, t.lon),
            )
        )
    return _unique_callsigns(out)


def _unique_callsigns(flights: list[ReplayFlight]) -> list[ReplayFlight]:
    """Rename a flight whose callsign is in use by another flight airborne at the same time."""
    order = sorted(range(len(flights)), key=lambda i: float(flights[i].time[0]))
    busy_until: dict[str, float] = {}
    renamed = list(flights)
    for i in order:
        f = flights[i]
        cs, n = f.callsign, 0
        while busy_until.get(cs, -np.inf) >= f.time[0]:
            n += 1
            cs = f.callsign[:7] + chr(ord("A") + (n - 1) % 26)
        busy_until[cs] = float(f.time[-1])
        if cs != f.callsign:
            renamed[i] = ReplayFlight(**{**f.__dict__, "callsign": cs})
    return renamed


@dataclass(frozen=True)
class Scan:
    """One surveillance batch: its time ``t`` [POSIX s] and, per reported flight, the index
    of the flight and of its point (the latest in ``(t - period, t]``)."""

    t: float
    flight: IntArray
    point: IntArray


def scans(
    flights: Sequence[ReplayFlight],
    start: float,
    end: float,
    period: float = 5.0,
    skip_idle: bool = True,
) -> Iterator[Scan]:
    """The radar scans at ``start + k * period`` (k = 0, 1, ...) up to ``end`` [POSIX s].

    A scan at ``t`` carries each flight's latest point with time in ``(t - period, t]``
    (at k = 0: ``<= start`` within one period). With ``skip_idle`` the scans in which no
    flight is in sight are left out: a feed has nothing to send then, and the replay
    fast-forwards over an empty sky.
    """
    if period <= 0:
        raise ValueError("period must be positive")
    fid = np.concatenate([np.full(len(f), i, dtype=np.intp) for i, f in enumerate(flights)])
    pid = np.concatenate([np.arange(len(f), dtype=np.intp) for f in flights])
    t = np.concatenate([f.time for f in flights]) if flights else np.zeros(0)
    keep = (t > start - period) & (t <= end)
    fid, pid, t = fid[keep], pid[keep], t[keep]
    k = np.maximum(np.ceil((t - start) / period - 1e-9), 0).astype(np.intp)
    # last point per (scan, flight): sort by scan, flight, time and keep each group's last
    o = np.lexsort((t, fid, k))
    k, fid, pid = k[o], fid[o], pid[o]
    last = np.ones(k.size, dtype=bool)
    if k.size > 1:
        last[:-1] = (k[1:] != k[:-1]) | (fid[1:] != fid[:-1])
    k, fid, pid = k[last], fid[last], pid[last]
    bounds = np.searchsorted(k, np.arange(int(np.floor((end - start) / period)) + 2))
    for scan in range(bounds.size - 1):
        a, b = int(bounds[scan]), int(bounds[scan + 1])
        if skip_idle and b == a:
            continue
        yield Scan(t=start + scan * period, flight=fid[a:b], point=pid[a:b])
