import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from planner.scheduling.cps import cps, fcfs, fcfs_order
from planner.scheduling.orlib import read_airland
from planner.scheduling.problem import make_problem, separation_violations
from planner.scheduling.timing import greedy_times, optimal_times


def test_k0_keeps_fcfs_order(airland_dir):
    p = read_airland(airland_dir / "airland3.txt").problem
    res = cps(p, 0, retime=False)
    assert list(res.order()) == list(fcfs_order(p))
    assert res.cost == pytest.approx(fcfs(p).cost)


def test_shift_never_exceeds_k(airland_dir):
    p = read_airland(airland_dir / "airland8.txt").problem
    base = {int(a): i for i, a in enumerate(fcfs_order(p))}
    for k in (1, 2, 3):
        res = cps(p, k, retime=False)
        shifts = [abs(pos - base[int(a)]) for pos, a in enumerate(res.order())]
        assert max(shifts) <= k


def test_cps_matches_brute_force_on_small_problem():
    # 6 aircraft, k = 5 allows every permutation: the DP must find the best order
    # (enumerated here with the same greedy timing, no retiming).
    rng = np.random.default_rng(3)
    n = 6
    tgt = np.sort(rng.uniform(0, 200, n))
    s = rng.uniform(20, 80, (n, n))
    p = make_problem(tgt - 10, tgt, tgt + 1000, s, cost_late=rng.uniform(1, 3, n))
    best = min(
        p.cost_late @ (greedy_times(p, list(perm))[0] - p.target)
        for perm in itertools.permutations(range(n))
    )
    res = cps(p, n - 1, retime=False)
    assert res.cost == pytest.approx(best, rel=1e-9)


def test_optimal_times_never_worse_than_greedy(airland_dir):
    p = read_airland(airland_dir / "airland4.txt").problem
    order = fcfs_order(p)
    t, rw = greedy_times(p, order)
    better = optimal_times(p, t, rw)
    assert better is not None
    assert not separation_violations(p.separation, better, rw)

    def cost(x):
        return float(
            p.cost_early @ np.maximum(p.target - x, 0) + p.cost_late @ np.maximum(x - p.target, 0)
        )

    assert cost(better) <= cost(t) + 1e-6


@settings(max_examples=25, deadline=None)
@given(
    seed=st.integers(0, 10_000),
    n=st.integers(2, 25),
    k=st.integers(0, 3),
    runways=st.integers(1, 2),
)
def test_cps_schedules_are_separated(seed, n, k, runways):
    rng = np.random.default_rng(seed)
    tgt = np.sort(rng.uniform(0, 30 * n, n))
    s = rng.uniform(30, 150, (n, n))  # random: no triangle inequality
    p = make_problem(tgt - 60, tgt, tgt + 1e5, s, n_runways=runways)
    res = cps(p, k)
    assert res.feasible
    assert not separation_violations(p.separation, res.times, res.runway)
