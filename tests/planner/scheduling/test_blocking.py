"""Time-distance blocking and the live schedule: acceptance 2 (property tests)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from planner.scheduling.live import LiveFlight, default_window, reschedule, to_arrivals
from planner.scheduling.problem import separation_violations
from planner.scheduling.separation import ICAO_CATEGORIES, RECAT_EU_CATEGORIES, SeparationRules
from planner.units import KT, NM

T0 = 1.7e9  # an arbitrary POSIX epoch for the synthetic traffic


def random_flights(rng, n, scheme="icao", mean_gap=70.0, runways=1):
    cats = ICAO_CATEGORIES if scheme == "icao" else RECAT_EU_CATEGORIES
    feeder = T0 + np.cumsum(rng.exponential(mean_gap, n))
    out = []
    for i in range(n):
        up = rng.uniform(500, 900)  # feeder -> gate [s]
        fin = rng.uniform(150, 250)  # gate -> threshold [s]
        eg, eg_max, fmin, fmax = default_window(feeder[i], feeder[i] + up, feeder[i] + up + fin)
        out.append(
            LiveFlight(
                callsign=f"F{i:03d}",
                runway=int(rng.integers(runways)),
                wake_category=str(rng.choice(cats)),
                eta_feeder=float(feeder[i]),
                eta_gate=float(feeder[i] + up),
                eta_runway=float(feeder[i] + up + fin),
                gate_earliest=eg,
                gate_latest=eg_max,
                final_min=fmin,
                final_max=fmax,
                final_groundspeed=float(rng.uniform(120, 150) * KT),
                gate_groundspeed=float(rng.uniform(180, 220) * KT),
                feeder_distance=40 * NM,
                gate_distance=10 * NM,
            )
        )
    return out


def check_schedule(flights, rules, sched):
    a = to_arrivals(flights, rules)
    r = sched.result
    # every ordered pair on a runway: wake separation at the threshold, spacing at the gate,
    # and the same order at the gate as at the threshold (no overtaking on the shared path)
    assert not separation_violations(a.runway_separation, r.sta_runway, a.runway)
    for w in np.unique(a.runway):
        idx = np.flatnonzero(a.runway == w)
        order = idx[np.argsort(r.sta_runway[idx], kind="stable")]
        assert np.all(np.diff(r.sta_gate[order]) >= -1e-9)
        gs = a.gate_separation[np.ix_(order, order)]
        gt = r.sta_gate[order]
        dt = gt[None, :] - gt[:, None]
        upper = np.triu(np.ones_like(dt, dtype=bool), 1)
        assert np.all(dt[upper] >= gs[upper] - 1e-6)
    free = ~r.frozen
    # the STA lies in the window, or the flight carries explicit upstream delay for the excess
    absorbed = r.path_stretch + r.holding
    assert np.all(r.sta_gate[free] >= a.gate_earliest[free] + absorbed[free] - 1e-6)
    assert np.all(r.sta_gate[free] <= a.gate_latest[free] + absorbed[free] + 1e-6)
    final = r.sta_runway - r.sta_gate
    assert np.all(final >= a.final_min - 1e-6) and np.all(final <= a.final_max + 1e-6)
    # delay bookkeeping: speed + stretch + holding = delay for every free flight
    assert np.allclose((r.speed + absorbed)[free], r.delay[free], atol=1e-6)
    assert np.all(r.holding >= 0) and np.all(r.path_stretch <= 180.0 + 1e-9)


@settings(max_examples=12, deadline=None)
@given(
    seed=st.integers(0, 2**31 - 1),
    scheme=st.sampled_from(["icao", "recat_eu"]),
    runways=st.integers(1, 2),
)
def test_200_random_arrivals_are_separated(seed, scheme, runways):
    rng = np.random.default_rng(seed)
    rules = SeparationRules(scheme=scheme)
    flights = random_flights(rng, 200, scheme, mean_gap=rng.uniform(40, 120), runways=runways)
    sched = reschedule(flights, rules, now=T0, freeze_horizon=0.0)
    check_schedule(flights, rules, sched)


@settings(max_examples=10, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), horizon=st.floats(600, 3600))
def test_new_flight_never_moves_a_frozen_sta(seed, horizon):
    rng = np.random.default_rng(seed)
    rules = SeparationRules()
    flights = random_flights(rng, 60, mean_gap=60.0)
    now = T0 + 900.0
    first = reschedule(flights, rules, now=now, freeze_horizon=horizon)
    frozen_before = first.result.sta_runway <= now + horizon
    # a newcomer that wants the runway right in the middle of the frozen block
    target = (
        float(np.median(first.result.sta_runway[frozen_before]))
        if frozen_before.any()
        else float(first.result.sta_runway[0])
    )
    new = random_flights(rng, 1)[0]
    shift = target - new.eta_runway
    new = LiveFlight(
        **{
            **new.__dict__,
            "callsign": "NEW1",
            "eta_feeder": new.eta_feeder + shift,
            "eta_gate": new.eta_gate + shift,
            "eta_runway": target,
            "gate_earliest": new.gate_earliest + shift,
            "gate_latest": new.gate_latest + shift,
            "wake_category": "H",
        }
    )
    second = reschedule([*flights, new], rules, now=now, freeze_horizon=horizon, previous=first)
    idx = np.flatnonzero(frozen_before)
    assert np.array_equal(second.result.sta_runway[idx], first.result.sta_runway[idx])
    assert np.array_equal(second.result.sta_gate[idx], first.result.sta_gate[idx])
    assert np.all(second.result.frozen[idx])
    check_schedule([*flights, new], rules, second)


def test_isolated_flight_lands_at_its_eta():
    rng = np.random.default_rng(1)
    f = random_flights(rng, 1)
    sched = reschedule(f, SeparationRules(), now=T0)
    assert sched.result.sta_runway[0] == pytest.approx(f[0].eta_runway)
    assert sched.result.delay[0] == pytest.approx(0.0)


def test_two_simultaneous_flights_get_wake_separation():
    # Heavy then Light with the same ETA: the light one follows by 6 NM at its ground speed
    # (ICAO H->L, separation.py) = 6 NM / 120 kt = 180 s of delay; speed control reaches at
    # most gate_latest + final_max = 690 + 230 = 920 s, i.e. 120 s after the 800 s ETA, so the
    # remaining 60 s are path stretching
    rng = np.random.default_rng(2)
    a, b = random_flights(rng, 2)
    common = {
        "eta_feeder": T0,
        "eta_gate": T0 + 600,
        "eta_runway": T0 + 800,
        "gate_earliest": T0 + 570,
        "gate_latest": T0 + 690,
        "final_min": 190.0,
        "final_max": 230.0,
    }
    a = LiveFlight(**{**a.__dict__, **common, "wake_category": "H", "final_groundspeed": 140 * KT})
    b = LiveFlight(
        **{
            **b.__dict__,
            **common,
            "eta_feeder": T0 + 1,
            "wake_category": "L",
            "final_groundspeed": 120 * KT,
        }
    )
    r = reschedule([a, b], SeparationRules(), now=T0).result
    assert r.sta_runway[0] == pytest.approx(T0 + 800)
    assert r.sta_runway[1] - r.sta_runway[0] == pytest.approx(6 * NM / (120 * KT), abs=1e-6)
    assert r.speed[1] == pytest.approx(120.0, abs=1e-6)
    assert r.path_stretch[1] == pytest.approx(60.0, abs=1e-6) and r.holding[1] == 0.0


def test_window_too_short_goes_to_path_stretch_then_holding():
    # 5 identical M flights with the same ETA: each needs 3 NM / 135 kt = 80 s more than the
    # previous; the window allows 120 s (gate) + 40 s (final) of speed control, so later
    # flights carry path stretch (<= 180 s) and then holding
    rng = np.random.default_rng(3)
    base = random_flights(rng, 1)[0]
    flights = [
        LiveFlight(
            **{
                **base.__dict__,
                "callsign": f"M{i}",
                "eta_feeder": T0 + i * 0.1,
                "eta_gate": T0 + 600,
                "eta_runway": T0 + 800,
                "gate_earliest": T0 + 570,
                "gate_latest": T0 + 690,
                "final_min": 190.0,
                "final_max": 230.0,
                "wake_category": "M",
                "final_groundspeed": 135 * KT,
                "gate_groundspeed": 400 * KT,
            }
        )
        for i in range(8)
    ]
    r = reschedule(flights, SeparationRules(use_runway_occupancy=False), now=T0).result
    gaps = np.diff(np.sort(r.sta_runway))
    assert np.allclose(gaps, 3 * NM / (135 * KT), atol=1e-6)
    assert r.holding.max() > 0.0 and r.path_stretch.max() == pytest.approx(180.0)
    assert np.all((r.holding == 0) | np.isclose(r.path_stretch, 180.0))


@settings(max_examples=200, deadline=None)
@given(st.integers(0, 2**31 - 1), st.integers(1, 30))
def test_wake_prefilter_keeps_exactly_what_fit_does_not_refuse_at_the_threshold(seed, n):
    """blocking._clear_of_wake drops a candidate touchdown time exactly when one of _fit's
    two threshold tests refuses it (a leader r_k <= r < r_k + S_kj, a follower r < r_k <
    r + S_jk), keeping the ascending order: the scheduler's result is that of trying every
    candidate, at a fraction of the cost in a dense lane."""
    from planner.scheduling.blocking import _clear_of_wake

    rng = np.random.default_rng(seed)
    lane_r = np.sort(rng.uniform(0, 600, n))
    ks = rng.permutation(n + 1)[:n]
    j = int(np.setdiff1d(np.arange(n + 1), ks)[0])
    sr = rng.choice([60.0, 90.0, 120.0, 180.0], size=(n + 1, n + 1))
    # candidates as the scheduler makes them: the base and the times after each leader
    cands = np.unique(np.concatenate([[float(rng.uniform(0, 600))], lane_r + sr[ks, j]]))
    cands = np.concatenate([cands, lane_r[:3]])  # and some exactly on a lane time
    cands.sort()

    def refused(r: float) -> bool:
        lead = any(rk <= r < rk + sr[k, j] for rk, k in zip(lane_r, ks, strict=True))
        follow = any(r < rk < r + sr[j, k] for rk, k in zip(lane_r, ks, strict=True))
        return lead or follow

    assert _clear_of_wake(cands, lane_r, ks, j, sr) == [float(r) for r in cands if not refused(r)]


@settings(max_examples=200, deadline=None)
@given(st.integers(0, 2**31 - 1), st.integers(0, 30))
def test_candidates_are_the_sorted_unique_clear_times(seed, n):
    """blocking._candidates (tested unsorted, only the kept ones sorted) tries the same times
    in the same order as sorting and deduplicating every candidate first, then dropping
    those a wake separation rules out (the scheduler before): repeats aside, which _fit
    answers alike."""
    from planner.scheduling.blocking import _candidates, _clear_of_wake, _Lane

    rng = np.random.default_rng(seed)
    j = n
    sr = rng.choice([60.0, 90.0, 120.0, 180.0], size=(n + 1, n + 1))
    sg = rng.choice([0.0, 45.0, 75.0], size=(n + 1, n + 1))
    lane = _Lane(n + 1)
    for k in rng.permutation(n).tolist():  # inserted out of order, as the scheduler does
        r = float(rng.choice([rng.uniform(0, 900), 300.0]))  # some touchdowns shared
        lane.insert(r, r - float(rng.uniform(200, 400)), k)
    assert lane.r == sorted(lane.r)
    base = float(rng.choice([rng.uniform(0, 900), *(lane.r[:1] or [0.0])]))
    final_min = float(rng.uniform(150, 300))
    got = _candidates(lane, j, base, sr, sg, final_min)
    if not lane.k:
        assert got == [base]
        return
    ks, lr, lg = np.asarray(lane.k), np.asarray(lane.r), np.asarray(lane.g)
    c = np.concatenate([lr + sr[ks, j], lg + sg[ks, j] + final_min])
    ref = _clear_of_wake(np.concatenate([[base], np.unique(c[c > base])]), lr, ks, j, sr)
    assert list(dict.fromkeys(got)) == ref
    assert got == sorted(got)
