"""Radar-analysis errors (see ``planner.errors`` for the shared ``loc``/``extra`` convention)."""

from __future__ import annotations

from typing import Any


class RadarAnalysisError(Exception):
    """Base class of every radar-analysis error."""

    def __init__(
        self,
        message: str,
        *,
        loc: tuple[str | int, ...] | None = None,
        extra: dict[str, Any] | None = None,
    ) -> None:
        super().__init__(message)
        self.message = message
        self.loc = loc
        self.extra = extra or {}


class TrackFormatError(RadarAnalysisError):
    """A track file that cannot be read at all (unknown format, corrupt gzip, bad JSON...)."""


class MissingColumnsError(RadarAnalysisError):
    """Required track columns are absent; ``extra["missing_columns"]`` lists them."""


class TimestampParseError(RadarAnalysisError):
    """A timestamp that cannot be parsed; ``extra["row"]`` is the first bad (0-based) row."""


class NoArrivalsError(RadarAnalysisError):
    """No track in the set is an arrival into the requested airport."""


class UnknownAirportError(RadarAnalysisError):
    """An ICAO code that openap's airport database does not know."""


class ClusteringError(RadarAnalysisError):
    """Clustering cannot run as asked (too few tracks for the requested clusters, ...)."""


class EmptyLibraryError(RadarAnalysisError):
    """A path library without paths was asked to match a track."""
