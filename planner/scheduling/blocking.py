"""Erzberger's time-distance blocking: conflict-free gate and touchdown times, FCFS at the feeder.

Erzberger & Pecsvaradi (1972), last section ("Arrival time assignment"): flights are taken in
the order in which they reach the feeder fix. Each blocks an interval that moves along its
trajectory; when it intersects the blocked interval of an already-scheduled flight anywhere on
the shared path (gate -> touchdown), the gate and touchdown times are reassigned inside
``[Tmin, Tmax]``; when no time inside the window works, the remaining delay is absorbed at the
feeder fix by path stretching and then holding.

Implementation notes. Between the gate and touchdown every flight is taken to move at constant
speed along the common final path, so its time-distance line is straight. The required spacing
varies linearly from the gate minimum (at the gate) to the wake minimum (at the threshold), and
the difference of two straight lines is linear too: two blocked intervals that do not intersect
at the gate and at the threshold do not intersect anywhere in between. Checking both ends, with
the same order at both (no overtaking on the shared path), is therefore exact. All ordered pairs
on a runway are checked, not only neighbours, because wake matrices violate the triangle
inequality; a sorted scan with early exit keeps that cheap.
"""

from __future__ import annotations

import bisect
from dataclasses import dataclass, replace

import numpy as np

from planner.errors import SchedulingError
from planner.scheduling.problem import FloatArray, IntArray


@dataclass(frozen=True)
class Arrivals:
    """Arrivals to schedule, one entry per flight (struct of arrays, SI).

    Attributes:
        ids: flight labels.
        eta_feeder: estimated time at the feeder fix [s] (the FCFS key).
        eta_gate: nominal (unconstrained) time at the gate [s].
        eta_runway: nominal time at the runway threshold [s].
        gate_earliest: earliest achievable time at the gate by speed control [s].
        gate_latest: latest achievable time at the gate by speed control [s].
        final_min: shortest flight time gate -> threshold [s].
        final_max: longest flight time gate -> threshold [s].
        runway: runway index per flight.
        runway_separation: ``S_ij`` at the threshold [s], row = leader.
        gate_separation: ``G_ij`` at the gate [s], row = leader.
        frozen_gate: fixed gate time [s] or NaN (frozen flights never move).
        frozen_runway: fixed touchdown time [s] or NaN.
        max_path_stretch: delay that path stretching can absorb per flight [s]; holding
            takes the rest.
    """

    ids: tuple[str, ...]
    eta_feeder: FloatArray
    eta_gate: FloatArray
    eta_runway: FloatArray
    gate_earliest: FloatArray
    gate_latest: FloatArray
    final_min: FloatArray
    final_max: FloatArray
    runway: IntArray
    runway_separation: FloatArray
    gate_separation: FloatArray
    frozen_gate: FloatArray
    frozen_runway: FloatArray
    max_path_stretch: FloatArray

    @property
    def n(self) -> int:
        """Number of flights."""
        return len(self.ids)

    @property
    def runway_earliest(self) -> FloatArray:
        """Earliest achievable touchdown time [s]."""
        return self.gate_earliest + self.final_min

    @property
    def runway_latest(self) -> FloatArray:
        """Latest touchdown time reachable by speed control alone [s]."""
        return self.gate_latest + self.final_max


@dataclass(frozen=True)
class BlockingSchedule:
    """Result of the blocking scheduler (arrays in the input order, SI).

    Attributes:
        sta_gate: scheduled time at the gate [s].
        sta_runway: scheduled touchdown time [s].
        delay: ``sta_runway - eta_runway`` [s].
        speed: delay absorbed by speed control inside the window [s].
        path_stretch: delay absorbed by path stretching at the feeder fix [s].
        holding: delay absorbed by holding at the feeder fix [s].
        frozen: the flight was frozen (its times were inputs).
        position: landing position on its runway (0 = first).
        runway: runway index.
    """

    sta_gate: FloatArray
    sta_runway: FloatArray
    delay: FloatArray
    speed: FloatArray
    path_stretch: FloatArray
    holding: FloatArray
    frozen: NDArrayBool
    position: IntArray
    runway: IntArray


NDArrayBool = np.ndarray[tuple[int], np.dtype[np.bool_]]


# [s] slack when comparing times; the scheduler works relative to the first feeder time so
# POSIX-sized values (1.7e9 s, ulp 2e-7 s) do not eat it.
_TOL = 1e-7


