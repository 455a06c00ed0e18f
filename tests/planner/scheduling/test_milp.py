"""Exact pipeline on the OR-Library airland1-8 (one and two runways) and a bound on airland9."""

import itertools

import numpy as np
import pytest

from planner.scheduling.cps import cps, fcfs
from planner.scheduling.exact import restrict, solve_exact, subset_bounds
from planner.scheduling.lns import improve_windows
from planner.scheduling.milp import solve_milp, solve_milp_bound, tightened_windows
from planner.scheduling.orlib import read_airland
from planner.scheduling.problem import build_schedule, make_problem, separation_violations
from planner.scheduling.shift_dp import improve_by_shifts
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
# KNOWN_OPTIMA.md, "MR_README m=1" column (not certified; the bound for airland9-13)
AIRLAND9_BOUND = 5611.70


def check_schedule(p, res):
    """Feasibility checked independently of build_schedule: all ordered pairs, windows."""
    assert not separation_violations(p.separation, res.times, res.runway)
    assert np.all(res.times >= p.earliest - 1e-6) and np.all(res.times <= p.latest + 1e-6)
    assert np.all((res.runway >= 0) & (res.runway < p.n_runways))


@pytest.mark.parametrize("runways", [1, 2])
@pytest.mark.parametrize("k", sorted(OPTIMA))
def test_airland_optimum(airland_dir, k, runways):
    inst = read_airland(airland_dir / f"airland{k}.txt")
    p = inst.with_runways(runways)
    res = solve(p, "optimal", time_limit=60.0)
    assert res.optimal and res.gap == 0.0
    assert res.feasible
    # integral data: the returned schedule is re-timed to integer times, so the cost is exact
    assert res.cost == pytest.approx(OPTIMA[k][runways - 1], abs=1e-6)
    check_schedule(p, res)
    # the heuristics can never beat a proven optimum
    assert fcfs(p).cost >= res.cost - 1e-6 and cps(p, 2).cost >= res.cost - 1e-6


def test_airland9_reaches_the_reference_bound(airland_dir):
    # airland9 (100 aircraft, one runway) is not proven here (the MILP's bound stays ~30 %
    # below), but the position-shift DP of the optimal pipeline's first round (shifts 2, 3)
    # finds a schedule at the KNOWN_OPTIMA.md bound (~1 s of CPU). Given no wall-clock limit
    # here: under a limit, how far an anytime search gets depends on the machine's load.
    p = read_airland(airland_dir / "airland9.txt").problem
    start = min((c for c in (cps(p, k) for k in range(4)) if c.feasible), key=lambda c: c.cost)
    assert start.cost > AIRLAND9_BOUND + 1.0  # the heuristics alone do not get there
    dp = improve_by_shifts(p, start, shifts=(2, 3), time_limit=float("inf"))
    assert dp.feasible
    check_schedule(p, dp)
    assert dp.cost <= AIRLAND9_BOUND + 1e-6
    # the whole pipeline within its limit: feasible, never worse than its start, an honest gap
    res = solve(p, "optimal", time_limit=10.0)
    assert res.feasible
    check_schedule(p, res)
    assert res.cost <= start.cost + 1e-6
    assert not res.optimal and res.gap is not None and 0.0 < res.gap < 1.0


def test_non_triangle_separation_is_enforced_for_all_pairs():
    # S_02 = 10 although S_01 + S_12 = 2: separating only consecutive aircraft would be wrong.
    s = np.array([[0, 1, 10], [1, 0, 1], [1, 1, 0]], dtype=float)
    p = make_problem([0, 0, 0], [0, 1, 2], [100, 100, 100], s)
    for res in (solve_milp(p, time_limit=5.0), solve(p, "optimal", time_limit=5.0)):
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


