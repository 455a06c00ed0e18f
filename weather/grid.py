"""Horizontal grids and the 1-D bracketing that every interpolation axis shares.

A grid turns query positions (lat, lon) [deg] into fractional indices on its two axes (y, x):
``LatLonGrid`` for regular lat/lon and Gaussian grids (1-D latitude and longitude axes, the
latitude spacing may be irregular: ``searchsorted`` handles it), ``ProjectedGrid`` for grids
defined in a map projection (Lambert conformal), where the bilinear interpolation is done in the
projected x/y plane [m] as the model computed the field there.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from types import EllipsisType
from typing import Any

import numpy as np
from numpy.typing import NDArray
from pyproj import CRS, Transformer

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]

# Up to this many query values a regular axis is bracketed by binary search too: the same
# cells in a third of the numpy calls of the arithmetic, which pays off only for many values.
SEARCH_BELOW = 2048

LON_EPS = 1e-9  # [deg] longitudes this close to the grid's west edge are on it, not 360 deg east


@dataclass(frozen=True)
class Bracket:
    """Position of query values on a sorted axis: ``axis[i0] + frac * (axis[i0+1] - axis[i0])``.

    ``i0`` is clipped to a valid cell (so indices are always safe to gather), ``frac`` in [0, 1]
    for inside points, ``inside`` says whether the value lies within the axis range.
    """

    i0: IntArray
    frac: FloatArray
    inside: NDArray[np.bool_]


def regular_step(axis: FloatArray) -> float | None:
    """The constant spacing of ``axis`` (its unit), or None when it is irregular or has fewer
    than two nodes. Axes are fixed once a field is built: compute this once, not per query."""
    if axis.shape[0] < 2:
        return None
    d = np.diff(axis)
    return float(d[0]) if np.allclose(d, d[0], rtol=1e-9, atol=0.0) else None


def bracket(
    axis: FloatArray,
    q: FloatArray,
    *,
    tolerance: float = 0.0,
    step: float | EllipsisType | None = ...,
) -> Bracket:
    """Bracket the values ``q`` on the strictly increasing ``axis`` (same unit as ``axis``).

    For a one-point axis every value maps to that point (``frac`` = 0) and counts as inside
    when it is within ``tolerance`` of it. ``step`` is :func:`regular_step` of ``axis`` when
    the caller has it (else it is computed here).
    """
    n = axis.shape[0]
    if n == 1:
        zeros = np.zeros(q.shape, dtype=np.intp)
        inside = np.abs(q - axis[0]) <= tolerance
        return Bracket(zeros, np.zeros(q.shape), inside)
    if q.size <= SEARCH_BELOW:
        step = None  # a binary search: fewer numpy calls than the arithmetic for few values
    elif step is ...:
        step = regular_step(axis)
    if step is not None:
        # Regular axis: the cell index by arithmetic (a few times cheaper than a binary
        # search over 100k points), then a one-cell correction for rounding at the nodes.
        # fmax/fmin rather than clip: they also map NaN (an outside point) to a valid cell.
        cell = np.fmin(np.fmax(np.floor((q - axis[0]) / step), 0.0), n - 2)
        i0 = cell.astype(np.intp)
        i0 += (q >= axis[np.minimum(i0 + 1, n - 1)]) & (i0 < n - 2)
        i0 -= (q < axis[i0]) & (i0 > 0)
    else:
        i0 = np.clip(np.searchsorted(axis, q, side="right") - 1, 0, n - 2)
    lo = axis[i0]
    frac = (q - lo) / (axis[i0 + 1] - lo)
    inside = (q >= axis[0]) & (q <= axis[-1])
    return Bracket(i0, frac, inside)


@dataclass(frozen=True)
class LatLonGrid:
    """A grid with 1-D latitude and longitude axes [deg], both strictly increasing.

    ``lon`` starts at the grid's west edge and may exceed 180 (a grid crossing the antimeridian
    is stored as e.g. 170..190); when ``periodic`` the grid is global in longitude and its
    last column repeats the first at ``lon[0] + 360`` so that interpolation wraps.
    """

    lat: FloatArray
    lon: FloatArray
    periodic: bool
    grid_type: str = "regular_ll"
    _steps: tuple[float | None, float | None] = field(
        default=(None, None), init=False, compare=False, repr=False
    )

    def __post_init__(self) -> None:
        """The axes' spacings, once (see :func:`regular_step`)."""
        object.__setattr__(self, "_steps", (regular_step(self.lat), regular_step(self.lon)))

    @property
    def shape(self) -> tuple[int, int]:
        """Number of (y, x) nodes, including the wrap column of a periodic grid."""
        return (self.lat.shape[0], self.lon.shape[0])

    @property
    def axes(self) -> tuple[FloatArray, FloatArray]:
        """The (y, x) axes: latitude, longitude [deg]."""
        return self.lat, self.lon

    def axis_coordinates(self, lat: FloatArray, lon: FloatArray) -> tuple[FloatArray, FloatArray]:
        """The points on the (y, x) axes: latitude, and the longitude [deg] in the grid's
        convention (any of -180..180, 0..360 or unwrapped mapped onto [lon0, lon0 + 360))."""
        lon0 = self.lon[0]
        q = lon0 + np.mod(lon - lon0, 360.0)
        return lat, np.where(q > lon0 + 360.0 - LON_EPS, q - 360.0, q)

    def locate(self, lat: FloatArray, lon: FloatArray) -> tuple[Bracket, Bracket]:
        """Bracket the points' latitude [deg] and longitude [deg, any 360 convention]."""
        _, q = self.axis_coordinates(lat, lon)
        lat_step, lon_step = self._steps
        return bracket(self.lat, lat, step=lat_step), bracket(self.lon, q, step=lon_step)


