"""Distance and time to go along a path; the state-conditioned time to go (Ma §4.3, eq. 5)."""

from __future__ import annotations

import numpy as np
import pytest

from planner.atmosphere import tas_to_cas
from planner.paths import SpeedProfile
from planner.units import KT, NM
from radar_analysis.along_path import member_time_to_go, project_distance_to_go
from radar_analysis.estimator import PathLearner
from radar_analysis.match import match_track
from radar_analysis.prepare import LocalProjection, prepare_tracks
from radar_analysis.time_to_go import (
    TimeToGoModel,
    conditioned_time,
    fit_time_model,
    nominal_time,
    speed_ratio,
)
from tests.radar_analysis.synthetic import AIRPORT, make_tracks

# An L-shaped path: 10 km east, then 10 km north; distance to go 20, 10, 0 km.
WX = np.array([0.0, 10_000.0, 10_000.0])
WY = np.array([0.0, 0.0, 10_000.0])
WDTG = np.array([20_000.0, 10_000.0, 0.0])


def test_projection_on_the_path_and_beyond_its_ends() -> None:
    px = np.array([[-3_000.0, 0.0, 5_000.0, 10_500.0, 9_800.0, 10_000.0]])
    py = np.array([[0.0, 200.0, -300.0, 2_000.0, 9_000.0, 12_000.0]])
    got = project_distance_to_go(px, py, WX, WY, WDTG, search_fraction=None)
    # Expected by hand: 3 km before the entry -> 23 km; on the first leg 20 and 15 km; on the
    # second leg 8 and 1 km; 2 km past the end -> -2 km (the last leg extended).
    np.testing.assert_allclose(got[0], [23_000, 20_000, 15_000, 8_000, 1_000, -2_000], atol=1e-6)


def test_projection_never_goes_backwards() -> None:
    # A point that lags (a jitter back along the path) keeps the distance reached before it.
    px = np.array([[0.0, 6_000.0, 5_000.0, 10_000.0]])
    py = np.array([[0.0, 0.0, 0.0, 5_000.0]])
    got = project_distance_to_go(px, py, WX, WY, WDTG, search_fraction=None)
    np.testing.assert_allclose(got[0], [20_000, 14_000, 14_000, 5_000], atol=1e-6)


def test_member_time_to_go_at_constant_speed() -> None:
    v = 100.0  # [m/s]
    dtg = np.linspace(18_000.0, 500.0, 50)[None, :]  # starts 2 km in, stops 0.5 km short
    time = (18_000.0 - dtg) / v
    grid = np.array([20_000.0, 18_500.0, 18_000.0, 9_000.0, 300.0, 0.0])
    ttg, gs = member_time_to_go(dtg, time, np.full_like(dtg, v), grid, start_tolerance=1_000.0)
    # Constant speed: time to go = distance / speed, extended 1 km beyond the start and to the
    # end; 2 km beyond the start is out of the tolerance (no vote).
    assert np.isnan(ttg[0, 0])
    np.testing.assert_allclose(ttg[0, 1:], grid[1:] / v, rtol=1e-9, atol=1e-6)
    np.testing.assert_allclose(gs[0, 1:], v)


def _profile(v: float = 100.0, length: float = 20_000.0) -> SpeedProfile:
    d = np.linspace(length, 0.0, 41)
    return SpeedProfile(d, np.full(d.size, v), d / v)


def test_nominal_time_beyond_entry_at_entry_speed() -> None:
    p = _profile()
    assert nominal_time(p, np.array(10_000.0)) == pytest.approx(100.0)
    # 5 km before the entry at the entry's 100 m/s: 50 s more than the path's 200 s.
    assert nominal_time(p, np.array(25_000.0)) == pytest.approx(250.0)


def test_conditioned_time_limits() -> None:
    p = _profile()
    d, rho = np.array([20_000.0]), np.array([1.25])
    # No deviation, or decay 0: the nominal 200 s.
    assert conditioned_time(p, d, np.array([1.0]), np.zeros(1), 5_000.0, 0.0)[0] == (
        pytest.approx(200.0)
    )
    assert conditioned_time(p, d, rho, np.zeros(1), 0.0, 0.0)[0] == pytest.approx(200.0)
    # A deviation that never decays: 25% faster all the way, 200 / 1.25 = 160 s.
    assert conditioned_time(p, d, rho, np.zeros(1), 1e12, 0.0)[0] == pytest.approx(160.0)
    # Decay over 5 km on a constant profile: integral of ds / (v (1 + 0.25 exp(-s/5 km))).
    s = np.linspace(0.0, 20_000.0, 200_001)
    want = np.trapezoid(1.0 / (100.0 * (1.0 + 0.25 * np.exp(-s / 5_000.0))), s)
    got = conditioned_time(p, d, rho, np.zeros(1), 5_000.0, 0.0, n_legs=512)[0]
    assert got == pytest.approx(want, rel=1e-4)
    # The altitude term adds altitude_time x excess: 0.01 s/m x 300 m.
    assert conditioned_time(p, d, np.ones(1), np.array([300.0]), 5_000.0, 0.01)[0] == (
        pytest.approx(203.0)
    )


