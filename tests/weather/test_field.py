"""WindField invariants (hypothesis), bounds policy, validation and the planner protocol."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import weather
from planner.wind import WindProvider

DATA = Path(__file__).resolve().parents[1] / "data" / "weather"
ESGG = weather.load(DATA / "esgg_weather_190410.nc")
UV = weather.load(DATA / "uv_on_different_levels.grib")  # global 5 deg, 2 times, no t, top 500 hPa
T_ESGG = ESGG.metadata.time_range
T_UV = UV.metadata.time_range

points = st.tuples(
    st.floats(57.0, 59.0),
    st.floats(9.5, 14.0),
    st.floats(0.0, 25000.0),
    st.floats(*T_ESGG),
)


def test_windfield_is_a_planner_wind_provider() -> None:
    assert isinstance(ESGG, WindProvider)


@settings(max_examples=200, deadline=None)
@given(points)
def test_interpolated_values_stay_within_the_surrounding_nodes(p: tuple[float, ...]) -> None:
    # Multilinear interpolation is a convex combination of the 16 surrounding nodes.
    lat, lon, alt, t = p
    u, _ = ESGG.wind([lat], [lon], [alt], [t])
    grid = ESGG.grid
    assert isinstance(grid, weather.field.LatLonGrid)
    ti = np.clip(np.searchsorted(ESGG.times, t, side="right") - 1, 0, ESGG.times.size - 2)
    zi = np.clip(np.searchsorted(ESGG.level_altitude, alt, side="right") - 1, 0, 29)
    yi = np.clip(np.searchsorted(grid.lat, lat, side="right") - 1, 0, grid.lat.size - 2)
    xi = np.clip(np.searchsorted(grid.lon, lon, side="right") - 1, 0, grid.lon.size - 2)
    box = ESGG.values[0, zi : zi + 2, ti : ti + 2, yi : yi + 2, xi : xi + 2]
    assert box.min() - 1e-9 <= u[0] <= box.max() + 1e-9


@settings(max_examples=100, deadline=None)
@given(st.floats(-89.0, 89.0), st.floats(-720.0, 720.0), st.floats(0.0, 5500.0))
def test_global_grid_is_periodic_in_longitude(lat: float, lon: float, alt: float) -> None:
    t = T_UV[0]
    a = UV.wind([lat, lat], [lon, lon + 360.0], [alt, alt], [t, t])
    np.testing.assert_allclose(a[0][0], a[0][1], atol=1e-9)
    np.testing.assert_allclose(a[1][0], a[1][1], atol=1e-9)


@settings(max_examples=100, deadline=None)
@given(st.lists(points, min_size=1, max_size=20))
def test_vectorised_equals_pointwise(ps: list[tuple[float, ...]]) -> None:
    lat, lon, alt, t = (np.array(c) for c in zip(*ps, strict=True))
    u, v = ESGG.wind(lat, lon, alt, t)
    for i in range(len(ps)):
        ui, vi = ESGG.wind(lat[i], lon[i], alt[i], t[i])
        assert ui == pytest.approx(u[i], abs=1e-12) and vi == pytest.approx(v[i], abs=1e-12)


def test_shapes_broadcast() -> None:
    lat = np.full((3, 4), 58.0)
    u, v = ESGG.wind(lat, 12.0, 3000.0, T_ESGG[0])
    assert u.shape == v.shape == (3, 4)
    assert ESGG.temperature(58.0, 12.0, 3000.0, T_ESGG[0]).shape == ()


@pytest.mark.parametrize(
    ("point", "coordinate"),
    [
        ((56.0, 12.0, 3000.0, T_ESGG[0]), "lat"),
        ((58.0, 20.0, 3000.0, T_ESGG[0]), "lon"),
        ((58.0, 12.0, 3000.0, T_ESGG[1] + 1.0), "time"),
        ((58.0, 12.0, 60000.0, T_ESGG[0]), "altitude"),
        ((float("nan"), 12.0, 3000.0, T_ESGG[0]), "lat"),
    ],
)
def test_outside_raises_naming_the_first_offending_point(
    point: tuple[float, ...], coordinate: str
) -> None:
    good = (58.0, 12.0, 3000.0, T_ESGG[0])
    lat, lon, alt, t = (np.array(c) for c in zip(good, good, point, point, strict=True))
    with pytest.raises(weather.OutsideGridError) as err:
        ESGG.wind(lat, lon, alt, t)
    assert err.value.loc == ("points", 2, coordinate)
    assert err.value.extra["index"] == 2 and err.value.extra["coordinate"] == coordinate
    u, v = ESGG.wind(lat, lon, alt, t, bounds="nan")
    assert np.isfinite(u[:2]).all() and np.isnan(u[2:]).all() and np.isnan(v[2:]).all()
    temp = ESGG.temperature(lat, lon, alt, t, bounds="nan")
    assert np.isfinite(temp[:2]).all() and np.isnan(temp[2:]).all()


def test_isa_temperature_when_the_file_has_none() -> None:
    # uv_on_different_levels holds no t: ISA at 5000 m is 288.15 - 6.5e-3 * 5000 = 255.65 K
    t = UV.temperature([10.0], [20.0], [5000.0], [T_UV[0]])
    assert t[0] == pytest.approx(255.65, abs=1e-6)


def test_nbytes_counts_the_arrays() -> None:
    assert ESGG.values.nbytes < ESGG.nbytes < ESGG.values.nbytes + 10_000


def test_construction_validates() -> None:
    with pytest.raises(ValueError, match="strictly increasing"):
        replace(ESGG, times=ESGG.times[::-1].copy())
    with pytest.raises(ValueError, match="float64"):
        replace(ESGG, values=ESGG.values.astype(np.float32))
    with pytest.raises(ValueError, match="shape"):
        replace(ESGG, values=np.ascontiguousarray(ESGG.values[:, :, :3]))
