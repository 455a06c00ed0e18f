"""The digital safety map (Grevtsov §5.1)."""

from __future__ import annotations

import numpy as np
import pytest
import shapely

from planner.errors import FlyAroundError
from planner.flyaround.safety_map import make_grid, safety_map

KM = 1000.0


def test_levels_are_integer_distance_in_grid_steps() -> None:
    # A 20 km square on a 5 km grid: levels are [r_min / Δl] (§5.1), 0 inside. The expected
    # values are the exact distances to the square divided by 5 km, floored, allowing the one
    # step the rasterisation may cost (areas are grown by half a cell diagonal).
    grid = make_grid((-60 * KM, -60 * KM, 60 * KM, 60 * KM), 5 * KM)
    square = shapely.box(-10 * KM, -10 * KM, 10 * KM, 10 * KM)
    smap = safety_map(grid, [square])
    x, y = grid.nodes()
    exact = shapely.distance(square, shapely.points(x, y))
    expected = np.floor(exact / (5 * KM) + 1e-9)
    inside = shapely.intersects_xy(square, x, y)
    assert np.all(smap.levels[inside] == 0)
    assert np.all(smap.levels <= expected)
    assert np.all(smap.levels >= expected - 1)
    # On the axes the distances are exact multiples of the step: 15 km east of the edge is the
    # paper's safety line, level 3 (15 km / 5 km).
    j, i = grid.nearest(np.array([25 * KM]), np.array([0.0]))
    assert smap.levels[j[0], i[0]] == 3


def test_concave_polygon_pocket_is_not_inside() -> None:
    # A U shape: nodes in the notch are outside the area, so their level is > 0.
    u = shapely.Polygon(
        [
            (0, 0),
            (40 * KM, 0),
            (40 * KM, 40 * KM),
            (30 * KM, 40 * KM),
            (30 * KM, 10 * KM),
            (10 * KM, 10 * KM),
            (10 * KM, 40 * KM),
            (0, 40 * KM),
        ]
    )
    grid = make_grid((-20 * KM, -20 * KM, 60 * KM, 60 * KM), 2 * KM)
    smap = safety_map(grid, [u])
    j, i = grid.nearest(np.array([20 * KM]), np.array([30 * KM]))
    # (20, 30) km is 10 km from both arms of the notch and 20 km above its floor.
    assert smap.levels[j[0], i[0]] in (4, 5)


def test_area_thinner_than_a_cell_still_marks_a_node() -> None:
    # A 1 km wide strip on a 5 km grid falls between node columns; it must not vanish.
    grid = make_grid((0.0, 0.0, 50 * KM, 50 * KM), 5 * KM)
    strip = shapely.box(22 * KM, 10 * KM, 23 * KM, 40 * KM)
    smap = safety_map(grid, [strip])
    assert (smap.levels == 0).any()


def test_grid_over_the_memory_bound_is_refused_with_the_limit() -> None:
    with pytest.raises(FlyAroundError) as err:
        make_grid((0.0, 0.0, 1000 * KM, 1000 * KM), 100.0, max_nodes=1_000_000)
    assert err.value.loc == ("grid_step",)
    assert err.value.extra["max_grid_nodes"] == 1_000_000
    assert err.value.extra["grid_nodes"] > 1_000_000
