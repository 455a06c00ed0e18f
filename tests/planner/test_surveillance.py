"""Screening of surveillance reports and the flight states (planner.surveillance), on the real
ESGG arrivals of 2019-04-10 (tests/data/tracks, OpenSky ADS-B every 5 s) where a test needs a
real track, and on hand-made glitches (a jump, a resend, a late report) added to them."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from planner.surveillance import (
    DROP_REASONS,
    Fix,
    Reports,
    Track,
    distance_from,
    flight_states,
    screen_reports,
)
from planner.units import FT, KT, NM
from radar_analysis.presets import ESGG

DATA = Path(__file__).resolve().parents[1] / "data" / "tracks"
# Runway 03 threshold as in the demo airport (app/demo/schedule/esgg.json) and its mean as the
# airport reference, as app.services.surveillance.airport_center takes it.
THRESHOLD = np.array([[57.6366, 12.2538, 154.0]])
CENTER = (57.6366, 12.2538)
RADIUS = 100 * NM


@pytest.fixture(scope="module")
def esgg() -> dict[str, pd.DataFrame]:
    raw = ESGG.read_csv((DATA / "ESGG_190410_actual_trajectories_with_IDs.csv").read_bytes())
    return {
        str(fid): g.sort_values("timestamp").reset_index(drop=True)
        for fid, g in raw.groupby("flightID")
    }


def _reports(frame: pd.DataFrame, callsign: str = "SAS1") -> Reports:
    n = len(frame)
    return Reports(
        callsign=np.full(n, callsign, dtype="<U8"),
        time=frame["timestamp"].to_numpy(dtype=float),
        lat=frame["lat"].to_numpy(dtype=float),
        lon=frame["lon"].to_numpy(dtype=float),
        altitude=frame["baroAltitude"].to_numpy(dtype=float) * FT,
        groundspeed=np.full(n, np.nan),
        track=np.full(n, np.nan),
    )


def _track(r: Reports, sl: slice = slice(None)) -> Track:
    return Track(r.time[sl], r.lat[sl], r.lon[sl], r.altitude[sl], r.groundspeed[sl], r.track[sl])


def test_real_tracks_lose_only_their_altitude_glitches(esgg: dict[str, pd.DataFrame]) -> None:
    """The 90 real tracks are taken but for the few reports no aircraft could have flown:
    AFL2180's altitude spike (9,924 ft to 30,922 ft in 10 s and back: its 6 reports) and the
    one report of SAS161 and VKG812 in the middle of a step of their reported altitude (after
    which the new altitude becomes the reference)."""
    dropped = {}
    total = 0
    for fid, f in esgg.items():
        r = _reports(f)
        s = screen_reports(r, {}, CENTER, RADIUS, received=float(r.time.max()))
        assert set(s.reason) <= {"", "impossible_jump"}
        assert np.all(np.diff(r.time[s.order]) > 0)
        total += len(r)
        if not s.accepted.all():
            dropped[fid] = np.flatnonzero(~s.accepted)
    assert set(dropped) == {"190410AFL2180", "190410SAS161", "190410VKG812"}
    spike = esgg["190410AFL2180"]["baroAltitude"].to_numpy()
    assert list(dropped["190410AFL2180"]) == list(np.flatnonzero(spike > 20000))
    assert sum(len(v) for v in dropped.values()) == 8 and total > 9000


def test_a_step_in_altitude_becomes_the_reference_over_batches() -> None:
    """A stale altitude snapping to the true one: one report per batch, as a live feed sends
    them; the first five at the new altitude are dropped, from then on the track goes on."""
    t = np.arange(12) * 5.0
    alt = np.where(t < 10, 11000.0, 4500.0)  # 21,300 ft down in 5 s: impossible
    lat = 57.0 + t * 1e-4
    last, pending, taken = None, {}, []
    for i in range(12):
        r = Reports(
            np.array(["AB12"], dtype="<U8"),
            t[i : i + 1],
            lat[i : i + 1],
            np.full(1, 12.0),
            alt[i : i + 1],
            np.full(1, np.nan),
            np.full(1, np.nan),
        )
        s = screen_reports(
            r,
            {} if last is None else {"AB12": last},
            (57.0, 12.0),
            RADIUS,
            received=1e9,
            pending=pending,
        )
        pending = s.pending
        if s.accepted[0]:
            taken.append(i)
            last = Fix(float(t[i]), float(lat[i]), 12.0, float(alt[i]))
    assert taken == [0, 1, 6, 7, 8, 9, 10, 11]


def test_each_glitch_is_dropped_with_its_reason(esgg: dict[str, pd.DataFrame]) -> None:
    f = esgg[next(iter(esgg))]
    r = _reports(f.iloc[40:60])
    last = Fix(float(r.time[0]) - 5.0, float(r.lat[0]), float(r.lon[0]), float(r.altitude[0]))
    n = len(r)
    cs = np.array([*(["SAS1"] * n), "SAS1", "SAS1", "SAS1", "SAS1", "SAS2"], dtype="<U8")
    # a resend of report 3, a late one older than the stored fix, a 30 NM jump 5 s after
    # report 7, a report one hour ahead of the clock, another flight 150 NM away
    extra_t = [r.time[3], last.time - 60.0, r.time[7] + 2.5, r.time[-1] + 3600.0, r.time[0]]
    lat = [r.lat[3], r.lat[0], r.lat[7] + 0.5, r.lat[-1], CENTER[0] + 2.5]
    rep = Reports(
        callsign=cs,
        time=np.concatenate([r.time, extra_t]),
        lat=np.concatenate([r.lat, lat]),
        lon=np.concatenate([r.lon, [r.lon[3], r.lon[0], r.lon[7], r.lon[-1], CENTER[1]]]),
        altitude=np.concatenate([r.altitude, [r.altitude[3], *r.altitude[[0, 7, -1, 0]]]]),
        groundspeed=np.full(n + 5, np.nan),
        track=np.full(n + 5, np.nan),
    )
    s = screen_reports(rep, {"SAS1": last}, CENTER, RADIUS, received=float(r.time[-1]))
    assert list(s.reason[n:]) == [
        "duplicate",
        "out_of_order",
        "impossible_jump",
        "future",
        "outside_radius",
    ]
    assert s.accepted[:n].all()  # the jump drops itself, not the reports after it
    assert s.counts() == {
        "future": 1,
        "outside_radius": 1,
        "out_of_order": 1,
        "duplicate": 1,
        "impossible_jump": 1,
    }
    assert set(s.counts()) == set(DROP_REASONS)


def test_a_jump_back_to_the_track_is_not_a_jump() -> None:
    """After a glitch the next good report is compared with the last good one, not the glitch."""
    t = np.arange(5) * 5.0
    lat = np.array([57.0, 57.005, 58.0, 57.015, 57.02])  # report 2 is 55 NM off
    r = Reports(
        np.full(5, "AB12", dtype="<U8"),
        t,
        lat,
        np.full(5, 12.0),
        np.full(5, 3000.0),
        np.full(5, np.nan),
        np.full(5, np.nan),
    )
    s = screen_reports(r, {}, (57.0, 12.0), RADIUS, received=100.0)
    assert list(s.reason) == ["", "", "impossible_jump", "", ""]


@settings(max_examples=60, deadline=None)
@given(
    st.lists(st.integers(0, 40), min_size=1, max_size=60),
    st.integers(0, 2**31 - 1),
)
def test_never_twice_never_backwards(times: list[int], seed: int) -> None:
    """Whatever order and repetition the reports come in, the taken ones of a flight have
    strictly increasing times, none at or before its stored fix, and every time that was
    sent later than the stored fix is taken once (slow, smooth motion: no jump)."""
    rng = np.random.default_rng(seed)
    n = len(times)
    cs = rng.choice(np.array(["AA1", "BB2"], dtype="<U8"), n)
    t = np.array(times, dtype=float) * 5.0
    lat = 57.0 + t * 1e-4 + (cs == "BB2") * 0.2
    r = Reports(
        cs, t, lat, np.full(n, 12.0), np.full(n, 1000.0), np.full(n, np.nan), np.full(n, np.nan)
    )
    last = {"AA1": Fix(50.0, 57.0 + 50e-4, 12.0, 1000.0)}
    s = screen_reports(r, last, (57.0, 12.0), RADIUS, received=1e9)
    for c in ("AA1", "BB2"):
        taken = t[s.order][cs[s.order] == c]
        assert np.all(np.diff(taken) > 0)
        floor = 50.0 if c == "AA1" else -1.0
        assert set(taken) == {x for x in t[cs == c] if x > floor}
    assert set(s.reason) <= {"", "duplicate", "out_of_order"}


def test_real_arrivals_are_inbound_and_never_leave(esgg: dict[str, pd.DataFrame]) -> None:
    """Every real ESGG arrival is inbound within its first minute of reports (most from their
    first two; one flying across the airport's bearing needs more), and along its whole track
    (trombones and downwind legs included) it is never taken to have left."""
    tracks, prefixes = [], []
    for f in esgg.values():
        r = _reports(f)
        ok = screen_reports(r, {}, CENTER, RADIUS, received=float(r.time.max())).accepted
        r = Reports(*(a[ok] for a in vars(r).values()))  # what the service keeps
        tracks.append(_track(r, slice(0, 13)))
        for k in range(2, len(r), 12):  # every minute of the track, the last 20 min of it
            k0 = int(np.searchsorted(r.time, r.time[k] - 1200.0))
            prefixes.append(_track(r, slice(k0, k + 1)))
    new = flight_states(tracks, [False] * len(tracks), center=CENTER, thresholds=THRESHOLD)
    assert new.count("inbound") == len(tracks), new
    first = [Track(*(a[:2] for a in vars(t).values())) for t in tracks]
    two = flight_states(first, [False] * len(first), center=CENTER, thresholds=THRESHOLD)
    assert two.count("inbound") >= 0.95 * len(first) and "landed" not in two
    seen = flight_states(prefixes, [True] * len(prefixes), center=CENTER, thresholds=THRESHOLD)
    assert set(seen) == {"inbound"}


def test_a_departure_is_not_taken_and_a_landing_is_seen(esgg: dict[str, pd.DataFrame]) -> None:
    f = esgg[next(iter(esgg))]
    r = _reports(f)
    # its last 40 s flown backwards: climbing out along the final, as a departure does
    dep = Track(
        r.time[:8],
        r.lat[::-1][:8],
        r.lon[::-1][:8],
        r.altitude[::-1][:8],
        r.groundspeed[:8],
        r.track[:8],
    )
    # a touchdown: the threshold at 50 ft above its elevation
    lat, lon, elev = THRESHOLD[0]
    td = Track(
        np.array([0.0, 5.0]),
        np.array([lat - 0.005, lat]),
        np.array([lon - 0.004, lon]),
        np.array([elev + 300 * FT, elev + 50 * FT]),
        np.full(2, 140 * KT),
        np.full(2, 30.0),
    )
    # on the ground, taxiing at 15 kt 1 NM from the threshold
    taxi = Track(
        np.array([0.0]),
        np.array([lat + 0.01]),
        np.array([lon]),
        np.array([elev]),
        np.array([15 * KT]),
        np.array([np.nan]),
    )
    states = flight_states(
        [dep, td, taxi, td], [False, True, True, False], center=CENTER, thresholds=THRESHOLD
    )
    assert states == ["not_inbound", "landed", "landed", "landed"]


def test_a_flight_flying_away_has_left() -> None:
    """An overflight: passes 10 NM from the airport, then flies on 30 NM: left."""
    lat = CENTER[0] + np.linspace(-0.5, 0.7, 25)
    lon = np.full(25, CENTER[1] + 10 * NM / (1852 * 60 * np.cos(np.radians(57.6))))
    t = np.arange(25) * 60.0
    tr = Track(t, lat, lon, np.full(25, 35000 * FT), np.full(25, np.nan), np.full(25, np.nan))
    d = distance_from(CENTER[0], CENTER[1], lat, lon)
    assert d[-1] - d.min() > 15 * NM
    assert flight_states([tr], [True], center=CENTER, thresholds=THRESHOLD) == ["left"]
    # a single report with a track: towards the airport is inbound, away from it is not
    one = [
        Track(t[:1], lat[:1], lon[:1], np.array([9000.0]), np.array([np.nan]), np.array([h]))
        for h in (0.0, 180.0, np.nan)
    ]
    states = flight_states(one, [False] * 3, center=CENTER, thresholds=THRESHOLD)
    assert states == ["inbound", "not_inbound", "undetermined"]
