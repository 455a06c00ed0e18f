"""replay.truth: landing runway, threshold time, distance to go and TMA transit."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from pyproj import Geod

from radar_analysis.segment import Track
from replay.driver import load_flights, registry_runways
from replay.feed import replay_flights
from replay.truth import (
    Runway,
    Transit,
    distance_to_go,
    extra_tma_time,
    landing_runway,
    threshold_crossing,
    tma_transit,
)

DATA = Path(__file__).resolve().parents[1] / "data" / "tracks"
GEOD = Geod(ellps="WGS84")
RW = Runway("26", 53.42, -6.25, 275.0)


def _approach(gs: float, stop_before: float, n: int = 40, dt: float = 5.0):
    """A straight-in approach along RW's centreline at ``gs`` [m/s], ending ``stop_before``
    [m] before the threshold."""
    back = (RW.heading + 180.0) % 360.0
    d = stop_before + gs * dt * np.arange(n)[::-1]
    lon, lat, _ = GEOD.fwd(np.full(n, RW.lon), np.full(n, RW.lat), np.full(n, back), d)
    t = 1000.0 + dt * np.arange(n)
    return replay_flights(
        [
            Track(
                "220708TST1", t, np.asarray(lat), np.asarray(lon), np.full(n, 900.0), np.full(n, gs)
            )
        ]
    )[0]


@settings(deadline=None)
@given(st.floats(60, 90), st.floats(100, 20000))
def test_extrapolated_threshold_time_is_distance_over_last_speed(gs, stop):
    f = _approach(gs, stop)
    assert landing_runway(f, [RW, Runway("08", 53.42, -6.30, 95.0)]) == RW
    ld = threshold_crossing(f, RW)
    assert math.isclose(ld.extrapolated, stop, rel_tol=1e-3)
    assert math.isclose(ld.time, f.time[-1] + stop / gs, abs_tol=0.2)
    dtg = distance_to_go(f, ld, RW)
    assert math.isclose(dtg[-1], stop, rel_tol=1e-3)
    assert np.all(np.diff(dtg) < 0)


def test_crossing_is_interpolated():
    f = _approach(70.0, -175.0)  # the last point is 175 m past the threshold, 2.5 s after it
    ld = threshold_crossing(f, RW)
    assert ld.extrapolated == 0.0
    assert math.isclose(ld.time, f.time[-1] - 175.0 / 70.0, abs_tol=0.05)


def test_real_days_land_on_their_runways():
    esgg = load_flights(DATA / "ESGG_190410_actual_trajectories_with_IDs.csv", "esgg")
    rws = registry_runways("ESGG")
    got = [landing_runway(f, rws) for f in esgg]
    assert all(r is not None and r.id == "03" for r in got)  # the day landed on 03
    ext = [threshold_crossing(f, r).extrapolated for f, r in zip(esgg, got, strict=True) if r]
    assert 5 * 1852 < np.median(ext) < 13 * 1852  # ends ~11 NM out on final (PROVENANCE)
    eidw = load_flights(DATA / "EIDW_PM_WEST_dataset_week2.csv.gz", "eidw")
    rws = registry_runways("EIDW")
    landed = [r for f in eidw if (r := landing_runway(f, rws)) is not None]
    assert len(landed) == 24 and {r.id for r in landed} == {"28L"}


def test_tma_transit_and_extra_time():
    f = _approach(70.0, 1000.0, n=200)
    ld = threshold_crossing(f, RW)
    tr = tma_transit(f, ld, RW, 20_000.0)
    assert tr is not None and math.isclose(tr.transit, 19_000.0 / 70.0 + 1000.0 / 70.0, abs_tol=6)
    assert tma_transit(f, ld, RW, 1e6) is None  # it started inside: its entry was not seen
    ts = [Transit(str(i), 0.0, 10.0, 600.0 + 60 * i) for i in range(5)] + [
        Transit("x", 0, 200.0, 1.0)
    ]
    extra = extra_tma_time(ts)
    assert "x" not in extra  # a sector with one flight has no unimpeded reference
    assert min(extra.values()) < 0 < max(extra.values())
    assert math.isclose(extra["4"] - extra["0"], 240.0)
