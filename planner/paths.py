"""Path-library types: the approach paths an airport's arrivals really fly (Ma §4).

Built by ``radar_analysis`` from historical tracks (or imported by hand), used by the planner to
predict and plan arrivals. All quantities SI: positions in deg WGS-84, altitudes [m], ground
speeds [m/s], distances [m], times [s].
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class Range:
    """Robust range of a quantity over a cluster's members (SI units of the quantity)."""

    min: float
    median: float
    max: float

    def __post_init__(self) -> None:
        if not (self.min <= self.median <= self.max):
            raise ValueError(f"range not ordered: {self.min} <= {self.median} <= {self.max}")

    def contains(self, x: float) -> bool:
        """Whether ``x`` lies inside ``[min, max]``."""
        return self.min <= x <= self.max


@dataclass(frozen=True)
class PathWaypoint:
    """One waypoint of an approach path.

    ``altitude`` [m] and ``groundspeed`` [m/s] are ranges over the members that passed it;
    ``distance_to_go`` [m] is measured along the path to its last point.
    """

    lat: float
    lon: float
    altitude: Range
    groundspeed: Range
    distance_to_go: float
    name: str | None = None


@dataclass(frozen=True)
class SpeedProfile:
    """Nominal speed profile along a path (Ma §4.2-4.3).

    ``distance_to_go`` [m] strictly decreasing to 0 at the path's end; ``groundspeed`` [m/s]
    median over the members at each distance; ``time_to_go`` [s] the median over the members
    of their own time from that distance to the path's end (not the integral of the median
    ground speed; non-increasing towards the end, 0 there). A hand-made (imported) profile
    carries whatever times its author gave.
    """

    distance_to_go: FloatArray
    groundspeed: FloatArray
    time_to_go: FloatArray

    def time_to_go_at(self, distance_to_go: float | FloatArray) -> float | FloatArray:
        """Nominal time to go [s] from a point ``distance_to_go`` [m] before the path's end."""
        # np.interp needs increasing x: the arrays run from the entry (far) to the end (0).
        res = np.interp(distance_to_go, self.distance_to_go[::-1], self.time_to_go[::-1])
        return float(res) if np.ndim(res) == 0 else res


@dataclass(frozen=True)
class ApproachPath:
    """One traffic flow's representative path with its nominal speed profile.

    ``distance`` [m] is the along-path length from the first waypoint to the last;
    ``nominal_time`` [s] the time to fly it on the nominal speed profile (Ma Table 2).
    ``member_ids`` name the tracks (flights) that formed the cluster, if known.
    """

    id: str
    waypoints: tuple[PathWaypoint, ...]
    distance: float
    nominal_time: float
    n_tracks: int
    speed_profile: SpeedProfile | None = None
    member_ids: tuple[str, ...] = ()
    runway: str | None = None

    @property
    def lat(self) -> FloatArray:
        """Latitudes of the waypoints [deg]."""
        return np.array([w.lat for w in self.waypoints])

    @property
    def lon(self) -> FloatArray:
        """Longitudes of the waypoints [deg]."""
        return np.array([w.lon for w in self.waypoints])


@dataclass(frozen=True)
class PathLibrary:
    """The approach paths learnt for one airport (and optionally one runway)."""

    airport_icao: str
    paths: tuple[ApproachPath, ...]
    runway: str | None = None
    clustering: dict[str, Any] = field(default_factory=dict)

    def path(self, path_id: str) -> ApproachPath:
        """The path with this id; ``KeyError`` if there is none."""
        for p in self.paths:
            if p.id == path_id:
                return p
        raise KeyError(path_id)
