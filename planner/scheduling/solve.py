"""One entry point for the static landing problem: ``fcfs``, ``cps`` or ``optimal``.

``optimal`` chains the pieces the way Beasley et al. (2000) recommend using a heuristic with
their MILP, each stage seeded with the best schedule so far:

1. the best constrained-position-shifting schedule (Balakrishnan & Chandran 2010) for
   k = 0..3, re-timed by the fixed-sequence LP;
2. round 1: the position-shift DP local search with exact landing times
   (:mod:`planner.scheduling.shift_dp`, shifts 2-3), runway by runway; where the DP alone is
   not enough (several runways, triangle inequality violated, fractional data) also the
   sliding-window MILP neighbourhood search (:mod:`planner.scheduling.lns`, windows of 6 and
   10), which moves aircraft between runways; then, for up to 60 aircraft, a proof attempt
   by the exact phase, which usually succeeds;
3. round 2, if unproven: the same with shifts 4-5 and windows of 16 and 24;
4. the exact phase (:mod:`planner.scheduling.exact`): independent blocks, subset lower bounds
   and the MILP seeded with the incumbent, whose cost shrinks the model (Beasley 2000 §3.2),
   for the time left; the result says whether optimality was proven, else the gap.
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

# Shares of the time limit [-]. Round 1 is cheap (small shifts and windows, then a proof attempt
# for small instances, which usually succeeds); round 2 searches deeper and the exact phase
# gets whatever is left. The searches stop early when no improving move is left.
_ROUND1_DP = 0.15
_ROUND1_LNS = 0.2
_ROUND1_EXACT = 0.25
_ROUND2_DP = 0.35
_ROUND2_LNS = 0.35
# Above this many aircraft a proof is out of reach in seconds (airland9: the MILP's bound
# stays ~30 % below after a minute), so round 1 skips the proof attempt.
_PROOF_ATTEMPT_MAX_N = 60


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
    # keep a margin for the work after the last HiGHS run (re-timing LP, result assembly)
    deadline = t0 + max(0.95 * time_limit - 0.05, 0.1)

    def budget(share: float) -> float:
        return min(share * time_limit, max(deadline - time.monotonic(), 0.0))

    candidates = [cps(problem, kk) for kk in range(4)]
    feasible = [c for c in candidates if c.feasible]
    if not feasible:
        # no heuristic schedule fits the windows: let the MILP search from scratch
        return solve_milp(problem, time_limit=max(budget(1.0), 0.5))
    start = _integral(problem, min(feasible, key=lambda c: c.cost))
    # the DP is exact in its neighbourhood only for one runway and consecutive separations;
    # otherwise the MILP windows (which also move aircraft between runways) are needed
    dp_complete = (
        problem.n_runways == 1
        and integral_times(problem)
        and satisfies_triangle(problem.separation)
    )
    res: LandingSchedule | None = None
    for dp_shifts, windows, dp_share, lns_share in (
        ((2, 3), (6, 10), _ROUND1_DP, _ROUND1_LNS),
        ((4, 5), (16, 24), _ROUND2_DP, _ROUND2_LNS),
    ):
        if start.cost <= 0.0:
            break
        start = improve_by_shifts(problem, start, shifts=dp_shifts, time_limit=budget(dp_share))
        if not dp_complete:
            sizes = tuple(w for w in windows if 2 * w <= problem.n) or (max(problem.n // 2, 2),)
            start = improve_windows(problem, start, window=sizes, time_limit=budget(lns_share))
            start = improve_by_shifts(problem, start, shifts=(2, 3), time_limit=budget(0.05))
        start = _integral(problem, start)
        if res is None and problem.n <= _PROOF_ATTEMPT_MAX_N:
            res = solve_exact(problem, start, time_limit=max(budget(_ROUND1_EXACT), 0.2))
            if res.optimal:
                break
            start = res if res.cost < start.cost else start
    if res is None or not res.optimal:
        res = solve_exact(problem, start, time_limit=max(budget(1.0), 0.2))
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
