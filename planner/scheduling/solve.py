"""One entry point for the static landing problem: ``fcfs``, ``cps`` or ``optimal``.

``optimal`` chains the pieces the way Beasley et al. (2000) recommend using a heuristic with
their MILP, each stage seeded with the best schedule so far:

1. the best constrained-position-shifting schedule (Balakrishnan & Chandran 2010) for
   k = 0..3;
2. the position-shift DP local search with exact landing times
   (:mod:`planner.scheduling.shift_dp`), runway by runway;
3. with several runways (or when the DP stalls), the sliding-window MILP neighbourhood search
   (:mod:`planner.scheduling.lns`), which can move aircraft between runways;
4. the exact phase (:mod:`planner.scheduling.exact`): independent blocks, subset lower bounds
   and the MILP seeded with the incumbent, whose cost shrinks the model (Beasley 2000 §3.2),
   for the time left; the result says whether optimality was proven.
"""

from __future__ import annotations

import time

from planner.errors import SchedulingError
from planner.scheduling.bounds import integral_times, satisfies_triangle
from planner.scheduling.cps import cps, fcfs
from planner.scheduling.exact import solve_exact
from planner.scheduling.lns import improve_windows
from planner.scheduling.milp import retime, solve_milp
from planner.scheduling.problem import LandingProblem, LandingSchedule, build_schedule
from planner.scheduling.shift_dp import improve_by_shifts

METHODS = ("fcfs", "cps", "optimal")

# Shares of the time limit for the local searches; the exact phase gets the rest. The DP and
# the LNS usually stop early (no improving move left), leaving more for the proof.
_DP_SHARE = 0.4
_LNS_SHARE = 0.3


def solve(
    problem: LandingProblem, method: str = "optimal", *, time_limit: float = 10.0, k: int = 2
) -> LandingSchedule:
    """Solve a landing problem.

    Args:
        problem: the problem.
        method: ``"fcfs"`` (target-time order, each as early as separation allows),
            ``"cps"`` (constrained position shifting with maximum shift ``k``) or
            ``"optimal"`` (heuristics + MILP; proven optimal when ``optimal`` is True in the
            result, otherwise the best schedule found within ``time_limit``).
        time_limit: wall-clock budget for ``optimal`` [s].
        k: maximum position shift for ``cps``.
    """
    if method == "fcfs":
        return fcfs(problem)
    if method == "cps":
        return cps(problem, k)
    if method != "optimal":
        raise SchedulingError(f"unknown method {method!r}; use one of {METHODS}", loc=("method",))
    return solve_optimal(problem, time_limit=time_limit)


def solve_optimal(problem: LandingProblem, *, time_limit: float = 10.0) -> LandingSchedule:
    """The ``optimal`` pipeline of the module docstring within ``time_limit`` [s]."""
    t0 = time.monotonic()
    deadline = t0 + time_limit

    def left() -> float:
        return max(deadline - time.monotonic(), 0.0)

    candidates = [cps(problem, kk) for kk in range(4)]
    feasible = [c for c in candidates if c.feasible]
    if not feasible:
        # no heuristic schedule fits the windows: let the MILP search from scratch
        return solve_milp(problem, time_limit=max(left(), 0.5))
    start = min(feasible, key=lambda c: c.cost)
    start = _integral(problem, start)
    if start.cost > 0.0:
        start = improve_by_shifts(problem, start, time_limit=_DP_SHARE * time_limit)
    # the DP is exact in its neighbourhood only for one runway and consecutive separations
    dp_complete = (
        problem.n_runways == 1
        and integral_times(problem)
        and satisfies_triangle(problem.separation)
    )
    if start.cost > 0.0 and not dp_complete:
        start = improve_windows(problem, start, time_limit=min(_LNS_SHARE * time_limit, left()))
        start = improve_by_shifts(problem, start, time_limit=min(0.1 * time_limit, left()))
    start = _integral(problem, start)
    res = solve_exact(problem, start, time_limit=max(left(), 0.5))
    elapsed = time.monotonic() - t0
    return build_schedule(
        problem,
        res.times,
        res.runway,
        method="optimal",
        optimal=res.optimal,
        gap=res.gap,
        message=f"{res.message} ({elapsed:.2f} s)",
    )


def _integral(problem: LandingProblem, s: LandingSchedule) -> LandingSchedule:
    """Re-time ``s`` by the fixed-sequence LP (integral with integral data) when that helps."""
    x = retime(problem, s.times, s.runway, integral=integral_times(problem))
    if x is None:
        return s
    cand = build_schedule(problem, x, s.runway, method="optimal", message=s.message)
    return cand if cand.feasible and cand.cost <= s.cost + 1e-9 else s
