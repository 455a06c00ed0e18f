"""Acceptance 1: every real file loads with the right metadata or is refused with its reason.

Expected metadata come from tests/data/PROVENANCE.md (run, step, levels, grid as described
there, checked against ecCodes' own reading of the files); node values are compared with an
independent cfgrib/xarray read of the same messages.
"""

from __future__ import annotations

from datetime import UTC, datetime
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import weather
from planner.units import G0

DATA = Path(__file__).resolve().parents[1] / "data" / "weather"
GFS_LEVELS = (1000, 975, 950, 925, 900, 850, 800, 750, 700, 650, 600, 550, 500, 450, 400,
              350, 300, 250, 200, 150, 100, 70, 50, 30, 20, 10)  # fmt: skip


def _raw(name: str, short: str, **keys: object) -> xr.DataArray:
    ds = xr.open_dataset(
        DATA / name,
        engine="cfgrib",
        backend_kwargs={
            "indexpath": "",
            "filter_by_keys": {"typeOfLevel": "isobaricInhPa", "shortName": short, **keys},
        },
    )
    return ds[short]


@pytest.mark.parametrize(
    ("name", "valid"),
    [
        ("gfs.grb", datetime(2011, 10, 11, 0, tzinfo=UTC)),  # run 2011-10-08 00Z + 72 h
        ("gfs.t12z.pgrbf120.2p5deg.grib2", datetime(2011, 1, 15, 12, tzinfo=UTC)),  # +120 h
    ],
)
def test_gfs_files(name: str, valid: datetime) -> None:
    wf = weather.load(DATA / name)
    m = wf.metadata
    assert m.variables == ("u", "v", "t", "z")
    assert m.pressure_levels_hpa == tuple(float(x) for x in GFS_LEVELS)
    assert m.valid_times == (valid,)
    assert m.grid_type == "regular_ll" and m.grid_shape == (73, 144)
    assert (m.bbox.lat_min, m.bbox.lat_max, m.bbox.lon_min, m.bbox.lon_max) == (-90, 90, -180, 180)
    assert m.vertical == "geopotential"
    assert m.sources == (name,)


def test_gfs_node_values_and_250hpa_mean_speed() -> None:
    wf = weather.load(DATA / "gfs.grb")
    u_raw = _raw("gfs.grb", "u").sel(isobaricInhPa=250.0)
    v_raw = _raw("gfs.grb", "v").sel(isobaricInhPa=250.0)
    gh = _raw("gfs.grb", "gh").sel(isobaricInhPa=250.0)
    lat2d, lon2d = np.meshgrid(u_raw.latitude.values, u_raw.longitude.values, indexing="ij")
    t = wf.times[0]
    # at every node of the 250 hPa surface (altitude = its geopotential height)
    u, v = wf.wind(lat2d, lon2d, gh.values.astype(np.float64), np.full(lat2d.shape, t))
    np.testing.assert_allclose(u, u_raw.values, rtol=0, atol=1e-5)
    np.testing.assert_allclose(v, v_raw.values, rtol=0, atol=1e-5)
    # PROVENANCE.md: mean wind speed at 250 hPa is 20 m/s (20.2 over the nodes)
    assert float(np.mean(np.hypot(u, v))) == pytest.approx(20.2, abs=0.1)


def test_eta_lambert_grid_and_wind_rotation() -> None:
    wf = weather.load(DATA / "eta.grb")
    m = wf.metadata
    assert m.grid_type == "lambert" and m.grid_shape == (65, 93)
    assert m.variables == ("u", "v", "t", "z") and len(m.pressure_levels_hpa) == 19
    assert m.pressure_levels_hpa[0] == 1000.0 and m.pressure_levels_hpa[-1] == 100.0
    assert m.valid_times == (datetime(2004, 12, 9, 12, tzinfo=UTC),)  # 2004-12-08 12Z + 24 h
    # PROVENANCE.md: lat 12..61N, lon 153..49W
    assert m.bbox.lat_min == pytest.approx(12.19, abs=0.01)
    assert m.bbox.lat_max == pytest.approx(61.3, abs=0.1)
    assert m.bbox.lon_min == pytest.approx(-152.9, abs=0.1)
    assert m.bbox.lon_max == pytest.approx(-49.4, abs=0.1)
    assert any("rotated to east/north" in n for n in m.notes)

    ug, vg = (
        _raw("eta.grb", "u").sel(isobaricInhPa=500.0),
        _raw("eta.grb", "v").sel(isobaricInhPa=500.0),
    )
    gh = _raw("eta.grb", "gh").sel(isobaricInhPa=500.0)
    rows, cols = np.meshgrid([5, 30, 60], [3, 46, 90], indexing="ij")
    lat = ug.latitude.values[rows, cols]
    lon = ug.longitude.values[rows, cols]
    u, v = wf.wind(lat, lon, gh.values[rows, cols].astype(float), np.full(lat.shape, wf.times[0]))
    # Grid-relative -> earth-relative with the textbook Lambert formula (NCEP/NCL): the angle
    # is the cone constant sin(25 deg) (tangent cone, Latin1 = Latin2 = 25) times lon - LoV.
    angle = np.sin(np.radians(25.0)) * np.radians(((lon - 265.0) + 180.0) % 360.0 - 180.0)
    u_grid, v_grid = ug.values[rows, cols], vg.values[rows, cols]
    u_exp = np.cos(angle) * u_grid + np.sin(angle) * v_grid
    v_exp = -np.sin(angle) * u_grid + np.cos(angle) * v_grid
    # float32 data; the angle itself agrees to ~1e-11 rad
    np.testing.assert_allclose(u, u_exp, atol=1e-4)
    np.testing.assert_allclose(v, v_exp, atol=1e-4)


