"""Preparation for DTW: local projection and resampling along the path.

Tracks are projected to an azimuthal-equidistant plane centred on the airport (pyproj; distances
from the centre are exact, and within the ~100 NM of a terminal area the plane distorts lengths
by well under 0.1%) and resampled to ``L`` points equally spaced along their horizontal path, so
that DTW compares shapes rather than sampling rates (Ma §4.1 clusters tracks by shape).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property, lru_cache

import numpy as np
from numpy.typing import NDArray
from pyproj import Transformer

from radar_analysis.segment import Airport, Track

FloatArray = NDArray[np.float64]


@lru_cache(maxsize=64)
def _aeqd(lat0: float, lon0: float) -> Transformer:
    """WGS-84 -> the azimuthal-equidistant plane at (lat0, lon0), built once per centre.

    Building a PROJ transformer costs milliseconds, more than projecting a track: a live
    feed matches every flight against the same airport's plane again and again.
    """
    crs = f"+proj=aeqd +lat_0={lat0} +lon_0={lon0} +datum=WGS84 +units=m"
    return Transformer.from_crs("EPSG:4326", crs, always_xy=True)


@dataclass(frozen=True)
class LocalProjection:
    """Azimuthal-equidistant plane centred on ``lat0``/``lon0`` [deg]; x east, y north [m]."""

    lat0: float
    lon0: float

    @cached_property
    def _forward(self) -> Transformer:
        return _aeqd(self.lat0, self.lon0)

    def to_xy(self, lat: FloatArray, lon: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Plane coordinates x, y [m] of points lat, lon [deg]."""
        x, y = self._forward.transform(lon, lat)
        return np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.float64)

    def to_latlon(self, x: FloatArray, y: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Latitude, longitude [deg] of plane points x, y [m]."""
        lon, lat = self._forward.transform(x, y, direction="INVERSE")
        return np.asarray(lat, dtype=np.float64), np.asarray(lon, dtype=np.float64)


@dataclass(frozen=True)
class PreparedTracks:
    """N tracks resampled to L points each, in the airport's local plane.

    ``features`` (N, L, 3): x, y [m] and altitude [m], the DTW channels; ``groundspeed`` (N, L)
    [m/s]; ``time`` (N, L) [POSIX s]; ``length`` (N,) horizontal path length [m].
    """

    ids: tuple[str, ...]
    projection: LocalProjection
    features: FloatArray
    groundspeed: FloatArray
    time: FloatArray
    length: FloatArray

    def __len__(self) -> int:
        """Number of tracks."""
        return len(self.ids)

    def subset(self, index: NDArray[np.intp]) -> PreparedTracks:
        """The tracks at ``index`` (integer array)."""
        return PreparedTracks(
            ids=tuple(self.ids[i] for i in index),
            projection=self.projection,
            features=self.features[index],
            groundspeed=self.groundspeed[index],
            time=self.time[index],
            length=self.length[index],
        )


def arc_length(x: FloatArray, y: FloatArray) -> FloatArray:
    """Cumulative horizontal distance [m] along the polyline x, y [m], starting at 0."""
    return np.concatenate(([0.0], np.cumsum(np.hypot(np.diff(x), np.diff(y)))))


def resample_along(
    x: FloatArray, y: FloatArray, channels: Sequence[FloatArray], n_points: int
) -> tuple[FloatArray, FloatArray, list[FloatArray], float]:
    """Resample a polyline and per-point channels to ``n_points`` equally spaced along its path.

    Returns x, y [m], the resampled channels, and the path length [m]. Repeated positions are
    dropped first (they would make the arc length non-increasing for ``np.interp``).
    """
    keep = np.concatenate(([True], np.hypot(np.diff(x), np.diff(y)) > 0.0))
    x, y = x[keep], y[keep]
    s = arc_length(x, y)
    grid = np.linspace(0.0, s[-1], n_points)
    out = [np.interp(grid, s, c[keep]) for c in channels]
    return np.interp(grid, s, x), np.interp(grid, s, y), out, float(s[-1])


def prepare_tracks(
    tracks: Sequence[Track], airport: Airport, n_points: int = 100
) -> PreparedTracks:
    """Project tracks to the airport's plane and resample each to ``n_points`` points."""
    proj = LocalProjection(airport.lat, airport.lon)
    n = len(tracks)
    feats = np.empty((n, n_points, 3))
    gs = np.empty((n, n_points))
    tm = np.empty((n, n_points))
    length = np.empty(n)
    for i, t in enumerate(tracks):
        x, y = proj.to_xy(t.lat, t.lon)
        rx, ry, (alt, g, tt), s = resample_along(
            x, y, (t.altitude, t.groundspeed, t.time), n_points
        )
        feats[i, :, 0], feats[i, :, 1], feats[i, :, 2] = rx, ry, alt
        gs[i], tm[i], length[i] = g, tt, s
    return PreparedTracks(tuple(t.id for t in tracks), proj, feats, gs, tm, length)
