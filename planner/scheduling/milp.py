"""Exact landing schedule: the Beasley et al. (2000) mixed-integer programme, solved by HiGHS.

Formulation (Beasley, Krishnamoorthy, Sharaiha & Abramson 2000, §2-§4), for aircraft pairs
``i < j``:

- ``W``: windows far apart (``L_i + S_ij <= E_j``): ``i`` first, separation automatic, no row.
- ``V``: ``L_i < E_j`` but separation can bind: ``i`` first for sure, ``x_j - x_i >= S_ij``
  (eq. 12); with several runways ``x_j - x_i >= S_ij z_ij`` (eq. 31).
- ``U``: overlapping windows: an order binary ``d_ij`` (``d_ij = 1``: ``i`` first; ``d_ji`` is
  ``1 - d_ij``, eq. 5) and the tight big-M rows of eq. 14 / eq. 32 with
  ``M = L_i + S_ij - E_j``. When one order is impossible (``E_j + S_ji > L_i``) the order is
  fixed (single runway), or that order is forbidden on a shared runway (``z_ij <= d_ij``).

Several runways: ``g_ir`` (aircraft on runway r, eq. 26-27), ``z_ij >= g_ir + g_jr - 1``
(eq. 29). Runways are identical, so the symmetry is broken by letting the q-th aircraft in
target order use only runways ``0..q``.

Objective eq. 23: ``sum g_i alpha_i + h_i beta_i`` with ``x_i = T_i - alpha_i + beta_i``.
A start solution (e.g. from CPS) seeds HiGHS so a time limit still returns a good incumbent.
"""

from __future__ import annotations

import highspy
import numpy as np

from planner.scheduling.problem import (
    FloatArray,
    IntArray,
    LandingProblem,
    LandingSchedule,
    build_schedule,
)


def tightened_windows(
    problem: LandingProblem, upper_bound: float | None
) -> tuple[FloatArray, FloatArray]:
    """Landing windows shrunk by an upper bound on the cost (Beasley et al. 2000 §3.2).

    A schedule costing at most ``Z`` cannot land ``i`` more than ``Z / g_i`` early or
    ``Z / h_i`` late (every other term is non-negative), so ``E_i' = max(E_i, T_i - Z/g_i)`` and
    ``L_i' = min(L_i, T_i + Z/h_i)``. Smaller windows mean fewer overlapping pairs and smaller
    big-M coefficients; optimal solutions are untouched.

    Args:
        problem: the landing problem.
        upper_bound: cost of a known feasible schedule, or None for the original windows.

    Returns:
        (earliest [s], latest [s]).
    """
    e, t, lt = problem.earliest, problem.target, problem.latest
    if upper_bound is None:
        return e.copy(), lt.copy()
    z = upper_bound * (1.0 + 1e-9) + 1e-6  # keep the bound's own schedule strictly inside
    with np.errstate(divide="ignore"):
        early = np.where(problem.cost_early > 0, z / problem.cost_early, np.inf)
        late = np.where(problem.cost_late > 0, z / problem.cost_late, np.inf)
    return np.maximum(e, t - early), np.minimum(lt, t + late)


def _pair_sets(
    problem: LandingProblem, e: FloatArray, lt: FloatArray
) -> tuple[IntArray, IntArray, IntArray, IntArray]:
    """Pairs (i, j) with i leading for sure and separation binding (V), and overlapping (U).

    ``e``, ``lt`` are the (possibly tightened) windows [s]. V pairs are returned oriented
    (leader, follower); U pairs with ``i < j`` by index.
    """
    s = problem.separation
    n = problem.n
    i, j = np.triu_indices(n, k=1)
    i_first = lt[i] < e[j]
    j_first = lt[j] < e[i]
    u = ~(i_first | j_first)
    v_ij = i_first & (lt[i] + s[i, j] > e[j])
    v_ji = j_first & (lt[j] + s[j, i] > e[i])
    v_lead = np.concatenate([i[v_ij], j[v_ji]])
    v_follow = np.concatenate([j[v_ij], i[v_ji]])
    return v_lead, v_follow, i[u], j[u]


