"""What really happened to each replayed flight, from its own track.

- **Landing runway**: the runway of the airport whose extended centreline the last point lies
  on (smallest lateral offset, at most ``max_offset``), whose threshold is ahead of it (or
  just behind: a track ending at touchdown), and whose direction the flight is heading for
  (final course within ``max_heading_error``: wide, because the ESGG tracks end in the turn
  onto final, up to 90 degrees off the centreline and 1.2 NM beside it).
- **Threshold time**: where the track crosses the threshold, the time interpolated there.
  Where it stops short (the ESGG day ends on final at 3,400-4,400 ft, about 10 NM out), the
  time is *extrapolated* along the centreline from the last point at the last ground speed
  (the median over the last ``final_window`` seconds). An aircraft still slows to its final
  approach speed on that stretch, so the extrapolated time is early by the deceleration's
  cost (tens of seconds); :class:`Landing` carries the extrapolated distance so a report can
  say how much of every figure rests on it.
- **Distance to go** at each point: the distance flown from there to the threshold (the
  track's arc length plus the extrapolated stretch), which defines the NM horizons.
- **TMA transit** (EUROCONTROL's ASMA "additional time" idea): from the first point inside
  ``radius`` of the threshold to the threshold; a flight's unimpeded time is a low percentile
  of the transit times of the flights that entered in the same sector, and its extra time is
  its transit minus that.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from pyproj import Geod

from replay.feed import ReplayFlight

FloatArray = NDArray[np.float64]
_GEOD = Geod(ellps="WGS84")


@dataclass(frozen=True)
class Runway:
    """A landing runway end: ``lat``/``lon`` of its threshold [deg], ``heading`` [deg true]."""

    id: str
    lat: float
    lon: float
    heading: float


@dataclass(frozen=True)
class Landing:
    """A flight's actual threshold crossing.

    ``time`` [POSIX s]; ``extrapolated`` [m]: the distance from the last point to the threshold
    covered by extrapolation (0 when the track crosses the threshold); ``lateral_offset`` [m]
    of the last point from the centreline.
    """

    flight_id: str
    runway: str
    time: float
    extrapolated: float
    lateral_offset: float


def runway_frame(runway: Runway, lat: FloatArray, lon: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Points [deg] in the runway's frame [m]: ``x`` along the landing direction from the
    threshold (negative before it), ``y`` to the right of the centreline."""
    n = lat.size
    az, _, dist = _GEOD.inv(np.full(n, runway.lon), np.full(n, runway.lat), lon, lat)
    rel = np.deg2rad(np.asarray(az, dtype=np.float64) - runway.heading)
    d = np.asarray(dist, dtype=np.float64)
    return d * np.cos(rel), -d * np.sin(rel)


def _heading_error(a: float, b: float) -> float:
    return float(abs((a - b + 180.0) % 360.0 - 180.0))


def landing_runway(
    flight: ReplayFlight,
    runways: Sequence[Runway],
    final_points: int = 3,
    max_heading_error: float = 100.0,
    max_offset: float = 2.0 * 1852.0,
    ahead: float = 20.0 * 1852.0,
    behind: float = 3000.0,
) -> Runway | None:
    """The runway the flight lands on (module doc), ``None`` if it is lined up with none.

    ``final_points``: the last points whose mean course is the final course; ``max_offset``
    [m] from the centreline; ``ahead`` [m]: how far before the threshold the track may end;
    ``behind`` [m]: how far past it (a track that ends at touchdown).
    """
    n = min(final_points, len(flight))
    if n < 2:
        return None
    course = float(np.rad2deg(np.angle(np.mean(np.exp(1j * np.deg2rad(flight.course[-n:-1]))))))
    best: tuple[float, Runway] | None = None
    for rw in runways:
        if _heading_error(course, rw.heading) > max_heading_error:
            continue
        x, y = runway_frame(rw, flight.lat[-1:], flight.lon[-1:])
        off = abs(float(y[0]))
        if not -ahead <= x[0] <= behind or off > max_offset:
            continue
        if best is None or off < best[0]:
            best = (off, rw)
    return None if best is None else best[1]


def arc_length(flight: ReplayFlight) -> FloatArray:
    """Distance flown from the first point to each point [m] (geodesic)."""
    if len(flight) < 2:
        return np.zeros(len(flight))
    _, _, step = _GEOD.inv(flight.lon[:-1], flight.lat[:-1], flight.lon[1:], flight.lat[1:])
    return np.concatenate(([0.0], np.cumsum(np.asarray(step, dtype=np.float64))))


