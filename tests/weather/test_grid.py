"""``weather.grid.bracket``: the binary search used for few query values and the arithmetic
used for many give the same cells and fractions on a regular axis."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from weather.grid import SEARCH_BELOW, bracket, regular_step


@settings(max_examples=300, deadline=None)
@given(
    st.floats(-1000, 1000),
    st.sampled_from([0.25, 0.5, 1.0, 0.1, 2.5, 3600.0]),
    st.integers(2, 60),
    st.lists(st.floats(-2000, 2000) | st.just(np.nan), min_size=1, max_size=50),
    st.booleans(),
)
def test_search_and_arithmetic_agree(
    start: float, step: float, n: int, values: list[float], on_nodes: bool
) -> None:
    axis = start + step * np.arange(n)
    q = np.array(values)
    if on_nodes:  # the nodes themselves, where rounding could put the arithmetic one cell off
        q = np.concatenate((q, axis))
    many = np.resize(q, SEARCH_BELOW + 1)  # above the limit: the arithmetic path
    few, lots = bracket(axis, q, step=regular_step(axis)), bracket(axis, many)
    k = q.size
    finite = np.isfinite(q)
    np.testing.assert_array_equal(few.i0[finite], lots.i0[:k][finite])
    np.testing.assert_array_equal(few.frac, lots.frac[:k])
    np.testing.assert_array_equal(few.inside, lots.inside[:k])