def interchangeable_first(problem: LandingProblem, ui: IntArray, uj: IntArray) -> FloatArray:
    """For pairs (ui, uj): +1 if ``ui`` may be assumed first, -1 if ``uj`` may, 0 otherwise.

    Two aircraft of the same separation class (identical rows and columns of ``S`` apart from
    their own pair, ``S_ij = S_ji``) with equal costs ``g``, ``h`` can swap landing slots: the
    swap keeps every separation and window when ``T_a <= T_b``, ``E_a <= E_b``, ``L_a <= L_b``,
    and does not raise the cost because ``phi(x - T)`` with convex ``phi`` is submodular. So some
    optimal schedule lands ``a`` first, and fixing that order removes the symmetry that makes
    the OR-Library instances with few wake classes (airland4, 5) slow for branch and bound.
    (A symmetry-breaking rule of our own, not in Beasley et al. 2000.)
    """
    s, e, t, lt = problem.separation, problem.earliest, problem.target, problem.latest
    g, h = problem.cost_early, problem.cost_late
    out = np.zeros(ui.shape[0])
    n = problem.n
    cand = np.flatnonzero((g[ui] == g[uj]) & (h[ui] == h[uj]) & (s[ui, uj] == s[uj, ui]))
    keep = np.ones(n, dtype=bool)
    for q in cand:
        i, j = int(ui[q]), int(uj[q])
        keep[[i, j]] = False
        same = np.array_equal(s[i, keep], s[j, keep]) and np.array_equal(s[keep, i], s[keep, j])
        keep[[i, j]] = True
        if not same:
            continue
        if t[i] <= t[j] and e[i] <= e[j] and lt[i] <= lt[j]:
            out[q] = 1.0
        elif t[j] <= t[i] and e[j] <= e[i] and lt[j] <= lt[i]:
            out[q] = -1.0
    return out


class _Model:
    """Column/row builder for a HiGHS model (kept tiny: a CSR row store)."""

    def __init__(self) -> None:
        self.lower: list[float] = []
        self.upper: list[float] = []
        self.cost: list[float] = []
        self.integer: list[bool] = []
        self.row_lo: list[float] = []
        self.row_hi: list[float] = []
        self.starts: list[int] = []
        self.index: list[int] = []
        self.value: list[float] = []

    def cols(self, lo: FloatArray, hi: FloatArray, cost: FloatArray, integer: bool) -> int:
        first = len(self.lower)
        self.lower.extend(lo.tolist())
        self.upper.extend(hi.tolist())
        self.cost.extend(cost.tolist())
        self.integer.extend([integer] * lo.shape[0])
        return first

    def rows(
        self, lo: FloatArray, hi: FloatArray, cols: list[IntArray], coef: list[FloatArray]
    ) -> None:
        # one row per element of lo; cols/coef are per-term arrays of the same length
        m = lo.shape[0]
        if m == 0:
            return
        idx = np.stack(cols, axis=1)
        val = np.stack(coef, axis=1)
        base = len(self.index)
        width = idx.shape[1]
        self.starts.extend((base + width * np.arange(m)).tolist())
        self.index.extend(idx.reshape(-1).tolist())
        self.value.extend(val.reshape(-1).tolist())
        self.row_lo.extend(lo.tolist())
        self.row_hi.extend(hi.tolist())

    def highs(self) -> highspy.Highs:
        h = highspy.Highs()  # type: ignore[no-untyped-call]  # highspy ships no stubs
        h.setOptionValue("output_flag", False)
        n = len(self.lower)
        h.addVars(n, np.asarray(self.lower), np.asarray(self.upper))
        h.changeColsCost(n, np.arange(n, dtype=np.int32), np.asarray(self.cost))
        ints = np.flatnonzero(np.asarray(self.integer)).astype(np.int32)
        if ints.size:
            h.changeColsIntegrality(
                ints.size, ints, np.full(ints.size, highspy.HighsVarType.kInteger)
            )
        m = len(self.row_lo)
        if m:
            h.addRows(
                m,
                np.asarray(self.row_lo),
                np.asarray(self.row_hi),
                len(self.index),
                np.asarray(self.starts, dtype=np.int32),
                np.asarray(self.index, dtype=np.int32),
                np.asarray(self.value),
            )
        return h


