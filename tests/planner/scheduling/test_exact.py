"""The whole ``optimal`` pipeline against enumeration on tiny random problems.

Every reduction (cost-bound windows rounded to integers, pair fixing by cost, interchangeable
ordering, subset bounds, proof by cost granularity, independent blocks) claims to keep an
optimal schedule; enumeration of all orders and runway assignments, each timed by the
fixed-sequence LP, checks that claim on matrices with and without the triangle inequality.
"""

import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from planner.scheduling.exact import packing_bound
from planner.scheduling.problem import make_problem, schedule_cost, separation_violations
from planner.scheduling.solve import solve
from planner.scheduling.timing import optimal_times


def enumerate_optimum(p):
    best = np.inf
    n = p.n
    for perm in itertools.permutations(range(n)):
        order_times = np.empty(n)
        order_times[list(perm)] = np.arange(float(n))
        for rw in itertools.product(range(p.n_runways), repeat=n):
            runway = np.asarray(rw, dtype=np.int64)
            x = optimal_times(p, order_times, runway)
            if x is not None and not separation_violations(p.separation, x, runway):
                best = min(best, schedule_cost(p, x))
    return best


@st.composite
def tiny_problems(draw):
    runways = draw(st.sampled_from([1, 1, 2]))
    n = draw(st.integers(2, 5 if runways == 1 else 4))
    integral = draw(st.booleans())
    scale = 1.0 if integral else 1.37
    t = np.array([draw(st.integers(0, 60)) for _ in range(n)], dtype=float) * scale
    early = np.array([draw(st.integers(0, 20)) for _ in range(n)], dtype=float)
    late = np.array([draw(st.integers(10, 80)) for _ in range(n)], dtype=float)
    # arbitrary (often non-triangle) separations, a few shared classes for interchangeability;
    # at least 1 s: with S = 0 a tie decides the order (by index, problem.separation_violations)
    # and the infimum of the cost is not attained
    cls = np.array([draw(st.integers(0, 2)) for _ in range(n)])
    table = np.array([[draw(st.integers(1, 30)) for _ in range(3)] for _ in range(3)], float)
    s = table[cls[:, None], cls[None, :]] * scale
    g = np.array([draw(st.sampled_from([1.0, 2.0, 3.0])) for _ in range(n)])
    h = np.array([draw(st.sampled_from([1.0, 2.0, 3.0])) for _ in range(n)])
    return make_problem(t - early, t, t + late, s, cost_early=g, cost_late=h, n_runways=runways)


@settings(max_examples=25, deadline=None)
@given(tiny_problems())
def test_optimal_pipeline_matches_enumeration(p):
    expected = enumerate_optimum(p)
    res = solve(p, "optimal", time_limit=20.0)
    if not np.isfinite(expected):
        assert not res.feasible
        return
    assert res.feasible and res.optimal
    assert not separation_violations(p.separation, res.times, res.runway)
    assert res.cost == pytest.approx(expected, abs=1e-6)


def test_packing_bound_is_a_fractional_cover():
    # three overlapping pairs with bound 1 each on a triangle: the LP gives 1.5 (c = 0.5 each),
    # which no single disjoint choice of subsets would show
    rows = [(np.array([0, 1]), 1.0), (np.array([1, 2]), 1.0), (np.array([0, 2]), 1.0)]
    assert packing_bound(3, rows) == pytest.approx(1.5)
    assert packing_bound(3, []) == 0.0
