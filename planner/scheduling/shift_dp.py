"""Position-shift dynamic programme with exact landing times: a very large neighbourhood search.

Balakrishnan & Chandran (2010) sequence a runway by dynamic programming over the positions of
a reference order when no aircraft may move more than ``k`` positions (constrained position
shifting); a state is the set of aircraft placed among the next ``k + 1`` reference positions
and the last aircraft placed. Their DP times each aircraft as early as possible, which is exact
for makespan-type objectives but not for Beasley et al. (2000)'s earliness/lateness cost.

Here each DP state carries a *value function of the last aircraft's landing time*: with integer
data (``E, T, L, S`` integers, so some optimal schedule has integer times, see
:mod:`planner.scheduling.bounds`) ``V(t)`` is an array over the aircraft's window, and the
transition to a follower ``j`` is ``V_j(t) = c_j(t) + min_{u <= t - S_lj} V_l(u)``, a prefix
minimum (numpy). When separations obey the triangle inequality only consecutive aircraft need
checking, so the DP finds the cheapest schedule among *all* sequences within ``k`` positions
of the reference, with optimal times. Used with the current best sequence as reference and
repeated until it stops improving, it is a dynasearch-style local search (Congram, Potts & van
de Velde 2002) whose neighbourhood is exponential in ``k``; it reaches 5611.70 on OR-Library
airland9 in a fraction of a second. Matrices violating the triangle inequality (airland8) are
still usable: the DP's sequence is re-timed over all pairs by the fixed-sequence LP and kept
only when that is feasible and cheaper.

The sequence is processed in overlapping chunks between two pinned aircraft so that the memory
(one back-pointer array per state and step) stays small.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from planner.scheduling.bounds import integral_times, schedule_costs, tightened_windows
from planner.scheduling.problem import (
    FloatArray,
    IntArray,
    LandingProblem,
    LandingSchedule,
    build_schedule,
)
from planner.scheduling.timing import optimal_times

# Chunk of the reference sequence optimised at once [aircraft] and the shift between chunks.
CHUNK = 48
CHUNK_STEP = 24
_IMPROVEMENT = 1e-6  # [cost]

_Key = tuple[int, int, int]  # (lowest unplaced reference position, placed mask above it, last)


@dataclass
class _State:
    """Value function over part of the last aircraft's window and how each value was reached.

    Only ``[first finite value, argmin]`` is kept: followers use the prefix minimum of ``V``
    (they need the leader no later than some time), which is constant beyond the argmin, and
    earlier times are unreachable. On OR-Library airland13 that is ~13 % of the window.
    """

    lo: int  # landing time of value[0] [s]
    value: FloatArray  # V(t) for t = lo, lo + 1, ... [cost]
    preds: list[_Key]  # predecessor states merged into this one
    choice: NDArray[np.uint16]  # per t: index into preds
    pred_time: IntArray  # per t: the predecessor's landing time [s]


@dataclass(frozen=True)
class _Chunk:
    """Integer windows, separations and per-aircraft cost arrays for one DP run."""

    e: IntArray
    lt: IntArray
    s: IntArray
    costs: dict[int, FloatArray]


def _cost(problem: LandingProblem, ch: _Chunk, j: int, t0: int) -> FloatArray:
    """Earliness/lateness cost of aircraft ``j`` landing at ``t0, t0 + 1, ..., L_j`` [cost]."""
    arr = ch.costs.get(j)
    if arr is None:
        dt = np.arange(ch.e[j], ch.lt[j] + 1, dtype=np.float64) - problem.target[j]
        arr = np.where(dt < 0.0, -problem.cost_early[j] * dt, problem.cost_late[j] * dt)
        ch.costs[j] = arr
    return arr[t0 - int(ch.e[j]) :]


def best_shifted_sequence(
    problem: LandingProblem,
    reference: IntArray,
    k: int,
    earliest: FloatArray,
    latest: FloatArray,
    before: tuple[int, float] | None = None,
    after: tuple[int, float] | None = None,
) -> tuple[float, IntArray, FloatArray] | None:
    """Cheapest single-runway schedule of ``reference`` with every aircraft within ``k`` places.

    Separation is enforced between consecutive aircraft only (exact under the triangle
    inequality) and against the pinned aircraft ``before`` and ``after``.

    Args:
        problem: the landing problem (integral times).
        reference: aircraft indices in reference order.
        k: maximum position shift.
        earliest: earliest landing time per aircraft [s] (e.g. tightened windows).
        latest: latest landing time per aircraft [s].
        before: (aircraft, time [s]) pinned just before the sequence, or None.
        after: (aircraft, time [s]) pinned just after the sequence, or None.

    Returns:
        (cost, sequence, landing times [s] in sequence order), or None when nothing fits.
    """
    n = int(reference.shape[0])
    if n == 0:
        return None
    ch = _Chunk(
        np.ceil(earliest - 1e-9).astype(np.int64),
        np.floor(latest + 1e-9).astype(np.int64),
        np.round(problem.separation).astype(np.int64),
        {},
    )
    if np.any(ch.e[reference] > ch.lt[reference]):
        return None
    states: dict[_Key, _State | None] = {(0, 0, -1): None}
    history: list[dict[_Key, _State]] = []
    for _step in range(n):
        nxt: dict[_Key, _State] = {}
        for key, st in states.items():
            _expand(problem, ch, reference, k, key, st, before, nxt)
        if not nxt:
            return None
        history.append(nxt)
        states = dict(nxt.items())
    return _backtrack(ch, history, after)


def _expand(
    problem: LandingProblem,
    ch: _Chunk,
    reference: IntArray,
    k: int,
    key: _Key,
    st: _State | None,
    before: tuple[int, float] | None,
    nxt: dict[_Key, _State],
) -> None:
    """All transitions out of one state, merged into ``nxt`` by element-wise minimum."""
    n = int(reference.shape[0])
    low, mask, last = key
    if st is not None:
        run_min = np.minimum.accumulate(st.value)
        ar = np.arange(st.value.shape[0])
        # time of the minimum of V up to t: the last position where V equals its running minimum
        arg_time = st.lo + np.maximum.accumulate(np.where(st.value == run_min, ar, 0))
    for off in range(k + 1):
        pos = low + off
        if pos >= n:
            break
        if mask >> off & 1:
            continue
        j = int(reference[pos])
        if st is None:
            t0 = int(ch.e[j])
            if before is not None:
                t0 = max(t0, int(np.ceil(before[1] - 1e-9)) + int(ch.s[before[0], j]))
            if t0 > ch.lt[j]:
                continue
            tj = np.arange(t0, ch.lt[j] + 1)
            new = _cost(problem, ch, j, t0)
            pred_t = np.full(tj.shape[0], -1, dtype=np.int64)
        else:
            sep = int(ch.s[last, j])
            t0 = max(int(ch.e[j]), st.lo + sep)
            if t0 > ch.lt[j]:
                continue
            tj = np.arange(t0, ch.lt[j] + 1)
            idx = np.minimum(tj - sep - st.lo, st.value.shape[0] - 1)
            new = run_min[idx] + _cost(problem, ch, j, t0)
            pred_t = arg_time[idx]
        m = int(np.argmin(new))
        if not np.isfinite(new[m]):
            continue
        new, pred_t = new[: m + 1], pred_t[: m + 1]
        new_mask = mask | (1 << off)
        new_low = low
        while new_mask & 1:
            new_mask >>= 1
            new_low += 1
        nk = (new_low, new_mask, j)
        old = nxt.get(nk)
        if old is None:
            nxt[nk] = _State(t0, new, [key], np.zeros(new.shape[0], dtype=np.uint16), pred_t)
        else:
            _merge(old, t0, new, pred_t, key)


def _merge(old: _State, lo: int, value: FloatArray, pred_t: IntArray, key: _Key) -> None:
    """Element-wise minimum of two value functions over the union of their time ranges.

    Missing values count as +inf; this keeps the prefix minimum exact because each stored
    range ends at that function's global minimum.
    """
    a_lo, a_hi = old.lo, old.lo + old.value.shape[0]
    b_lo, b_hi = lo, lo + value.shape[0]
    tag = len(old.preds)
    old.preds.append(key)
    if a_lo <= b_lo and b_hi <= a_hi:
        # the common case: update in place, no allocation
        sl = slice(b_lo - a_lo, b_hi - a_lo)
        better = value < old.value[sl]
        if not better.any():
            return
        old.value[sl][better] = value[better]
        old.choice[sl][better] = tag
        old.pred_time[sl][better] = pred_t[better]
        v, c, pt, u_lo = old.value, old.choice, old.pred_time, a_lo
    else:
        u_lo, u_hi = min(a_lo, b_lo), max(a_hi, b_hi)
        v = np.full(u_hi - u_lo, np.inf)
        c = np.zeros(u_hi - u_lo, dtype=np.uint16)
        pt = np.full(u_hi - u_lo, -1, dtype=np.int64)
        v[a_lo - u_lo : a_hi - u_lo] = old.value
        c[a_lo - u_lo : a_hi - u_lo] = old.choice
        pt[a_lo - u_lo : a_hi - u_lo] = old.pred_time
        sl = slice(b_lo - u_lo, b_hi - u_lo)
        better = value < v[sl]
        v[sl][better] = value[better]
        c[sl][better] = tag
        pt[sl][better] = pred_t[better]
    m = int(np.argmin(v))
    first = int(np.argmax(np.isfinite(v)))
    old.lo = u_lo + first
    old.value, old.choice, old.pred_time = v[first : m + 1], c[first : m + 1], pt[first : m + 1]


def _backtrack(
    ch: _Chunk, history: list[dict[_Key, _State]], after: tuple[int, float] | None
) -> tuple[float, IntArray, FloatArray] | None:
    """Best final state (respecting ``after``) and the sequence and times that reach it."""
    best: tuple[float, _Key, int] | None = None
    for key, st in history[-1].items():
        v = st.value
        if after is not None:
            limit = int(np.floor(after[1] + 1e-9)) - int(ch.s[key[2], after[0]]) - st.lo
            if limit < 0:
                continue
            v = v[: limit + 1]
        i = int(np.argmin(v))
        if np.isfinite(v[i]) and (best is None or v[i] < best[0]):
            best = (float(v[i]), key, st.lo + i)
    if best is None:
        return None
    cost, key, t = best
    seq: list[int] = []
    times: list[float] = []
    for step in range(len(history) - 1, -1, -1):
        st = history[step][key]
        seq.append(key[2])
        times.append(float(t))
        if step == 0:
            break
        i = t - st.lo
        key = st.preds[int(st.choice[i])]
        t = int(st.pred_time[i])
    seq.reverse()
    times.reverse()
    return cost, np.asarray(seq, dtype=np.int64), np.asarray(times)


def improve_by_shifts(
    problem: LandingProblem,
    start: LandingSchedule,
    *,
    shifts: Sequence[int] = (2, 3, 4, 5),
    time_limit: float = 10.0,
    chunk: int = CHUNK,
    chunk_step: int = CHUNK_STEP,
) -> LandingSchedule:
    """Local search with the position-shift DP, runway by runway, for each ``k`` in ``shifts``.

    Args:
        problem: the landing problem; needs integral times (else ``start`` is returned).
        start: a feasible schedule; its runway assignment is kept.
        shifts: maximum position shifts tried in turn (each until it stops improving).
        time_limit: wall-clock budget [s].
        chunk: aircraft per DP run.
        chunk_step: shift between chunks [aircraft].

    Returns:
        A feasible schedule no worse than ``start``.
    """
    if not start.feasible or problem.n < 2 or not integral_times(problem):
        return start
    deadline = time.monotonic() + time_limit
    times, runway = start.times.copy(), start.runway.copy()
    best = start.cost
    for k in shifts:
        while time.monotonic() < deadline:
            before_pass = best
            for r in np.unique(runway):
                on_r = np.flatnonzero(runway == r)
                times, best = _sweep(
                    problem, times, runway, on_r, k, best, deadline, chunk, chunk_step
                )
            if best >= before_pass - _IMPROVEMENT:
                break
    return build_schedule(
        problem, times, runway, method="optimal", message="position-shift DP local search"
    )


def _sweep(
    problem: LandingProblem,
    times: FloatArray,
    runway: IntArray,
    on_r: IntArray,
    k: int,
    best: float,
    deadline: float,
    chunk: int,
    chunk_step: int,
) -> tuple[FloatArray, float]:
    """One pass of overlapping chunks over the aircraft of one runway."""
    m = int(on_r.shape[0])
    a = 0
    while a < m and time.monotonic() < deadline:
        order = on_r[np.lexsort((on_r, times[on_r]))]
        seg = order[a : a + chunk]
        before = (int(order[a - 1]), float(times[order[a - 1]])) if a > 0 else None
        after = (int(order[a + chunk]), float(times[order[a + chunk]])) if a + chunk < m else None
        share = float(np.sum(schedule_costs(problem, times)[seg]))
        if share > _IMPROVEMENT:
            e, lt = tightened_windows(problem, share)
            res = best_shifted_sequence(problem, seg, k, e, lt, before, after)
            if res is not None and res[0] < share - _IMPROVEMENT:
                cand = times.copy()
                cand[res[1]] = res[2]
                sched = build_schedule(problem, cand, runway, method="optimal")
                if not sched.feasible:
                    # separations beyond consecutive aircraft (no triangle inequality): re-time
                    # the DP's order over all pairs
                    x = optimal_times(problem, cand, runway)
                    if x is not None:
                        sched = build_schedule(problem, np.round(x), runway, method="optimal")
                        if not sched.feasible:
                            sched = build_schedule(problem, x, runway, method="optimal")
                if sched.feasible and sched.cost < best - _IMPROVEMENT:
                    times, best = sched.times.copy(), sched.cost
        if a + chunk >= m:
            break
        a += chunk_step
    return times, best
