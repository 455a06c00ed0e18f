"""replay.metrics: error statistics, STA changes, separation, order, throughput, timing."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import stats

from replay.metrics import (
    batch_timing,
    delay_comparison,
    error_stats,
    first_inside,
    hourly_counts,
    late_causes,
    order_agreement,
    phase_timing,
    separation_violations,
    sta_changes,
)

finite = st.floats(-5000, 5000, allow_nan=False)


def test_first_inside_needs_a_sample_outside_first():
    assert first_inside(np.array([50.0, 45.0, 39.0, 30.0]), 40.0) == 2
    assert first_inside(np.array([35.0, 30.0]), 40.0) is None  # first seen inside
    assert first_inside(np.array([50.0, 45.0]), 40.0) is None  # never reached


def test_error_stats_by_hand():
    s = error_stats(np.array([-30.0, 10.0, 20.0, 40.0]))
    assert s.n == 4
    assert s.median_abs == 25.0
    assert s.bias == 10.0
    assert math.isclose(s.rms, math.sqrt((900 + 100 + 400 + 1600) / 4))
    assert math.isclose(s.p90_abs, np.percentile([30, 10, 20, 40], 90))
    assert math.isnan(s.coverage) and s.n_interval == 0


def test_coverage_counts_actual_inside_interval():
    e = np.zeros(4)
    lo = np.array([-10.0, 5.0, -3.0, np.nan])  # lower end minus actual
    hi = np.array([10.0, 20.0, -1.0, np.nan])
    s = error_stats(e, lo, hi)
    assert s.n_interval == 3
    assert math.isclose(s.coverage, 1 / 3)


@settings(deadline=None)
@given(st.lists(finite, min_size=1, max_size=50))
def test_error_stats_invariants(xs):
    s = error_stats(np.array(xs))
    assert s.n == len(xs)
    assert s.median_abs <= s.p90_abs + 1e-9 or s.n < 2
    assert abs(s.bias) <= s.rms + 1e-9
    assert s.median_abs <= max(abs(x) for x in xs) + 1e-9


def test_sta_changes_flags_changes_after_freeze():
    t = np.array([0.0, 5, 10, 15, 20])
    sta = np.array([100.0, 100.2, 130.0, 130.0, 125.0])
    frozen = [False, False, False, True, True]
    ch = sta_changes(t, sta, frozen)
    assert [(c.t, round(c.delta, 6), c.after_freeze) for c in ch] == [
        (10.0, 29.8, False),
        (20.0, -5.0, True),
    ]


@settings(deadline=None)
@given(st.lists(st.tuples(finite, st.booleans()), min_size=1, max_size=30))
def test_sta_changes_sum_to_net_change(rows):
    sta = np.array([r[0] for r in rows])
    frozen = [r[1] for r in rows]
    ch = sta_changes(np.arange(sta.size, dtype=float), sta, frozen, tolerance=0.0)
    assert math.isclose(sum(c.delta for c in ch), sta[-1] - sta[0], abs_tol=1e-6)
    for c in ch:  # a change between answers k-1 and k is after freeze iff frozen before k
        assert c.after_freeze == any(frozen[: int(c.t)])


def test_separation_checks_every_pair_per_runway():
    ids = ["A", "B", "C", "D"]
    t = np.array([0.0, 100.0, 150.0, 120.0])
    req = np.full((4, 4), 90.0)
    req[0, 2] = 200.0  # a heavy leader A needs 200 s behind it, C is only 150 s after
    v = separation_violations(ids, t, ["03", "03", "03", "21"], req)
    pairs = {(x.leader, x.follower) for x in v}
    assert pairs == {("A", "C"), ("B", "C")}  # D is on another runway


@settings(deadline=None)
@given(st.lists(st.floats(0, 1e4, allow_nan=False), min_size=1, max_size=20), st.floats(1, 300))
def test_separation_respected_by_construction(gaps, sep):
    t = np.cumsum(np.array(gaps) + sep)
    req = np.full((t.size, t.size), sep)
    ids = [str(i) for i in range(t.size)]
    assert separation_violations(ids, t, ["r"] * t.size, req) == []


@settings(deadline=None)
@given(st.permutations(list(range(8))))
def test_order_agreement_swaps_are_inversions(perm):
    planned = np.arange(8, dtype=float)
    actual = np.array(perm, dtype=float)
    o = order_agreement(planned, actual)
    inversions = sum(1 for i in range(8) for j in range(i + 1, 8) if perm[i] > perm[j])
    assert o.swaps == inversions
    assert math.isclose(o.tau, stats.kendalltau(planned, actual).statistic)
    assert math.isclose(o.tau, 1 - 4 * inversions / (8 * 7))


def test_hourly_counts():
    t = np.array([3600.0 * 5 + 10, 3600.0 * 5 + 3000, 3600.0 * 6 + 1, 3600.0 * 6 + 2])
    assert hourly_counts(t, ["03", "03", "03", "21"]) == {
        "03": {18000: 2, 21600: 1},
        "21": {21600: 1},
    }


def test_batch_timing_counts_late_batches():
    tm = batch_timing(
        np.array([0.01, 0.02, 0.2]), np.array([1.0, 2.0, 3.5]), np.array([1.1, 2.1, 3.1])
    )
    assert tm.n == 3 and tm.late == 1 and tm.max == 0.2


def test_delay_comparison_pairs_common_flights():
    d = delay_comparison(
        {"A": 60.0, "B": 0.0, "C": 120.0, "X": 5.0}, {"A": 50.0, "B": 10.0, "C": 100.0}
    )
    assert d.n == 3
    assert math.isclose(d.mean_asked, 60.0) and math.isclose(d.mean_extra, 160 / 3)
    assert d.spearman_rho == 1.0


def _server(commit_io: float, rq: float = 0.0, gc: float = 0.0, cpu: float = 10.0) -> dict:
    """A batch's Server-Timing [ms]: ``cpu`` in apply, ``rq`` waiting for a core in apply, the
    commit blocked ``commit_io``; the write path is all of the request but 2 ms."""
    apply = {"dur": cpu + rq, "cpu": cpu, "rq": rq}
    commit = {"dur": 1.0 + commit_io, "cpu": 1.0, "rq": 0.0}
    update = apply["dur"] + commit["dur"]
    return {
        "app": {"dur": update + 2.0, "cpu": cpu + 2.0},
        "gc": {"dur": gc, "n": 1.0 if gc else 0.0},
        "apply": apply,
        "commit": commit,
        "update": {"dur": update, "cpu": cpu + 1.0, "rq": rq},
    }


def test_phase_timing_by_hand():
    servers = [_server(commit_io=float(k)) for k in range(101)]  # commit 1 .. 101 ms
    t = phase_timing(servers)
    assert t["commit"]["n"] == 101 and t["commit"]["max_ms"] == 101.0
    assert t["commit"]["p50_ms"] == 51.0 and t["commit"]["cpu_p50_ms"] == 1.0
    assert math.isclose(t["commit"]["blocked_p99_ms"], 99.0)
    assert t["apply"]["blocked_p99_ms"] == 0.0 and t["apply"]["rq_p99_ms"] == 0.0
    assert "cpu_p50_ms" not in t["gc"]  # the collector's entry has no CPU time
    assert t["app"]["cpu_p50_ms"] == 12.0 and "rq_p99_ms" not in t["app"]  # the process's
    assert phase_timing([]) == {}


def test_late_causes_name_the_part_that_alone_made_a_batch_late():
    budget = 0.080
    servers = [
        _server(commit_io=10.0),  # 25 ms in all (+ 2 ms outside): on time
        _server(commit_io=90.0),  # the WAL's sync
        _server(commit_io=0.0, rq=90.0),  # waiting for a core
        _server(commit_io=0.0, gc=75.0),  # the collector (its pause inside apply's CPU time)
        _server(commit_io=70.0, rq=70.0),  # neither alone would have kept it on time
    ]
    servers[3]["apply"]["cpu"] = 85.0
    servers[3]["apply"]["dur"] = 85.0
    servers[3]["update"]["dur"] = 87.0
    servers[3]["app"]["dur"] = 89.0
    elapsed = [(s["app"]["dur"] + 1.0) / 1000.0 for s in servers]  # 1 ms of HTTP round trip
    causes = late_causes(np.array(elapsed), servers, budget)
    assert causes == {"commit_io": 1, "run_queue": 1, "gc": 1, "several": 1}
    assert sum(causes.values()) == sum(e > budget for e in elapsed) == 4
