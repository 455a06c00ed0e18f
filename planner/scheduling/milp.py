"""Exact landing schedule: the Beasley et al. (2000) mixed-integer programme, solved by HiGHS.

Formulation (Beasley, Krishnamoorthy, Sharaiha & Abramson 2000, §2-§4), for aircraft pairs
``i < j`` (sets from :func:`planner.scheduling.bounds.interacting_pairs`):

- ``W``: windows far apart (``L_i + S_ij <= E_j``): ``i`` first, separation automatic, no row.
- ``V``: ``L_i < E_j`` but separation can bind: ``i`` first for sure, ``x_j - x_i >= S_ij``
  (eq. 12); with several runways ``x_j - x_i >= S_ij z_ij`` (eq. 31).
- ``U``: overlapping windows: an order binary ``d_ij`` (``d_ij = 1``: ``i`` first; ``d_ji`` is
  ``1 - d_ij``, eq. 5) and the tight big-M rows of eq. 14 / eq. 32 with
  ``M = L_i + S_ij - E_j``.

Several runways: ``g_ir`` (aircraft on runway r, eq. 26-27), ``z_ij >= g_ir + g_jr - 1``
(eq. 29). Runways are identical, so the symmetry is broken by letting the q-th aircraft in
target order use only runways ``0..q``. Objective eq. 23: ``sum g_i alpha_i + h_i beta_i`` with
``x_i = T_i - alpha_i + beta_i``.

Given a feasible start of cost ``Z`` the model is reduced to the schedules that can beat it
(each reduction keeps at least one optimal schedule, see :mod:`planner.scheduling.bounds`):
windows shrunk by ``Z`` (Beasley 2000 §3.2) and rounded to integers when the data are integral;
pair orders impossible by window or costing more than ``Z`` on their own fixed (one runway) or
forbidden on a shared runway; interchangeable aircraft ordered; optional *subset bounds*
``sum_{i in G} (g_i alpha_i + h_i beta_i) >= LB_G`` (lower bounds of sub-problems, computed by
:mod:`planner.scheduling.exact`) added as rows. With integral data the optimum is a multiple of
the cost granularity ``q``, so a gap below ``q`` is a proof.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import highspy
import numpy as np
from numpy.typing import NDArray

from planner.scheduling.bounds import (
    cost_granularity,
    integral_times,
    interacting_pairs,
    is_integral,
    pair_lower_bounds,
)
from planner.scheduling.bounds import tightened_windows as tightened_windows
from planner.scheduling.problem import (
    FloatArray,
    IntArray,
    LandingProblem,
    LandingSchedule,
    build_schedule,
)
from planner.scheduling.timing import optimal_times

BoolArray = NDArray[np.bool_]

# A lower bound on a sub-problem, used as a row ``cost(members) >= bound`` [cost].
SubsetBound = tuple[IntArray, float]

# HiGHS' sub-MIP heuristics (RINS/RENS, ...) cost most of the run time on these models while the
# incumbent usually comes from the LNS already (airland8: 10 s with them, 1 s without).
_SUB_MIP_HEURISTICS = (
    "mip_heuristic_run_rins",
    "mip_heuristic_run_rens",
    "mip_heuristic_run_root_reduced_cost",
    "mip_heuristic_run_feasibility_jump",
)


@dataclass(frozen=True)
class MilpOutcome:
    """A MILP run: the schedule and the proven lower bound on the optimum [cost]."""

    schedule: LandingSchedule
    lower_bound: float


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

    def sparse_row(self, lo: float, hi: float, cols: IntArray, coef: FloatArray) -> None:
        self.starts.append(len(self.index))
        self.index.extend(cols.tolist())
        self.value.extend(coef.tolist())
        self.row_lo.append(lo)
        self.row_hi.append(hi)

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


@dataclass
class _Layout:
    """Where each variable family starts in the column vector."""

    x0: int
    a0: int
    b0: int
    du: IntArray
    ui: IntArray
    uj: IntArray
    g0: int | None = None
    zc: IntArray | None = None
    zl: IntArray | None = None
    zf: IntArray | None = None


def retime(
    problem: LandingProblem, times: FloatArray, runway: IntArray, *, integral: bool
) -> FloatArray | None:
    """Times of the fixed-sequence LP for the order in ``times`` (Beasley 2000 §3).

    A MILP solution satisfies its big-M rows only to HiGHS' tolerances (an order binary at
    ``1 - 5e-7`` times ``M = 1000`` leaves 5e-4 s of overlap); the LP over the same sequence
    has exact difference constraints and, with integral data, an integral optimal vertex.
    """
    x = optimal_times(problem, times, runway)
    if x is None:
        return None
    if integral:
        r = np.round(x)
        if not build_schedule(problem, r, runway, method="").feasible:
            return x
        return r
    return x


def _canonical(
    problem: LandingProblem, start: LandingSchedule, ui: IntArray, uj: IntArray, swap: FloatArray
) -> LandingSchedule:
    """Swap interchangeable aircraft of a start so that it obeys the fixed orders of ``swap``.

    Exchanging the slots (time and runway) of two interchangeable aircraft keeps feasibility and
    never raises the cost (see :func:`interchangeable_first`); the start then satisfies the
    fixings and stays a valid MIP start. A few passes suffice in practice; fixings the result
    still violates are dropped by :func:`_consistent_swaps`.
    """
    fixed = np.flatnonzero(swap != 0)
    if fixed.size == 0:
        return start
    first = np.where(swap[fixed] > 0, ui[fixed], uj[fixed])
    second = np.where(swap[fixed] > 0, uj[fixed], ui[fixed])
    x, rw = start.times.copy(), start.runway.copy()
    for _ in range(8):
        bad = np.flatnonzero(x[second] < x[first])
        if bad.size == 0:
            break
        for k in bad:
            a, b = int(first[k]), int(second[k])
            if x[b] < x[a]:
                x[a], x[b] = x[b], x[a]
                rw[a], rw[b] = rw[b], rw[a]
    cand = build_schedule(problem, x, rw, method=start.method, message=start.message)
    if cand.feasible and cand.cost <= start.cost + 1e-9:
        return cand
    return start


def solve_milp(
    problem: LandingProblem,
    *,
    time_limit: float = 10.0,
    start: LandingSchedule | None = None,
    threads: int = 1,
    subset_bounds: Sequence[SubsetBound] = (),
    fixed_runway: IntArray | None = None,
    heuristics: bool = True,
) -> LandingSchedule:
    """Minimum-cost landing times and runways (Beasley et al. 2000 MILP) with HiGHS.

    Args:
        problem: the landing problem (1 or more runways).
        time_limit: wall-clock limit for HiGHS [s]; the best solution found is returned.
        start: a feasible schedule to seed the search (its times and runways); its cost shrinks
            the model (module docstring) and it is returned when HiGHS finds nothing better.
        threads: HiGHS threads.
        subset_bounds: ``(members, LB)`` rows, valid for every schedule cheaper than ``start``.
        fixed_runway: runway per aircraft, ``-1`` where free (used by the neighbourhood search
            to pin aircraft outside its window); disables the runway symmetry breaking.
        heuristics: run HiGHS' sub-MIP heuristics (off when the start is already very good and
            only a proof is wanted).

    Returns:
        The schedule with ``optimal`` True when optimality is proven and ``gap`` the relative
        gap to the proven lower bound otherwise.
    """
    return solve_milp_bound(
        problem,
        time_limit=time_limit,
        start=start,
        threads=threads,
        subset_bounds=subset_bounds,
        fixed_runway=fixed_runway,
        heuristics=heuristics,
    ).schedule


def solve_milp_bound(
    problem: LandingProblem,
    *,
    time_limit: float = 10.0,
    start: LandingSchedule | None = None,
    threads: int = 1,
    subset_bounds: Sequence[SubsetBound] = (),
    fixed_runway: IntArray | None = None,
    heuristics: bool = True,
) -> MilpOutcome:
    """:func:`solve_milp`, also returning the proven lower bound [cost] on the optimum."""
    n = problem.n
    if n == 0:
        empty = build_schedule(
            problem,
            np.zeros(0),
            np.zeros(0, dtype=np.int64),
            method="optimal",
            optimal=True,
            gap=0.0,
        )
        return MilpOutcome(empty, 0.0)
    integral = integral_times(problem)
    if start is not None and start.feasible:
        start = _integral_start(problem, start, integral)
    z_ub = start.cost if start is not None and start.feasible else None
    if start is not None and z_ub is not None and z_ub <= 0.0:
        # costs are non-negative: a zero-cost schedule is optimal
        done = build_schedule(
            problem, start.times, start.runway, method="optimal", optimal=True, gap=0.0
        )
        return MilpOutcome(done, 0.0)
    if start is not None and z_ub is not None and not is_integral(start.times):
        integral = False  # rounded windows could cut the (fractional) start off
    e, lt = tightened_windows(problem, z_ub, integral=integral)
    mdl, lay, start = _build(problem, e, lt, z_ub, fixed_runway, subset_bounds, start)
    h = mdl.highs()
    q = cost_granularity(problem) if integral else 0.0
    h.setOptionValue("time_limit", max(float(time_limit), 0.01))
    h.setOptionValue("threads", int(threads))
    h.setOptionValue("mip_rel_gap", 0.0)
    # every integral schedule costs a multiple of q, so closing the gap to below q proves it
    abs_gap = max(0.999 * q, 1e-6)
    h.setOptionValue("mip_abs_gap", abs_gap)
    if not heuristics:
        h.setOptionValue("mip_heuristic_effort", 0.0)
        for name in _SUB_MIP_HEURISTICS:
            h.setOptionValue(name, False)
    if start is not None and z_ub is not None:
        hs = highspy.HighsSolution()
        hs.col_value = _start_vector(problem, start, len(mdl.lower), lay, fixed_runway).tolist()
        hs.value_valid = True
        h.setSolution(hs)
    h.run()
    return _outcome(problem, h, lay, e, lt, start, integral, q, abs_gap)


def _integral_start(
    problem: LandingProblem, start: LandingSchedule, integral: bool
) -> LandingSchedule:
    """The start re-timed by the fixed-sequence LP (integral when the data are)."""
    x = retime(problem, start.times, start.runway, integral=integral)
    if x is None:
        return start
    cand = build_schedule(problem, x, start.runway, method=start.method, message=start.message)
    if cand.feasible and cand.cost <= start.cost + 1e-9:
        return cand
    return start


def _build(
    problem: LandingProblem,
    e: FloatArray,
    lt: FloatArray,
    z_ub: float | None,
    fixed_runway: IntArray | None,
    subset_bounds: Sequence[SubsetBound],
    start: LandingSchedule | None,
) -> tuple[_Model, _Layout, LandingSchedule | None]:
    """The reduced Beasley model; also returns the start made consistent with its fixings."""
    n = problem.n
    r_count = min(problem.n_runways, n)
    t, s = problem.target, problem.separation
    v_lead, v_follow, ui, uj = interacting_pairs(problem, e, lt)
    multi = r_count > 1
    mdl = _Model()
    ar = np.arange(n)
    x0 = mdl.cols(e, lt, np.zeros(n), False)
    a0 = mdl.cols(np.zeros(n), np.maximum(t - e, 0.0), problem.cost_early, False)
    b0 = mdl.cols(np.zeros(n), np.maximum(lt - t, 0.0), problem.cost_late, False)
    one = np.ones(n)
    mdl.rows(t, t, [x0 + ar, a0 + ar, b0 + ar], [one, one, -one])  # x = T - alpha + beta
    inf = highspy.kHighsInf

    # Which orders are impossible on a shared runway: by the windows, or because the pair alone
    # would cost more than the start (then no schedule cheaper than the start uses that order).
    nu = ui.shape[0]
    j_cannot_lead = e[uj] + s[uj, ui] > lt[ui]
    i_cannot_lead = e[ui] + s[ui, uj] > lt[uj]
    if z_ub is not None:
        cut = z_ub * (1.0 + 1e-9) + 1e-6
        j_cannot_lead |= pair_lower_bounds(problem, e, lt, uj, ui) > cut
        i_cannot_lead |= pair_lower_bounds(problem, e, lt, ui, uj) > cut
    d_lo = np.zeros(nu)
    d_hi = np.ones(nu)
    if not multi:
        # both orders impossible cannot happen below a feasible start; keep the model sane
        both = j_cannot_lead & i_cannot_lead
        d_lo[j_cannot_lead & ~both] = 1.0
        d_hi[i_cannot_lead & ~both] = 0.0
    swap = interchangeable_first(problem, ui, uj)
    if start is not None and z_ub is not None:
        start = _canonical(problem, start, ui, uj, swap)
        swap = _consistent_swaps(start, ui, uj, swap)
    d_lo[swap > 0] = 1.0
    d_hi[swap < 0] = 0.0
    d_lo, d_hi = np.minimum(d_lo, d_hi), np.maximum(d_lo, d_hi)
    d0 = mdl.cols(d_lo, d_hi, np.zeros(nu), True)
    du = d0 + np.arange(nu)
    lay = _Layout(x0, a0, b0, du, ui, uj)
    m_ij = lt[ui] + s[ui, uj] - e[uj]
    m_ji = lt[uj] + s[uj, ui] - e[ui]
    xi, xj = x0 + ui, x0 + uj
    nv = v_lead.shape[0]
    ones_u = np.ones(nu)

    if not multi:
        # V: x_f - x_l >= S_lf
        mdl.rows(
            s[v_lead, v_follow],
            np.full(nv, inf),
            [x0 + v_follow, x0 + v_lead],
            [np.ones(nv), -np.ones(nv)],
        )
        # U, eq. 14: x_j - x_i - M_ij d >= -M_ij + S_ij ; x_i - x_j + M_ji d >= S_ji
        mdl.rows(s[ui, uj] - m_ij, np.full(nu, inf), [xj, xi, du], [ones_u, -ones_u, -m_ij])
        mdl.rows(s[uj, ui], np.full(nu, inf), [xi, xj, du], [ones_u, -ones_u, m_ji])
    else:
        _multi_runway_rows(
            problem,
            mdl,
            lay,
            e,
            lt,
            z_ub,
            v_lead,
            v_follow,
            j_cannot_lead,
            i_cannot_lead,
            fixed_runway,
            r_count,
        )
    for members, bound in subset_bounds:
        mdl.sparse_row(
            float(bound),
            inf,
            np.concatenate([a0 + members, b0 + members]),
            np.concatenate([problem.cost_early[members], problem.cost_late[members]]),
        )
    return mdl, lay, start


def _multi_runway_rows(
    problem: LandingProblem,
    mdl: _Model,
    lay: _Layout,
    e: FloatArray,
    lt: FloatArray,
    z_ub: float | None,
    v_lead: IntArray,
    v_follow: IntArray,
    j_cannot_lead: BoolArray,
    i_cannot_lead: BoolArray,
    fixed_runway: IntArray | None,
    r_count: int,
) -> None:
    """Runway assignment, same-runway binaries and eq. 31-32 rows (Beasley 2000 §5)."""
    n = problem.n
    s, t = problem.separation, problem.target
    inf = highspy.kHighsInf
    ar = np.arange(n)
    one = np.ones(n)
    x0, ui, uj, du = lay.x0, lay.ui, lay.uj, lay.du
    nu, nv = ui.shape[0], v_lead.shape[0]
    if fixed_runway is None:
        # symmetry breaking by target order: the q-th aircraft may only use runways 0..q
        rank = np.empty(n, dtype=np.int64)
        rank[np.lexsort((ar, t))] = ar
        g_hi = (np.arange(r_count)[None, :] <= rank[:, None]).astype(np.float64)
        g_lo = np.zeros((n, r_count))
    else:
        pinned = fixed_runway >= 0
        g_hi = np.ones((n, r_count))
        g_lo = np.zeros((n, r_count))
        g_hi[pinned] = 0.0
        g_hi[pinned, fixed_runway[pinned]] = 1.0
        g_lo[pinned, fixed_runway[pinned]] = 1.0
    g0 = mdl.cols(g_lo.reshape(-1), g_hi.reshape(-1), np.zeros(n * r_count), True)

    def gcol(i: IntArray, r: int) -> IntArray:
        return g0 + i * r_count + r

    mdl.rows(one, one, [gcol(ar, r) for r in range(r_count)], [one] * r_count)
    # same-runway binaries for V and U pairs; a V pair whose order alone costs more than the
    # start can never share a runway in a better schedule
    zl = np.concatenate([v_lead, ui])
    zf = np.concatenate([v_follow, uj])
    nz = zl.shape[0]
    z_hi = np.ones(nz)
    if z_ub is not None and nv:
        v_cost = pair_lower_bounds(problem, e, lt, v_lead, v_follow)
        z_hi[:nv][v_cost > z_ub * (1.0 + 1e-9) + 1e-6] = 0.0
    both = j_cannot_lead & i_cannot_lead
    z_hi[nv:][both] = 0.0
    z0 = mdl.cols(np.zeros(nz), z_hi, np.zeros(nz), True)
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
    m_ij = lt[ui] + s[ui, uj] - e[uj]
    m_ji = lt[uj] + s[uj, ui] - e[ui]
    xi, xj = x0 + ui, x0 + uj
    # U, eq. 32: x_j - x_i - S_ij z - M_ij d >= -M_ij ; x_i - x_j - S_ji z + M_ji d >= 0
    mdl.rows(-m_ij, np.full(nu, inf), [xj, xi, zu, du], [ones_u, -ones_u, -s[ui, uj], -m_ij])
    mdl.rows(np.zeros(nu), np.full(nu, inf), [xi, xj, zu, du], [ones_u, -ones_u, -s[uj, ui], m_ji])
    # An impossible order may still happen on different runways: forbid only the shared one.
    fj = np.flatnonzero(j_cannot_lead & ~both)  # z - d <= 0
    mdl.rows(
        np.full(fj.size, -inf),
        np.zeros(fj.size),
        [zu[fj], du[fj]],
        [np.ones(fj.size), -np.ones(fj.size)],
    )
    fi = np.flatnonzero(i_cannot_lead & ~both)  # z + d <= 1
    mdl.rows(
        np.full(fi.size, -inf),
        np.ones(fi.size),
        [zu[fi], du[fi]],
        [np.ones(fi.size), np.ones(fi.size)],
    )
    lay.g0, lay.zc, lay.zl, lay.zf = g0, zc, zl, zf


def _consistent_swaps(
    start: LandingSchedule, ui: IntArray, uj: IntArray, swap: FloatArray
) -> FloatArray:
    """Keep only the interchangeable-order fixings that the start obeys (it must stay feasible).

    Each fixing is valid on its own and any subset of them is too (all of them together are
    met by sorting interchangeable aircraft), so dropping some only weakens the model.
    """
    x = start.times
    first_i = (x[ui] < x[uj]) | ((x[ui] == x[uj]) & (ui < uj))
    out = swap.copy()
    out[((swap > 0) & ~first_i) | ((swap < 0) & first_i)] = 0.0
    return out


def _start_vector(
    problem: LandingProblem,
    start: LandingSchedule,
    n_cols: int,
    lay: _Layout,
    fixed_runway: IntArray | None,
) -> FloatArray:
    """Column values of a start schedule for HiGHS' ``setSolution`` (MIP start)."""
    n = problem.n
    x = start.times
    col = np.zeros(n_cols)
    col[lay.x0 : lay.x0 + n] = x
    col[lay.a0 : lay.a0 + n] = np.maximum(problem.target - x, 0.0)
    col[lay.b0 : lay.b0 + n] = np.maximum(x - problem.target, 0.0)
    ui, uj = lay.ui, lay.uj
    d = ((x[ui] < x[uj]) | ((x[ui] == x[uj]) & (ui < uj))).astype(np.float64)
    rw = start.runway
    if lay.g0 is not None and lay.zc is not None and lay.zl is not None and lay.zf is not None:
        r_count = min(problem.n_runways, n)
        if fixed_runway is None:
            # relabel runways by first use in target order so the start obeys symmetry breaking
            order = np.lexsort((np.arange(n), problem.target))
            relabel: dict[int, int] = {}
            for i in order:
                relabel.setdefault(int(start.runway[i]), len(relabel))
            rw = np.array([relabel[int(r)] for r in start.runway], dtype=np.int64)
        col[lay.g0 + np.arange(n) * r_count + rw] = 1.0
        col[lay.zc] = (rw[lay.zl] == rw[lay.zf]).astype(np.float64)
    col[lay.du] = d
    return col


