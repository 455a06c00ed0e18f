"""``WindField``: a decoded forecast answering wind and temperature at 4-D points.

The planner turns the wind into ground speed with Grevtsov's relation (after his eq. 3),
V_g = sqrt(V^2 - W^2 sin^2 psi_W) + W cos psi_W, W and psi_W from the (u, v) given here. None of
the seed papers prescribes how a forecast is interpolated; the scheme below is issue 3's.

Interpolation (vectorised over N points, no per-point Python):

- horizontal: bilinear in (lat, lon) [deg] on lat/lon and Gaussian grids, in (x, y) [m] on
  projected grids;
- time: linear between valid times [POSIX s];
- vertical: linear in geopotential height z/g0 [m] when the forecast holds z (the column of
  level heights is first interpolated to the point, then the two levels that bracket the
  point's altitude are found by bisection), else linear in the ISA pressure altitude of the
  levels [m] (openap ``aero.h_isa``), which makes the whole scheme 4-D multilinear.

Below the lowest isobaric level (1000 hPa is about 110 m ISA) the lowest level's values are
held: isobaric forecasts stop there and an arrival's last few hundred feet still need a wind.
Above the top level, outside the grid or the time range, a point is out of bounds:
``bounds="raise"`` (default) raises ``OutsideGridError`` naming the first such point,
``bounds="nan"`` returns NaN there.

Hand-written rather than ``scipy.interpolate.RegularGridInterpolator``/``xarray.interp``:
one set of corner indices and weights serves u, v and T at once, the geopotential vertical
coordinate varies in space and time (not a rectilinear axis), and the bounds policy needs the
first offending point.
"""

from __future__ import annotations

import hashlib
import threading
from collections import OrderedDict
from dataclasses import dataclass, field
from typing import Literal, cast

import numpy as np
from numpy.typing import ArrayLike, NDArray
from openap import aero

from weather import kernel
from weather.errors import OutsideGridError
from weather.grid import (
    LON_EPS,
    Bracket,
    FloatArray,
    HorizontalGrid,
    IntArray,
    LatLonGrid,
    bracket,
    regular_step,
)
from weather.metadata import FieldMetadata, VerticalCoordinate
from weather.points import PointSeries

Bounds = Literal["raise", "nan"]
POINT_SERIES_BYTES = 32 * 2**20  # point sets kept per field (many paths x aircraft types)


@dataclass(frozen=True)
class WindSample:
    """Wind and temperature at query points: ``u`` east, ``v`` north [m/s], ``temperature`` [K]."""

    u: FloatArray
    v: FloatArray
    temperature: FloatArray


@dataclass(frozen=True)
class _Stencil:
    """The 8 (time, y, x) corners of every point: flat offsets into one level block + weights."""

    idx: IntArray  # (8, N)
    w: FloatArray  # (8, N)
    inside: NDArray[np.bool_]  # (N,) horizontally and in time
    brackets: tuple[Bracket, Bracket, Bracket]  # time, y, x


