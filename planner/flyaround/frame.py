"""The local tangent plane of the digital safety map (Grevtsov §5.1).

The map lies in the plane tangent to the Earth at the aircraft's position. We use pyproj's
azimuthal equidistant projection centred there: distances and bearings from the centre are
exact, and across a few hundred kilometres the plane differs from the tangent plane by far less
than a grid step. ``x`` points east and ``y`` north, both [m].
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from numpy.typing import ArrayLike, NDArray
from pyproj import Transformer

FloatArray = NDArray[np.float64]


@lru_cache(maxsize=64)
def _transformers(lat0: float, lon0: float) -> tuple[Transformer, Transformer]:
    # Cached because building a pyproj transformer costs ~1 ms and frames are reused per request.
    crs = f"+proj=aeqd +lat_0={lat0!r} +lon_0={lon0!r} +datum=WGS84 +units=m +no_defs"
    fwd = Transformer.from_crs("EPSG:4326", crs, always_xy=True)
    inv = Transformer.from_crs(crs, "EPSG:4326", always_xy=True)
    return fwd, inv


@dataclass(frozen=True)
class LocalFrame:
    """A local east/north plane centred at (``lat0``, ``lon0``) [deg WGS-84]."""

    lat0: float
    lon0: float

    def to_xy(self, lat: ArrayLike, lon: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """Project ``lat``, ``lon`` [deg] to ``x`` east, ``y`` north [m]."""
        fwd, _ = _transformers(float(self.lat0), float(self.lon0))
        x, y = fwd.transform(np.asarray(lon, dtype=np.float64), np.asarray(lat, dtype=np.float64))
        return np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.float64)

    def to_latlon(self, x: ArrayLike, y: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """Inverse of :meth:`to_xy`: ``x``, ``y`` [m] to ``lat``, ``lon`` [deg]."""
        _, inv = _transformers(float(self.lat0), float(self.lon0))
        lon, lat = inv.transform(np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.float64))
        return np.asarray(lat, dtype=np.float64), np.asarray(lon, dtype=np.float64)
