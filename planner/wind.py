"""The wind-field interface the planner flies through (implemented by ``weather.WindField``).

The planner does not know where winds come from: anything with these two vectorised methods
will do (a decoded GRIB forecast, a steady wind, an altitude profile). Conventions:

- ``lat``, ``lon`` [deg WGS-84], ``altitude`` [m, geometric/pressure altitude as the provider
  documents], ``time`` [POSIX s, UTC]; all broadcastable to one shape.
- ``wind`` returns ``(u, v)`` [m/s], u towards east, v towards north.
- ``temperature`` returns static air temperature [K].
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from planner.atmosphere import isa_temperature

FloatArray = NDArray[np.float64]


@runtime_checkable
class WindProvider(Protocol):
    """Anything that answers wind and temperature at (lat, lon, altitude, time)."""

    def wind(
        self, lat: ArrayLike, lon: ArrayLike, altitude: ArrayLike, time: ArrayLike
    ) -> tuple[FloatArray, FloatArray]:
        """Wind components (u east, v north) [m/s] at the given points."""
        ...

    def temperature(
        self, lat: ArrayLike, lon: ArrayLike, altitude: ArrayLike, time: ArrayLike
    ) -> FloatArray:
        """Static air temperature [K] at the given points."""
        ...


@dataclass(frozen=True)
class SteadyWind:
    """A uniform, steady wind with ISA temperature. ``u``, ``v`` [m/s]."""

    u: float = 0.0
    v: float = 0.0

    def wind(
        self, lat: ArrayLike, lon: ArrayLike, altitude: ArrayLike, time: ArrayLike
    ) -> tuple[FloatArray, FloatArray]:
        """Return the constant wind broadcast to the points' shape."""
        shape = np.broadcast(
            np.asarray(lat), np.asarray(lon), np.asarray(altitude), np.asarray(time)
        ).shape
        return np.full(shape, self.u), np.full(shape, self.v)

    def temperature(
        self, lat: ArrayLike, lon: ArrayLike, altitude: ArrayLike, time: ArrayLike
    ) -> FloatArray:
        """ISA temperature [K] at the points' altitude."""
        alt = np.broadcast_to(
            np.asarray(altitude, dtype=np.float64),
            np.broadcast(
                np.asarray(lat), np.asarray(lon), np.asarray(altitude), np.asarray(time)
            ).shape,
        )
        return isa_temperature(alt)


CALM = SteadyWind()


def wind_and_temperature(
    provider: WindProvider, lat: ArrayLike, lon: ArrayLike, altitude: ArrayLike, time: ArrayLike
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """``(u, v, temperature)`` [m/s, m/s, K] at the points, in one pass when the provider can.

    A provider with a ``sample(lat, lon, altitude, time)`` method returning ``u``, ``v`` and
    ``temperature`` (``weather.WindField``) locates the points on its grid once for all three,
    instead of once for the wind and again for the temperature.
    """
    sample = getattr(provider, "sample", None)
    if callable(sample):
        s = sample(lat, lon, altitude, time)
        return (
            np.asarray(s.u, dtype=np.float64),
            np.asarray(s.v, dtype=np.float64),
            np.asarray(s.temperature, dtype=np.float64),
        )
    u, v = provider.wind(lat, lon, altitude, time)
    temp = provider.temperature(lat, lon, altitude, time)
    return (
        np.asarray(u, dtype=np.float64),
        np.asarray(v, dtype=np.float64),
        np.asarray(temp, dtype=np.float64),
    )


PointWinds = Callable[[ArrayLike], tuple[FloatArray, FloatArray, FloatArray]]


def winds_at(
    provider: WindProvider, lat: FloatArray, lon: FloatArray, altitude: FloatArray
) -> PointWinds:
    """``time -> (u, v, temperature)`` at fixed points (``time`` their shape or one they
    broadcast to), for flying the same samples many times.

    A provider with ``at_points(lat, lon, altitude)`` (``weather.WindField``: interpolated in
    space once, then only in time) answers through it; any other through
    :func:`wind_and_temperature` at each call.
    """
    at_points = getattr(provider, "at_points", None)
    if callable(at_points):
        series = at_points(lat, lon, altitude)

        def from_series(time: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
            s = series.sample(time)
            return s.u, s.v, s.temperature

        return from_series

    def direct(time: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
        t = np.asarray(time, dtype=np.float64)
        shape = np.broadcast_shapes(np.shape(lat), t.shape)
        return wind_and_temperature(
            provider,
            np.broadcast_to(lat, shape),
            np.broadcast_to(lon, shape),
            np.broadcast_to(altitude, shape),
            t,
        )

    return direct
