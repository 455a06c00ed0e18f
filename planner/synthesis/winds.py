"""Winds for synthesis: steady, an altitude profile, or any ``planner.wind.WindProvider``.

The paper's formulas need a steady wind per segment (its closing remark: a wind varying with
altitude "could be easily incorporated"). We take, for every segment, the wind at the segment's
mid-point (horizontal position and its mean altitude — the altitude is linear along a leg, so
the mid-point altitude is the mean) at the synthesis' reference time. Ground speed therefore
steps at segment joints where the wind changes; the airspeed stays continuous.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from planner.synthesis.frames import RunwayFrame
from planner.wind import SteadyWind, WindProvider

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class WindProfile:
    """Wind as a function of altitude only (the same everywhere and at all times).

    ``altitudes`` [m] strictly increasing; ``speeds`` [m/s]; ``directions_from`` [deg] the
    meteorological direction the wind blows from (true north). Components are interpolated
    linearly in altitude and held constant beyond the ends. Implements ``WindProvider``.
    """

    altitudes: tuple[float, ...]
    speeds: tuple[float, ...]
    directions_from: tuple[float, ...]

    def __post_init__(self) -> None:
        n = len(self.altitudes)
        if n == 0 or len(self.speeds) != n or len(self.directions_from) != n:
            raise ValueError("wind profile: altitudes, speeds and directions differ in length")
        if any(b <= a for a, b in zip(self.altitudes, self.altitudes[1:], strict=False)):
            raise ValueError("wind profile: altitudes must be strictly increasing")

    def wind(
        self, lat: ArrayLike, lon: ArrayLike, altitude: ArrayLike, time: ArrayLike
    ) -> tuple[FloatArray, FloatArray]:
        """Wind components (u east, v north) [m/s] at ``altitude`` [m]."""
        shape = np.broadcast(
            np.asarray(lat), np.asarray(lon), np.asarray(altitude), np.asarray(time)
        ).shape
        d = np.radians(np.asarray(self.directions_from, dtype=np.float64))
        sp = np.asarray(self.speeds, dtype=np.float64)
        alt = np.broadcast_to(np.asarray(altitude, dtype=np.float64), shape)
        xp = np.asarray(self.altitudes, dtype=np.float64)
        u = np.interp(alt, xp, -sp * np.sin(d))
        v = np.interp(alt, xp, -sp * np.cos(d))
        return u, v

    def temperature(
        self, lat: ArrayLike, lon: ArrayLike, altitude: ArrayLike, time: ArrayLike
    ) -> FloatArray:
        """ISA temperature [K] (the synthesis does not use temperature)."""
        return SteadyWind().temperature(lat, lon, altitude, time)


def frame_winds(
    wind: WindProvider,
    frame: RunwayFrame | None,
    x: Sequence[float],
    y: Sequence[float],
    altitude: Sequence[float],
    time: float,
) -> list[tuple[float, float]]:
    """Wind vectors (towards +x, towards +y) [m/s] in the runway frame at points ``x``, ``y``
    [m], ``altitude`` [m], POSIX ``time`` [s].

    Without a frame the runway frame's +x is taken as true north (the paper's example: runway
    heading 0°), and only position-independent winds (``SteadyWind``, ``WindProfile``) are
    accepted, since there is no latitude/longitude to ask a wind field for.
    """
    if frame is None:
        if not isinstance(wind, SteadyWind | WindProfile):
            raise TypeError("a wind field needs a runway frame (lat/lon) to be queried")
        lat = np.zeros(len(x))
        lon = np.zeros(len(x))
        heading = 0.0
    else:
        lat, lon = frame.to_latlon(np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.float64))
        heading = frame.heading
    u, v = wind.wind(lat, lon, np.asarray(altitude, dtype=np.float64), np.full(len(x), time))
    c, s = math.cos(heading), math.sin(heading)
    # Rotate (east, north) into (along the runway, right of it).
    return [
        (float(ui) * s + float(vi) * c, float(ui) * c - float(vi) * s)
        for ui, vi in zip(np.atleast_1d(u), np.atleast_1d(v), strict=True)
    ]
