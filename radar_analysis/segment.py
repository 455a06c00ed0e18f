"""Segmentation of a track table into flights, and the airport reference point.

A flight is one ``flight_id`` (icao24 + callsign, or a preset's flight key) split wherever the
time between two points exceeds a gap. Which flights are arrivals, and on which runway, is
:mod:`radar_analysis.landing`'s business.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import lru_cache

import numpy as np
from numpy.typing import NDArray
from openap import nav
from pyproj import Geod

from planner.units import FT
from radar_analysis.errors import UnknownAirportError
from radar_analysis.io import TrackTable

FloatArray = NDArray[np.float64]
_GEOD = Geod(ellps="WGS84")


@dataclass(frozen=True)
class Airport:
    """An aerodrome reference point: ``lat``/``lon`` [deg], ``elevation`` [m]."""

    icao: str
    lat: float
    lon: float
    elevation: float


@lru_cache(maxsize=64)
def airport_position(icao: str) -> Airport:
    """The aerodrome reference point of ``icao`` from openap's airport database."""
    try:
        rec = nav.airport(icao.upper())
    except Exception as exc:  # openap raises bare errors for unknown codes
        raise UnknownAirportError(f"unknown airport {icao!r}", loc=("airport_icao",)) from exc
    if not rec:
        raise UnknownAirportError(f"unknown airport {icao!r}", loc=("airport_icao",))
    return Airport(
        icao=str(rec["icao"]),
        lat=float(rec["lat"]),
        lon=float(rec["lon"]),
        elevation=float(rec["alt"]) * FT,
    )


@dataclass(frozen=True)
class Track:
    """One flight segment: ``time`` [POSIX s], ``lat``/``lon`` [deg], ``altitude`` [m],
    ``groundspeed`` [m/s] (derived from positions when the source had none)."""

    id: str
    time: FloatArray
    lat: FloatArray
    lon: FloatArray
    altitude: FloatArray
    groundspeed: FloatArray

    def __len__(self) -> int:
        """Number of points."""
        return int(self.time.size)


def derived_groundspeed(
    time: FloatArray, lat: FloatArray, lon: FloatArray, window: float = 10.0
) -> FloatArray:
    """Ground speed [m/s] from positions [deg] and times [s]: the geodesic distance flown over
    at least ``window`` [s] around each point (from the last point at or before ``t - window/2``
    to the first at or after ``t + window/2``, one-sided at the track's ends).

    Not point-to-point differences: surveillance times are whole seconds, so a short interval
    carries up to a second's error; the ESGG day's last point of every track comes 2 s after
    the one before (an interpolated end), and a one-sided difference there read 245 kt where
    the last 30 s median was 207 kt, which made every final leg 15 % too fast."""
    n = time.size
    if n < 2:
        return np.full(n, np.nan)
    _, _, step = _GEOD.inv(lon[:-1], lat[:-1], lon[1:], lat[1:])
    cum = np.concatenate(([0.0], np.cumsum(step)))
    a = np.clip(np.searchsorted(time, time - 0.5 * window, side="right") - 1, 0, n - 1)
    b = np.clip(np.searchsorted(time, time + 0.5 * window, side="left"), 0, n - 1)
    dt = time[b] - time[a]
    with np.errstate(invalid="ignore", divide="ignore"):
        gs = (cum[b] - cum[a]) / dt
    return np.asarray(np.where(dt > 0.0, gs, np.nan), dtype=np.float64)


def segment_flights(table: TrackTable, max_gap: float = 300.0, min_points: int = 10) -> list[Track]:
    """Split the table into flight segments at time gaps longer than ``max_gap`` [s].

    Segments with fewer than ``min_points`` points are dropped. A flight split in several
    segments names them ``<flight_id>#<k>`` (k from 1) after the first.
    """
    df = table.frame
    out: list[Track] = []
    if df.empty:
        return out
    ids = df["flight_id"].to_numpy()
    time = df["time"].to_numpy(np.float64)
    new_flight = np.concatenate(([True], ids[1:] != ids[:-1]))
    gap = np.concatenate(([True], np.diff(time) > max_gap))
    starts = np.flatnonzero(new_flight | gap)
    stops = np.append(starts[1:], len(df))
    lat = df["lat"].to_numpy(np.float64)
    lon = df["lon"].to_numpy(np.float64)
    alt = df["altitude"].to_numpy(np.float64)
    gs = df["groundspeed"].to_numpy(np.float64)
    seen: dict[str, int] = {}
    for a, b in zip(starts, stops, strict=True):
        fid = str(ids[a])
        k = seen.get(fid, 0)
        seen[fid] = k + 1
        if b - a < min_points:
            continue
        sl = slice(a, b)
        g = gs[sl]
        if np.isnan(g).any():
            derived = derived_groundspeed(time[sl], lat[sl], lon[sl])
            g = np.where(np.isnan(g), derived, g)
        out.append(
            Track(
                id=fid if k == 0 else f"{fid}#{k}",
                time=time[sl].copy(),
                lat=lat[sl].copy(),
                lon=lon[sl].copy(),
                altitude=alt[sl].copy(),
                groundspeed=g.copy(),
            )
        )
    return out


def distance_from(airport: Airport, lat: FloatArray, lon: FloatArray) -> FloatArray:
    """Geodesic distance [m] of points [deg] from the airport."""
    n = lat.size
    _, _, d = _GEOD.inv(np.full(n, airport.lon), np.full(n, airport.lat), lon, lat)
    return np.asarray(d, dtype=np.float64)


def crop_to_radius(track: Track, airport: Airport, radius: float) -> Track | None:
    """The part of the track inside ``radius`` [m] of the airport down to its last point.

    That is the points after the last one outside the radius; ``None`` if fewer than two remain.
    """
    r = distance_from(airport, track.lat, track.lon)
    outside = np.flatnonzero(r > radius)
    first = int(outside[-1]) + 1 if outside.size else 0
    if track.time.size - first < 2:
        return None
    sl = slice(first, None)
    return replace(
        track,
        time=track.time[sl],
        lat=track.lat[sl],
        lon=track.lon[sl],
        altitude=track.altitude[sl],
        groundspeed=track.groundspeed[sl],
    )
