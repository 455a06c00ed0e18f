"""replay.folds: the cross-fitting cut."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from replay.folds import crossfit_folds


def test_cut_in_the_idle_gap_nearest_the_median():
    first = [0, 10, 100, 200, 210]
    landed = [20, 30, 150, 250, 260]
    f = crossfit_folds(first, landed)
    assert (f.idle and 30 < f.cut < 100) or 150 < f.cut < 200
    assert f.fold == tuple(int(x >= f.cut) for x in landed)


@settings(deadline=None)
@given(st.lists(st.tuples(st.floats(0, 1e5), st.floats(60, 3000)), min_size=1, max_size=40))
def test_an_idle_cut_has_no_flight_airborne(spans):
    first = [a for a, _ in spans]
    landed = [a + d for a, d in spans]
    f = crossfit_folds(first, landed)
    if f.idle:
        assert all(not (a <= f.cut <= b) for a, b in zip(first, landed, strict=True))
    assert len(f.fold) == len(spans)
