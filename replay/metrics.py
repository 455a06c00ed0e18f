"""The replay's figures, as pure functions of what the AMAN answered and what happened.

Every time is in seconds (POSIX for instants); every distance in metres. The driver collects
the answers; :mod:`replay.truth` gives the actual threshold times and distances to go.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy import stats

from planner.units import NM

FloatArray = NDArray[np.float64]

#: Distance horizons [m] (100 / 60 / 40 / 20 NM) and time horizons [s] (30 / 20 / 10 min).
DISTANCE_HORIZONS: tuple[float, ...] = (100 * NM, 60 * NM, 40 * NM, 20 * NM)
TIME_HORIZONS: tuple[float, ...] = (1800.0, 1200.0, 600.0)


def first_inside(value: FloatArray, threshold: float) -> int | None:
    """Index of the first sample with ``value <= threshold`` when the flight was seen outside
    it before (an earlier sample ``> threshold``); ``None`` otherwise.

    A flight first seen inside a horizon was not observed *at* it and is not scored there.
    """
    v = np.asarray(value, dtype=np.float64)
    if v.size == 0 or not v[0] > threshold:
        return None
    hit = np.flatnonzero(v <= threshold)
    return int(hit[0]) if hit.size else None


@dataclass(frozen=True)
class ErrorStats:
    """Summary of prediction errors ``predicted - actual`` [s] at one horizon.

    ``coverage``: share of the ``n_interval`` predictions with an interval whose interval
    held the actual time (NaN when none had one).
    """

    n: int
    median_abs: float
    rms: float
    bias: float
    p90_abs: float
    coverage: float
    n_interval: int

    def to_dict(self) -> dict[str, float | int | None]:
        """JSON-ready (NaN as None)."""
        return {k: _json_float(v) for k, v in self.__dict__.items()}


def _json_float(v: float | int) -> float | int | None:
    if isinstance(v, float) and not math.isfinite(v):
        return None
    return v


def error_stats(
    error: FloatArray, lower: FloatArray | None = None, upper: FloatArray | None = None
) -> ErrorStats:
    """Median |e|, rms, bias (mean e), P90 |e| of ``error`` [s], and the coverage of the
    intervals ``[lower, upper]`` (errors of the interval's ends, same sign convention: the
    actual time is inside when ``lower <= 0 <= upper``; NaN ends mean no interval)."""
    e = np.asarray(error, dtype=np.float64)
    e = e[np.isfinite(e)]
    n = int(e.size)
    nan = float("nan")
    if n == 0:
        return ErrorStats(0, nan, nan, nan, nan, nan, 0)
    a = np.abs(e)
    cov, n_int = nan, 0
    if lower is not None and upper is not None:
        lo = np.asarray(lower, dtype=np.float64)
        hi = np.asarray(upper, dtype=np.float64)
        ok = np.isfinite(lo) & np.isfinite(hi)
        n_int = int(ok.sum())
        if n_int:
            cov = float(np.mean((lo[ok] <= 0.0) & (hi[ok] >= 0.0)))
    return ErrorStats(
        n=n,
        median_abs=float(np.median(a)),
        rms=float(np.sqrt(np.mean(e * e))),
        bias=float(np.mean(e)),
        p90_abs=float(np.percentile(a, 90)),
        coverage=cov,
        n_interval=n_int,
    )


@dataclass(frozen=True)
class StaChange:
    """One change of a flight's STA at the runway: at ``t`` [s] by ``delta`` [s];
    ``after_freeze``: the flight was already frozen in an earlier answer."""

    t: float
    delta: float
    after_freeze: bool


def sta_changes(
    t: FloatArray, sta: FloatArray, frozen: Sequence[bool], tolerance: float = 0.5
) -> list[StaChange]:
    """The changes of one flight's STA between consecutive answers (times ``t`` [s], STAs
    [s], frozen flags), larger than ``tolerance`` [s] (the documents' rounding)."""
    s = np.asarray(sta, dtype=np.float64)
    fz = np.asarray(frozen, dtype=bool)
    if s.size < 2:
        return []
    was_frozen = np.maximum.accumulate(fz)
    d = np.diff(s)
    idx = np.flatnonzero(np.abs(d) > tolerance)
    return [StaChange(float(t[i + 1]), float(d[i]), bool(was_frozen[i])) for i in idx]


@dataclass(frozen=True)
class Violation:
    """Two flights on one runway (or at one gate) closer than required: ``gap`` [s] between
    the leader's and the follower's scheduled times, ``required`` [s]."""

    leader: str
    follower: str
    gap: float
    required: float


def separation_violations(
    ids: Sequence[str],
    times: FloatArray,
    groups: Sequence[str],
    required: FloatArray,
    tolerance: float = 1.0,
) -> list[Violation]:
    """Every ordered pair on the same runway/gate (``groups``) whose scheduled times [s] are
    closer than ``required[leader, follower]`` [s] minus ``tolerance`` (every pair, not only
    consecutive ones: a heavy's wake outlasts the next landing)."""
    t = np.asarray(times, dtype=np.float64)
    req = np.asarray(required, dtype=np.float64)
    g = np.asarray(groups, dtype=object)
    gap = t[None, :] - t[:, None]
    same = g[:, None] == g[None, :]
    # leader i, follower j: j scheduled at or after i (ties: index order)
    order = (gap > 0) | ((gap == 0) & (np.arange(t.size)[:, None] < np.arange(t.size)[None, :]))
    bad = same & order & (gap < req - tolerance)
    return [
        Violation(ids[i], ids[j], float(gap[i, j]), float(req[i, j]))
        for i, j in zip(*np.nonzero(bad), strict=True)
    ]


@dataclass(frozen=True)
class OrderAgreement:
    """The AMAN's landing order against the actual one: Kendall's tau (and its p-value), the
    number of swapped pairs, over ``n`` flights."""

    n: int
    tau: float
    p_value: float
    swaps: int


def order_agreement(planned: FloatArray, actual: FloatArray) -> OrderAgreement:
    """Kendall's tau (scipy.stats.kendalltau, tau-b) between the planned [s] and actual [s]
    times of the same flights, and the pairs the two orders put the other way round."""
    p = np.asarray(planned, dtype=np.float64)
    a = np.asarray(actual, dtype=np.float64)
    n = int(p.size)
    if n < 2:
        return OrderAgreement(n, float("nan"), float("nan"), 0)
    res = stats.kendalltau(p, a)
    dp = np.sign(p[None, :] - p[:, None])
    da = np.sign(a[None, :] - a[:, None])
    swaps = int(np.sum(np.triu(dp * da < 0, k=1)))
    return OrderAgreement(n, float(res.statistic), float(res.pvalue), swaps)


def hourly_counts(times: FloatArray, groups: Sequence[str]) -> dict[str, dict[int, int]]:
    """Landings per group (runway) and hour: ``{group: {hour start [POSIX s]: count}}``."""
    t = np.asarray(times, dtype=np.float64)
    hour = (np.floor(t / 3600.0) * 3600.0).astype(np.int64)
    out: dict[str, dict[int, int]] = {}
    for g, h in zip(groups, hour, strict=True):
        row = out.setdefault(str(g), {})
        row[int(h)] = row.get(int(h), 0) + 1
    return {g: dict(sorted(r.items())) for g, r in sorted(out.items())}


@dataclass(frozen=True)
class Timing:
    """Compute time per batch [s] and whether the replay kept up with its clock.

    ``late``: batches whose answer came after the next batch was due.
    """

    n: int
    p50: float
    p99: float
    max: float
    late: int

    def to_dict(self) -> dict[str, float | int | None]:
        """JSON-ready (NaN as None)."""
        return {k: _json_float(v) for k, v in self.__dict__.items()}


def batch_timing(elapsed: FloatArray, done: FloatArray, next_due: FloatArray) -> Timing:
    """p50 / p99 / max of ``elapsed`` [s] and the number of batches with ``done > next_due``
    (wall-clock instants [s])."""
    e = np.asarray(elapsed, dtype=np.float64)
    if e.size == 0:
        nan = float("nan")
        return Timing(0, nan, nan, nan, 0)
    late = int(np.sum(np.asarray(done) > np.asarray(next_due)))
    p50, p99 = np.percentile(e, [50, 99])
    return Timing(int(e.size), float(p50), float(p99), float(e.max()), late)


# The live write path's phases as the service's Server-Timing names them (app/timing.py), in
# order; "update" is all of them, "predict" a part of "apply".
WRITE_PHASES = ("queue", "load", "apply", "schedule", "begin", "check", "write", "commit", "after")


def phase_timing(servers: Sequence[Mapping[str, Mapping[str, float]]]) -> dict[str, Any]:
    """Per phase of the batches' Server-Timing (``{phase: {"dur", "cpu", "rq"}}`` [ms] per
    batch): p50 / p99 / max of its wall time, p50 of its CPU time, and for a phase of one
    thread (with a run-queue wait) p99 of that wait (runnable, waiting for a core) and of the
    rest (blocked: the disk, a lock, the GIL) [ms]; batches without the phase are left out
    of its figures."""
    out: dict[str, Any] = {}
    names: list[str] = []
    for s in servers:
        names += [k for k in s if k not in names]
    for name in names:
        rows = [s[name] for s in servers if name in s]
        dur = np.array([r.get("dur", np.nan) for r in rows], dtype=np.float64)
        cpu = np.array([r.get("cpu", np.nan) for r in rows], dtype=np.float64)
        rq = np.array([r.get("rq", 0.0) for r in rows], dtype=np.float64)
        entry = {
            "n": int(dur.size),
            "p50_ms": _json_float(float(np.nanmedian(dur))),
            "p99_ms": _json_float(float(np.nanpercentile(dur, 99))),
            "max_ms": _json_float(float(np.nanmax(dur))),
        }
        if not np.all(np.isnan(cpu)):
            entry["cpu_p50_ms"] = _json_float(float(np.nanmedian(cpu)))
        if not np.all(np.isnan(cpu)) and any("rq" in r for r in rows):
            # ("app" has the whole process's CPU time and no wait: nothing to split)
            entry["rq_p99_ms"] = _json_float(float(np.nanpercentile(rq, 99)))
            entry["blocked_p99_ms"] = _json_float(float(np.nanpercentile(dur - cpu - rq, 99)))
        out[name] = entry
    return out


def late_causes(
    elapsed: FloatArray, servers: Sequence[Mapping[str, Mapping[str, float]]], budget: float
) -> dict[str, int]:
    """Why each late batch (``elapsed`` [s] over ``budget`` [s]) was late: the first part of
    its time, in this order, that alone taken away would have brought it under budget -
    ``gc`` (the service's collector; its pause is also CPU time of the phase it fell in),
    ``commit_io`` (the commit's time neither on a CPU nor waiting for one: the WAL's sync),
    ``run_queue`` (the write path's wait for a core: other processes on the machine),
    ``blocked`` (the other phases' time off a CPU: a lock, the GIL), ``outside`` (the request
    outside the write path, and the driver's HTTP round trip), ``cpu`` (the write path's own
    CPU time); ``several`` when no single part would. Counts per cause, largest first."""
    counts: dict[str, int] = {}
    for e, s in zip(np.asarray(elapsed, dtype=np.float64) * 1000.0, servers, strict=True):
        if e <= budget * 1000.0:
            continue
        if "update" not in s:
            counts["unknown"] = counts.get("unknown", 0) + 1
            continue
        ph = {k: s[k] for k in WRITE_PHASES if k in s}
        blocked = {k: v["dur"] - v.get("cpu", 0.0) - v.get("rq", 0.0) for k, v in ph.items()}
        parts = {
            "gc": s.get("gc", {}).get("dur", 0.0),
            "commit_io": blocked.get("commit", 0.0),
            "run_queue": sum(v.get("rq", 0.0) for v in ph.values()),
            "blocked": sum(v for k, v in blocked.items() if k != "commit"),
            "outside": e - s["update"]["dur"],
            "cpu": sum(v.get("cpu", 0.0) for v in ph.values()),
        }
        cause = next((k for k, v in parts.items() if e - v <= budget * 1000.0), "several")
        counts[cause] = counts.get(cause, 0) + 1
    return dict(sorted(counts.items(), key=lambda kv: -kv[1]))


@dataclass(frozen=True)
class DelayComparison:
    """Delay the AMAN asked each flight to absorb [s] against its extra TMA time [s]."""

    n: int
    mean_asked: float
    mean_extra: float
    median_difference: float
    pearson_r: float
    spearman_rho: float
    per_flight: Mapping[str, tuple[float, float]] = field(default_factory=dict)


def delay_comparison(asked: Mapping[str, float], extra: Mapping[str, float]) -> DelayComparison:
    """Pairs the flights present in both maps (asked delay, extra time) [s]."""
    ids = sorted(set(asked) & set(extra))
    a = np.array([asked[i] for i in ids], dtype=np.float64)
    x = np.array([extra[i] for i in ids], dtype=np.float64)
    nan = float("nan")
    if a.size == 0:
        return DelayComparison(0, nan, nan, nan, nan, nan, {})
    r = rho = nan
    if a.size >= 3 and np.ptp(a) > 0 and np.ptp(x) > 0:
        r = float(stats.pearsonr(a, x).statistic)
        rho = float(stats.spearmanr(a, x).statistic)
    return DelayComparison(
        n=int(a.size),
        mean_asked=float(a.mean()),
        mean_extra=float(x.mean()),
        median_difference=float(np.median(a - x)),
        pearson_r=r,
        spearman_rho=rho,
        per_flight={i: (float(u), float(v)) for i, u, v in zip(ids, a, x, strict=True)},
    )
