"""Sliding-window MILP improvement of a landing schedule (fix-and-optimise neighbourhood search).

A good incumbent matters twice for the Beasley et al. (2000) MILP: its cost shrinks every
window and fixes pair orders (:mod:`planner.scheduling.bounds`), and with an optimal incumbent
the MILP only has to prove it. The neighbourhood: a window of consecutive aircraft of the
current landing order (all runways together) is re-optimised exactly while every other aircraft
stays pinned at its time and runway (pinned aircraft enter the sub-MILP with ``E = T = L = x``
and zero cost, so the disjunctive separation rows against them are kept). Each sub-problem is
small and its windows shrink with its own cost bound (Beasley 2000 §3.2), so it solves in a
fraction of a second. Windows of several sizes sweep the sequence with half-window overlap;
the sweep repeats until no window of any size improves. This is the rolling-horizon idea also
used by Beasley et al. (2004, the displacement problem); the sweep structure is ours.
"""

from __future__ import annotations

import time
from collections.abc import Sequence

import numpy as np

from planner.scheduling.bounds import schedule_costs, tightened_windows
from planner.scheduling.milp import solve_milp
from planner.scheduling.problem import (
    IntArray,
    LandingProblem,
    LandingSchedule,
    build_schedule,
    make_problem,
)

# Window sizes [aircraft] tried in turn: small ones are cheap and fix local mistakes, larger
# ones move aircraft across more positions. Beyond ~25 the sub-MILPs stop being quick.
DEFAULT_WINDOWS = (6, 10, 16, 24)
_IMPROVEMENT = 1e-6  # [cost] smaller changes are rounding noise


def window_problem(
    problem: LandingProblem, times: np.ndarray, runway: IntArray, free: IntArray
) -> tuple[LandingProblem, IntArray, IntArray]:
    """Sub-problem with the ``free`` aircraft and the pinned ones that can interact with them.

    The free aircraft are consecutive in landing order; they may move anywhere between the
    pinned aircraft just before and just after them (plus the largest separation), and never
    further than their current cost allows (Beasley 2000 §3.2). Keeping the neighbourhood
    local keeps the sub-MILP small (short windows, small big-M, few pinned neighbours); larger
    moves come from larger windows.

    Args:
        problem: the full problem.
        times: current landing times [s] (feasible).
        runway: current runway per aircraft.
        free: indices of the aircraft to re-optimise.

    Returns:
        (sub-problem, member indices into ``problem`` (free ones first), runway per member with
        ``-1`` for the free ones).
    """
    s = problem.separation
    smax = float(np.max(s, initial=0.0))
    share = float(np.sum(schedule_costs(problem, times)[free]))
    e, lt = tightened_windows(problem, share, integral=False)
    is_free = np.zeros(problem.n, dtype=bool)
    is_free[free] = True
    t_lo, t_hi = float(np.min(times[free])), float(np.max(times[free]))
    before = times[~is_free & (times <= t_lo)]
    after = times[~is_free & (times >= t_hi)]
    span_lo = (float(np.max(before)) if before.size else t_lo) - smax
    span_hi = (float(np.min(after)) if after.size else t_hi) + smax
    e_f = np.minimum(np.maximum(e[free], span_lo), times[free])
    l_f = np.maximum(np.minimum(lt[free], span_hi), times[free])
    lo, hi = float(np.min(e_f)) - smax, float(np.max(l_f)) + smax
    pinned = np.flatnonzero(~is_free & (times >= lo) & (times <= hi))
    members = np.concatenate([free, pinned]).astype(np.int64)
    x = times[members]
    nf = free.size
    t_f = np.clip(problem.target[free], e_f, l_f)
    # a target outside the restricted window: inside it the cost is linear, so the clipped
    # target gives the same cost up to a constant (make_problem needs E <= T <= L)
    sub = make_problem(
        np.concatenate([e_f, x[nf:]]),
        np.concatenate([t_f, x[nf:]]),
        np.concatenate([l_f, x[nf:]]),
        s[np.ix_(members, members)],
        cost_early=np.concatenate([problem.cost_early[free], np.zeros(pinned.size)]),
        cost_late=np.concatenate([problem.cost_late[free], np.zeros(pinned.size)]),
        n_runways=problem.n_runways,
    )
    fixed = np.concatenate([np.full(nf, -1), runway[pinned]]).astype(np.int64)
    return sub, members, fixed


