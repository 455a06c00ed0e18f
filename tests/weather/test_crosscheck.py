"""Acceptance 3: our interpolation equals ``xarray.Dataset.interp`` at 1,000 random points.

Done on the ISA pressure-altitude vertical coordinate, where the scheme is 4-D multilinear and
xarray (scipy ``interpn``, linear) computes the same thing from the same nodes: the dataset is
re-indexed by valid time [POSIX s], ISA altitude of each level [m] (openap ``aero.h_isa``),
latitude and longitude, and interpolated pointwise.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr
from openap import aero

import weather
from planner.units import HPA

DATA = Path(__file__).resolve().parents[1] / "data" / "weather"
N = 1000
TOL = 1e-6


def test_esgg_era5_matches_xarray_interp() -> None:
    raw = xr.open_dataset(DATA / "esgg_weather_190410.nc", engine="h5netcdf")
    posix = raw.valid_time.values.astype("datetime64[ns]").astype(np.int64) / 1e9
    alt = aero.h_isa(raw.pressure_level.values * HPA)
    ref = (
        raw[["u", "v", "t"]]
        .astype(np.float64)
        .assign_coords(valid_time=posix, pressure_level=alt)
        .rename(pressure_level="alt")
        .sortby(["alt", "latitude"])
    )
    rng = np.random.default_rng(42)
    q = {
        "valid_time": rng.uniform(posix[0], posix[-1], N),
        "alt": rng.uniform(alt.min(), 20000.0, N),
        "latitude": rng.uniform(57.0, 59.0, N),
        "longitude": rng.uniform(9.5, 14.0, N),
    }
    expected = ref.interp({k: xr.DataArray(v, dims="p") for k, v in q.items()}, method="linear")
    wf = weather.load(DATA / "esgg_weather_190410.nc")
    assert wf.vertical == "pressure"
    got = wf.sample(q["latitude"], q["longitude"], q["alt"], q["valid_time"])
    np.testing.assert_allclose(got.u, expected.u.values, rtol=0, atol=TOL)
    np.testing.assert_allclose(got.v, expected.v.values, rtol=0, atol=TOL)
    np.testing.assert_allclose(got.temperature, expected.t.values, rtol=0, atol=TOL)


def test_gfs_global_matches_xarray_interp_in_pressure_altitude() -> None:
    wf = weather.load(DATA / "gfs.grb", vertical="pressure")
    raw = xr.open_dataset(
        DATA / "gfs.grb",
        engine="cfgrib",
        backend_kwargs={"indexpath": "", "filter_by_keys": {"typeOfLevel": "isobaricInhPa"}},
    )[["u", "v", "t"]]
    alt = aero.h_isa(raw.isobaricInhPa.values * HPA)
    ref = (
        raw.astype(np.float64)
        .assign_coords(isobaricInhPa=alt)
        .rename(isobaricInhPa="alt")
        .sortby(["alt", "latitude"])
    )
    rng = np.random.default_rng(7)
    # longitudes inside 0..357.5: xarray does not wrap (the wrap is tested in test_synthetic)
    q = {
        "alt": rng.uniform(alt.min(), alt.max(), N),
        "latitude": rng.uniform(-90.0, 90.0, N),
        "longitude": rng.uniform(0.0, 357.5, N),
    }
    expected = ref.interp({k: xr.DataArray(v, dims="p") for k, v in q.items()}, method="linear")
    # Map the same longitudes to -180..180 to also exercise the convention change.
    lon = (q["longitude"] + 180.0) % 360.0 - 180.0
    got = wf.sample(q["latitude"], lon, q["alt"], np.full(N, wf.times[0]))
    np.testing.assert_allclose(got.u, expected.u.values, rtol=0, atol=TOL)
    np.testing.assert_allclose(got.v, expected.v.values, rtol=0, atol=TOL)
    np.testing.assert_allclose(got.temperature, expected.t.values, rtol=0, atol=TOL)