class _Lane:
    """Scheduled flights on one runway, sorted by touchdown time (gate order is the same)."""

    def __init__(self, capacity: int) -> None:
        self.r: list[float] = []
        self.g: list[float] = []
        self.k: list[int] = []
        # the same in arrays, for the vectorised candidate tests (shifted in place on insert:
        # converting the lists for every flight placed cost more)
        self._arr = np.empty((3, max(capacity, 1)))

    def insert(self, r: float, g: float, k: int) -> None:
        pos = bisect.bisect_right(self.r, r)
        m = len(self.r)
        self.r.insert(pos, r)
        self.g.insert(pos, g)
        self.k.insert(pos, k)
        arr = self._arr
        arr[:, pos + 1 : m + 1] = arr[:, pos:m]
        arr[:, pos] = (r, g, k)

    def arrays(self) -> tuple[IntArray, FloatArray, FloatArray]:
        """(k, r, g) of the lane's flights as arrays (views: valid until the next insert)."""
        m = len(self.r)
        return self._arr[2, :m].astype(np.int64), self._arr[0, :m], self._arr[1, :m]


def _lane(lanes: dict[int, _Lane], runway: int, capacity: int) -> _Lane:
    """The runway's lane (a new one of ``capacity`` flights the first time)."""
    lane = lanes.get(runway)
    if lane is None:
        lane = lanes[runway] = _Lane(capacity)
    return lane


def _fit(
    a: Arrivals,
    lane: _Lane,
    j: int,
    r: float,
    smax_in: tuple[float, float],
    smax_out: tuple[float, float],
) -> tuple[float, float] | None:
    """(gate time [s], upstream delay [s]) for flight ``j`` touching down at ``r``, or None."""
    sr, sg = a.runway_separation, a.gate_separation
    lo_final = r - float(a.final_max[j])  # slowest final segment
    hi_final = r - float(a.final_min[j])  # fastest final segment
    lo, hi = lo_final, hi_final
    pos = bisect.bisect_right(lane.r, r)
    # leaders (touch down no later than r): scan back until neither end can bind any more
    q = pos - 1
    while q >= 0:
        rk, gk, k = lane.r[q], lane.g[q], lane.k[q]
        if rk + smax_in[0] <= r and gk + smax_in[1] <= lo_final:
            break
        if r < rk + sr[k, j]:
            return None
        lo = max(lo, gk + sg[k, j])
        q -= 1
    q = pos
    while q < len(lane.r):
        rk, gk, k = lane.r[q], lane.g[q], lane.k[q]
        if r + smax_out[0] <= rk and hi_final + smax_out[1] <= gk:
            break
        if rk < r + sr[j, k]:
            return None
        hi = min(hi, gk - sg[j, k])
        q += 1
    if lo > hi + _TOL:
        return None
    # The least delay absorbed before the gate (path stretch / holding) that lets the flight
    # reach the gate as late as ``lo``: speed control alone reaches at most ``gate_latest``.
    g_min, g_max = float(a.gate_earliest[j]), float(a.gate_latest[j])
    d = max(0.0, lo - g_max)
    lo, hi = max(lo, g_min + d), min(hi, g_max + d)
    if lo > hi + _TOL:
        return None
    nominal = r - (float(a.eta_runway[j]) - float(a.eta_gate[j]))
    return min(max(nominal, lo), hi), d


def _clear_of_wake(
    cands: FloatArray, lane_r: FloatArray, ks: IntArray, j: int, sr: FloatArray
) -> list[float]:
    """The candidate touchdown times [s] (ascending) that no wake separation at the threshold
    rules out, in order: those :func:`_fit` would refuse at once for a leader ``k`` (``r_k <= r
    < r_k + S_kj``) or a follower (``r < r_k < r + S_jk``).

    The same test as _fit's scans, for every candidate at once: a prefix maximum of the
    leaders' ``r_k + S_kj`` and a suffix minimum of the followers' ``r_k - S_jk`` (lane sorted
    by touchdown time). In a dense lane most candidates fall there, and testing each with
    _fit made one schedule of n flights cost O(n^3).
    """
    return [float(x) for x in cands[_clear_mask(cands, lane_r, ks, j, sr)]]


def _clear_mask(
    cands: FloatArray, lane_r: FloatArray, ks: IntArray, j: int, sr: FloatArray
) -> NDArrayBool:
    """Per candidate (any order): :func:`_clear_of_wake` keeps it."""
    n = lane_r.size
    pos = np.searchsorted(lane_r, cands, side="right")  # leaders of r: lane[:pos]
    lead_end = np.maximum.accumulate(lane_r + sr[ks, j])
    fol_start = np.minimum.accumulate((lane_r - sr[j, ks])[::-1])[::-1]
    bad = (pos > 0) & (cands < lead_end[np.maximum(pos - 1, 0)])
    bad |= (pos < n) & (fol_start[np.minimum(pos, n - 1)] < cands)
    return np.asarray(~bad, dtype=np.bool_)


