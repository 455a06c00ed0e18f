"""The runway-centred frame (Erzberger's coordinate system) on the WGS-84 ellipsoid.

Origin at the runway threshold/touchdown point, x along the landing direction, y to the right,
headings clockwise from +x. Points are projected with pyproj's azimuthal equidistant
projection centred on the threshold (distances and bearings from the origin exact), then
rotated by the runway's true heading.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from numpy.typing import ArrayLike, NDArray
from pyproj import Transformer

FloatArray = NDArray[np.float64]


@lru_cache(maxsize=64)
def _transformer(lat0: float, lon0: float) -> Transformer:
    # Building a Transformer costs ~milliseconds; airports reuse a handful of thresholds.
    proj = f"+proj=aeqd +lat_0={lat0!r} +lon_0={lon0!r} +datum=WGS84 +units=m +no_defs"
    return Transformer.from_crs("EPSG:4326", proj, always_xy=True)


@dataclass(frozen=True)
class RunwayFrame:
    """Runway frame: threshold ``lat``, ``lon`` [deg WGS-84] and true ``heading`` [rad] of the
    landing direction."""

    lat: float
    lon: float
    heading: float

    def to_xy(self, lat: ArrayLike, lon: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """Runway-frame x (along), y (right) [m] of points at ``lat``, ``lon`` [deg]."""
        e, n = _transformer(self.lat, self.lon).transform(
            np.asarray(lon, dtype=np.float64), np.asarray(lat, dtype=np.float64)
        )
        c, s = math.cos(self.heading), math.sin(self.heading)
        e, n = np.asarray(e, dtype=np.float64), np.asarray(n, dtype=np.float64)
        return e * s + n * c, e * c - n * s

    def to_latlon(self, x: ArrayLike, y: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """Latitude, longitude [deg] of runway-frame points ``x``, ``y`` [m]."""
        c, s = math.cos(self.heading), math.sin(self.heading)
        xa, ya = np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.float64)
        e = xa * s + ya * c
        n = xa * c - ya * s
        lon, lat = _transformer(self.lat, self.lon).transform(e, n, direction="INVERSE")
        return np.asarray(lat, dtype=np.float64), np.asarray(lon, dtype=np.float64)

    def true_heading(self, heading: float) -> float:
        """True heading [rad, 0..2π) of a runway-frame heading [rad]."""
        return (heading + self.heading) % (2.0 * math.pi)
