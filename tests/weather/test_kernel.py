"""The compiled interpolation (weather.kernel) equals the numpy reference
(``WindField._evaluate_reference``) to rounding, on every kind of field the decoders build:
pressure and geopotential verticals, one and several valid times, lat/lon (regional, global
periodic) and projected grids, with and without temperature, with missing values, for points
inside and outside the field."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import weather
from weather.field import WindField
from weather.grid import LatLonGrid

DATA = Path(__file__).resolve().parents[1] / "data" / "weather"
ESGG = weather.load(DATA / "esgg_weather_190410.nc")  # pressure, 24 times, t, regional
UV = weather.load(DATA / "uv_on_different_levels.grib")  # pressure, 2 times, no t, global
GFS = weather.load(DATA / "gfs.grb")  # geopotential, 1 time, global
ETA = weather.load(DATA / "eta.grb")  # geopotential, 1 time, Lambert conformal


def _two_times(f: WindField) -> WindField:
    """A geopotential field with a second valid time 6 h on: winds and heights changed."""
    assert f.height is not None
    t0 = float(f.times[0])
    values = np.ascontiguousarray(np.concatenate([f.values, f.values * 0.7 + 3.0], axis=2))
    height = np.ascontiguousarray(np.concatenate([f.height, f.height + 40.0], axis=1))
    return replace(f, times=np.array([t0, t0 + 6 * 3600.0]), values=values, height=height,
                   time_tolerance=0.0)  # fmt: skip


def _with_gaps(f: WindField) -> WindField:
    """``f`` with a few missing values (NaN, as a GRIB bitmap decodes)."""
    values = f.values.copy()
    flat = values.reshape(-1)
    flat[np.random.default_rng(3).choice(flat.size, flat.size // 50, replace=False)] = np.nan
    return replace(f, values=values)


GFS2 = _two_times(GFS)
FIELDS = {"esgg": ESGG, "uv": UV, "gfs": GFS, "eta": ETA, "gfs_two_times": GFS2,
          "esgg_gaps": _with_gaps(ESGG)}  # fmt: skip


Points = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]


def _points(f: WindField, rng: np.random.Generator, n: int, spill: float) -> Points:
    """``n`` points in the field's box, time range and up to its top, ``spill`` of each range
    beyond it (so some points are outside)."""
    b, (t0, t1) = f.metadata.bbox, f.metadata.time_range
    lon_hi = b.lon_max if b.lon_max >= b.lon_min else b.lon_max + 360.0

    def u(lo: float, hi: float) -> np.ndarray:
        pad = spill * (hi - lo)
        return rng.uniform(lo - pad, hi + pad, n)

    top = float(f.level_altitude[-1])
    return u(b.lat_min, b.lat_max), u(b.lon_min, lon_hi), u(-200.0, top), u(t0, t1)


def _assert_same(f: WindField, pts: Points, variables: tuple[int, ...]) -> None:
    got, alt, inside = f._evaluate(*pts, variables, "nan")
    ref, alt_ref, inside_ref = f._evaluate_reference(*pts, variables, "nan")
    np.testing.assert_array_equal(inside, inside_ref)
    np.testing.assert_array_equal(alt, alt_ref)
    for g, r in zip(got, ref, strict=True):
        np.testing.assert_allclose(g, r, rtol=1e-12, atol=1e-9, equal_nan=True)


@settings(max_examples=40, deadline=None)
@given(
    name=st.sampled_from(sorted(FIELDS)),
    seed=st.integers(0, 2**32 - 1),
    n=st.integers(1, 300),
    spill=st.sampled_from([0.0, 0.05, 0.3]),
)
def test_kernel_equals_the_numpy_reference(name: str, seed: int, n: int, spill: float) -> None:
    f = FIELDS[name]
    pts = _points(f, np.random.default_rng(seed), n, spill)
    _assert_same(f, pts, (0, 1, 2) if f.has_temperature else (0, 1))
    _assert_same(f, pts, (1,))


@pytest.mark.parametrize("name", sorted(FIELDS))
def test_kernel_at_the_nodes_and_edges(name: str) -> None:
    # on the nodes themselves (fractions 0 and 1, the axes' ends) both return the same values
    f = FIELDS[name]
    ay, ax = f.grid.axes
    if isinstance(f.grid, LatLonGrid):
        lat, lon = np.meshgrid(ay, ax, indexing="ij")
    else:
        lat, lon = f.grid.lat2d, f.grid.lon2d
    k = lat.size
    t = np.resize(f.times, k)
    alt = np.resize(f.level_altitude, k)
    _assert_same(f, (lat.ravel(), lon.ravel(), alt, t), (0, 1))


@pytest.mark.parametrize("name", sorted(FIELDS))
def test_kernel_refusals_are_the_references(name: str) -> None:
    # bounds="raise": the point named, and how, is the reference's
    f = FIELDS[name]
    lat, lon, alt, t = _points(f, np.random.default_rng(5), 200, 0.3)
    with pytest.raises(weather.OutsideGridError) as got:
        f._evaluate(lat, lon, alt, t, (0, 1), "raise")
    with pytest.raises(weather.OutsideGridError) as ref:
        f._evaluate_reference(lat, lon, alt, t, (0, 1), "raise")
    assert got.value.loc == ref.value.loc and got.value.extra == ref.value.extra


@settings(max_examples=40, deadline=None)
@given(
    name=st.sampled_from(["esgg", "gfs", "gfs_two_times", "uv"]),
    seed=st.integers(0, 2**32 - 1),
    shape=st.sampled_from([(1,), (37,), (3, 1, 50), (2, 1, 2500)]),
    schedules=st.integers(1, 3),
)
def test_point_series_kernel_equals_the_numpy_reference(
    name: str, seed: int, shape: tuple[int, ...], schedules: int
) -> None:
    # PointSeries.sample (kernel.series_at_times) and its numpy formulation: the same numbers,
    # also for times broadcast over a schedule axis and over the regular-axis arithmetic's size
    f = FIELDS[name]
    rng = np.random.default_rng(seed)
    lat, lon, alt, _ = _points(f, rng, int(np.prod(shape)), 0.0)
    alt *= 0.8  # below the top of every column
    series = f.at_points(lat.reshape(shape), lon.reshape(shape), alt.reshape(shape))
    t_shape = (*shape[:-2], schedules, shape[-1]) if len(shape) == 3 else shape
    pad = f.time_tolerance
    t = rng.uniform(f.times[0] - pad, f.times[-1] + pad, t_shape)
    got, ref = series.sample(t), series._sample_reference(t)
    for a, b in ((got.u, ref.u), (got.v, ref.v), (got.temperature, ref.temperature)):
        np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize("name", ["esgg", "gfs"])
def test_point_series_kernel_outside_the_time_range_is_the_fields_answer(name: str) -> None:
    f = FIELDS[name]
    lat, lon, alt, _ = _points(f, np.random.default_rng(2), 5, 0.0)
    t = np.full(5, f.times[-1] + f.time_tolerance + 7200.0)
    with pytest.raises(weather.OutsideGridError) as got:
        f.at_points(lat, lon, alt).sample(t)
    with pytest.raises(weather.OutsideGridError) as ref:
        f.at_points(lat, lon, alt)._sample_reference(t)
    assert got.value.loc == ref.value.loc


@pytest.mark.parametrize("name", sorted(FIELDS))
def test_the_kernel_brings_longitudes_of_any_convention_onto_the_grid(name: str) -> None:
    # the kernel's own wrap of lat/lon grids (LatLonGrid.axis_coordinates' arithmetic)
    f = FIELDS[name]
    lat, lon, alt, t = _points(f, np.random.default_rng(11), 200, 0.05)
    for shift in (-360.0, 0.0, 360.0):
        _assert_same(f, (lat, lon + shift, alt, t), (0, 1))
    west = float(f.grid.axes[1][0])
    edge = np.full(lat.shape, west - 1e-10)  # within LON_EPS of the west edge: on it
    _assert_same(f, (lat, edge, alt, t), (0, 1))
