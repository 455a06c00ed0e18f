"""radar_analysis.along_path: the single-point projection is the general one's float."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from radar_analysis.along_path import project_distance_to_go, project_point_distance_to_go


@settings(max_examples=300, deadline=None)
@given(
    st.integers(0, 2**31 - 1),
    st.integers(2, 25),
    st.booleans(),
    st.booleans(),
    st.sampled_from(["anywhere", "on_vertex", "repeated_vertex"]),
)
def test_one_point_projection_equals_the_general_one(
    seed: int, n: int, first: bool, last: bool, where: str
) -> None:
    # a live match projects one point per candidate path (radar_analysis.match._project_end):
    # before the path, past it, on a vertex, on a zero-length segment, anywhere around
    rng = np.random.default_rng(seed)
    wx = np.cumsum(rng.uniform(-3000.0, 3000.0, n))
    wy = np.cumsum(rng.uniform(-3000.0, 3000.0, n))
    if where == "repeated_vertex":
        k = int(rng.integers(0, n - 1))
        wx[k + 1], wy[k + 1] = wx[k], wy[k]
    dtg = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(wx), np.diff(wy)))])[::-1].copy()
    if where == "on_vertex":
        k = int(rng.integers(0, n))
        px, py = float(wx[k]), float(wy[k])
    else:
        px, py = (float(v) for v in rng.uniform(-40000.0, 40000.0, 2))
    ref = project_distance_to_go(
        np.array([[px]]), np.array([[py]]), wx, wy, dtg, search_fraction=None, extend=(first, last)
    )
    assert project_point_distance_to_go(px, py, wx, wy, dtg, extend=(first, last)) == ref[0, 0]