def test_uv_on_different_levels_uses_common_levels() -> None:
    wf = weather.load(DATA / "uv_on_different_levels.grib")
    m = wf.metadata
    # PROVENANCE.md: u on 1000/850/700/500/400 hPa, v on 1000/700/500 hPa; steps 6 and 12 h
    assert m.pressure_levels_hpa == (1000.0, 700.0, 500.0)
    assert any("u and v on different levels: used common levels" in n for n in m.notes)
    assert m.valid_times == (
        datetime(2017, 10, 18, 18, tzinfo=UTC),
        datetime(2017, 10, 19, 0, tzinfo=UTC),
    )
    assert m.variables == ("u", "v") and m.vertical == "pressure"
    assert m.grid_shape == (37, 72)


def test_esgg_era5_netcdf() -> None:
    wf = weather.load(DATA / "esgg_weather_190410.nc")
    m = wf.metadata
    assert m.variables == ("u", "v", "t") and m.vertical == "pressure"
    assert len(m.pressure_levels_hpa) == 31
    assert (m.pressure_levels_hpa[0], m.pressure_levels_hpa[-1]) == (1000.0, 2.0)
    assert len(m.valid_times) == 24
    assert m.valid_times[0] == datetime(2019, 4, 10, 0, tzinfo=UTC)
    assert m.valid_times[-1] == datetime(2019, 4, 10, 23, tzinfo=UTC)
    assert (m.bbox.lat_min, m.bbox.lat_max, m.bbox.lon_min, m.bbox.lon_max) == (57, 59, 9.5, 14)
    raw = xr.open_dataset(DATA / "esgg_weather_190410.nc", engine="h5netcdf")
    node = raw.isel(valid_time=5, pressure_level=10, latitude=3, longitude=7)
    alt = float(wf.level_altitude[10])  # level 10 from the bottom = pressure_level index 10
    t = datetime(2019, 4, 10, 5, tzinfo=UTC).timestamp()
    s = wf.sample([float(node.latitude)], [float(node.longitude)], [alt], [t])
    assert s.u[0] == pytest.approx(float(node.u), abs=1e-5)
    assert s.v[0] == pytest.approx(float(node.v), abs=1e-5)
    assert s.temperature[0] == pytest.approx(float(node.t), abs=1e-5)


def test_era5_members_without_wind_is_refused() -> None:
    with pytest.raises(weather.MissingVariableError, match="no wind") as err:
        weather.load(DATA / "era5-levels-members.grib")
    assert err.value.extra["variables_found"] == ["t", "z"]


def test_u_without_v_is_refused() -> None:
    with pytest.raises(weather.MissingVariableError, match="u without v") as err:
        weather.load(DATA / "multi_param_on_multi_dims.grib")
    assert err.value.extra["variables_found"] == ["t", "u", "z"]


@pytest.mark.parametrize(
    ("content", "reason"),
    [
        (b"", "empty"),
        (np.random.default_rng(0).bytes(5000), "not_grib"),
        (b"\x89PNG\r\n\x1a\n" + bytes(2000), "not_grib"),
        (b"\x89HDF\r\n\x1a\n" + bytes(2000), "decode_failed"),
    ],
    ids=["empty", "random-bytes", "png-image", "broken-hdf5"],
)
def test_not_a_forecast_is_refused(tmp_path: Path, content: bytes, reason: str) -> None:
    path = tmp_path / "upload.bin"
    path.write_bytes(content)
    with pytest.raises(weather.GribDecodeError) as err:
        weather.load(path)
    assert err.value.extra["reason"] == reason


