"""Radar-analysis errors (see ``planner.errors`` for the shared ``loc``/``extra`` convention)."""

from __future__ import annotations

from planner.errors import DomainError


class RadarAnalysisError(DomainError):
    """Base class of every radar-analysis error."""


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
