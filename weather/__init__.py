"""Weather: GRIB/NetCDF forecasts decoded into a validated 4-D wind and temperature field.

``load(path | paths, *, ensemble="control" | "mean") -> WindField``; ``WindField`` implements
``planner.wind.WindProvider`` (``wind`` -> (u, v) [m/s], ``temperature`` -> [K]) and carries a
``FieldMetadata`` and its ``nbytes``.
"""

from weather.errors import (
    GribDecodeError,
    MissingVariableError,
    OutsideGridError,
    ProjectionError,
    UnsupportedGridError,
    WeatherError,
)
from weather.field import WindField, WindSample
from weather.load import load
from weather.metadata import BBox, FieldMetadata

__all__ = [
    "BBox",
    "FieldMetadata",
    "GribDecodeError",
    "MissingVariableError",
    "OutsideGridError",
    "ProjectionError",
    "UnsupportedGridError",
    "WeatherError",
    "WindField",
    "WindSample",
    "load",
]