def test_truncated_grib_is_refused(tmp_path: Path) -> None:
    data = (DATA / "gfs.grb").read_bytes()
    path = tmp_path / "truncated.grb"
    path.write_bytes(data[: len(data) // 2])
    with pytest.raises(weather.GribDecodeError, match="truncated") as err:
        weather.load(path)
    assert err.value.extra["reason"] == "truncated"
    assert err.value.extra["messages_read"] > 0


def test_real_ensemble_temperature_with_winds_from_another_file(tmp_path: Path) -> None:
    """era5-levels-members (z, t; 10 members, 4 times) + a u/v file on its grid -> one field.

    The winds are synthetic (that file has none); temperature and geopotential come from the
    real ensemble: the control member or the member mean.
    """
    from tests.weather.gribwriter import write_grib2

    run = datetime(2017, 1, 1, 0, tzinfo=UTC)
    winds = tmp_path / "winds.grib2"
    write_grib2(
        winds,
        lats=np.arange(90.0, -90.1, -3.0),
        lons=np.arange(0.0, 360.0, 3.0),
        levels_hpa=[850.0, 500.0],
        run=run,
        steps_h=[0, 12, 24, 36],  # the ERA5 file's 4 times
        fields={"u": lambda la, lo, k, t: 5.0 + 0 * la, "v": lambda la, lo, k, t: 0 * la},
    )
    real = DATA / "era5-levels-members.grib"
    t_raw = _raw(real.name, "t").sel(isobaricInhPa=500.0, latitude=45.0, longitude=12.0)
    z_raw = _raw(real.name, "z").sel(isobaricInhPa=500.0, latitude=45.0, longitude=12.0)
    when = datetime(2017, 1, 1, 12, tzinfo=UTC)
    for ensemble, reduce in (
        ("control", lambda a: a.sel(number=0)),
        ("mean", lambda a: a.mean("number")),
    ):
        wf = weather.load([real, winds], ensemble=ensemble)  # type: ignore[arg-type]
        assert wf.metadata.variables == ("u", "v", "t", "z")
        assert len(wf.metadata.valid_times) == 4
        height = float(reduce(z_raw).sel(time=when.replace(tzinfo=None))) / G0
        temp = wf.temperature([45.0], [12.0], [height], [when.timestamp()])
        expected = float(reduce(t_raw).sel(time=when.replace(tzinfo=None)))
        assert temp[0] == pytest.approx(expected, abs=1e-4)
        assert wf.wind([45.0], [12.0], [height], [when.timestamp()])[0][0] == pytest.approx(5.0)


def test_older_cf_netcdf_layout(tmp_path: Path) -> None:
    # Older CDS NetCDF: time (no valid_time) and level in millibars; same data, same answers.
    ds = xr.open_dataset(DATA / "esgg_weather_190410.nc", engine="h5netcdf")
    old = ds.rename(valid_time="time", pressure_level="level").drop_vars(["expver", "number"])
    old.level.attrs["units"] = "millibars"
    old.to_netcdf(tmp_path / "old.nc", engine="h5netcdf")
    a, b = weather.load(DATA / "esgg_weather_190410.nc"), weather.load(tmp_path / "old.nc")
    assert b.metadata.valid_times == a.metadata.valid_times
    assert b.metadata.pressure_levels_hpa == a.metadata.pressure_levels_hpa
    q = ([58.1, 57.3], [11.0, 13.9], [900.0, 10500.0], [a.times[3] + 100.0, a.times[20]])
    np.testing.assert_array_equal(a.sample(*q).u, b.sample(*q).u)


@pytest.mark.parametrize(
    ("sample", "grid_type"),
    [
        ("reduced_gg_pl_32_grib2", "reduced_gg"),
        ("rotated_ll_pl_grib2", "rotated_ll"),
        ("polar_stereographic_pl_grib2", "polar_stereographic"),
    ],
)
def test_unsupported_grids_are_refused_with_their_type(
    tmp_path: Path, sample: str, grid_type: str
) -> None:
    import eccodes

    path = tmp_path / f"{grid_type}.grib2"
    with open(path, "wb") as f:
        for name in ("u", "v"):
            for level in (1000, 500):
                gid = eccodes.codes_grib_new_from_samples(sample)
                eccodes.codes_set(gid, "typeOfLevel", "isobaricInhPa")
                eccodes.codes_set(gid, "level", level)
                eccodes.codes_set(gid, "shortName", name)
                n = eccodes.codes_get(gid, "numberOfDataPoints")
                eccodes.codes_set_values(gid, np.linspace(0.0, 10.0, n))
                eccodes.codes_write(gid, f)
                eccodes.codes_release(gid)
    with pytest.raises(weather.UnsupportedGridError, match=grid_type) as err:
        weather.load(path)
    assert err.value.extra["grid_type"] == grid_type
