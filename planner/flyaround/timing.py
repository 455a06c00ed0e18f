"""Time to fly a leg: constant ground speed (Grevtsov §5.4, T = D / V_g) or through a wind."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from planner.flyaround.frame import LocalFrame
from planner.wind import WindProvider

FloatArray = NDArray[np.float64]

LegTimer = Callable[[FloatArray, FloatArray, float], float]
"""``(p0 [m], p1 [m], t0 [s]) -> t1 [s]``: when an aircraft leaving p0 at t0 reaches p1."""


@dataclass(frozen=True)
class CalmTimer:
    """Constant ground speed ``speed`` [m/s]: t1 = t0 + |p1 - p0| / V_g (Grevtsov §5.4)."""

    speed: float

    def __call__(self, p0: FloatArray, p1: FloatArray, t0: float) -> float:
        """Arrival time [s] at ``p1`` [m] leaving ``p0`` [m] at ``t0`` [s]."""
        return t0 + float(np.hypot(*(p1 - p0))) / self.speed


@dataclass(frozen=True)
class WindTimer:
    """True airspeed ``airspeed`` [m/s] through ``wind``, sampled at each leg's midpoint.

    The ground speed along the track d solves the wind triangle, gs = w·d + √(tas² − (w×d)²);
    a crosswind stronger than the airspeed makes the leg unflyable (infinite time).
    ``frame`` places the local plane on the Earth, ``altitude`` [m], ``start_time`` [POSIX s]
    is the time 0 of the plan.
    """

    airspeed: float
    wind: WindProvider
    frame: LocalFrame
    altitude: float = 0.0
    start_time: float = 0.0

    def __call__(self, p0: FloatArray, p1: FloatArray, t0: float) -> float:
        """Arrival time [s] at ``p1`` [m] leaving ``p0`` [m] at ``t0`` [s]."""
        delta = p1 - p0
        length = float(np.hypot(*delta))
        if length == 0.0:
            return t0
        d = delta / length
        mid = 0.5 * (p0 + p1)
        lat, lon = self.frame.to_latlon(mid[0], mid[1])
        t_mid = self.start_time + t0 + 0.5 * length / self.airspeed
        u, v = self.wind.wind(lat, lon, self.altitude, t_mid)
        w = np.array([float(u), float(v)])
        along = float(w @ d)
        cross = float(w[0] * d[1] - w[1] * d[0])
        disc = self.airspeed**2 - cross**2
        gs = along + np.sqrt(disc) if disc > 0.0 else 0.0
        if gs <= 0.0:
            return float("inf")
        return t0 + length / float(gs)
