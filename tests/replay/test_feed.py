"""replay.feed: flights from the real files and the radar scans a replay sends."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from radar_analysis.segment import Track
from replay.driver import load_flights
from replay.feed import callsign_of, replay_flights, scans, synthetic_icao24

DATA = Path(__file__).resolve().parents[1] / "data" / "tracks"


def _track(fid: str, t0: float, n: int, dt: float) -> Track:
    t = t0 + dt * np.arange(n, dtype=float)
    lat = 57.0 + 0.01 * np.arange(n)
    lon = np.full(n, 12.0)
    return Track(fid, t, lat, lon, np.full(n, 3000.0), np.full(n, 100.0))


def test_callsigns_drop_the_date_prefix():
    assert callsign_of("190410AFL2180") == "AFL2180"
    assert callsign_of("220708EIN104") == "EIN104"
    assert callsign_of("-SAS123") == "SAS123"
    assert callsign_of("190410SCW4x#1") == "SCW4XK1"
    assert len(synthetic_icao24("x")) == 6 and synthetic_icao24("x") == synthetic_icao24("x")


def test_overlapping_flights_get_distinct_callsigns():
    fl = replay_flights([_track("190410ABC1", 0, 20, 5), _track("190411ABC1", 50, 20, 5)])
    assert fl[0].callsign == "ABC1" and fl[1].callsign != "ABC1"
    apart = replay_flights([_track("190410ABC1", 0, 20, 5), _track("190411ABC1", 1e5, 20, 5)])
    assert [f.callsign for f in apart] == ["ABC1", "ABC1"]  # a later day may reuse it


def test_esgg_day_streams_every_point_once():
    flights = load_flights(DATA / "ESGG_190410_actual_trajectories_with_IDs.csv", "esgg")
    assert len(flights) == 90
    start = min(float(f.time[0]) for f in flights)
    end = max(float(f.time[-1]) for f in flights)
    sent = sum(s.flight.size for s in scans(flights, start, end, 5.0))
    # the file is sampled every 5 s: one point per flight and scan is nearly every point (a
    # few samples come closer than 5 s apart; only the later one of a scan is sent)
    expected = sum(np.unique(np.ceil((f.time - start) / 5.0 - 1e-9)).size for f in flights)
    assert sent == expected
    assert sent > 0.99 * sum(len(f) for f in flights)


@settings(max_examples=30, deadline=None)
@given(
    st.lists(
        st.tuples(st.floats(0, 500), st.integers(2, 60), st.sampled_from([1.0, 2.5, 5.0, 7.0])),
        min_size=1,
        max_size=5,
    ),
    st.floats(1.0, 10.0),
)
def test_scans_report_only_the_past_and_the_latest_point(specs, period):
    flights = replay_flights([_track(f"F{i}", t0, n, dt) for i, (t0, n, dt) in enumerate(specs)])
    start = 0.0
    end = max(float(f.time[-1]) for f in flights) + period
    last_t = -np.inf
    for s in scans(flights, start, end, period):
        assert s.t > last_t
        last_t = s.t
        assert np.unique(s.flight).size == s.flight.size  # one report per flight and scan
        for fi, pi in zip(s.flight, s.point, strict=True):
            tp = flights[fi].time[pi]
            assert s.t - period < tp <= s.t + 1e-9  # seen by then, inside this scan
            later = flights[fi].time[pi + 1] if pi + 1 < len(flights[fi]) else np.inf
            assert later > s.t - 1e-9  # the latest point of the scan
