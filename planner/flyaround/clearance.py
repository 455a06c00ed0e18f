"""Exact clearance of a straight leg from (possibly moving) no-go areas.

The grid (Grevtsov §5.1) resolves areas only to a step Δl; the guarantee the service gives is
checked exactly instead, with shapely on the original polygons. For an area moving at constant
velocity V0 (§5.4) an aircraft flying a leg from p0 at t0 to p1 at t1 at constant speed moves,
relative to the area, along the straight segment p0 - V0 t0 -> p1 - V0 t1; its least distance
to the area at time 0 is the least distance over the leg, exactly.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import shapely
from numpy.typing import NDArray

from planner.flyaround.areas import Area

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class AreaSet:
    """The areas of one problem, vectorised for shapely: ``geoms`` at time 0 [m],
    ``velocity`` (n, 2) [m/s], and ``zones``: each area buffered by ``clearance`` [m]."""

    areas: tuple[Area, ...]
    geoms: NDArray[np.object_]
    velocity: FloatArray
    zones: NDArray[np.object_]
    clearance: float

    @classmethod
    def build(cls, areas: Sequence[Area], clearance: float) -> AreaSet:
        """Vectorise ``areas`` and buffer them by ``clearance`` [m]."""
        geoms = np.array([a.geometry for a in areas], dtype=object)
        vel = np.array([a.velocity for a in areas], dtype=np.float64).reshape(-1, 2)
        zones = shapely.buffer(geoms, clearance, quad_segs=8)
        shapely.prepare(geoms)
        shapely.prepare(zones)
        return cls(tuple(areas), geoms, vel, zones, clearance)

    def __len__(self) -> int:
        return len(self.areas)


def relative_legs(
    areas: AreaSet, p0: FloatArray, t0: float, p1: FloatArray, t1: float
) -> NDArray[np.object_]:
    """Per area, the leg p0 (at t0 [s]) -> p1 (at t1 [s]) [m] seen from the area (§5.4)."""
    a = p0[None, :] - areas.velocity * t0
    b = p1[None, :] - areas.velocity * t1
    legs: NDArray[np.object_] = shapely.linestrings(np.stack([a, b], axis=1))
    return legs


def leg_distances(
    areas: AreaSet, p0: FloatArray, t0: float, p1: FloatArray, t1: float
) -> FloatArray:
    """Least distance [m] from each area to an aircraft flying p0 -> p1 [m], t0 -> t1 [s]."""
    if len(areas) == 0:
        return np.zeros(0)
    return np.asarray(shapely.distance(relative_legs(areas, p0, t0, p1, t1), areas.geoms))


def blocking_areas(
    areas: AreaSet, p0: FloatArray, t0: float, p1: FloatArray, t1: float
) -> list[int]:
    """Indices of the areas the leg comes closer to than ``areas.clearance`` [m], ordered by
    where along the leg it first enters their safety zone (the nearest first)."""
    if len(areas) == 0:
        return []
    legs = relative_legs(areas, p0, t0, p1, t1)
    d = np.asarray(shapely.distance(legs, areas.geoms))
    blocked = np.flatnonzero(d < areas.clearance)
    if blocked.size == 0:
        return []
    fractions = []
    for i in blocked:
        fractions.append(_entry_fraction(legs[i], areas.zones[i], areas.geoms[i]))
    order = np.argsort(np.array(fractions), kind="stable")
    return [int(blocked[k]) for k in order]


def _entry_fraction(leg: shapely.LineString, zone: object, geom: object) -> float:
    # Where the leg first enters the buffered zone, as a fraction of its length. The buffer is a
    # polygonal (inscribed) approximation, so a leg that only grazes it falls back on the point
    # of closest approach.
    inter = shapely.intersection(leg, zone)
    if inter.is_empty:
        pts = shapely.get_coordinates(shapely.shortest_line(leg, geom))[:1]
    else:
        pts = shapely.get_coordinates(inter)
    c = shapely.get_coordinates(leg)
    d = c[1] - c[0]
    n2 = float(d @ d)
    if n2 == 0.0:
        return 0.0
    return float(np.min((pts - c[0]) @ d) / n2)
