"""Exact MILP on the OR-Library airland1-8 (single and two runways) and a bound on airland9."""

import itertools

import numpy as np
import pytest

from planner.scheduling.cps import cps, fcfs
from planner.scheduling.milp import solve_milp, tightened_windows
from planner.scheduling.orlib import read_airland
from planner.scheduling.problem import make_problem, separation_violations
from planner.scheduling.solve import solve
from planner.scheduling.timing import optimal_times

# Proven optima, Beasley et al. (2000), as listed in tests/data/airland/KNOWN_OPTIMA.md.
OPTIMA = {
    1: (700, 90),
    2: (1480, 210),
    3: (820, 60),
    4: (2520, 640),
    5: (3100, 650),
    6: (24442, 554),
    7: (1550, 0),
    8: (1950, 135),
}


@pytest.mark.parametrize("runways", [1, 2])
# all 16 cases run through HTTP in tests/app/test_schedule.py; here a subset keeps CI light
@pytest.mark.parametrize("k", [1, 3, 6, 7])
def test_airland_optimum(airland_dir, k, runways):
    inst = read_airland(airland_dir / f"airland{k}.txt")
    p = inst.with_runways(runways)
    start = cps(p, 2)
    res = solve(p, "optimal", time_limit=60.0)
    assert res.optimal
    assert res.feasible
    # costs are integers here; HiGHS tolerances leave < 1e-4 of noise
    assert res.cost == pytest.approx(OPTIMA[k][runways - 1], abs=1e-3)
    # check the feasibility independently of build_schedule: all ordered pairs, windows
    assert not separation_violations(p.separation, res.times, res.runway)
    assert np.all(res.times >= p.earliest - 1e-6) and np.all(res.times <= p.latest + 1e-6)
    # the heuristics can never beat a proven optimum
    assert fcfs(p).cost >= res.cost - 1e-6 and start.cost >= res.cost - 1e-6


def test_airland9_feasible_and_better_than_heuristics(airland_dir):
    # airland9 (100 aircraft) is too big to prove in CI time; the optimal path must return a
    # feasible schedule no worse than its own CPS start. (The bound, MR_README m=1 =
    # 5611.70 from KNOWN_OPTIMA.md, is measured by benchmarks/scheduling.py, not asserted here.)
    p = read_airland(airland_dir / "airland9.txt").problem
    res = solve(p, "optimal", time_limit=20.0)
    assert res.feasible
    assert not separation_violations(p.separation, res.times, res.runway)
    assert res.cost <= min(cps(p, k).cost for k in range(4)) + 1e-6
    assert res.cost < fcfs(p).cost


def test_non_triangle_separation_is_enforced_for_all_pairs():
    # S_02 = 10 although S_01 + S_12 = 2: separating only consecutive aircraft would be wrong.
    s = np.array([[0, 1, 10], [1, 0, 1], [1, 1, 0]], dtype=float)
    p = make_problem([0, 0, 0], [0, 1, 2], [100, 100, 100], s)
    res = solve_milp(p, time_limit=5.0)
    assert res.optimal and res.feasible
    assert not separation_violations(s, res.times, res.runway)
    # expected: enumerate the 6 orders, each timed optimally by the fixed-sequence LP
    best = np.inf
    for perm in itertools.permutations(range(3)):
        order_times = np.empty(3)
        order_times[list(perm)] = np.arange(3.0)
        x = optimal_times(p, order_times, np.zeros(3, dtype=np.int64))
        if x is not None:
            best = min(best, float(np.sum(np.abs(x - p.target))))
    assert res.cost == pytest.approx(best, abs=1e-6)


def test_tightened_windows_keep_the_bound_schedule():
    p = read_airland_stub()
    start = cps(p, 2)
    e, lt = tightened_windows(p, start.cost)
    assert np.all(start.times >= e - 1e-9) and np.all(start.times <= lt + 1e-9)
    assert np.all(e >= p.earliest) and np.all(lt <= p.latest)


def read_airland_stub():
    from pathlib import Path

    return read_airland(Path(__file__).resolve().parents[2] / "data/airland/airland2.txt").problem