def last_groundspeed(flight: ReplayFlight, window: float = 30.0) -> float:
    """Median ground speed [m/s] over the track's last ``window`` seconds."""
    sel = flight.time >= flight.time[-1] - window
    return float(np.nanmedian(flight.groundspeed[sel]))


def _crossing(x: FloatArray, y: FloatArray, max_offset: float = 2.0 * 1852.0) -> int | None:
    """Index of the point just past the threshold of the track's last crossing of it near
    the centreline (a flight far out on the other side is "past" it too, without landing)."""
    j = np.flatnonzero((x[:-1] < 0.0) & (x[1:] >= 0.0) & (np.abs(y[1:]) <= max_offset))
    return int(j[-1]) + 1 if j.size else None


def threshold_crossing(flight: ReplayFlight, runway: Runway, final_window: float = 30.0) -> Landing:
    """The flight's threshold time on ``runway`` (module doc): interpolated where the track
    crosses the threshold, else extrapolated along the centreline at the last ground speed."""
    x, y = runway_frame(runway, flight.lat, flight.lon)
    j = _crossing(x, y)
    if j is not None:
        f = -x[j - 1] / (x[j] - x[j - 1])
        t = float(flight.time[j - 1] + f * (flight.time[j] - flight.time[j - 1]))
        return Landing(flight.id, runway.id, t, 0.0, float(abs(y[j])))
    remaining = max(-float(x[-1]), 0.0)
    gs = last_groundspeed(flight, final_window)
    t = float(flight.time[-1] + remaining / gs)
    return Landing(flight.id, runway.id, t, remaining, float(abs(y[-1])))


def distance_to_go(flight: ReplayFlight, landing: Landing, runway: Runway) -> FloatArray:
    """Distance [m] flown from each point to the threshold (negative past it)."""
    s = arc_length(flight)
    if landing.extrapolated > 0.0 or len(flight) < 2:
        return np.asarray(s[-1] + landing.extrapolated - s, dtype=np.float64)
    x, y = runway_frame(runway, flight.lat, flight.lon)
    j = _crossing(x, y)
    assert j is not None  # an interpolated landing has its crossing
    f = -x[j - 1] / (x[j] - x[j - 1])
    s_thr = s[j - 1] + f * (s[j] - s[j - 1])
    return np.asarray(s_thr - s, dtype=np.float64)


@dataclass(frozen=True)
class Transit:
    """A flight's time inside the TMA: it entered at ``entry_time`` [POSIX s] on bearing
    ``entry_bearing`` [deg from the threshold] and took ``transit`` [s] to the threshold."""

    flight_id: str
    entry_time: float
    entry_bearing: float
    transit: float


def tma_transit(
    flight: ReplayFlight, landing: Landing, runway: Runway, radius: float
) -> Transit | None:
    """The flight's transit from ``radius`` [m] of the threshold (``None`` when the track
    starts inside it: its entry was not seen)."""
    n = len(flight)
    az, _, dist = _GEOD.inv(np.full(n, runway.lon), np.full(n, runway.lat), flight.lon, flight.lat)
    d = np.asarray(dist, dtype=np.float64)
    inside = np.flatnonzero(d <= radius)
    if inside.size == 0 or inside[0] == 0:
        return None
    j = int(inside[0])
    f = (d[j - 1] - radius) / (d[j - 1] - d[j])
    t_in = float(flight.time[j - 1] + f * (flight.time[j] - flight.time[j - 1]))
    return Transit(flight.id, t_in, float(np.mod(az[j], 360.0)), landing.time - t_in)


def extra_tma_time(
    transits: Sequence[Transit], sector: float = 90.0, percentile: float = 20.0, min_group: int = 3
) -> dict[str, float]:
    """Each flight's transit minus the unimpeded transit of its entry sector [s].

    Sectors are ``sector`` degrees wide from north; a sector's unimpeded transit is the
    ``percentile`` of its flights' transits (ASMA uses the 20th); flights of a sector with
    fewer than ``min_group`` flights get none (too few to say what unimpeded is).
    """
    if not transits:
        return {}
    group = np.array([int(t.entry_bearing // sector) for t in transits])
    times = np.array([t.transit for t in transits])
    out: dict[str, float] = {}
    for g in np.unique(group):
        sel = np.flatnonzero(group == g)
        if sel.size < min_group:
            continue
        ref = float(np.percentile(times[sel], percentile))
        for i in sel:
            out[transits[int(i)].flight_id] = float(times[i] - ref)
    return out
