"""Landing times for a given landing sequence: greedy timing and the optimal-timing LP.

Once the order (and runway) of every aircraft is fixed, the remaining problem is a linear
programme (Beasley et al. 2000 §3, the "LP for a given sequence" used by their heuristic):
minimise ``sum g_i alpha_i + h_i beta_i`` subject to ``x_j - x_i >= S_ij`` for every ordered pair
on the same runway and ``E_i <= x_i <= L_i``. We solve it with HiGHS rather than by hand because
all-pairs separation (no triangle inequality) breaks the simple forward-pass solutions.
"""

from __future__ import annotations

from collections.abc import Sequence

import highspy
import numpy as np

from planner.scheduling.problem import FloatArray, IntArray, LandingProblem


def greedy_times(
    problem: LandingProblem,
    order: Sequence[int] | IntArray,
    *,
    choose_runway: bool = True,
    runway: IntArray | None = None,
) -> tuple[FloatArray, IntArray]:
    """Land aircraft in ``order``, each as close after its target as separation allows.

    Each aircraft lands at ``max(T_j, max_i x_i + S_ij)`` over the aircraft ``i`` already placed
    on its runway (all pairs, not only the previous one). With ``choose_runway`` the runway with
    the lowest resulting cost (then time) is picked; otherwise ``runway`` is used as given.

    Returns:
        (times [s], runway index) in problem order. A time may exceed ``L_j``: the caller
        checks feasibility (the live scheduler turns that excess into holding delay).
    """
    n = problem.n
    r_count = problem.n_runways
    times = np.full(n, np.nan)
    rw = np.zeros(n, dtype=np.int64)
    placed: list[list[int]] = [[] for _ in range(r_count)]
    s = problem.separation
    for j in order:
        j = int(j)
        cand = [r for r in range(r_count)] if choose_runway else [int(runway[j])]  # type: ignore[index]
        best_r, best_t, best_c = cand[0], np.inf, np.inf
        for r in cand:
            idx = placed[r]
            t = problem.target[j]
            if idx:
                t = max(t, float(np.max(times[idx] + s[idx, j])))
            c = problem.cost_late[j] * (t - problem.target[j])
            if c < best_c - 1e-12 or (abs(c - best_c) <= 1e-12 and t < best_t):
                best_r, best_t, best_c = r, t, c
        times[j] = best_t
        rw[j] = best_r
        placed[best_r].append(j)
    return times, rw


def optimal_times(
    problem: LandingProblem, times: FloatArray, runway: IntArray
) -> FloatArray | None:
    """Cheapest landing times that keep the sequence implied by ``times`` on each runway.

    Solves the fixed-sequence LP of Beasley et al. (2000) §3 with HiGHS. Only pairs whose
    separation can bind (``L_i + S_ij > E_j``) get a row.

    Args:
        problem: the landing problem.
        times: any landing times [s] giving the order on each runway.
        runway: runway index per aircraft.

    Returns:
        Times [s], or None when the LP is infeasible (the sequence cannot fit the windows).
    """
    n = problem.n
    e, t, lt = problem.earliest, problem.target, problem.latest
    s = problem.separation
    rows_i: list[int] = []
    rows_j: list[int] = []
    for r in range(problem.n_runways):
        idx = np.flatnonzero(runway == r)
        seq = idx[np.lexsort((idx, times[idx]))]
        m = seq.shape[0]
        if m < 2:
            continue
        a, b = np.triu_indices(m, k=1)
        li, fj = seq[a], seq[b]
        binds = lt[li] + s[li, fj] > e[fj]
        rows_i.extend(li[binds].tolist())
        rows_j.extend(fj[binds].tolist())
    # Columns: x (n), alpha (n), beta (n).  Rows: x + alpha - beta = T; x_j - x_i >= S_ij.
    h = highspy.Highs()  # type: ignore[no-untyped-call]  # highspy ships no stubs
    h.setOptionValue("output_flag", False)
    h.setOptionValue("threads", 1)
    inf = highspy.kHighsInf
    lower = np.concatenate([e, np.zeros(n), np.zeros(n)])
    upper = np.concatenate([lt, np.maximum(t - e, 0.0), np.maximum(lt - t, 0.0)])
    cost = np.concatenate([np.zeros(n), problem.cost_early, problem.cost_late])
    h.addVars(3 * n, lower, upper)
    h.changeColsCost(3 * n, np.arange(3 * n, dtype=np.int32), cost)
    ar = np.arange(n, dtype=np.int32)
    starts = np.arange(0, 3 * n, 3, dtype=np.int32)
    index = np.stack([ar, ar + n, ar + 2 * n], axis=1).reshape(-1).astype(np.int32)
    value = np.tile(np.array([1.0, 1.0, -1.0]), n)
    h.addRows(n, t, t, index.size, starts, index, value)
    k = len(rows_i)
    if k:
        ii = np.asarray(rows_i, dtype=np.int32)
        jj = np.asarray(rows_j, dtype=np.int32)
        sep = s[ii, jj]
        starts2 = np.arange(0, 2 * k, 2, dtype=np.int32)
        index2 = np.stack([jj, ii], axis=1).reshape(-1).astype(np.int32)
        value2 = np.tile(np.array([1.0, -1.0]), k)
        h.addRows(k, sep, np.full(k, inf), index2.size, starts2, index2, value2)
    h.run()
    if h.getModelStatus() != highspy.HighsModelStatus.kOptimal:
        return None
    x = np.asarray(h.getSolution().col_value[:n], dtype=np.float64)
    return np.clip(x, e, lt)