def _candidates(
    lane: _Lane, j: int, base: float, sr: FloatArray, sg: FloatArray, final_min: float
) -> list[float]:
    """Touchdown times [s] to try for flight ``j``, ascending: ``base`` and every time at
    which it would follow a flight of the lane at the runway or gate separation, that no wake
    separation rules out (:func:`_clear_of_wake`).

    Tested unsorted and only the kept ones sorted; a time may come twice (``_fit`` answers
    the same for both, so the first that fits is the same as in the deduplicated list).
    """
    if not lane.k:
        return [base]
    ks, lr, lg = lane.arrays()
    c = np.concatenate([[base], lr + sr[ks, j], lg + sg[ks, j] + final_min])
    c = c[c >= base]
    return list(np.sort(c[_clear_mask(c, lr, ks, j, sr)]).tolist())


def schedule_blocking(arrivals: Arrivals) -> BlockingSchedule:
    """Gate and touchdown times by time-distance blocking, FCFS at the feeder fix.

    Frozen flights keep their times and are placed first. Each other flight, in order of
    ``eta_feeder``, gets the earliest touchdown time at or after ``max(eta_runway, earliest)``
    whose blocked intervals at the gate and at the threshold clear every scheduled flight on the
    same runway (gaps between scheduled flights are used when they are wide enough). Delay
    beyond the speed-control window is split into path stretching (up to
    ``max_path_stretch``) and holding (Erzberger & Pecsvaradi 1972, last section).

    Args:
        arrivals: the flights (SI, POSIX seconds).

    Returns:
        The schedule, arrays in input order.
    """
    n = arrivals.n
    ref = float(np.min(arrivals.eta_feeder)) if n else 0.0
    a = replace(
        arrivals,
        eta_feeder=arrivals.eta_feeder - ref,
        eta_gate=arrivals.eta_gate - ref,
        eta_runway=arrivals.eta_runway - ref,
        gate_earliest=arrivals.gate_earliest - ref,
        gate_latest=arrivals.gate_latest - ref,
        frozen_gate=arrivals.frozen_gate - ref,
        frozen_runway=arrivals.frozen_runway - ref,
    )
    if a.runway_separation.shape != (n, n) or a.gate_separation.shape != (n, n):
        raise SchedulingError("separation matrices must be n x n", loc=("separation",))
    sr, sg = a.runway_separation, a.gate_separation
    sr_in = sr.max(axis=0, initial=0.0)
    sr_out = sr.max(axis=1, initial=0.0)
    sg_in = sg.max(axis=0, initial=0.0)
    sg_out = sg.max(axis=1, initial=0.0)
    lanes: dict[int, _Lane] = {}
    sta_r = np.full(n, np.nan)
    sta_g = np.full(n, np.nan)
    beyond = np.zeros(n)
    frozen = ~np.isnan(a.frozen_runway)
    for jf in np.flatnonzero(frozen).tolist():
        j = int(jf)
        g = a.frozen_gate[j]
        g = a.frozen_runway[j] - (a.eta_runway[j] - a.eta_gate[j]) if np.isnan(g) else g
        sta_r[j], sta_g[j] = a.frozen_runway[j], g
        _lane(lanes, int(a.runway[j]), n).insert(float(sta_r[j]), float(g), int(j))
    free = np.flatnonzero(~frozen)
    free = free[np.lexsort((free, a.eta_feeder[free]))]
    base_all = np.maximum(a.eta_runway, a.runway_earliest)
    for jj in free.tolist():
        j = int(jj)
        lane = _lane(lanes, int(a.runway[j]), n)
        base = float(base_all[j])
        cands = _candidates(lane, j, base, sr, sg, float(a.final_min[j]))
        smax_in = (float(sr_in[j]), float(sg_in[j]))
        smax_out = (float(sr_out[j]), float(sg_out[j]))
        placed = False
        for r in cands:
            fit = _fit(a, lane, j, r, smax_in, smax_out)
            if fit is not None:
                sta_r[j], sta_g[j] = r, fit[0]
                beyond[j] = fit[1]
                lane.insert(r, fit[0], j)
                placed = True
                break
        if not placed:  # pragma: no cover - the last candidate (after everyone) always fits
            raise SchedulingError(f"no slot found for flight {a.ids[j]}", loc=("flights", j))
    stretch = np.minimum(beyond, a.max_path_stretch)
    holding = beyond - stretch
    delay = sta_r - a.eta_runway
    speed = np.maximum(0.0, delay - beyond)
    position = np.zeros(n, dtype=np.int64)
    for lane in lanes.values():
        position[np.asarray(lane.k, dtype=np.int64)] = np.arange(len(lane.k))
    return BlockingSchedule(
        sta_gate=sta_g + ref,
        sta_runway=sta_r + ref,
        delay=delay,
        speed=speed,
        path_stretch=stretch,
        holding=holding,
        frozen=frozen,
        position=position,
        runway=a.runway.astype(np.int64),
    )
