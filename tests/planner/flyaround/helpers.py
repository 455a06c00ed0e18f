"""Checks every fly-around test applies to a route (Grevtsov §5 acceptance invariants)."""

from __future__ import annotations

import math

import numpy as np
import shapely

from planner.flyaround import Area, LocalPlan

KM = 1000.0


def box_km(x0: float, y0: float, w: float, h: float) -> shapely.Polygon:
    """An axis-aligned rectangle given in km, returned in metres."""
    return shapely.box(x0 * KM, y0 * KM, (x0 + w) * KM, (y0 + h) * KM)


def poly_km(coords: list[tuple[float, float]]) -> shapely.Polygon:
    """A polygon given in km, returned in metres."""
    return shapely.Polygon([(x * KM, y * KM) for x, y in coords])


def static_clearance(points: np.ndarray, areas: list[Area]) -> float:
    """Exact least distance [m] from the polyline to the original polygons (shapely)."""
    line = shapely.LineString(points)
    return min(float(a.geometry.distance(line)) for a in areas)


def turns(points: np.ndarray) -> list[float]:
    """Change of direction [rad] at every intermediate waypoint."""
    out = []
    for k in range(1, len(points) - 1):
        a = points[k] - points[k - 1]
        b = points[k + 1] - points[k]
        out.append(abs(math.atan2(a[0] * b[1] - a[1] * b[0], a @ b)))
    return out


def assert_route_invariants(
    plan: LocalPlan,
    origin: np.ndarray,
    destination: np.ndarray,
    areas: list[Area],
    safety: float,
    step: float,
) -> None:
    """Acceptance 2: clearance >= safety - Δl/2 on the original polygons, inside the map,
    turns <= 120°, starts at the origin and ends at the destination."""
    xmin, ymin, xmax, ymax = plan.bounds
    for r in plan.routes:
        np.testing.assert_allclose(r.points[0], origin, atol=1e-6)
        np.testing.assert_allclose(r.points[-1], destination, atol=1e-6)
        assert static_clearance(r.points, areas) >= safety - step / 2
        assert np.all(r.points[:, 0] >= xmin - 1e-6) and np.all(r.points[:, 0] <= xmax + 1e-6)
        assert np.all(r.points[:, 1] >= ymin - 1e-6) and np.all(r.points[:, 1] <= ymax + 1e-6)
        assert all(t <= math.radians(120.0) + 1e-9 for t in turns(r.points))
