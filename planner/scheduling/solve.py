"""One entry point for the static landing problem: ``fcfs``, ``cps`` or ``optimal``.

``optimal`` chains the pieces the way Beasley et al. (2000) recommend using a heuristic with
their MILP: the best CPS schedule (Balakrishnan & Chandran 2010) for k = 0..3, a sliding-window
MILP improvement for long single-runway sequences, and then the full MILP seeded with that
incumbent (whose cost also tightens every landing window, Beasley 2000 §3.2) for the time left.
"""

from __future__ import annotations

import time

from planner.errors import SchedulingError
from planner.scheduling.cps import cps, fcfs
from planner.scheduling.lns import improve_windows
from planner.scheduling.milp import solve_milp
from planner.scheduling.problem import LandingProblem, LandingSchedule

METHODS = ("fcfs", "cps", "optimal")


def solve(
    problem: LandingProblem, method: str = "optimal", *, time_limit: float = 10.0, k: int = 2
) -> LandingSchedule:
    """Solve a landing problem.

    Args:
        problem: the problem.
        method: ``"fcfs"`` (target-time order, each as early as separation allows),
            ``"cps"`` (constrained position shifting with maximum shift ``k``) or
            ``"optimal"`` (MILP; proven optimal when ``optimal`` is True in the result).
        time_limit: wall-clock budget for ``optimal`` [s].
        k: maximum position shift for ``cps``.
    """
    if method == "fcfs":
        return fcfs(problem)
    if method == "cps":
        return cps(problem, k)
    if method != "optimal":
        raise SchedulingError(f"unknown method {method!r}; use one of {METHODS}", loc=("method",))
    t0 = time.monotonic()
    candidates = [cps(problem, kk) for kk in range(4)]
    feasible = [c for c in candidates if c.feasible]
    start = min(feasible, key=lambda c: c.cost) if feasible else None
    if start is not None and problem.n_runways == 1 and problem.n > 60:
        start = improve_windows(problem, start, window=30, step=10, time_limit=0.6 * time_limit)
    left = max(time_limit - (time.monotonic() - t0), 0.5)
    return solve_milp(problem, time_limit=left, start=start)