def test_fractional_data_are_solved_without_rounding():
    # non-integer times: no window rounding, no granularity proof; still the optimum
    s = np.array([[0, 1.5, 1.5], [1.5, 0, 1.5], [1.5, 1.5, 0]])
    p = make_problem([0, 0, 0], [0.2, 0.3, 0.4], [10, 10, 10], s)
    res = solve(p, "optimal", time_limit=5.0)
    assert res.optimal and res.feasible
    # best: first at 0.2 or earlier; the other two 1.5 s apart; by enumeration with the LP
    best = np.inf
    for perm in itertools.permutations(range(3)):
        ot = np.empty(3)
        ot[list(perm)] = np.arange(3.0)
        x = optimal_times(p, ot, np.zeros(3, dtype=np.int64))
        if x is not None:
            best = min(best, float(np.sum(np.abs(x - p.target))))
    assert res.cost == pytest.approx(best, abs=1e-6)


def test_tightened_windows_keep_the_bound_schedule(airland_dir):
    p = read_airland(airland_dir / "airland2.txt").problem
    start = cps(p, 2)
    e, lt = tightened_windows(p, start.cost)
    assert np.all(start.times >= e - 1e-9) and np.all(start.times <= lt + 1e-9)
    assert np.all(e >= p.earliest) and np.all(lt <= p.latest)
    # integral data: the bounds are rounded inward to whole seconds
    assert np.all(e == np.round(e)) and np.all(lt == np.round(lt))


def test_subset_bounds_never_exceed_the_optimum_of_their_members(airland_dir):
    # each row cost(G) >= LB_G must hold for the optimal schedule (KNOWN_OPTIMA: 640)
    p = read_airland(airland_dir / "airland4.txt").with_runways(2)
    opt = solve(p, "optimal", time_limit=60.0)
    assert opt.optimal
    cuts = subset_bounds(p, opt)
    assert cuts
    t = p.target
    costs = p.cost_early * np.maximum(t - opt.times, 0) + p.cost_late * np.maximum(opt.times - t, 0)
    for members, lb in cuts:
        assert lb <= costs[members].sum() + 1e-6
        # and LB_G is the optimum of G alone (here proven within the sub-MILP's limit)
        sub = restrict(p, members)
        alone = solve_milp_bound(sub, time_limit=10.0)
        assert lb <= alone.schedule.cost + 1e-6


def test_milp_from_a_poor_start_and_the_proof(airland_dir):
    # airland5 on two runways: CPS gives 690; the exact phase alone must reach and prove 650
    p = read_airland(airland_dir / "airland5.txt").with_runways(2)
    start = cps(p, 2)
    assert start.cost > 650
    res = solve_exact(p, start, time_limit=60.0)
    assert res.optimal and res.cost == pytest.approx(650, abs=1e-6)
    check_schedule(p, res)


def test_time_limit_returns_the_incumbent_with_a_gap(airland_dir):
    p = read_airland(airland_dir / "airland9.txt").problem
    start = cps(p, 0)
    out = solve_milp_bound(p, time_limit=0.5, start=start, heuristics=False)
    assert out.schedule.feasible and out.schedule.cost <= start.cost + 1e-6
    assert not out.schedule.optimal
    assert 0.0 <= out.lower_bound < out.schedule.cost
    assert out.schedule.gap == pytest.approx(
        (out.schedule.cost - out.lower_bound) / out.schedule.cost
    )


def test_pinned_runways_are_kept(airland_dir):
    p = read_airland(airland_dir / "airland3.txt").with_runways(2)
    start = cps(p, 1)
    fixed = np.full(p.n, -1, dtype=np.int64)
    fixed[::2] = start.runway[::2]
    res = solve_milp(p, time_limit=30.0, start=start, fixed_runway=fixed)
    assert res.feasible
    assert np.array_equal(res.runway[::2], start.runway[::2])
    assert res.cost <= start.cost + 1e-6


def test_window_search_improves_two_runways(airland_dir):
    p = read_airland(airland_dir / "airland5.txt").with_runways(2)
    start = cps(p, 2)
    res = improve_windows(p, start, window=(6,), time_limit=30.0)
    assert res.feasible and not res.optimal
    check_schedule(p, res)
    # window 6 alone reaches the optimum on this instance (KNOWN_OPTIMA.md: 650)
    assert res.cost == pytest.approx(650, abs=1e-6)
    assert build_schedule(p, res.times, res.runway, method="x").cost == pytest.approx(res.cost)
