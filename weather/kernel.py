"""The field's 4-D interpolation (:mod:`weather.field`) per point in scalar code compiled by numba.

The numpy formulation (``WindField._evaluate_reference``) spends ~60 array operations of a few
microseconds each per query whatever its size: a 100-point wind query took ~0.5 ms of call
overhead for a few microseconds of arithmetic (issue 11, profiled). Here each point is
bracketed, its corners weighted and its column searched in one loop, in the order of
operations of the numpy formulation (corner weights ``w_t * (w_y * w_x)``, corners summed
time-major then y then x, ``(1 - f) a + f b`` in the vertical), so that both agree to
rounding; ``tests/weather/test_kernel.py`` pins that.

Written by hand because no interpolation library does the geopotential column search on the
time-blended stencil (see :mod:`weather.field`).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, TypeVar, cast

import numba
import numpy as np

from weather.grid import FloatArray

F = TypeVar("F", bound=Callable[..., Any])


def _jit(f: F) -> F:
    # cache=True: compiled once per source version (a few s) into __pycache__, loaded after
    return cast(F, numba.njit(cache=True, nogil=True)(f))


@_jit
def _cell(axis: FloatArray, q: float) -> int:
    """``searchsorted(axis, q, side="right") - 1`` clipped to a valid cell [0, n - 2]."""
    lo, hi = 0, axis.shape[0]
    while lo < hi:  # first index with axis[i] > q (NaN: past the end, as numpy sorts NaN last)
        mid = (lo + hi) // 2
        if q < axis[mid]:
            hi = mid
        else:
            lo = mid + 1
    return int(min(max(lo - 1, 0), axis.shape[0] - 2))


@_jit
def _gather(flat: FloatArray, base: int, off: Any, w: Any, nc: int) -> float:
    """Weighted sum of ``flat`` at ``base + off[c]`` with weights ``w[c]``, c < ``nc``."""
    s = 0.0
    for c in range(nc):
        s += w[c] * flat[base + off[c]]
    return s


@_jit
def sample_points(
    times: FloatArray,
    time_tolerance: float,
    axis_y: FloatArray,
    axis_x: FloatArray,
    level_altitude: FloatArray,
    values: FloatArray,
    height: FloatArray,
    variables: Any,
    qt: FloatArray,
    qy: FloatArray,
    qx: FloatArray,
    alt: FloatArray,
    lon0: float,
    lon_eps: float,
) -> tuple[FloatArray, Any, Any]:
    """Interpolate ``values`` (var, level * time * y * x, flattened) at N points.

    ``qt`` [POSIX s], ``qy``, ``qx`` (the grid's axis coordinates of the points) and ``alt``
    [m] have N values; ``height`` is the flattened geopotential height of every node [m]
    (level * time * y * x) or empty for the ISA pressure-altitude vertical. With a finite
    ``lon0`` (a lat/lon grid's west edge [deg]) ``qx`` are longitudes in any 360 deg
    convention, brought onto the grid's here as :meth:`weather.grid.LatLonGrid.axis_coordinates`
    does (the same arithmetic, ``lon_eps`` its ``LON_EPS``; one pass fewer over the points).

    Returns the values of ``variables`` (len(variables), N), whether each point lies within the
    grid and the time range, and whether it lies below the top of its column; where either is
    False the values are NaN.
    """
    n = qt.shape[0]
    nl, nt, ny, nx = level_altitude.shape[0], times.shape[0], axis_y.shape[0], axis_x.shape[0]
    block = nt * ny * nx
    geo = height.shape[0] > 0
    out = np.empty((len(variables), n))
    inside = np.empty(n, dtype=np.bool_)
    below_top = np.empty(n, dtype=np.bool_)
    off = np.empty(8, dtype=np.int64)
    w = np.empty(8)
    wrap = np.isfinite(lon0)
    east = lon0 + 360.0 - lon_eps
    for p in range(n):
        x = qx[p]
        if wrap:
            x = lon0 + (x - lon0) % 360.0  # Python's float modulo is numpy's np.mod
            if x > east:
                x = x - 360.0
        # time: a one-node axis answers within the tolerance, frac 0
        if nt == 1:
            it, ft = 0, 0.0
            in_t = abs(qt[p] - times[0]) <= time_tolerance
        else:
            it = _cell(times, qt[p])
            ft = (qt[p] - times[it]) / (times[it + 1] - times[it])
            in_t = qt[p] >= times[0] and qt[p] <= times[nt - 1]
        iy = _cell(axis_y, qy[p])
        fy = (qy[p] - axis_y[iy]) / (axis_y[iy + 1] - axis_y[iy])
        ix = _cell(axis_x, x)
        fx = (x - axis_x[ix]) / (axis_x[ix + 1] - axis_x[ix])
        inside[p] = (
            in_t
            and qy[p] >= axis_y[0]
            and qy[p] <= axis_y[ny - 1]
            and x >= axis_x[0]
            and x <= axis_x[nx - 1]
        )
        base = (it * ny + iy) * nx + ix
        wy0, wy1, wx0, wx1 = 1.0 - fy, fy, 1.0 - fx, fx
        wyx = (wy0 * wx0, wy0 * wx1, wy1 * wx0, wy1 * wx1)
        yx = (0, 1, nx, nx + 1)
        nc = 4 if nt == 1 else 8
        for c in range(4):
            off[c] = yx[c]
            w[c] = wyx[c] if nt == 1 else (1.0 - ft) * wyx[c]
            if nt > 1:
                off[4 + c] = yx[c] + ny * nx
                w[4 + c] = ft * wyx[c]
        a = alt[p]
        if geo:
            # the two levels bracketing the altitude on the point's interpolated column,
            # from the ISA guess, one level at a time
            lo = _cell(level_altitude, a)
            h_lo = _gather(height, base + lo * block, off, w, nc)
            h_hi = _gather(height, base + (lo + 1) * block, off, w, nc)
            for _ in range(nl):
                if a >= h_hi and lo < nl - 2:
                    lo += 1
                elif a < h_lo and lo > 0:
                    lo -= 1
                else:
                    break
                h_lo = _gather(height, base + lo * block, off, w, nc)
                h_hi = _gather(height, base + (lo + 1) * block, off, w, nc)
            fz = (a - h_lo) / (h_hi - h_lo)
            bottom = h_lo if lo == 0 else -np.inf
            top = h_hi if lo == nl - 2 else np.inf
        else:
            lo = _cell(level_altitude, a)
            fz = (a - level_altitude[lo]) / (level_altitude[lo + 1] - level_altitude[lo])
            bottom, top = level_altitude[0], level_altitude[nl - 1]
        if a < bottom:
            fz = 0.0  # hold the lowest level below it
        below_top[p] = a <= top
        ok = inside[p] and below_top[p]
        for j in range(len(variables)):
            flat = values[variables[j]]
            if ok:
                v0 = _gather(flat, base + lo * block, off, w, nc)
                v1 = _gather(flat, base + (lo + 1) * block, off, w, nc)
                out[j, p] = (1.0 - fz) * v0 + fz * v1
            else:
                out[j, p] = np.nan
    return out, inside, below_top


def evaluate(
    times: FloatArray,
    time_tolerance: float,
    axis_y: FloatArray,
    axis_x: FloatArray,
    level_altitude: FloatArray,
    values: FloatArray,
    height: FloatArray | None,
    variables: tuple[int, ...],
    qt: FloatArray,
    qy: FloatArray,
    qx: FloatArray,
    alt: FloatArray,
    lon0: float = np.nan,
    lon_eps: float = 0.0,
) -> tuple[FloatArray, Any, Any]:
    """:func:`sample_points` on the field's arrays as they are held: ``values`` (var, level,
    time, y, x) and ``height`` (level, time, y, x) or None; the query arrays contiguous;
    ``lon0``, ``lon_eps``: ``qx`` longitudes to bring onto a lat/lon grid (NaN: ``qx`` are
    the grid's x already)."""
    flat = values.reshape(values.shape[0], -1)
    h = _NO_HEIGHT if height is None else height.reshape(-1)
    var = _VARIABLES.get(variables)
    if var is None:
        var = _VARIABLES.setdefault(variables, np.array(variables, dtype=np.int64))
    f = frozen
    out = sample_points(
        f(times), time_tolerance, f(axis_y), f(axis_x), f(level_altitude), f(flat), f(h),
        f(var), f(qt), f(qy), f(qx), f(alt), float(lon0), float(lon_eps),
    )  # fmt: skip
    return out


def frozen(a: Any) -> Any:
    """``a`` as a read-only C-contiguous array (a read-only view, or ``a`` itself when it is
    one). numba compiles a kernel once per array type, and read-only (a file's buffers, views
    of bytes) and writeable, or C and strided, are different types: what its callers hand the
    kernels is made one type, so that each compiles once (five times before, 14 s of a cold
    start's compiling, issue 11)."""
    if not a.flags.c_contiguous:
        a = np.ascontiguousarray(a)
    if a.flags.writeable:
        a = a.view()
        a.flags.writeable = False
    return a


_NO_HEIGHT = np.empty(0)
_VARIABLES: dict[tuple[int, ...], Any] = {}  # the variables' index arrays, made once


@_jit
def series_at_times(
    table: FloatArray, times: FloatArray, time_tolerance: float, point: Any, qt: FloatArray
) -> tuple[FloatArray, bool]:
    """Values of ``table`` (variable, valid time, point) at K (point, time) pairs, linear in
    time between the two valid times around each (``(1 - f) a + f b``, as the field does):
    ``point`` [index] and ``qt`` [POSIX s] have K values. Returns the values (variable, K)
    and whether every time lay within the forecast's (else the values are incomplete)."""
    nv, nt = table.shape[0], table.shape[1]
    k = qt.shape[0]
    out = np.empty((nv, k))
    for j in range(k):
        q = qt[j]
        p = point[j]
        if nt == 1:
            if not abs(q - times[0]) <= time_tolerance:
                return out, False
            for v in range(nv):
                out[v, j] = table[v, 0, p]
            continue
        if not (q >= times[0] and q <= times[nt - 1]):
            return out, False
        i = _cell(times, q)
        f = (q - times[i]) / (times[i + 1] - times[i])
        for v in range(nv):
            out[v, j] = (1.0 - f) * table[v, i, p] + f * table[v, i + 1, p]
    return out, True


def warm_up() -> None:
    """Compile the kernels for the array types :func:`evaluate` and
    :class:`weather.points.PointSeries` hand them (every array :func:`frozen`, so one type
    each), or load them from numba's cache: a first query must not compile (seconds, on the
    event loop for a small one, app/routes/weather.py)."""
    axis = np.array([0.0, 1.0])
    q = np.array([0.5])
    values = np.zeros((3, 2, 2, 2, 2))
    evaluate(axis, 0.0, axis, axis, axis, values, None, (0, 1, 2), q, q, q, q, np.nan, 0.0)
    z = frozen
    series_at_times(z(np.zeros((3, 2, 1))), z(axis), 0.0, z(np.zeros(1, np.int64)), z(q))
