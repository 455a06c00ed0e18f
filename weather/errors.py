"""Weather errors (see ``planner.errors`` for the shared ``loc``/``extra`` convention)."""

from __future__ import annotations

from planner.errors import DomainError


class WeatherError(DomainError):
    """Base class of every weather error."""


class GribDecodeError(WeatherError):
    """The file is not a readable GRIB/NetCDF forecast (not GRIB, empty, truncated, corrupt)."""


class MissingVariableError(WeatherError):
    """The file decodes but lacks what a wind field needs (u and v on isobaric levels)."""


class UnsupportedGridError(WeatherError):
    """The horizontal grid type cannot be interpolated (e.g. reduced Gaussian, rotated)."""


class ProjectionError(UnsupportedGridError):
    """A projected grid whose projection parameters do not reproduce its coordinates."""


class OutsideGridError(WeatherError):
    """A query point lies outside the grid, the level range or the forecast's time range.

    ``loc`` is ``("points", index, coordinate)`` for the first offending point; ``extra`` holds
    ``index``, ``coordinate`` and the accepted range of that coordinate.
    """
