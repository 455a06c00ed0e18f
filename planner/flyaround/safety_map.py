"""The digital safety map (Grevtsov §5.1).

A grid of step Δl in the local plane; each node holds r̄_min = [r_min / Δl], the integer part of
its distance to the nearest no-go area in units of Δl, and 0 inside an area. Distances come from
``scipy.ndimage.distance_transform_edt`` on the rasterised areas.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np
import shapely
from numpy.typing import NDArray
from scipy.ndimage import distance_transform_edt, map_coordinates
from shapely.geometry.base import BaseGeometry

from planner.errors import FlyAroundError

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int32]
BoolArray = NDArray[np.bool_]

DEFAULT_MAX_NODES = 4_000_000
"""Largest grid accepted (≈ 2000 × 2000 nodes, ~100 MB of working arrays)."""


@dataclass(frozen=True)
class Grid:
    """Nodes ``x0 + i step``, ``y0 + j step`` for i < ``nx``, j < ``ny``; all lengths [m]."""

    x0: float
    y0: float
    step: float
    nx: int
    ny: int

    @property
    def xs(self) -> FloatArray:
        """Node abscissae (east) [m]."""
        return self.x0 + self.step * np.arange(self.nx, dtype=np.float64)

    @property
    def ys(self) -> FloatArray:
        """Node ordinates (north) [m]."""
        return self.y0 + self.step * np.arange(self.ny, dtype=np.float64)

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """(xmin, ymin, xmax, ymax) [m] of the map."""
        return (
            self.x0,
            self.y0,
            self.x0 + self.step * (self.nx - 1),
            self.y0 + self.step * (self.ny - 1),
        )

    def nodes(self) -> tuple[FloatArray, FloatArray]:
        """Node coordinates X, Y [m], each of shape (ny, nx)."""
        return np.meshgrid(self.xs, self.ys)

    def inside(self, x: FloatArray, y: FloatArray) -> BoolArray:
        """Whether points ``x``, ``y`` [m] lie within the map."""
        xmin, ymin, xmax, ymax = self.bounds
        return (x >= xmin) & (x <= xmax) & (y >= ymin) & (y <= ymax)

    def nearest(self, x: FloatArray, y: FloatArray) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
        """Row and column of the node nearest to each point (clipped to the map)."""
        i = np.clip(np.rint((np.asarray(x) - self.x0) / self.step), 0, self.nx - 1)
        j = np.clip(np.rint((np.asarray(y) - self.y0) / self.step), 0, self.ny - 1)
        return j.astype(np.intp), i.astype(np.intp)


def make_grid(
    bounds: tuple[float, float, float, float], step: float, max_nodes: int = DEFAULT_MAX_NODES
) -> Grid:
    """A grid of ``step`` [m] covering ``bounds`` (xmin, ymin, xmax, ymax) [m].

    Raises :class:`FlyAroundError` (``loc=("grid_step",)``, ``extra`` with the node count and
    the limit) when it would hold more than ``max_nodes`` nodes.
    """
    xmin, ymin, xmax, ymax = bounds
    nx = math.ceil((xmax - xmin) / step) + 1
    ny = math.ceil((ymax - ymin) / step) + 1
    if nx * ny > max_nodes:
        raise FlyAroundError(
            f"the safety map would need {nx} x {ny} = {nx * ny} nodes, more than the limit of "
            f"{max_nodes}; use a coarser grid step or smaller areas",
            loc=("grid_step",),
            extra={"grid_nodes": nx * ny, "max_grid_nodes": max_nodes},
        )
    return Grid(float(xmin), float(ymin), float(step), nx, ny)


@dataclass(frozen=True)
class SafetyMap:
    """Grevtsov §5.1: ``distance`` [m] from each node to the nearest area, ``levels`` = its
    integer part in units of the grid step (0 inside an area); arrays of shape (ny, nx)."""

    grid: Grid
    distance: FloatArray
    levels: IntArray

    def level_at(self, x: FloatArray, y: FloatArray) -> IntArray:
        """Level of the node nearest to each point ``x``, ``y`` [m]."""
        j, i = self.grid.nearest(x, y)
        return self.levels[j, i]

    def distance_at(self, x: FloatArray, y: FloatArray) -> FloatArray:
        """Distance [m] at points ``x``, ``y`` [m], bilinear between nodes (clipped to the
        map's edge outside it)."""
        if not np.all(np.isfinite(self.distance)):
            return np.full(np.shape(x), np.inf)
        rows = (np.asarray(y) - self.grid.y0) / self.grid.step
        cols = (np.asarray(x) - self.grid.x0) / self.grid.step
        out = map_coordinates(self.distance, [rows, cols], order=1, mode="nearest")
        return np.asarray(out, dtype=np.float64)


def node_margin(step: float) -> float:
    """Half the diagonal of a cell [m]: every point lies this close to some node, so an area
    grown by it covers at least one node however thin it is."""
    return step / math.sqrt(2.0)


def rasterise(
    grid: Grid, geometry: BaseGeometry, qx: FloatArray | None = None, qy: FloatArray | None = None
) -> BoolArray:
    """Nodes inside ``geometry`` grown by :func:`node_margin` (so that areas thinner than a cell
    still mark a node, conservatively); ``qx``, ``qy`` [m] replace the node coordinates (the
    moving map tests each node against the area where it will be, §5.4)."""
    if qx is None or qy is None:
        qx, qy = grid.nodes()
    grown = shapely.buffer(geometry, node_margin(grid.step), quad_segs=4)
    return np.asarray(shapely.intersects_xy(grown, qx, qy), dtype=bool)


def map_from_mask(grid: Grid, mask: BoolArray) -> SafetyMap:
    """The safety map of rasterised areas ``mask`` (True inside), Grevtsov §5.1."""
    if not mask.any():
        # No area on the map: every node is "infinitely" safe.
        dist = np.full(mask.shape, np.inf)
        levels = np.full(mask.shape, np.iinfo(np.int32).max, dtype=np.int32)
        return SafetyMap(grid, dist, levels)
    dist = np.asarray(distance_transform_edt(~mask, sampling=grid.step), dtype=np.float64)
    # The small epsilon keeps exact multiples of the step (15 km / 5 km) on their level.
    levels = np.floor(dist / grid.step + 1e-9).astype(np.int32)
    return SafetyMap(grid, dist, levels)


def safety_map(grid: Grid, geometries: Iterable[BaseGeometry]) -> SafetyMap:
    """The safety map of static ``geometries`` [m] on ``grid`` (Grevtsov §5.1)."""
    mask = np.zeros((grid.ny, grid.nx), dtype=bool)
    for g in geometries:
        mask |= rasterise(grid, g)
    return map_from_mask(grid, mask)
