"""Cost bounds that shrink the landing problem before the MILP.

Beasley et al. (2000) §3.2 use an upper bound ``Z`` on the cost (from a heuristic) to shrink
every landing window. This module adds three more uses of the same bound, all of which keep at
least one optimal schedule:

- **integral data** (``cost_granularity``): with integer ``E, T, L, S`` the fixed-sequence LP is a
  difference-constraint system with an integral optimal vertex, so some optimal schedule lands
  every aircraft at an integer time. Its cost is then a multiple of the largest ``q`` dividing all
  of ``g_i`` and ``h_i``; windows may be rounded inward to integers, and a MIP gap below ``q``
  proves optimality.
- **pair bounds** (``pair_lower_bounds``): the cheapest way to land ``a`` before ``b`` with
  ``x_b - x_a >= S_ab`` costs at least ``LB_ab`` (closed form below). If ``LB_ab > Z`` the order
  is fixed ``b`` first (single runway) or forbidden on a shared runway (several runways).
- the same ``LB_ab`` gives the valid inequality ``c_a + c_b >= LB_ab d_ab + LB_ba d_ba`` on the
  pair's cost, which the MILP adds to strengthen its LP relaxation (ours, not in Beasley 2000).
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np

from planner.scheduling.problem import FloatArray, IntArray, LandingProblem

# Coefficients are matched to a rational with this denominator at most (OR-Library costs have
# two decimals); anything finer is treated as not integral.
_MAX_DENOMINATOR = 1000


def is_integral(a: FloatArray) -> bool:
    """True when every element of ``a`` is an integer (to 1e-9 relative)."""
    return bool(np.all(np.abs(a - np.round(a)) <= 1e-9 * np.maximum(1.0, np.abs(a))))


def integral_times(problem: LandingProblem) -> bool:
    """True when ``E, T, L`` and ``S`` are all integers (some optimum then has integer times)."""
    return all(
        is_integral(a)
        for a in (problem.earliest, problem.target, problem.latest, problem.separation)
    )


def cost_granularity(problem: LandingProblem) -> float:
    """The largest ``q`` such that every integer-time schedule costs a multiple of ``q`` [cost].

    Zero when the times are not integral or a cost rate is not a short rational: then nothing
    can be inferred from the objective's granularity.
    """
    if not integral_times(problem):
        return 0.0
    rates = np.concatenate([problem.cost_early, problem.cost_late])
    fracs: list[Fraction] = []
    for r in np.unique(rates):
        f = Fraction(float(r)).limit_denominator(_MAX_DENOMINATOR)
        if abs(float(f) - float(r)) > 1e-9 * max(1.0, abs(float(r))):
            return 0.0
        fracs.append(f)
    den = 1
    for f in fracs:
        den = den * f.denominator // np.gcd(den, f.denominator)
    nums = [int(f * den) for f in fracs if f != 0]
    if not nums:
        return 0.0
    g = 0
    for v in nums:
        g = int(np.gcd(g, v))
    return g / den


def tightened_windows(
    problem: LandingProblem, upper_bound: float | None, *, integral: bool | None = None
) -> tuple[FloatArray, FloatArray]:
    """Landing windows shrunk by an upper bound on the cost (Beasley et al. 2000 §3.2).

    A schedule costing at most ``Z`` cannot land ``i`` more than ``Z / g_i`` early or
    ``Z / h_i`` late (every other term is non-negative), so ``E_i' = max(E_i, T_i - Z/g_i)`` and
    ``L_i' = min(L_i, T_i + Z/h_i)``. With integral data (see module docstring) the bounds are
    rounded inward to integers, which keeps the integral optimum.

    Args:
        problem: the landing problem.
        upper_bound: cost of a known feasible schedule [cost], or None for the original windows.
        integral: whether to round; default: detect integral times.

    Returns:
        (earliest [s], latest [s]).
    """
    e, t, lt = problem.earliest, problem.target, problem.latest
    if upper_bound is None:
        return e.copy(), lt.copy()
    z = upper_bound * (1.0 + 1e-9) + 1e-6  # keep the bound's own schedule inside
    with np.errstate(divide="ignore"):
        early = np.where(problem.cost_early > 0, z / problem.cost_early, np.inf)
        late = np.where(problem.cost_late > 0, z / problem.cost_late, np.inf)
    e2 = np.maximum(e, t - early)
    l2 = np.minimum(lt, t + late)
    if integral_times(problem) if integral is None else integral:
        e2 = np.ceil(e2 - 1e-6)
        l2 = np.floor(l2 + 1e-6)
    return e2, l2


def pair_lower_bounds(
    problem: LandingProblem, e: FloatArray, lt: FloatArray, a: IntArray, b: IntArray
) -> FloatArray:
    """Least cost of aircraft ``a`` and ``b`` when ``a`` lands first, ``S_ab`` ahead of ``b``.

    The targets leave a shortfall ``D = S_ab - (T_b - T_a)``; closing it needs ``a`` earlier
    (at most ``T_a - E_a``, ``g_a`` per second) and/or ``b`` later (at most ``L_b - T_b``,
    ``h_b`` per second), the cheaper rate first. Moving ``a`` later or ``b`` earlier only widens
    the shortfall. ``inf`` when the windows cannot absorb ``D``.

    Args:
        problem: the landing problem.
        e: earliest times [s] (possibly tightened).
        lt: latest times [s] (possibly tightened).
        a: leaders, shape (m,).
        b: followers, shape (m,).

    Returns:
        Lower bounds [cost], shape (m,).
    """
    t = problem.target
    d = np.maximum(problem.separation[a, b] - (t[b] - t[a]), 0.0)
    cap_a = np.maximum(t[a] - e[a], 0.0)
    cap_b = np.maximum(lt[b] - t[b], 0.0)
    ga, hb = problem.cost_early[a], problem.cost_late[b]
    a_cheaper = ga <= hb
    cheap = np.where(a_cheaper, ga, hb)
    dear = np.where(a_cheaper, hb, ga)
    cap_cheap = np.where(a_cheaper, cap_a, cap_b)
    lb = cheap * np.minimum(d, cap_cheap) + dear * np.maximum(d - cap_cheap, 0.0)
    return np.where(d > cap_a + cap_b + 1e-9, np.inf, lb)


def interacting_pairs(
    problem: LandingProblem, e: FloatArray, lt: FloatArray
) -> tuple[IntArray, IntArray, IntArray, IntArray]:
    """Pairs that need a separation row (Beasley et al. 2000 sets ``V`` and ``U``).

    ``V``: ``i`` lands first for sure (``L_i < E_j``) but ``S_ij`` can still bind
    (``L_i + S_ij > E_j``), returned oriented (leader, follower). ``U``: overlapping windows,
    returned with ``i < j`` by index. Every other pair (set ``W``) is separated by its windows.

    Args:
        problem: the landing problem.
        e: earliest times [s] (possibly tightened).
        lt: latest times [s] (possibly tightened).

    Returns:
        (V leaders, V followers, U first index, U second index).
    """
    s = problem.separation
    i, j = np.triu_indices(problem.n, k=1)
    i_first = lt[i] < e[j]
    j_first = lt[j] < e[i]
    u = ~(i_first | j_first)
    v_ij = i_first & (lt[i] + s[i, j] > e[j])
    v_ji = j_first & (lt[j] + s[j, i] > e[i])
    v_lead = np.concatenate([i[v_ij], j[v_ji]])
    v_follow = np.concatenate([j[v_ij], i[v_ji]])
    return v_lead, v_follow, i[u], j[u]


def schedule_costs(problem: LandingProblem, times: FloatArray) -> FloatArray:
    """Per-aircraft earliness/lateness cost of ``times`` [s] (terms of Beasley 2000 eq. 23)."""
    t = problem.target
    return problem.cost_early * np.maximum(t - times, 0.0) + problem.cost_late * np.maximum(
        times - t, 0.0
    )


def independent_blocks(problem: LandingProblem, times: FloatArray) -> list[IntArray]:
    """Split the aircraft into blocks that no optimal schedule couples.

    Windows are tightened by the cost of the feasible schedule ``times`` (Beasley 2000 §3.2);
    two aircraft interact when they form a ``V`` or ``U`` pair. Connected components of that
    graph can be scheduled independently, and since the given schedule restricted to one block
    is feasible for it, each block's optimum costs at most that block's share of the schedule's
    cost, so its windows can be tightened by that smaller bound. Repeated until no block splits.

    Args:
        problem: the landing problem.
        times: a feasible schedule's landing times [s].

    Returns:
        Index arrays, one per block, each sorted, blocks ordered by their first index.
    """
    n = problem.n
    share = schedule_costs(problem, times)
    blocks = [np.arange(n)]
    e, lt = problem.earliest.copy(), problem.latest.copy()
    while True:
        for b in blocks:
            eb, lb = tightened_windows(problem, float(np.sum(share[b])))
            e[b] = np.maximum(e[b], eb[b])
            lt[b] = np.minimum(lt[b], lb[b])
        v_lead, v_follow, ui, uj = interacting_pairs(problem, e, lt)
        label = _components(n, np.concatenate([v_lead, ui]), np.concatenate([v_follow, uj]))
        new = [np.flatnonzero(label == c) for c in np.unique(label)]
        if len(new) == len(blocks):
            return sorted(new, key=lambda b: int(b[0]))
        blocks = new


def _components(n: int, a: IntArray, b: IntArray) -> IntArray:
    """Connected-component label per node of the graph with edges ``(a[k], b[k])``."""
    parent = np.arange(n)

    def find(x: int) -> int:
        while parent[x] != x:
            parent[x] = parent[parent[x]]
            x = int(parent[x])
        return x

    for p, q in zip(a.tolist(), b.tolist(), strict=True):
        rp, rq = find(p), find(q)
        if rp != rq:
            parent[rp] = rq
    return np.array([find(x) for x in range(n)], dtype=np.int64)


def satisfies_triangle(separation: FloatArray, tol: float = 1e-9) -> bool:
    """True when ``S_ik <= S_ij + S_jk`` for all distinct ``i, j, k``.

    Then separating consecutive aircraft on a runway separates every pair; the OR-Library
    airland8 matrix is a counter-example (Beasley et al. 2000 note such matrices).
    """
    s = np.array(separation, dtype=np.float64, copy=True)
    n = s.shape[0]
    np.fill_diagonal(s, np.inf)  # j = i or j = k must not serve as the middle aircraft
    best = np.full((n, n), np.inf)
    for j in range(n):
        np.minimum(best, s[:, j : j + 1] + s[j : j + 1, :], out=best)
    np.fill_diagonal(best, np.inf)
    return bool(np.all(best >= s - tol))
