"""No-go areas: polygons (convex or concave), circles, and areas moving at constant velocity.

Grevtsov §5.1 admits "any shape of dangerous areas ... both convex and concave"; §5.4 adds a
constant velocity. :class:`Area` lives in the local plane [m]; :class:`GeoArea` is the same in
WGS-84 degrees, projected with :func:`project_areas`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import shapely
from numpy.typing import NDArray
from shapely.geometry.base import BaseGeometry

from planner.errors import FlyAroundError
from planner.flyaround.frame import LocalFrame

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class Area:
    """A no-go area in the local plane.

    ``geometry`` is a shapely Polygon, MultiPolygon or Point [m] at time 0 (a Point is another
    aircraft: the safety distance is then its proximity radius); ``velocity`` (east, north)
    [m/s] moves every point of it, S(T) = S(0) + V0 T (Grevtsov §5.4).
    """

    geometry: BaseGeometry
    velocity: tuple[float, float] = (0.0, 0.0)
    name: str = ""

    @property
    def moving(self) -> bool:
        """Whether the area has a non-zero velocity."""
        return self.velocity != (0.0, 0.0)

    def at(self, t: float) -> BaseGeometry:
        """The area's geometry at time ``t`` [s] (Grevtsov §5.4, S(T) = S(0) + V0 T)."""
        if not self.moving:
            return self.geometry
        return shapely.affinity.translate(self.geometry, self.velocity[0] * t, self.velocity[1] * t)


@dataclass(frozen=True)
class GeoArea:
    """A no-go area in WGS-84.

    ``geometry`` has (lon, lat) [deg] coordinates: a Polygon or MultiPolygon, or a Point with
    ``radius`` [m] > 0 for a circle (or radius 0 for another aircraft); ``velocity`` (east,
    north) [m/s].
    """

    geometry: BaseGeometry
    radius: float = 0.0
    velocity: tuple[float, float] = (0.0, 0.0)
    name: str = ""


def _polygonal(geom: BaseGeometry) -> BaseGeometry:
    # make_valid may return a GeometryCollection with stray lines/points of a bow-tie; only the
    # polygonal parts enclose airspace.
    if geom.geom_type in ("Polygon", "MultiPolygon"):
        return geom
    parts = [g for g in getattr(geom, "geoms", []) if g.geom_type in ("Polygon", "MultiPolygon")]
    return shapely.union_all(parts) if parts else shapely.Polygon()


def validate_area(area: Area, index: int) -> tuple[Area, str | None]:
    """Check one local-plane area; repair a self-intersecting polygon with ``make_valid``.

    Returns the (possibly repaired) area and a note saying what was repaired, or ``None``.
    Raises :class:`FlyAroundError` (``loc=("no_go_areas", index)``) for an empty area.
    """
    geom = area.geometry
    loc: tuple[str | int, ...] = ("no_go_areas", index)
    if geom.is_empty:
        raise FlyAroundError(f"no-go area {index} is empty", loc=loc)
    if geom.geom_type == "Point":
        return area, None
    if geom.geom_type not in ("Polygon", "MultiPolygon"):
        raise FlyAroundError(
            f"no-go area {index} is a {geom.geom_type}; expected a Polygon, MultiPolygon or Point",
            loc=loc,
        )
    if geom.is_valid:
        return area, None
    reason = shapely.is_valid_reason(geom)
    fixed = _polygonal(shapely.make_valid(geom))
    if fixed.is_empty or fixed.area <= 0.0:
        raise FlyAroundError(
            f"no-go area {index} is invalid ({reason}) and encloses no area", loc=loc
        )
    note = f"no-go area {index} was invalid ({reason}); repaired with shapely make_valid"
    return Area(fixed, area.velocity, area.name), note


def project_areas(frame: LocalFrame, areas: Sequence[GeoArea]) -> list[Area]:
    """Project WGS-84 areas to the local plane of ``frame``; circles become 64-gons.

    A circle of ``radius`` [m] is buffered in the local plane, where distances are true to well
    under a grid step across the map (the aeqd projection, see :mod:`.frame`).
    """

    def _proj(coords: FloatArray) -> FloatArray:
        x, y = frame.to_xy(coords[:, 1], coords[:, 0])
        return np.column_stack([x, y])

    out: list[Area] = []
    for a in areas:
        geom = shapely.transform(a.geometry, _proj)
        if geom.geom_type == "Point" and a.radius > 0.0:
            geom = geom.buffer(a.radius, quad_segs=16)
        out.append(Area(geom, a.velocity, a.name))
    return out