def _outcome(
    problem: LandingProblem,
    h: highspy.Highs,
    lay: _Layout,
    e: FloatArray,
    lt: FloatArray,
    start: LandingSchedule | None,
    integral: bool,
    q: float,
    abs_gap: float,
) -> MilpOutcome:
    """Read HiGHS' answer, re-time it exactly, compare with the start, state what is proven."""
    n = problem.n
    status = h.getModelStatus()
    info = h.getInfo()
    message = h.modelStatusToString(status)
    finished = status == highspy.HighsModelStatus.kOptimal
    dual = float(info.mip_dual_bound) if np.isfinite(info.mip_dual_bound) else 0.0
    best: LandingSchedule | None = None
    if info.primal_solution_status == 2:  # kSolutionStatusFeasible
        col = np.asarray(h.getSolution().col_value)
        times = np.clip(col[lay.x0 : lay.x0 + n], e, lt)
        if lay.g0 is not None:
            r_count = min(problem.n_runways, n)
            gv = col[lay.g0 : lay.g0 + n * r_count].reshape(n, r_count)
            runway = np.argmax(gv, axis=1).astype(np.int64)
        else:
            runway = np.zeros(n, dtype=np.int64)
        x = retime(problem, times, runway, integral=integral)
        if x is not None:
            times = x
        best = build_schedule(problem, times, runway, method="optimal", message=message)
        if not best.feasible:
            best = None
    if start is not None and start.feasible and (best is None or start.cost < best.cost - 1e-9):
        best = build_schedule(
            problem, start.times, start.runway, method="optimal", message=message + " (start kept)"
        )
    if best is None:
        fallback = build_schedule(
            problem,
            problem.target.copy(),
            np.zeros(n, dtype=np.int64),
            method="optimal",
            message=message + " (no solution found)",
        )
        return MilpOutcome(fallback, dual)
    lower = max(dual, 0.0)
    if finished:
        # HiGHS stops with "optimal" once its incumbent is within mip_abs_gap of its bound
        # (the reported dual bound is 0 when presolve alone solved the model, so use the gap)
        primal = float(info.objective_function_value)
        lower = max(lower, primal - abs_gap)
        # with granularity q the optimum lies on the lattice; if the (integral) incumbent is the
        # only lattice value between the bound and itself, it is the optimum
        if q > 0 and _on_lattice(best.cost, q) and best.cost - lower < q * (1.0 - 1e-6):
            lower = best.cost
    proven = best.cost - lower <= 2e-6 * max(1.0, abs(best.cost))
    gap = 0.0 if proven else (best.cost - lower) / max(abs(best.cost), 1e-9)
    out = build_schedule(
        problem,
        best.times,
        best.runway,
        method="optimal",
        optimal=proven,
        gap=gap,
        message=best.message,
    )
    return MilpOutcome(out, lower)


def _on_lattice(cost: float, q: float) -> bool:
    k = round(cost / q)
    return abs(cost - k * q) <= 1e-6 * max(1.0, abs(cost))
