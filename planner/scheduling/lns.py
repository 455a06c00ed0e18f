"""Sliding-window MILP improvement of a landing schedule (fix-and-optimise neighbourhood search).

For instances too large for the full Beasley et al. (2000) MILP inside a time limit (OR-Library
airland9-13, 100-500 aircraft), a good incumbent is found by re-optimising windows of
consecutive aircraft of the current sequence exactly while every other aircraft stays pinned at
its time (pinned aircraft enter the sub-MILP with ``E = T = L = x`` and zero cost, so the
disjunctive separation rows against them are kept). Each sub-problem is small and its windows
shrink with its own cost bound (Beasley 2000 §3.2), so it solves in a fraction of a second. This
is the rolling-horizon idea also used in Beasley et al. (2004, displacement problem); the sweep
structure is ours. The result seeds the full MILP (``solve_milp(start=...)``).
"""

from __future__ import annotations

import time

import numpy as np

from planner.scheduling.milp import solve_milp
from planner.scheduling.problem import (
    TIME_TOL,
    LandingProblem,
    LandingSchedule,
    build_schedule,
    make_problem,
)


def _window_problem(
    problem: LandingProblem, times: np.ndarray, free: np.ndarray
) -> tuple[LandingProblem, np.ndarray]:
    """Sub-problem with ``free`` aircraft and the pinned ones that can interact with them."""
    s = problem.separation
    smax = float(np.max(s, initial=0.0))
    lo = float(np.min(problem.earliest[free])) - smax
    hi = float(np.max(problem.latest[free])) + smax
    is_free = np.zeros(problem.n, dtype=bool)
    is_free[free] = True
    pinned = np.flatnonzero(~is_free & (times >= lo) & (times <= hi))
    members = np.concatenate([free, pinned])
    x = times[members]
    nf = free.size
    e = np.concatenate([problem.earliest[free], x[nf:]])
    t = np.concatenate([problem.target[free], x[nf:]])
    lt = np.concatenate([problem.latest[free], x[nf:]])
    g = np.concatenate([problem.cost_early[free], np.zeros(pinned.size)])
    h = np.concatenate([problem.cost_late[free], np.zeros(pinned.size)])
    sub = make_problem(e, t, lt, s[np.ix_(members, members)], cost_early=g, cost_late=h)
    return sub, members


def improve_windows(
    problem: LandingProblem,
    start: LandingSchedule,
    *,
    window: int = 20,
    step: int = 10,
    time_limit: float = 30.0,
    sub_time_limit: float = 2.0,
    max_sweeps: int = 20,
) -> LandingSchedule:
    """Improve a feasible single-runway schedule by exact re-optimisation of sliding windows.

    Args:
        problem: the landing problem (``n_runways == 1``; other counts are returned unchanged).
        start: a feasible schedule.
        window: aircraft per window (consecutive in the current landing order).
        step: shift between windows [aircraft].
        time_limit: total wall-clock budget [s].
        sub_time_limit: HiGHS limit per window [s].
        max_sweeps: sweeps over the sequence; stops earlier when a sweep improves nothing.

    Returns:
        A feasible schedule no worse than ``start`` (``method = "optimal"``, ``optimal`` False).
    """
    if problem.n_runways != 1 or not start.feasible or problem.n <= window:
        return start
    deadline = time.monotonic() + time_limit
    times = start.times.copy()
    best = start.cost
    for _sweep in range(max_sweeps):
        improved = False
        order = np.lexsort((np.arange(problem.n), times))
        for a in range(0, problem.n - step, step):
            if time.monotonic() > deadline:
                break
            free = order[a : a + window]
            sub, members = _window_problem(problem, times, free)
            sub_now = build_schedule(sub, times[members], np.zeros(members.size), method="cps")
            left = min(sub_time_limit, deadline - time.monotonic())
            if left <= 0:
                break
            res = solve_milp(sub, time_limit=left, start=sub_now)
            if res.feasible and res.cost < sub_now.cost - 1e-6:
                cand = times.copy()
                cand[members] = res.times
                full = build_schedule(problem, cand, np.zeros(problem.n), method="optimal")
                if full.feasible and full.cost < best - TIME_TOL:
                    times, best, improved = cand, full.cost, True
                    order = np.lexsort((np.arange(problem.n), times))
        if not improved or time.monotonic() > deadline:
            break
    return build_schedule(
        problem,
        times,
        np.zeros(problem.n, dtype=np.int64),
        method="optimal",
        message="sliding-window MILP improvement",
    )