def test_speed_ratio_in_calibrated_airspeed() -> None:
    p = _profile(v=200.0)
    flown, elapsed = np.array(2_000.0), np.array(8.0)  # 250 m/s against the flow's 200
    same = speed_ratio(p, np.array(10_000.0), flown, elapsed, (0.5, 2.0))
    assert float(same) == pytest.approx(1.25)
    # 1,500 m below the path: the ratio is of CAS (ISA), not of ground speeds.
    low = speed_ratio(
        p, np.array(10_000.0), flown, elapsed, (0.5, 2.0), np.array(4_500.0), np.array(6_000.0)
    )
    want = tas_to_cas(250.0, 4_500.0) / tas_to_cas(200.0, 6_000.0)
    assert float(low) == pytest.approx(float(want), rel=1e-9)
    assert float(speed_ratio(p, np.array(10_000.0), flown, np.array(0.0), (0.5, 2.0))) == 1.0


def test_persistent_speed_deviation_is_learnt() -> None:
    # The synthetic generator gives every track one speed factor (0.85-1.15) for its whole path:
    # the deviation never decays, so the fit must choose a long decay, not "speed ignored".
    tracks, _ = make_tracks(3, per_route=12, seed=4)
    prepared = prepare_tracks(tracks, AIRPORT, 100)
    learner = PathLearner("ESGG").fit(prepared)
    model = fit_time_model(prepared, learner.library_.paths)
    assert model.speed_decay >= 40.0 * NM


def test_match_conditions_on_speed() -> None:
    tracks, _ = make_tracks(3, per_route=12, seed=4)
    learner = PathLearner("ESGG").fit(prepare_tracks(tracks, AIRPORT, 100))
    new, _ = make_tracks(3, per_route=4, seed=77)
    model = TimeToGoModel(speed_decay=1e9)
    for t in new:
        k = len(t) // 3
        sl = slice(0, k)
        args = (learner.library_, t.lat[sl], t.lon[sl], t.altitude[sl], learner.center_)
        timed = match_track(*args, time=t.time[sl], model=model)
        plain = match_track(*args, model=model)
        # Without times or speeds the flight is taken at the flow's speed.
        assert plain.speed_ratio == 1.0
        assert plain.time_to_go == pytest.approx(plain.nominal_time_to_go, rel=1e-2)
        # A flight faster than its flow is predicted sooner than the nominal, a slower one later.
        if timed.speed_ratio > 1.02:
            assert timed.time_to_go < timed.nominal_time_to_go
        if timed.speed_ratio < 0.98:
            assert timed.time_to_go > timed.nominal_time_to_go
        # With ground speeds instead of times, the same sign of the ratio (last point only).
        by_gs = match_track(*args, groundspeed=t.groundspeed[sl], model=model)
        assert (by_gs.speed_ratio - 1.0) * (timed.speed_ratio - 1.0) > -1e-3


def test_flight_before_the_entry_adds_the_distance_to_it() -> None:
    tracks, _ = make_tracks(3, per_route=12, seed=4)
    learner = PathLearner("ESGG").fit(prepare_tracks(tracks, AIRPORT, 100))
    path = learner.library_.paths[0]
    plane = LocalProjection(*learner.center_)
    wx, wy = plane.to_xy(path.lat, path.lon)
    # Two points 5 and 4 NM before the entry, on the first leg's line extended backwards.
    u = np.array([wx[0] - wx[1], wy[0] - wy[1]])
    u /= np.hypot(*u)
    px = wx[0] + u[0] * np.array([5.0, 4.0]) * NM
    py = wy[0] + u[1] * np.array([5.0, 4.0]) * NM
    lat, lon = plane.to_latlon(px, py)
    alt = np.full(2, path.waypoints[0].altitude.median)
    res = match_track(learner.library_, lat, lon, alt, learner.center_)
    cand = next(c for c in res.candidates if c.path_id == path.id)
    assert cand.distance_to_go == pytest.approx(path.distance + 4.0 * NM, abs=0.05 * NM)
    assert path.speed_profile is not None
    v_entry = path.speed_profile.groundspeed[0]
    assert cand.nominal_time_to_go == pytest.approx(
        path.nominal_time + 4.0 * NM / v_entry, rel=1e-3
    )
    assert v_entry > 100 * KT
