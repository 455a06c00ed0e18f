"""Unit conversions: the one place where aviation units meet SI.

Constants are multipliers to SI (``altitude = altitude_ft * FT``), the openap convention; the
helpers do the same for readability at call sites. Only ``app`` (the HTTP boundary) and the CLI
should need the ``*_to_*`` helpers; libraries stay in SI.
"""

from __future__ import annotations

import math
from datetime import UTC, datetime
from typing import Any, TypeVar, overload

import numpy as np
from numpy.typing import NDArray

FT = 0.3048  # ft -> m
NM = 1852.0  # NM -> m
KT = NM / 3600.0  # kt -> m/s
FPM = FT / 60.0  # ft/min -> m/s
FT_S = FT  # ft/s -> m/s
FT_S2 = FT  # ft/s^2 -> m/s^2
KT_S = KT  # kt/s -> m/s^2
HPA = 100.0  # hPa -> Pa
DEG = math.pi / 180.0  # deg -> rad
KM = 1000.0  # km -> m
G0 = 9.80665  # standard gravity [m/s^2]

T = TypeVar("T", float, NDArray[np.float64])


def ft_to_m(x: T) -> T:
    """Feet to metres."""
    return x * FT


def m_to_ft(x: T) -> T:
    """Metres to feet."""
    return x / FT


def kt_to_ms(x: T) -> T:
    """Knots to metres per second."""
    return x * KT


def ms_to_kt(x: T) -> T:
    """Metres per second to knots."""
    return x / KT


def nm_to_m(x: T) -> T:
    """Nautical miles to metres."""
    return x * NM


def m_to_nm(x: T) -> T:
    """Metres to nautical miles."""
    return x / NM


def fpm_to_ms(x: T) -> T:
    """Feet per minute to metres per second."""
    return x * FPM


def ms_to_fpm(x: T) -> T:
    """Metres per second to feet per minute."""
    return x / FPM


def to_posix(t: datetime) -> float:
    """Timezone-aware datetime -> POSIX seconds (UTC). Naive datetimes are refused."""
    if t.tzinfo is None:
        raise ValueError("naive datetime: absolute times must be timezone-aware UTC")
    return t.timestamp()


def from_posix(s: float) -> datetime:
    """POSIX seconds -> timezone-aware UTC datetime."""
    return datetime.fromtimestamp(float(s), tz=UTC)


@overload
def wind_from_uv(u: float, v: float) -> tuple[float, float]: ...
@overload
def wind_from_uv(
    u: NDArray[np.float64], v: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]: ...
def wind_from_uv(u: Any, v: Any) -> tuple[Any, Any]:
    """Wind speed and meteorological direction (deg, the direction the wind blows FROM).

    ``u`` towards east and ``v`` towards north, any consistent unit. A wind blowing towards the
    east (u > 0, v = 0) comes from 270 deg.
    """
    speed = np.hypot(u, v)
    direction = np.mod(np.degrees(np.arctan2(-u, -v)), 360.0)
    if isinstance(u, np.ndarray) or isinstance(v, np.ndarray):
        return speed, direction
    return float(speed), float(direction)


@overload
def uv_from_wind(speed: float, direction_from_deg: float) -> tuple[float, float]: ...
@overload
def uv_from_wind(
    speed: NDArray[np.float64], direction_from_deg: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]: ...
def uv_from_wind(speed: Any, direction_from_deg: Any) -> tuple[Any, Any]:
    """Components (u towards east, v towards north) of a wind given as speed and FROM-direction."""
    d = np.radians(direction_from_deg)
    u = -speed * np.sin(d)
    v = -speed * np.cos(d)
    if isinstance(speed, np.ndarray) or isinstance(direction_from_deg, np.ndarray):
        return u, v
    return float(u), float(v)
