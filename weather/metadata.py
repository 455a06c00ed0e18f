"""What a decoded forecast holds: variables, levels, valid times, grid and notes."""

from __future__ import annotations

from dataclasses import dataclass
from datetime import datetime
from typing import Literal

GridType = Literal["regular_ll", "regular_gg", "lambert"]
VerticalCoordinate = Literal["geopotential", "pressure"]


@dataclass(frozen=True)
class BBox:
    """Horizontal extent [deg WGS-84].

    Longitudes are in -180..180; ``lon_min > lon_max`` means the grid crosses the antimeridian
    (the GeoJSON RFC 7946 §5.2 convention). A global grid is -180..180.
    """

    lat_min: float
    lat_max: float
    lon_min: float
    lon_max: float


@dataclass(frozen=True)
class FieldMetadata:
    """Description of a decoded wind field.

    ``variables`` are the CF short names held (``u``, ``v`` and, when present, ``t`` and ``z``
    for geopotential); ``pressure_levels_hpa`` are the isobaric levels used [hPa], from the
    bottom (highest pressure) up; ``valid_times`` are timezone-aware UTC instants;
    ``time_range`` is the interval [POSIX s] queries are accepted in (wider than the valid times
    only for a single-time file, see ``notes``); ``vertical`` says what the altitude argument of
    queries is interpolated on: ``"geopotential"`` (geopotential height, z/g0 [m]) or
    ``"pressure"`` (ISA pressure altitude of the levels [m]).
    """

    variables: tuple[str, ...]
    pressure_levels_hpa: tuple[float, ...]
    valid_times: tuple[datetime, ...]
    time_range: tuple[float, float]
    bbox: BBox
    grid_type: GridType
    grid_shape: tuple[int, int]
    vertical: VerticalCoordinate
    sources: tuple[str, ...]
    notes: tuple[str, ...]