@dataclass(frozen=True)
class ProjectedGrid:
    """A grid regular in a map projection: 1-D ``x``, ``y`` axes [m], strictly increasing.

    ``crs`` is the projection (a PROJ string), ``lat2d``/``lon2d`` the nodes' geographic
    coordinates [deg] (for the bounding box and for reporting).
    """

    x: FloatArray
    y: FloatArray
    crs: str
    lat2d: FloatArray
    lon2d: FloatArray
    grid_type: str = "lambert"
    _transformer: Any = field(default=None, compare=False, repr=False)
    _steps: tuple[float | None, float | None] = field(
        default=(None, None), init=False, compare=False, repr=False
    )

    def __post_init__(self) -> None:
        """Build the (thread-safe, reusable) geographic -> projected transformer and the axes'
        spacings once."""
        if self._transformer is None:
            t = Transformer.from_crs(CRS.from_epsg(4326), CRS.from_proj4(self.crs), always_xy=True)
            object.__setattr__(self, "_transformer", t)
        object.__setattr__(self, "_steps", (regular_step(self.y), regular_step(self.x)))

    @property
    def shape(self) -> tuple[int, int]:
        """Number of (y, x) nodes."""
        return (self.y.shape[0], self.x.shape[0])

    def project(self, lat: FloatArray, lon: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Projected coordinates (x, y) [m] of points given in lat/lon [deg]."""
        x, y = self._transformer.transform(lon, lat)
        return np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.float64)

    @property
    def axes(self) -> tuple[FloatArray, FloatArray]:
        """The (y, x) axes [m]."""
        return self.y, self.x

    def axis_coordinates(self, lat: FloatArray, lon: FloatArray) -> tuple[FloatArray, FloatArray]:
        """The points on the (y, x) axes: projected coordinates [m]."""
        x, y = self.project(lat, lon)
        return y, x

    def locate(self, lat: FloatArray, lon: FloatArray) -> tuple[Bracket, Bracket]:
        """Bracket the points on the projected y and x axes."""
        x, y = self.project(lat, lon)
        return bracket(self.y, y, step=self._steps[0]), bracket(self.x, x, step=self._steps[1])


HorizontalGrid = LatLonGrid | ProjectedGrid