def solve_milp(
    problem: LandingProblem,
    *,
    time_limit: float = 10.0,
    start: LandingSchedule | None = None,
    threads: int = 1,
) -> LandingSchedule:
    """Minimum-cost landing times and runways (Beasley et al. 2000 MILP) with HiGHS.

    Args:
        problem: the landing problem (1 or more runways).
        time_limit: wall-clock limit for HiGHS [s]; the best solution found is returned.
        start: a feasible schedule to seed the search (its times and runways); when it is
            better than what HiGHS finds in the limit, it is returned.
        threads: HiGHS threads.

    Returns:
        The schedule with ``optimal`` True when HiGHS proved optimality (gap 0 to its absolute
        tolerance) and ``gap`` the relative MIP gap otherwise.
    """
    n = problem.n
    r_count = min(problem.n_runways, max(n, 1))
    if n == 0:
        return build_schedule(
            problem,
            np.zeros(0),
            np.zeros(0, dtype=np.int64),
            method="optimal",
            optimal=True,
            gap=0.0,
        )
    t, s = problem.target, problem.separation
    e, lt = tightened_windows(problem, start.cost if start is not None and start.feasible else None)
    v_lead, v_follow, ui, uj = _pair_sets(problem, e, lt)
    multi = r_count > 1
    mdl = _Model()
    ar = np.arange(n)
    x0 = mdl.cols(e, lt, np.zeros(n), False)
    a0 = mdl.cols(np.zeros(n), np.maximum(t - e, 0.0), problem.cost_early, False)
    b0 = mdl.cols(np.zeros(n), np.maximum(lt - t, 0.0), problem.cost_late, False)
    one = np.ones(n)
    mdl.rows(t, t, [x0 + ar, a0 + ar, b0 + ar], [one, one, -one])  # x = T - alpha + beta
    inf = highspy.kHighsInf

    # Order binaries on U pairs, fixed where one order is impossible on a single runway.
    nu = ui.shape[0]
    j_cannot_lead = e[uj] + s[uj, ui] > lt[ui]
    i_cannot_lead = e[ui] + s[ui, uj] > lt[uj]
    d_lo = np.zeros(nu)
    d_hi = np.ones(nu)
    if not multi:
        d_lo[j_cannot_lead] = 1.0
        d_hi[i_cannot_lead] = 0.0
    swap = interchangeable_first(problem, ui, uj)
    d_lo[swap > 0] = 1.0
    d_hi[swap < 0] = 0.0
    if np.any(d_lo > d_hi):
        # contradictory fixings can only come from the window/separation rule: no schedule
        d_lo, d_hi = np.minimum(d_lo, d_hi), np.maximum(d_lo, d_hi)
    d0 = mdl.cols(d_lo, d_hi, np.zeros(nu), True)
    du = d0 + np.arange(nu)
    m_ij = lt[ui] + s[ui, uj] - e[uj]
    m_ji = lt[uj] + s[uj, ui] - e[ui]
    xi, xj = x0 + ui, x0 + uj
    nv = v_lead.shape[0]

    if not multi:
        # V: x_f - x_l >= S_lf
        mdl.rows(
            s[v_lead, v_follow],
            np.full(nv, inf),
            [x0 + v_follow, x0 + v_lead],
            [np.ones(nv), -np.ones(nv)],
        )
        # U, eq. 14: x_j - x_i - M_ij d >= -M_ij + S_ij ; x_i - x_j + M_ji d >= S_ji
        ones_u = np.ones(nu)
        mdl.rows(s[ui, uj] - m_ij, np.full(nu, inf), [xj, xi, du], [ones_u, -ones_u, -m_ij])
        mdl.rows(s[uj, ui], np.full(nu, inf), [xi, xj, du], [ones_u, -ones_u, m_ji])
    else:
        # runway assignment with symmetry breaking by target order
        rank = np.empty(n, dtype=np.int64)
        rank[np.lexsort((ar, t))] = ar
        g_hi = (np.arange(r_count)[None, :] <= rank[:, None]).astype(np.float64).reshape(-1)
        g0 = mdl.cols(np.zeros(n * r_count), g_hi, np.zeros(n * r_count), True)

        def gcol(i: IntArray, r: int) -> IntArray:
            return g0 + i * r_count + r

        mdl.rows(one, one, [gcol(ar, r) for r in range(r_count)], [one] * r_count)
        # same-runway binaries for V and U pairs
        zl = np.concatenate([v_lead, ui])
        zf = np.concatenate([v_follow, uj])
        nz = zl.shape[0]
        z0 = mdl.cols(np.zeros(nz), np.ones(nz), np.zeros(nz), True)
        zc = z0 + np.arange(nz)
        ones_z = np.ones(nz)
        for r in range(r_count):
            mdl.rows(
                np.full(nz, -inf), ones_z, [gcol(zl, r), gcol(zf, r), zc], [ones_z, ones_z, -ones_z]
            )
        zv, zu = zc[:nv], zc[nv:]
        ones_v = np.ones(nv)
        # V, eq. 31: x_f - x_l - S z >= 0
        mdl.rows(
            np.zeros(nv),
            np.full(nv, inf),
            [x0 + v_follow, x0 + v_lead, zv],
            [ones_v, -ones_v, -s[v_lead, v_follow]],
        )
        ones_u = np.ones(nu)
        # U, eq. 32: x_j - x_i - S_ij z - M_ij d >= -M_ij ; x_i - x_j - S_ji z + M_ji d >= 0
        mdl.rows(-m_ij, np.full(nu, inf), [xj, xi, zu, du], [ones_u, -ones_u, -s[ui, uj], -m_ij])
        mdl.rows(
            np.zeros(nu), np.full(nu, inf), [xi, xj, zu, du], [ones_u, -ones_u, -s[uj, ui], m_ji]
        )
        # An impossible order may still happen on different runways: forbid only the shared one.
        fj = np.flatnonzero(j_cannot_lead)  # j first & same runway impossible: z - d <= 0
        mdl.rows(
            np.full(fj.size, -inf),
            np.zeros(fj.size),
            [zu[fj], du[fj]],
            [np.ones(fj.size), -np.ones(fj.size)],
        )
        fi = np.flatnonzero(i_cannot_lead)  # i first & same runway impossible: z + d <= 1
        mdl.rows(
            np.full(fi.size, -inf),
            np.ones(fi.size),
            [zu[fi], du[fi]],
            [np.ones(fi.size), np.ones(fi.size)],
        )

    h = mdl.highs()
    h.setOptionValue("time_limit", float(time_limit))
    h.setOptionValue("threads", int(threads))
    h.setOptionValue("mip_rel_gap", 0.0)
    h.setOptionValue("mip_abs_gap", 1e-6)
    if start is not None and start.feasible:
        sol = _start_vector(
            problem,
            start,
            len(mdl.lower),
            x0,
            a0,
            b0,
            du,
            ui,
            uj,
            r_count,
            locals().get("g0"),
            locals().get("zc"),
            locals().get("zl"),
            locals().get("zf"),
        )
        hs = highspy.HighsSolution()
        hs.col_value = sol.tolist()
        hs.value_valid = True
        h.setSolution(hs)
    h.run()
    status = h.getModelStatus()
    info = h.getInfo()
    has_sol = info.primal_solution_status == 2  # kSolutionStatusFeasible
    proven = status == highspy.HighsModelStatus.kOptimal
    message = h.modelStatusToString(status)
    if has_sol:
        col = np.asarray(h.getSolution().col_value)
        times = np.clip(col[x0 : x0 + n], e, lt)
        if multi:
            gv = col[g0 : g0 + n * r_count].reshape(n, r_count)
            runway = np.argmax(gv, axis=1).astype(np.int64)
        else:
            runway = np.zeros(n, dtype=np.int64)
        gap = 0.0 if proven else float(info.mip_gap)
        result = build_schedule(
            problem, times, runway, method="optimal", optimal=proven, gap=gap, message=message
        )
        if start is None or not start.feasible or result.cost <= start.cost + 1e-9:
            return result
    if start is not None:
        return build_schedule(
            problem,
            start.times,
            start.runway,
            method="optimal",
            optimal=False,
            gap=None,
            message=message + " (start kept)",
        )
    return build_schedule(
        problem,
        t.copy(),
        np.zeros(n, dtype=np.int64),
        method="optimal",
        optimal=False,
        gap=None,
        message=message + " (no solution found)",
    )


