"""Proving a landing schedule optimal: independent blocks, subset lower bounds, then the MILP.

Beasley et al. (2000)'s MILP has a weak LP relaxation (the big-M disjunctions are slack at
fractional order binaries; at the root the bound is often 0), so branch and bound needs many
nodes even when the incumbent is already optimal. Three steps make the proof cheap:

1. **Independent blocks** (:func:`planner.scheduling.bounds.independent_blocks`): aircraft that
   cannot interact in any schedule cheaper than the incumbent are solved separately.
2. **Subset bounds** (ours): for every run of ``m`` consecutive aircraft ``G`` in target order
   the sub-problem on ``G`` alone (same windows, same runways, every other aircraft dropped) is
   solved by the same MILP. Dropping aircraft only removes constraints, so its optimum ``LB_G``
   bounds the cost of ``G`` in every schedule, and ``sum_{i in G} g_i alpha_i + h_i beta_i >=
   LB_G`` is a valid row for the full model. Overlapping runs give the LP a fractional packing
   of local conflicts; on airland5 with two runways the root bound goes from 0 to the optimum.
3. **MILP** (:func:`planner.scheduling.milp.solve_milp_bound`) seeded with the incumbent, with
   HiGHS' sub-MIP heuristics off (the incumbent comes from the local searches).
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence

import highspy
import numpy as np

from planner.scheduling.bounds import (
    cost_granularity,
    independent_blocks,
    interacting_pairs,
    tightened_windows,
)
from planner.scheduling.milp import SubsetBound, solve_milp_bound
from planner.scheduling.problem import (
    IntArray,
    LandingProblem,
    LandingSchedule,
    build_schedule,
    make_problem,
)

# Sub-problems of these sizes [aircraft] give the subset bounds. Six is enough to close the
# root gap on airland1-8; larger runs cost more sub-MILPs than they save.
DEFAULT_SUBSET_SIZES = (6,)
_SUBSET_TIME = 0.5  # HiGHS limit per subset sub-problem [s]
# Blocks with more interacting pairs than this do not go to the full MILP: HiGHS' root cut
# rounds there ignore the time limit (airland13, two runways, 8500 pairs: 13 s for a 2 s
# limit) and the bound it reaches is far from the incumbent anyway. Such a block keeps the
# local searches' schedule and gets the subset-bound LP as its lower bound.
MAX_MILP_PAIRS = 4000


def restrict(problem: LandingProblem, members: IntArray) -> LandingProblem:
    """The problem on ``members`` only (same windows, costs, separations and runways)."""
    return make_problem(
        problem.earliest[members],
        problem.target[members],
        problem.latest[members],
        problem.separation[np.ix_(members, members)],
        cost_early=problem.cost_early[members],
        cost_late=problem.cost_late[members],
        n_runways=problem.n_runways,
        ids=[problem.ids[i] for i in members],
    )


def subset_bounds(
    problem: LandingProblem,
    start: LandingSchedule,
    *,
    sizes: Sequence[int] = DEFAULT_SUBSET_SIZES,
    deadline: float | None = None,
) -> list[SubsetBound]:
    """Lower bounds on the cost of runs of consecutive aircraft (target order).

    Each run's sub-problem uses the windows tightened by ``start``'s cost, so the bounds hold
    for every schedule no dearer than ``start`` (the only ones the MILP still looks for).

    Args:
        problem: the landing problem.
        start: a feasible schedule.
        sizes: run lengths [aircraft]; runs no longer than the runway count are skipped (their
            aircraft can all land at their targets).
        deadline: ``time.monotonic()`` value after which no more runs are solved.

    Returns:
        ``(members, LB)`` pairs with ``LB > 0`` [cost].
    """
    n = problem.n
    e, lt = tightened_windows(problem, start.cost)
    windowed = make_problem(
        e,
        np.clip(problem.target, e, lt),
        lt,
        problem.separation,
        cost_early=problem.cost_early,
        cost_late=problem.cost_late,
        n_runways=problem.n_runways,
    )
    order = np.lexsort((np.arange(n), problem.target))
    out: list[SubsetBound] = []
    for m in sizes:
        if m <= problem.n_runways or m > n:
            continue
        for a in range(0, n - m + 1):
            if deadline is not None and time.monotonic() > deadline:
                return out
            members = np.sort(order[a : a + m])
            sub = restrict(windowed, members)
            sub_start = build_schedule(
                sub, start.times[members], start.runway[members], method="optimal"
            )
            if sub_start.feasible and sub_start.cost <= 0.0:
                continue  # the start lands the whole run on target: its bound is 0
            limit = (
                _SUBSET_TIME if deadline is None else min(_SUBSET_TIME, deadline - time.monotonic())
            )
            res = solve_milp_bound(
                sub,
                time_limit=max(limit, 0.01),
                start=sub_start if sub_start.feasible else None,
                heuristics=False,
            )
            lb = res.lower_bound
            q = cost_granularity(sub)
            if q > 0:
                # the sub-problem's optimum is a multiple of q (integral data)
                lb = math.ceil(lb / q - 1e-6) * q
            lb -= 1e-6 * max(1.0, abs(lb))  # numerical slack for HiGHS' feasibility tolerance
            if lb > 0:
                out.append((members, lb))
    return out


def packing_bound(n: int, bounds: Sequence[SubsetBound]) -> float:
    """Lower bound on the total cost implied by subset bounds alone [cost].

    The LP ``min sum_i c_i`` s.t. ``sum_{i in G} c_i >= LB_G`` for every subset, ``c >= 0``:
    every schedule's per-aircraft costs satisfy the rows, so the LP optimum bounds its total.
    (The dual is a fractional packing of the subsets.)
    """
    if not bounds:
        return 0.0
    h = highspy.Highs()  # type: ignore[no-untyped-call]  # highspy ships no stubs
    h.setOptionValue("output_flag", False)
    h.addVars(n, np.zeros(n), np.full(n, highspy.kHighsInf))
    h.changeColsCost(n, np.arange(n, dtype=np.int32), np.ones(n))
    starts: list[int] = []
    index: list[int] = []
    for members, _ in bounds:
        starts.append(len(index))
        index.extend(members.tolist())
    m = len(bounds)
    h.addRows(
        m,
        np.array([b for _, b in bounds]),
        np.full(m, highspy.kHighsInf),
        len(index),
        np.asarray(starts, dtype=np.int32),
        np.asarray(index, dtype=np.int32),
        np.ones(len(index)),
    )
    h.run()
    if h.getModelStatus() != highspy.HighsModelStatus.kOptimal:
        return 0.0
    return max(float(h.getInfo().objective_function_value), 0.0)


def solve_exact(
    problem: LandingProblem,
    start: LandingSchedule,
    *,
    time_limit: float,
    sizes: Sequence[int] = DEFAULT_SUBSET_SIZES,
) -> LandingSchedule:
    """Improve ``start`` to optimality (or as far as ``time_limit`` allows), block by block.

    Args:
        problem: the landing problem.
        start: a feasible schedule (the incumbent).
        time_limit: wall-clock budget [s].
        sizes: subset-bound run lengths [aircraft].

    Returns:
        The best schedule; ``optimal`` when every block was proven, ``gap`` relative to the
        sum of the blocks' lower bounds otherwise.
    """
    deadline = time.monotonic() + time_limit
    blocks = independent_blocks(problem, start.times)
    times, runway = start.times.copy(), start.runway.copy()
    lower = 0.0
    proven = True
    messages: list[str] = []
    # small blocks first: they are cheap to prove and leave the time to the big ones
    work = sorted(blocks, key=lambda b: int(b.shape[0]))
    total = float(sum(int(b.shape[0]) ** 2 for b in work))
    for b in work:
        left = deadline - time.monotonic()
        share = left * int(b.shape[0]) ** 2 / max(total, 1.0)
        total -= int(b.shape[0]) ** 2
        sub = restrict(problem, b)
        sub_start = build_schedule(sub, times[b], runway[b], method="optimal")
        if b.shape[0] == 1 or sub_start.cost <= 0.0:
            # a lone aircraft lands on its target (any runway); zero cost is optimal
            if b.shape[0] == 1:
                times[b] = problem.target[b]
            continue
        if left <= 0.0:
            # out of time: the block keeps its incumbent, unproven, with the trivial bound 0
            proven = False
            messages.append("time limit reached before this block")
            continue
        block_deadline = time.monotonic() + max(share, 0.05)
        e, lt = tightened_windows(sub, sub_start.cost)
        v_lead, _, ui, _ = interacting_pairs(sub, e, lt)
        too_big = v_lead.shape[0] + ui.shape[0] > MAX_MILP_PAIRS
        cuts = subset_bounds(
            sub,
            sub_start,
            sizes=sizes,
            deadline=time.monotonic() + (1.0 if too_big else 0.5) * max(share, 0.05),
        )
        if too_big:
            lower += packing_bound(sub.n, cuts)
            proven = False
            messages.append(f"block of {sub.n} aircraft too large for the MILP")
            continue
        res = solve_milp_bound(
            sub,
            time_limit=max(block_deadline - time.monotonic(), 0.05),
            start=sub_start,
            subset_bounds=cuts,
            heuristics=False,
        )
        if res.schedule.feasible and res.schedule.cost <= sub_start.cost + 1e-9:
            times[b] = res.schedule.times
            runway[b] = res.schedule.runway
        lower += res.lower_bound
        proven &= res.schedule.optimal
        if not res.schedule.optimal:
            messages.append(res.schedule.message)
    out = build_schedule(problem, times, runway, method="optimal")
    if not out.feasible:
        # blocks are independent by construction; fall back to the incumbent if rounding bit
        out = build_schedule(problem, start.times, start.runway, method="optimal")
        proven = False
    gap = 0.0 if proven else (out.cost - lower) / max(out.cost, 1e-9)
    note = f"{len(blocks)} independent block(s)"
    message = "proven optimal, " + note if proven else ("; ".join(messages[:1]) + ", " + note)
    return build_schedule(
        problem,
        out.times,
        out.runway,
        method="optimal",
        optimal=proven,
        gap=max(gap, 0.0),
        message=message,
    )
