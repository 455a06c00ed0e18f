"""Position-shift DP with exact landing times (planner.scheduling.shift_dp)."""

import itertools

import numpy as np
import pytest

from planner.scheduling.bounds import satisfies_triangle
from planner.scheduling.cps import cps
from planner.scheduling.orlib import read_airland
from planner.scheduling.problem import make_problem, separation_violations
from planner.scheduling.shift_dp import best_shifted_sequence, improve_by_shifts
from planner.scheduling.timing import optimal_times


def random_problem(seed, n=6):
    rng = np.random.default_rng(seed)
    t = np.sort(rng.integers(0, 120, n)).astype(float)
    # class-based separations from two classes: satisfies the triangle inequality
    cls = rng.integers(0, 2, n)
    table = np.array([[20.0, 30.0], [25.0, 28.0]])
    s = table[cls[:, None], cls[None, :]]
    return make_problem(
        t - rng.integers(0, 15, n),
        t,
        t + 200,
        s,
        cost_early=rng.integers(1, 4, n),
        cost_late=rng.integers(1, 4, n),
    )


def brute_force(p):
    best = np.inf
    for perm in itertools.permutations(range(p.n)):
        order_times = np.empty(p.n)
        order_times[list(perm)] = np.arange(float(p.n))
        x = optimal_times(p, order_times, np.zeros(p.n, dtype=np.int64))
        if x is not None:
            cost = p.cost_early @ np.maximum(p.target - x, 0) + p.cost_late @ np.maximum(
                x - p.target, 0
            )
            best = min(best, float(cost))
    return best


@pytest.mark.parametrize("seed", range(4))
def test_full_shift_equals_enumeration(seed):
    # k = n - 1 admits every permutation; with the triangle inequality and integer data the DP
    # must match the enumeration of all orders, each timed by the fixed-sequence LP
    p = random_problem(seed)
    assert satisfies_triangle(p.separation)
    cost, seq, times = best_shifted_sequence(p, np.arange(p.n), p.n - 1, p.earliest, p.latest)
    assert cost == pytest.approx(brute_force(p), abs=1e-9)
    x = np.empty(p.n)
    x[seq] = times
    assert not separation_violations(p.separation, x, np.zeros(p.n, dtype=np.int64))
    assert sorted(seq.tolist()) == list(range(p.n))


def test_pinned_neighbours_are_respected():
    p = random_problem(7)
    # pin aircraft 0 at its time before and the last one after; the DP orders the middle ones
    mid = np.arange(1, p.n - 1)
    before = (0, float(p.target[0]))
    after = (p.n - 1, float(p.target[0]) + 400.0)
    _, seq, times = best_shifted_sequence(
        p, mid, 2, p.earliest, p.latest, before=before, after=after
    )
    assert times[0] >= before[1] + p.separation[0, seq[0]]
    assert times[-1] <= after[1] - p.separation[seq[-1], p.n - 1]
    assert np.all(np.diff(times) >= p.separation[seq[:-1], seq[1:]] - 1e-9)


def test_local_search_reaches_the_airland9_bound(airland_dir):
    # KNOWN_OPTIMA.md, MR_README m=1: 5611.70 for airland9 on one runway
    p = read_airland(airland_dir / "airland9.txt").problem
    start = cps(p, 0)
    res = improve_by_shifts(p, start, shifts=(2, 3), time_limit=60.0)
    assert res.feasible
    assert not separation_violations(p.separation, res.times, res.runway)
    assert res.cost <= 5611.70 + 1e-6


def test_non_triangle_matrix_falls_back_to_the_all_pairs_lp(airland_dir):
    # airland8 violates the triangle inequality: every accepted DP move is re-timed over all
    # pairs, so the result stays feasible (and here reaches the proven optimum 1950)
    p = read_airland(airland_dir / "airland8.txt").problem
    res = improve_by_shifts(p, cps(p, 2), time_limit=60.0)
    assert res.feasible
    assert not separation_violations(p.separation, res.times, res.runway)
    assert res.cost == pytest.approx(1950.0, abs=1e-6)
