"""First-come-first-served and constrained position shifting (CPS) runway sequencing.

CPS (Dear 1976; dynamic programme after Balakrishnan & Chandran 2010, "Algorithms for
scheduling runway operations under constrained position shifting", Oper. Res. 58(6)): no
aircraft may move more than ``k`` positions from its first-come-first-served (FCFS) position.
The DP walks the sequence position by position; a state is the set of aircraft already placed
inside the shift window (the B&C "window" bitmask) plus the last aircraft on each runway; its
value is the cost so far. FCFS is CPS with ``k = 0``.

Balakrishnan & Chandran's DP is exact when only the previous aircraft's separation matters
(triangle inequality). The OR-Library and RECAT matrices violate it, so here each state keeps
its partial sequence (a back-pointer chain) and a new aircraft is timed against *every* earlier
aircraft on its runway; the DP is then a (very good) heuristic, and the final landing times come
from the fixed-sequence LP (``timing.optimal_times``), which also allows landing before target.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from planner.scheduling.problem import (
    IntArray,
    LandingProblem,
    LandingSchedule,
    build_schedule,
)
from planner.scheduling.timing import greedy_times, optimal_times


def fcfs_order(problem: LandingProblem) -> IntArray:
    """FCFS order: by target (estimated) landing time, ties by earliest time then index."""
    n = problem.n
    return np.lexsort((np.arange(n), problem.earliest, problem.target)).astype(np.int64)


@dataclass(frozen=True)
class _Node:
    """One placed aircraft in a partial sequence (a persistent linked list, newest first)."""

    aircraft: int
    runway: int
    time: float
    parent: _Node | None


def _time_on_runway(
    problem: LandingProblem, node: _Node | None, j: int, r: int, s_max_to_j: float
) -> float:
    # Walk back through the partial sequence: times on one runway are monotone in sequence
    # order, so once an aircraft's time plus the largest possible separation to j is behind
    # the candidate, no earlier aircraft on that runway can bind either.
    t = float(problem.target[j])
    while node is not None:
        if node.runway == r:
            if node.time + s_max_to_j <= t:
                break
            t = max(t, node.time + float(problem.separation[node.aircraft, j]))
        node = node.parent
    return t


def cps(
    problem: LandingProblem, k: int = 2, *, retime: bool = True, method: str = "cps"
) -> LandingSchedule:
    """Constrained-position-shifting sequence with maximum shift ``k`` (B&C 2010 DP).

    Args:
        problem: the landing problem (any number of runways; each aircraft goes to the runway
            that gives it the lowest cost in the DP transition).
        k: maximum position shift from the FCFS order [positions]; 0 gives FCFS.
        retime: re-optimise the times of the chosen sequence with the fixed-sequence LP.
        method: label stored in the result.

    Returns:
        The schedule; ``feasible`` is False when some aircraft cannot land inside its window.
    """
    n = problem.n
    if n == 0:
        return build_schedule(problem, np.zeros(0), np.zeros(0, dtype=np.int64), method=method)
    order = fcfs_order(problem)
    s_max_to = np.max(problem.separation, axis=0)
    r_count = problem.n_runways
    # state key: (lowest unplaced FCFS position, bitmask of placed positions above it,
    #             last aircraft per runway); value: (cost, chain)
    states: dict[tuple[int, int, tuple[int, ...]], tuple[float, _Node | None]] = {
        (0, 0, (-1,) * r_count): (0.0, None)
    }
    for _step in range(n):
        nxt: dict[tuple[int, int, tuple[int, ...]], tuple[float, _Node | None]] = {}
        for (low, mask, lasts), (cost, chain) in states.items():
            for off in range(k + 1):
                pos = low + off
                if pos >= n:
                    break
                if mask >> off & 1:
                    continue
                # Position ``low`` is the oldest unplaced aircraft; anything more than k
                # positions above it would let ``low`` slip more than k places.
                j = int(order[pos])
                best: tuple[float, int, float] | None = None
                for r in range(r_count):
                    t = _time_on_runway(problem, chain, j, r, float(s_max_to[j]))
                    c = float(problem.cost_late[j]) * (t - float(problem.target[j]))
                    if t > problem.latest[j]:
                        c += 1e6 * (t - float(problem.latest[j]))  # infeasible: heavy penalty
                    if best is None or c < best[0] - 1e-12:
                        best = (c, r, t)
                assert best is not None
                c, r, t = best
                new_mask = mask | (1 << off)
                new_low = low
                while new_mask & 1:
                    new_mask >>= 1
                    new_low += 1
                new_lasts = (*lasts[:r], j, *lasts[r + 1 :])
                key = (new_low, new_mask, new_lasts)
                val = cost + c
                old = nxt.get(key)
                if old is None or val < old[0] - 1e-9:
                    nxt[key] = (val, _Node(j, r, t, chain))
            # A state whose oldest aircraft can no longer be placed within k is dropped by
            # construction: off ranges only over [0, k].
        states = nxt
    _, chain = min(states.values(), key=lambda v: v[0])
    seq: list[int] = []
    rw = np.zeros(n, dtype=np.int64)
    node = chain
    while node is not None:
        seq.append(node.aircraft)
        rw[node.aircraft] = node.runway
        node = node.parent
    seq.reverse()
    times, rw = greedy_times(problem, seq, choose_runway=False, runway=rw)
    message = f"CPS k={k}"
    if retime:
        better = optimal_times(problem, times, rw)
        if better is not None:
            times = better
            message += ", times by fixed-sequence LP"
    return build_schedule(problem, times, rw, method=method, message=message)


def fcfs(problem: LandingProblem, *, retime: bool = False) -> LandingSchedule:
    """First-come-first-served by target time: each lands as soon after target as allowed."""
    order = fcfs_order(problem)
    times, rw = greedy_times(problem, order)
    if retime:
        better = optimal_times(problem, times, rw)
        if better is not None:
            times = better
    return build_schedule(problem, times, rw, method="fcfs", message="FCFS by target time")
