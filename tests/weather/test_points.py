"""``WindField.at_points`` (weather.points): the field at fixed points for any time equals the
field's own 4-D query, raises the same errors, and is reused for the same points."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import weather

DATA = Path(__file__).resolve().parents[1] / "data" / "weather"
ESGG = weather.load(DATA / "esgg_weather_190410.nc")  # ERA5, 24 hourly times, pressure altitude
GFS = weather.load(DATA / "gfs.grb")  # global 2.5 deg, one time, geopotential height
T0, T1 = ESGG.metadata.time_range


@settings(max_examples=60, deadline=None)
@given(
    st.integers(0, 2**32 - 1),
    st.integers(1, 40),
)
def test_point_series_equals_the_field_query(seed: int, n: int) -> None:
    # on ISA pressure altitude the interpolation is multilinear: interpolating in space at
    # each valid time first, then in time, is the same sum in another order
    rng = np.random.default_rng(seed)
    lat, lon = rng.uniform(57.0, 59.0, n), rng.uniform(9.5, 14.0, n)
    alt = rng.uniform(0.0, 20000.0, n)
    series = ESGG.at_points(lat, lon, alt)
    for _ in range(3):
        t = rng.uniform(T0, T1, n)
        got, want = series.sample(t), ESGG.sample(lat, lon, alt, t)
        for a, b in ((got.u, want.u), (got.v, want.v), (got.temperature, want.temperature)):
            np.testing.assert_allclose(a, b, rtol=0, atol=1e-9)


def test_nodes_are_returned_exactly_and_single_time_fields_work() -> None:
    lat, lon, alt = np.array([57.5, 58.25]), np.array([10.0, 12.5]), np.array([3000.0, 9000.0])
    s = ESGG.at_points(lat, lon, alt).sample(np.full(2, ESGG.times[5]))
    np.testing.assert_allclose(s.u, ESGG.sample(lat, lon, alt, np.full(2, ESGG.times[5])).u)
    # a one-time forecast on geopotential height: no time interpolation at all
    la, lo, h = np.array([0.0, 45.0, -60.0]), np.array([0.0, 100.0, -170.0]), np.full(3, 10000.0)
    t = np.full(3, GFS.times[0])
    got, want = GFS.at_points(la, lo, h).sample(t), GFS.sample(la, lo, h, t)
    np.testing.assert_allclose(got.u, want.u, rtol=0, atol=1e-9)
    np.testing.assert_allclose(got.temperature, want.temperature, rtol=0, atol=1e-9)


def test_schedules_broadcast_over_the_points() -> None:
    # two paths of 4 samples (path, 1, sample) flown at 3 speed schedules (path, 3, sample)
    rng = np.random.default_rng(3)
    lat, lon = rng.uniform(57, 59, (2, 1, 4)), rng.uniform(10, 13, (2, 1, 4))
    alt = rng.uniform(500, 8000, (2, 1, 4))
    t = rng.uniform(T0, T1, (2, 3, 4))
    got = ESGG.at_points(lat, lon, alt).sample(t)
    b = np.broadcast_arrays(lat, lon, alt, t)
    want = ESGG.sample(*b)
    assert got.u.shape == (2, 3, 4)
    np.testing.assert_allclose(got.v, want.v, rtol=0, atol=1e-9)


@pytest.mark.parametrize(
    ("lat", "alt", "t", "coordinate"),
    [
        (58.0, 3000.0, T1 + 3600.0, "time"),  # after the forecast
        (58.0, 60000.0, T0, "altitude"),  # above the top level
        (70.0, 3000.0, T0, "lat"),  # north of the grid
    ],
)
def test_out_of_bounds_raises_what_the_field_raises(
    lat: float, alt: float, t: float, coordinate: str
) -> None:
    series = ESGG.at_points(np.array([58.0, lat]), np.array([12.0, 12.0]), np.array([1e3, alt]))
    with pytest.raises(weather.OutsideGridError) as got:
        series.sample(np.array([T0, t]))
    with pytest.raises(weather.OutsideGridError) as want:
        ESGG.sample([58.0, lat], [12.0, 12.0], [1e3, alt], [T0, t])
    assert got.value.extra["coordinate"] == coordinate
    assert (got.value.message, got.value.loc) == (want.value.message, want.value.loc)


def test_the_same_points_are_interpolated_once() -> None:
    lat, lon, alt = np.array([57.3, 58.6]), np.array([11.0, 13.0]), np.array([1500.0, 2500.0])
    first = ESGG.at_points(lat, lon, alt)
    assert ESGG.at_points(lat.copy(), lon.copy(), alt.copy()) is first  # by content
    assert ESGG.at_points(lat, lon, alt + 1.0) is not first