def improve_windows(
    problem: LandingProblem,
    start: LandingSchedule,
    *,
    window: int | Sequence[int] = DEFAULT_WINDOWS,
    step: int | None = None,
    time_limit: float = 30.0,
    sub_time_limit: float = 0.5,
    max_sweeps: int = 20,
) -> LandingSchedule:
    """Improve a feasible schedule by exact re-optimisation of sliding windows.

    Args:
        problem: the landing problem (any number of runways).
        start: a feasible schedule.
        window: aircraft per window, or several sizes tried in turn.
        step: shift between windows [aircraft]; default half the window.
        time_limit: total wall-clock budget [s].
        sub_time_limit: HiGHS limit per window [s].
        max_sweeps: passes over all window sizes; stops earlier when a pass improves nothing.

    Returns:
        A feasible schedule no worse than ``start`` (``method = "optimal"``, ``optimal`` False).
    """
    if not start.feasible or problem.n < 3:
        return start
    deadline = time.monotonic() + time_limit
    sizes = [window] if isinstance(window, int) else list(window)
    # a window of all aircraft is the full MILP, which is the exact phase's job
    sizes = sorted({int(w) for w in sizes if 2 <= int(w) < problem.n})
    if not sizes:
        return start
    times, runway = start.times.copy(), start.runway.copy()
    best = start.cost
    for _sweep in range(max_sweeps):
        improved = False
        for w in sizes:
            stride = max(1, step if step is not None else w // 2)
            order = np.lexsort((np.arange(problem.n), times))
            a = 0
            while a < problem.n and time.monotonic() < deadline:
                free = order[a : a + w]
                a += stride
                if free.size < 2:
                    break
                res = _improve_once(problem, times, runway, free, best, deadline, sub_time_limit)
                if res is not None:
                    times, runway, best = res
                    improved = True
                    order = np.lexsort((np.arange(problem.n), times))
                if a + w - stride >= problem.n:
                    break
            if time.monotonic() >= deadline:
                break
        if not improved or time.monotonic() >= deadline:
            break
    return build_schedule(
        problem, times, runway, method="optimal", message="sliding-window MILP improvement"
    )


def _improve_once(
    problem: LandingProblem,
    times: np.ndarray,
    runway: IntArray,
    free: IntArray,
    best: float,
    deadline: float,
    sub_time_limit: float,
) -> tuple[np.ndarray, IntArray, float] | None:
    """Re-optimise one window; the new (times, runway, cost) when it is strictly cheaper."""
    sub, members, fixed = window_problem(problem, times, runway, free)
    sub_now = build_schedule(sub, times[members], runway[members], method="cps")
    left = min(sub_time_limit, deadline - time.monotonic())
    if left <= 0 or not sub_now.feasible or sub_now.cost <= _IMPROVEMENT:
        return None
    pin = fixed if problem.n_runways > 1 else None
    res = solve_milp(sub, time_limit=left, start=sub_now, fixed_runway=pin, heuristics=False)
    if not res.feasible or res.cost >= sub_now.cost - _IMPROVEMENT:
        return None
    cand_t, cand_r = times.copy(), runway.copy()
    cand_t[members] = res.times
    cand_r[members] = np.where(fixed >= 0, fixed, res.runway)
    full = build_schedule(problem, cand_t, cand_r, method="optimal")
    if not full.feasible or full.cost >= best - _IMPROVEMENT:
        return None
    return cand_t, cand_r, full.cost