def _start_vector(
    problem: LandingProblem,
    start: LandingSchedule,
    n_cols: int,
    x0: int,
    a0: int,
    b0: int,
    du: IntArray,
    ui: IntArray,
    uj: IntArray,
    r_count: int,
    g0: int | None,
    zc: IntArray | None,
    zl: IntArray | None,
    zf: IntArray | None,
) -> FloatArray:
    """Column values of a start schedule for HiGHS' ``setSolution`` (MIP start)."""
    n = problem.n
    x = start.times
    col = np.zeros(n_cols)
    col[x0 : x0 + n] = x
    col[a0 : a0 + n] = np.maximum(problem.target - x, 0.0)
    col[b0 : b0 + n] = np.maximum(x - problem.target, 0.0)
    col[du] = ((x[ui] < x[uj]) | ((x[ui] == x[uj]) & (ui < uj))).astype(np.float64)
    if g0 is not None and zc is not None and zl is not None and zf is not None:
        # relabel runways by first use in target order so the start obeys symmetry breaking
        order = np.lexsort((np.arange(n), problem.target))
        relabel: dict[int, int] = {}
        for i in order:
            relabel.setdefault(int(start.runway[i]), len(relabel))
        rw = np.array([relabel[int(r)] for r in start.runway])
        col[g0 + np.arange(n) * r_count + rw] = 1.0
        col[zc] = (rw[zl] == rw[zf]).astype(np.float64)
    return col
