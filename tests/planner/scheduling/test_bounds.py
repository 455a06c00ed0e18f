"""Cost bounds and reductions used before the MILP (planner.scheduling.bounds)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from planner.scheduling.bounds import (
    cost_granularity,
    independent_blocks,
    integral_times,
    pair_lower_bounds,
    satisfies_triangle,
    tightened_windows,
)
from planner.scheduling.orlib import read_airland
from planner.scheduling.problem import make_problem


@pytest.mark.parametrize(
    ("k", "q"),
    [
        (1, 10.0),  # g, h in {10, 30}
        (6, 1.0),  # {1, 2, 3, 4}
        (8, 5.0),  # {10, 15, 20, 25, 30}
        (9, 0.01),  # two-decimal rates such as 1.45, 1.02
    ],
)
def test_cost_granularity_of_the_orlib_files(airland_dir, k, q):
    p = read_airland(airland_dir / f"airland{k}.txt").problem
    assert integral_times(p)
    assert cost_granularity(p) == pytest.approx(q)


def test_no_granularity_without_integral_times():
    p = make_problem([0, 0], [0.5, 1.0], [9, 9], [[0, 2], [2, 0]])
    assert not integral_times(p)
    assert cost_granularity(p) == 0.0


def test_triangle_inequality_flags(airland_dir):
    # KNOWN_OPTIMA.md: the matrices "do not satisfy the triangle inequality" - airland8 does not;
    # airland1 and airland9 do (checked over all distinct triples).
    assert not satisfies_triangle(read_airland(airland_dir / "airland8.txt").problem.separation)
    assert satisfies_triangle(read_airland(airland_dir / "airland1.txt").problem.separation)
    assert satisfies_triangle(read_airland(airland_dir / "airland9.txt").problem.separation)
    assert not satisfies_triangle(np.array([[0, 1, 10], [1, 0, 1], [1, 1, 0]], dtype=float))


@settings(max_examples=60, deadline=None)
@given(
    ta=st.integers(0, 50),
    tb=st.integers(0, 50),
    sep=st.integers(0, 40),
    ga=st.integers(1, 5),
    hb=st.integers(1, 5),
    early=st.integers(0, 30),
    late=st.integers(0, 30),
)
def test_pair_lower_bound_is_the_two_aircraft_optimum(ta, tb, sep, ga, hb, early, late):
    # brute force over integer times: a lands first, b at least sep after a
    e = np.array([ta - early, tb - early], dtype=float)
    lt = np.array([ta + late, tb + late], dtype=float)
    p = make_problem(
        e,
        [ta, tb],
        lt,
        [[0, sep], [sep, 0]],
        cost_early=[ga, 3],
        cost_late=[2, hb],
    )
    best = np.inf
    for xa in range(int(e[0]), int(lt[0]) + 1):
        for xb in range(int(e[1]), int(lt[1]) + 1):
            if xb - xa >= sep:
                c = ga * max(ta - xa, 0) + 2 * max(xa - ta, 0)
                c += 3 * max(tb - xb, 0) + hb * max(xb - tb, 0)
                best = min(best, c)
    lb = pair_lower_bounds(p, e, lt, np.array([0]), np.array([1]))[0]
    # the closed form moves a earlier / b later only, so it is a lower bound, exact whenever
    # the pair is feasible (moving a later or b earlier never helps)
    assert lb == pytest.approx(best)


def test_tightened_windows_contain_every_cheaper_schedule():
    p = make_problem([0, 0], [10, 20], [100, 100], [[0, 5], [5, 0]], cost_early=[2, 1])
    e, lt = tightened_windows(p, 7.0)
    # landing 3.5 s early costs 7 at g = 2; rounded inward to whole seconds (integral data)
    assert e.tolist() == [7.0, 13.0]
    assert lt.tolist() == [17.0, 27.0]
    e2, _ = tightened_windows(p, 7.0, integral=False)
    assert e2[0] == pytest.approx(6.5, abs=1e-5)


def test_independent_blocks_split_far_apart_clusters():
    # two pairs 1000 s apart with 1000 s windows: only the cost bound separates them
    t = np.array([0.0, 10.0, 1000.0, 1010.0])
    s = np.full((4, 4), 60.0)
    p = make_problem(t, t, t + 1000.0, s)
    # a feasible schedule: 0, 60, 1000, 1060 costs 100
    blocks = independent_blocks(p, np.array([0.0, 60.0, 1000.0, 1060.0]))
    assert [b.tolist() for b in blocks] == [[0, 1], [2, 3]]
    # a schedule that delays everyone by 900 s couples everything
    assert len(independent_blocks(p, np.array([900.0, 960.0, 1900.0, 1960.0]))) == 1
