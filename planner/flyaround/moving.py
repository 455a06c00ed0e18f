"""The time-dependent safety map of moving areas (Grevtsov §5.4).

An aircraft at ``p`` at time ``t_p`` flying straight at ground speed V_g reaches a node at
distance D from ``p`` at T = t_p + D / V_g. The area then lies at S(T) = S(0) + V0 T, so the node
is inside it when ``node - V0 T`` is inside S(0): the map shows each area where it will be when
the aircraft gets there, not where it is.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from planner.flyaround.areas import Area
from planner.flyaround.safety_map import Grid, SafetyMap, map_from_mask, rasterise

FloatArray = NDArray[np.float64]


def arrival_times(grid: Grid, p: FloatArray, t_p: float, speed: float) -> FloatArray:
    """T = t_p + D / V_g [s] at every node (Grevtsov §5.4), D the straight distance [m] from
    ``p`` [m]; ``speed`` V_g [m/s]. The turn towards the node is neglected, as in the paper."""
    x, y = grid.nodes()
    t: FloatArray = t_p + np.hypot(x - p[0], y - p[1]) / speed
    return t


def moving_map(grid: Grid, area: Area, p: FloatArray, t_p: float, speed: float) -> SafetyMap:
    """Safety map of one ``area`` as met by an aircraft leaving ``p`` [m] at ``t_p`` [s] at
    ``speed`` [m/s] (Grevtsov §5.4)."""
    if not area.moving:
        return map_from_mask(grid, rasterise(grid, area.geometry))
    x, y = grid.nodes()
    t = arrival_times(grid, p, t_p, speed)
    qx = x - area.velocity[0] * t
    qy = y - area.velocity[1] * t
    return map_from_mask(grid, rasterise(grid, area.geometry, qx, qy))
