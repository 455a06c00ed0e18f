"""The runway landing problem shared by every scheduler in this package, and its result type.

Notation follows Beasley, Krishnamoorthy, Sharaiha & Abramson (2000), "Scheduling aircraft
landings - the static case" (Transp. Sci. 34(2)): aircraft ``i`` lands at ``x_i`` inside
``[E_i, L_i]`` with target ``T_i``; landing early costs ``g_i`` per second, late ``h_i`` per
second (Beasley 2000 eq. 1-2, objective eq. 23); ``S_ij`` is the separation [s] needed after
``i`` lands before ``j`` may land on the same runway. Separation is required for *every* ordered
pair on a runway, not only consecutive ones: real matrices (and the OR-Library ones) violate the
triangle inequality.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from planner.errors import SchedulingError

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

# Tolerance [s] used when checking separations and windows of solver output: HiGHS returns
# floating-point times whose constraints hold to its primal feasibility tolerance (1e-7 relative).
TIME_TOL = 1e-6


@dataclass(frozen=True)
class LandingProblem:
    """A static landing problem (Beasley 2000 §2).

    Attributes:
        earliest: ``E_i`` earliest landing time [s], shape (n,).
        target: ``T_i`` preferred landing time [s], shape (n,).
        latest: ``L_i`` latest landing time [s], shape (n,).
        cost_early: ``g_i`` cost per second of landing before the target [cost/s].
        cost_late: ``h_i`` cost per second of landing after the target [cost/s].
        separation: ``S_ij`` [s], shape (n, n), row = leader, column = follower (same runway).
        n_runways: number of identical runways; aircraft on different runways need no spacing.
        ids: one label per aircraft (defaults to "0", "1", ...).
    """

    earliest: FloatArray
    target: FloatArray
    latest: FloatArray
    cost_early: FloatArray
    cost_late: FloatArray
    separation: FloatArray
    n_runways: int = 1
    ids: tuple[str, ...] = field(default=())

    @property
    def n(self) -> int:
        """Number of aircraft."""
        return int(self.target.shape[0])


def make_problem(
    earliest: ArrayLike,
    target: ArrayLike,
    latest: ArrayLike,
    separation: ArrayLike,
    *,
    cost_early: ArrayLike | None = None,
    cost_late: ArrayLike | None = None,
    n_runways: int = 1,
    ids: tuple[str, ...] | list[str] | None = None,
) -> LandingProblem:
    """Validate and build a :class:`LandingProblem`.

    Args:
        earliest: ``E_i`` [s].
        target: ``T_i`` [s].
        latest: ``L_i`` [s].
        separation: ``S_ij`` [s], (n, n), row = leader, column = follower; the diagonal is
            ignored.
        cost_early: ``g_i`` [cost/s]; default 1.
        cost_late: ``h_i`` [cost/s]; default 1.
        n_runways: number of runways (>= 1).
        ids: labels; default the indices as strings.

    Raises:
        SchedulingError: on inconsistent shapes, ``E > T``, ``T > L`` or negative separations;
            ``loc`` names the offending field.
    """
    e = np.asarray(earliest, dtype=np.float64).reshape(-1)
    t = np.asarray(target, dtype=np.float64).reshape(-1)
    lt = np.asarray(latest, dtype=np.float64).reshape(-1)
    n = t.shape[0]
    g = np.ones(n) if cost_early is None else np.asarray(cost_early, dtype=np.float64).reshape(-1)
    h = np.ones(n) if cost_late is None else np.asarray(cost_late, dtype=np.float64).reshape(-1)
    s = np.array(separation, dtype=np.float64, copy=True)
    for name, arr in (("earliest", e), ("latest", lt), ("cost_early", g), ("cost_late", h)):
        if arr.shape != (n,):
            raise SchedulingError(f"{name} has {arr.shape[0]} values, expected {n}", loc=(name,))
    if s.shape != (n, n):
        raise SchedulingError(f"separation must be {n}x{n}, got {s.shape}", loc=("separation",))
    if n_runways < 1:
        raise SchedulingError("at least one runway is needed", loc=("runways",))
    if not (np.all(np.isfinite(e)) and np.all(np.isfinite(t)) and np.all(np.isfinite(lt))):
        raise SchedulingError("times must be finite", loc=("target",))
    bad = np.flatnonzero((e > t + TIME_TOL) | (t > lt + TIME_TOL))
    if bad.size:
        i = int(bad[0])
        raise SchedulingError(
            f"aircraft {i}: need earliest <= target <= latest", loc=("aircraft", i)
        )
    if np.any(g < 0) or np.any(h < 0):
        raise SchedulingError("costs must be non-negative", loc=("cost_early",))
    np.fill_diagonal(s, 0.0)
    if np.any(s < 0) or not np.all(np.isfinite(s)):
        raise SchedulingError("separations must be finite and >= 0", loc=("separation",))
    labels = tuple(str(i) for i in range(n)) if ids is None else tuple(str(x) for x in ids)
    if len(labels) != n:
        raise SchedulingError("one id per aircraft is needed", loc=("ids",))
    return LandingProblem(e, t, lt, g, h, s, int(n_runways), labels)


@dataclass(frozen=True)
class LandingSchedule:
    """A solution: landing time and runway per aircraft (in the problem's order).

    Attributes:
        times: landing time ``x_i`` [s], shape (n,).
        runway: runway index ``0..R-1`` per aircraft.
        cost: objective value, Beasley 2000 eq. 23 [cost units].
        method: ``"fcfs"``, ``"cps"`` or ``"optimal"``.
        optimal: True only when a solver proved optimality.
        gap: relative MIP gap when the MILP stopped early (0 when proven), else None.
        feasible: every window and every same-runway ordered-pair separation holds.
        message: solver status text.
    """

    times: FloatArray
    runway: IntArray
    cost: float
    method: str
    optimal: bool
    gap: float | None
    feasible: bool
    message: str

    def order(self) -> IntArray:
        """Aircraft indices by landing time (ties by index)."""
        return np.lexsort((np.arange(self.times.shape[0]), self.times)).astype(np.int64)


def schedule_cost(problem: LandingProblem, times: FloatArray) -> float:
    """Total earliness/lateness cost of landing times ``times`` [s] (Beasley 2000 eq. 23)."""
    early = np.maximum(problem.target - times, 0.0)
    late = np.maximum(times - problem.target, 0.0)
    return float(np.sum(problem.cost_early * early + problem.cost_late * late))


def separation_violations(
    separation: FloatArray, times: FloatArray, runway: ArrayLike, tol: float = TIME_TOL
) -> list[tuple[int, int]]:
    """Every ordered pair ``(i, j)`` on a shared runway with ``x_i <= x_j < x_i + S_ij``.

    Args:
        separation: ``S_ij`` [s], row = leader.
        times: landing times [s].
        runway: runway index per aircraft.
        tol: tolerance [s].

    Returns:
        The violating (leader, follower) index pairs; empty when the schedule is separated.
    """
    rw = np.asarray(runway)
    dt = times[None, :] - times[:, None]  # dt[i, j] = x_j - x_i
    same = rw[:, None] == rw[None, :]
    np.fill_diagonal(same, False)
    # i leads j when x_i < x_j, or on a tie the lower index leads (the pair must then be
    # separated by S_ij, which a tie never is unless S_ij = 0).
    n = times.shape[0]
    idx = np.arange(n)
    leads = (dt > tol) | ((np.abs(dt) <= tol) & (idx[:, None] < idx[None, :]))
    bad = same & leads & (dt < separation - tol)
    ii, jj = np.nonzero(bad)
    return [(int(a), int(b)) for a, b in zip(ii, jj, strict=True)]


def build_schedule(
    problem: LandingProblem,
    times: FloatArray,
    runway: ArrayLike,
    *,
    method: str,
    optimal: bool = False,
    gap: float | None = None,
    message: str = "",
) -> LandingSchedule:
    """Wrap times/runways into a :class:`LandingSchedule`, computing cost and feasibility."""
    rw = np.asarray(runway, dtype=np.int64)
    in_window = bool(
        np.all(times >= problem.earliest - TIME_TOL) and np.all(times <= problem.latest + TIME_TOL)
    )
    sep_ok = not separation_violations(problem.separation, times, rw)
    return LandingSchedule(
        times=np.asarray(times, dtype=np.float64),
        runway=rw,
        cost=schedule_cost(problem, times),
        method=method,
        optimal=optimal,
        gap=gap,
        feasible=in_window and sep_ok,
        message=message,
    )