@dataclass(frozen=True, eq=False)
class WindField:
    """A 4-D wind (and temperature) field, validated on construction.

    ``values`` (var, level, time, y, x) [SI] holds u, v [m/s] and, when ``has_temperature``,
    T [K]: one contiguous block per variable, as gathering from 1-D arrays is ~10x faster than
    gathering rows of a (..., var) array. ``height`` (level, time, y, x) is the geopotential
    height [m] of each level node, or None. ``times`` are the valid times [POSIX s];
    ``level_altitude`` the ISA pressure altitude [m] of each level, increasing (levels are
    ordered bottom-up); ``time_tolerance`` [s] how far from a single valid time queries are
    accepted (0 when the field has several times).
    """

    grid: HorizontalGrid
    times: FloatArray
    level_altitude: FloatArray
    values: FloatArray
    height: FloatArray | None
    has_temperature: bool
    time_tolerance: float
    metadata: FieldMetadata
    _steps: tuple[float | None, float | None] = field(
        default=(None, None), init=False, compare=False, repr=False
    )
    _points: OrderedDict[bytes, PointSeries] = field(
        default_factory=OrderedDict, init=False, compare=False, repr=False
    )
    _points_lock: threading.Lock = field(
        default_factory=threading.Lock, init=False, compare=False, repr=False
    )

    def __post_init__(self) -> None:
        """Check dims, axis order, dtypes and the vertical coordinate."""
        ny, nx = self.grid.shape
        nl, nt = self.level_altitude.shape[0], self.times.shape[0]
        nv = 3 if self.has_temperature else 2
        if self.values.shape != (nv, nl, nt, ny, nx):
            raise ValueError(f"values shape {self.values.shape} != {(nv, nl, nt, ny, nx)}")
        if not self.values.flags.c_contiguous:
            raise ValueError("values must be C-contiguous")
        for name, a in (
            ("values", self.values),
            ("times", self.times),
            ("level_altitude", self.level_altitude),
        ):
            if a.dtype != np.float64:
                raise ValueError(f"{name} must be float64, not {a.dtype}")
        if nl < 2:
            raise ValueError("a wind field needs at least two levels")
        axes: list[tuple[str, FloatArray]] = [
            ("times", self.times),
            ("level_altitude", self.level_altitude),
        ]
        if isinstance(self.grid, LatLonGrid):
            axes += [("lat", self.grid.lat), ("lon", self.grid.lon)]
        else:
            axes += [("y", self.grid.y), ("x", self.grid.x)]
        for name, axis in axes:
            if axis.size > 1 and not np.all(np.diff(axis) > 0):
                raise ValueError(f"axis {name} is not strictly increasing")
        if self.height is not None:
            if self.height.shape != self.values.shape[1:] or self.height.dtype != np.float64:
                raise ValueError("height must be float64 (level, time, y, x)")
            dz = np.diff(self.height, axis=0)
            if np.any(dz[np.isfinite(dz)] <= 0):
                raise ValueError("geopotential height does not increase upwards")
        # the time and level axes' spacings, once rather than per query
        steps = (regular_step(self.times), regular_step(self.level_altitude))
        object.__setattr__(self, "_steps", steps)

    @property
    def vertical(self) -> VerticalCoordinate:
        """``"geopotential"`` or ``"pressure"``: what query altitudes are interpolated on."""
        return "geopotential" if self.height is not None else "pressure"

    @property
    def nbytes(self) -> int:
        """Memory held by the field's arrays [bytes] (for a size-bounded cache)."""
        n = self.values.nbytes + self.times.nbytes + self.level_altitude.nbytes
        if self.height is not None:
            n += self.height.nbytes
        if isinstance(self.grid, LatLonGrid):
            return n + self.grid.lat.nbytes + self.grid.lon.nbytes
        return n + self.grid.x.nbytes + self.grid.y.nbytes + 2 * self.grid.lat2d.nbytes

    # ---- public queries ------------------------------------------------------------------

    def wind(
        self,
        lat: ArrayLike,
        lon: ArrayLike,
        altitude: ArrayLike,
        time: ArrayLike,
        *,
        bounds: Bounds = "raise",
    ) -> tuple[FloatArray, FloatArray]:
        """Wind components u (east), v (north) [m/s].

        ``lat``, ``lon`` [deg], ``altitude`` [m] (geopotential height or ISA pressure
        altitude, see ``vertical``), ``time`` [POSIX s UTC], broadcast to one shape.
        """
        out, _, _ = self._evaluate(lat, lon, altitude, time, (0, 1), bounds)
        return out[0], out[1]

    def temperature(
        self,
        lat: ArrayLike,
        lon: ArrayLike,
        altitude: ArrayLike,
        time: ArrayLike,
        *,
        bounds: Bounds = "raise",
    ) -> FloatArray:
        """Static air temperature [K] (ISA at ``altitude`` when the file holds no t)."""
        if self.has_temperature:
            return self._evaluate(lat, lon, altitude, time, (2,), bounds)[0][0]
        _, alt, inside = self._evaluate(lat, lon, altitude, time, (), bounds)
        return _isa_temperature(alt, inside)

    def sample(
        self,
        lat: ArrayLike,
        lon: ArrayLike,
        altitude: ArrayLike,
        time: ArrayLike,
        *,
        bounds: Bounds = "raise",
    ) -> WindSample:
        """Wind [m/s] and temperature [K] in one pass (arguments as in ``wind``)."""
        variables = (0, 1, 2) if self.has_temperature else (0, 1)
        out, alt, inside = self._evaluate(lat, lon, altitude, time, variables, bounds)
        temp = out[2] if self.has_temperature else _isa_temperature(alt, inside)
        return WindSample(u=out[0], v=out[1], temperature=temp)

    @property
    def time_step(self) -> float | None:
        """Spacing of the valid times [s], or None when irregular or a single time."""
        return self._steps[0]

    def at_points(self, lat: ArrayLike, lon: ArrayLike, altitude: ArrayLike) -> PointSeries:
        """The field at fixed points for any time (:mod:`weather.points`): interpolated in
        space once, then per query only in time. ``lat``, ``lon`` [deg], ``altitude`` [m]
        broadcast to one shape.

        Kept per field, least recently used first out beyond :data:`POINT_SERIES_BYTES`,
        keyed by the points' content (a planned path's samples), so that the next plan along
        the same path reuses them; they go when the field goes.
        """
        arrays = np.broadcast_arrays(
            *(np.asarray(a, dtype=np.float64) for a in (lat, lon, altitude))
        )
        la, lo, al = (np.ascontiguousarray(a) for a in arrays)
        h = hashlib.blake2b(digest_size=16)
        h.update(repr(la.shape).encode())
        for a in (la, lo, al):
            h.update(a.data)
        key = h.digest()
        with self._points_lock:
            series = self._points.get(key)
            if series is not None:
                self._points.move_to_end(key)
                return series
        series = PointSeries.build(self, la, lo, al)
        with self._points_lock:
            self._points[key] = series
            held = sum(p.nbytes for p in self._points.values())
            while held > POINT_SERIES_BYTES and len(self._points) > 1:
                held -= self._points.popitem(last=False)[1].nbytes
        return series

    # ---- internals -----------------------------------------------------------------------

    def _evaluate(
        self,
        lat: ArrayLike,
        lon: ArrayLike,
        altitude: ArrayLike,
        time: ArrayLike,
        variables: tuple[int, ...],
        bounds: Bounds,
    ) -> tuple[list[FloatArray], FloatArray, NDArray[np.bool_]]:
        """Interpolated ``variables`` (broadcast shape), the altitudes and the inside mask:
        the compiled kernel (:mod:`weather.kernel`); a point out of bounds under
        ``bounds="raise"`` is named by :meth:`_evaluate_reference`."""
        shape, (la, lo, al, ti) = _flat_points(lat, lon, altitude, time)
        if isinstance(self.grid, LatLonGrid):  # the longitudes brought onto it in the kernel
            qy, qx, lon0 = la, lo, float(self.grid.lon[0])
        else:
            qy, qx = self.grid.axis_coordinates(la, lo)
            qy, qx = np.ascontiguousarray(qy, np.float64), np.ascontiguousarray(qx, np.float64)
            lon0 = np.nan
        ay, ax = self.grid.axes
        out, inside_h, below_top = kernel.evaluate(
            self.times, self.time_tolerance, ay, ax, self.level_altitude, self.values,
            self.height, variables, ti, qy, qx, al, lon0, LON_EPS,
        )  # fmt: skip
        inside = inside_h & below_top
        if bounds == "raise" and not inside.all():
            return self._evaluate_reference(la, lo, al, ti, variables, bounds)  # raises
        if len(shape) == 1:  # the shape they have
            return list(out), al, inside
        return [r.reshape(shape) for r in out], al.reshape(shape), inside.reshape(shape)

    def _evaluate_reference(
        self,
        lat: ArrayLike,
        lon: ArrayLike,
        altitude: ArrayLike,
        time: ArrayLike,
        variables: tuple[int, ...],
        bounds: Bounds,
    ) -> tuple[list[FloatArray], FloatArray, NDArray[np.bool_]]:
        """:meth:`_evaluate` in numpy expressions over the points (the reference the kernel
        is tested against, and what names the first point out of bounds)."""
        shape, (la, lo, al, ti) = _flat_points(lat, lon, altitude, time)
        st = self._stencil(la, lo, ti)
        if bounds == "raise" and not np.all(st.inside):
            self._raise_outside(la, lo, ti, st)
        res, inside_z, top = self._vertical(st, al, variables)
        if bounds == "raise" and not np.all(inside_z):
            i = int(np.flatnonzero(~inside_z)[0])
            raise OutsideGridError(
                f"point {i}: altitude {al[i]:.1f} m is above the top level ({top[i]:.1f} m)",
                loc=("points", i, "altitude"),
                extra={
                    "index": i,
                    "coordinate": "altitude",
                    "value": float(al[i]),
                    "valid_range": [None, float(top[i])],
                },
            )
        inside = st.inside & inside_z
        if not np.all(inside):
            for r in res:
                r[~inside] = np.nan
        return [r.reshape(shape) for r in res], al.reshape(shape), inside.reshape(shape)

    def _stencil(self, lat: FloatArray, lon: FloatArray, time: FloatArray) -> _Stencil:
        by, bx = self.grid.locate(lat, lon)
        bt = bracket(self.times, time, tolerance=self.time_tolerance, step=self._steps[0])
        _, _, nt, ny, nx = self.values.shape
        base = (bt.i0 * ny + by.i0) * nx + bx.i0
        # The corners' offsets and weights as outer products (a handful of numpy calls
        # whatever the number of corners). A one-node time axis has no second corner: a
        # single-time field needs 4 corners, not 8.
        wy = np.stack((1.0 - by.frac, by.frac))
        wx = np.stack((1.0 - bx.frac, bx.frac))
        wyx = (wy[:, None, :] * wx[None, :, :]).reshape(4, -1)
        yx = np.array([0, 1, nx, nx + 1], dtype=np.intp)
        if nt > 1:
            wt = np.stack((1.0 - bt.frac, bt.frac))
            w = (wt[:, None, :] * wyx[None, :, :]).reshape(8, -1)
            offsets = np.concatenate((yx, yx + ny * nx))
        else:
            w, offsets = wyx, yx
        idx = base[None, :] + offsets[:, None]
        return _Stencil(idx, w, bt.inside & by.inside & bx.inside, (bt, by, bx))

    def _level_block(self) -> int:
        _, _, nt, ny, nx = self.values.shape
        return int(nt * ny * nx)

    def _gather(self, flat: FloatArray, ix: IntArray, w: FloatArray) -> FloatArray:
        """Weighted sum over the stencil corners of ``flat`` at flat indices ``ix`` (c, N)."""
        out: FloatArray = np.einsum("cn,cn->n", w, flat.take(ix))
        return out

    def _height_at(self, level: IntArray, st: _Stencil) -> FloatArray:
        assert self.height is not None
        return self._gather(self.height.reshape(-1), st.idx + level * self._level_block(), st.w)

    def _height_bracket(
        self, st: _Stencil, alt: FloatArray
    ) -> tuple[IntArray, FloatArray, FloatArray, FloatArray]:
        """Level ``lo`` with h(lo) <= alt < h(lo + 1) on the point's interpolated column.

        Returns ``lo``, the vertical fraction, and the column's bottom and top heights [m].
        Starts from the ISA guess (geopotential and pressure altitude differ by a few hundred
        metres at most, about one level), then walks the points that miss one level at a time.
        """
        nl = self.level_altitude.shape[0]
        lo = bracket(self.level_altitude, alt, step=self._steps[1]).i0
        h_lo, h_hi = self._height_at(lo, st), self._height_at(lo + 1, st)
        for _ in range(nl):
            down = (alt < h_lo) & (lo > 0)
            up = (alt >= h_hi) & (lo < nl - 2)
            move = np.flatnonzero(down | up)
            if move.size == 0:
                break
            lo[move] += np.where(up[move], 1, -1)
            sub = _Stencil(st.idx[:, move], st.w[:, move], st.inside[move], st.brackets)
            h_lo[move] = self._height_at(lo[move], sub)
            h_hi[move] = self._height_at(lo[move] + 1, sub)
        frac = (alt - h_lo) / (h_hi - h_lo)
        # After the walk a point below the column sits at lo = 0 (h_lo is the bottom) and a
        # point above it at lo = nl - 2 (h_hi is the top); elsewhere these bounds are loose
        # but on the right side, so the column's ends need no gathers of their own.
        bottom = np.where(lo == 0, h_lo, -np.inf)
        top = np.where(lo == nl - 2, h_hi, np.inf)
        return lo, frac, bottom, top

    def _vertical(
        self, st: _Stencil, alt: FloatArray, variables: tuple[int, ...]
    ) -> tuple[list[FloatArray], NDArray[np.bool_], FloatArray]:
        """Interpolated values of ``variables``, whether each point is below the top, the top."""
        if self.height is None:
            bz = bracket(self.level_altitude, alt, step=self._steps[1])
            lo, frac = bz.i0, bz.frac
            top = np.full(alt.shape, self.level_altitude[-1])
            bottom = np.full(alt.shape, self.level_altitude[0])
        else:
            lo, frac, bottom, top = self._height_bracket(st, alt)
        frac = np.where(alt < bottom, 0.0, frac)  # hold the lowest level below it
        ix0 = st.idx + lo * self._level_block()
        ix1 = ix0 + self._level_block()
        res = []
        for k in variables:
            flat = self.values[k].reshape(-1)
            v0, v1 = self._gather(flat, ix0, st.w), self._gather(flat, ix1, st.w)
            # (1 - f) a + f b (not a + f (b - a)) so that f = 0 and f = 1 return the nodes.
            res.append((1.0 - frac) * v0 + frac * v1)
        return res, alt <= top, top

    def _raise_outside(
        self, lat: FloatArray, lon: FloatArray, time: FloatArray, st: _Stencil
    ) -> None:
        i = int(np.flatnonzero(~st.inside)[0])
        bt, by, _ = st.brackets
        md = self.metadata
        if not bt.inside[i]:
            coord, value, rng = "time", float(time[i]), list(md.time_range)
            msg = f"point {i}: time {value:.0f} s is outside the forecast's time range"
        elif isinstance(self.grid, LatLonGrid) and not by.inside[i]:
            coord, value, rng = "lat", float(lat[i]), [md.bbox.lat_min, md.bbox.lat_max]
            msg = f"point {i}: latitude {value} deg is outside the grid"
        elif isinstance(self.grid, LatLonGrid):
            coord, value, rng = "lon", float(lon[i]), [md.bbox.lon_min, md.bbox.lon_max]
            msg = f"point {i}: longitude {value} deg is outside the grid"
        else:
            coord, value, rng = "lat", float(lat[i]), [md.bbox.lat_min, md.bbox.lat_max]
            msg = f"point {i}: ({lat[i]}, {lon[i]}) deg is outside the projected grid"
        raise OutsideGridError(
            msg,
            loc=("points", i, coord),
            extra={"index": i, "coordinate": coord, "value": value, "valid_range": rng},
        )


def _isa_temperature(altitude: FloatArray, inside: NDArray[np.bool_]) -> FloatArray:
    """ISA temperature [K] at ``altitude`` [m] (openap aero), NaN where not ``inside``."""
    temp = np.asarray(aero.temperature(altitude), dtype=np.float64)
    return np.where(inside, temp, np.nan)


def _flat_points(*coords: ArrayLike) -> tuple[tuple[int, ...], list[FloatArray]]:
    """The broadcast shape of ``coords`` and each of them broadcast to it, as a contiguous
    flat float64 array."""
    first = coords[0]
    if type(first) is np.ndarray and first.ndim == 1:
        shape = first.shape
        for a in coords:
            if not _flat_float(a, shape):
                break
        else:  # a query's arrays: as they are
            return shape, cast(list[FloatArray], list(coords))
    arrays = np.broadcast_arrays(*(np.asarray(a, dtype=np.float64) for a in coords))
    return arrays[0].shape, [np.ascontiguousarray(a).ravel() for a in arrays]


def _flat_float(a: object, shape: tuple[int, ...]) -> bool:
    return (
        type(a) is np.ndarray and a.shape == shape and a.dtype == np.float64
        and a.flags.c_contiguous
    )  # fmt: skip
