"""Acceptance 2: exactness on synthetic GRIB2 files written with ecCodes.

The fields are linear in lat, lon and time with a distinct value per level, so the expected
values are known in closed form: bilinear/linear interpolation reproduces a linear function
exactly, and in the vertical the expected value is the per-level value interpolated linearly in
the vertical coordinate (``np.interp``, independent of our code). cfgrib hands values back as
float32, so the closed form is met to ~1e-5 m/s; the acceptance bound is 1e-3 m/s.
"""

from __future__ import annotations

from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import xarray as xr
from openap import aero

import weather
from planner.units import G0, HPA
from tests.weather.gribwriter import write_grib2

RUN = datetime(2024, 5, 1, 0, tzinfo=UTC)
T0 = RUN.timestamp()
LEVELS = [1000.0, 850.0, 700.0, 500.0, 300.0]
LEVEL_TERM = np.array([0.0, 7.0, 3.0, 11.0, 20.0])  # distinct, non-monotonic per level [m/s]
HEIGHTS = np.array([100.0, 1500.0, 3000.0, 5600.0, 9200.0])  # geopotential height per level [m]
TOL = 1e-3  # [m/s] acceptance 2


def linear_u(lat: np.ndarray, lon: np.ndarray, hours: np.ndarray) -> np.ndarray:
    return 1.0 + 0.5 * lat + 0.25 * lon + 1.5 * hours


def linear_v(lat: np.ndarray, lon: np.ndarray, hours: np.ndarray) -> np.ndarray:
    return -2.0 + 0.1 * lat - 0.4 * lon - 0.75 * hours


def _fields(with_z: bool) -> dict[str, Any]:
    def u(la, lo, k, t):
        return linear_u(la, lo, (t - RUN).total_seconds() / 3600.0) + LEVEL_TERM[k]

    def v(la, lo, k, t):
        return linear_v(la, lo, (t - RUN).total_seconds() / 3600.0) - LEVEL_TERM[k]

    def temp(la, lo, k, t):
        return 288.0 - 6.5e-3 * HEIGHTS[k] + 0.01 * la + np.zeros_like(lo)

    fields = {"u": u, "v": v, "t": temp}
    if with_z:
        fields["z"] = lambda la, lo, k, t: np.full_like(la, HEIGHTS[k] * G0)
    return fields


@pytest.fixture(scope="module")
def europe(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Regional grid crossing Greenwich, stored north to south, 3 valid times, with z."""
    path = tmp_path_factory.mktemp("syn") / "europe.grib2"
    write_grib2(
        path,
        lats=np.arange(60.0, 39.5, -0.5),
        lons=np.arange(-10.0, 10.01, 0.5),
        levels_hpa=LEVELS,
        run=RUN,
        steps_h=[0, 6, 12],
        fields=_fields(with_z=True),
    )
    return path


def _random_points(rng: np.random.Generator, n: int, lon_range: tuple[float, float]):
    lat = rng.uniform(40.0, 60.0, n)
    lon = rng.uniform(*lon_range, n)
    hours = rng.uniform(0.0, 12.0, n)
    return lat, lon, hours


def test_random_interior_points_geopotential(europe: Path) -> None:
    wf = weather.load(europe)
    assert wf.vertical == "geopotential"
    rng = np.random.default_rng(1)
    lat, lon, hours = _random_points(rng, 2000, (-10.0, 10.0))
    alt = rng.uniform(HEIGHTS[0], HEIGHTS[-1], lat.size)
    u, v = wf.wind(lat, lon, alt, T0 + hours * 3600.0)
    level = np.interp(alt, HEIGHTS, LEVEL_TERM)  # expected vertical part, linear in height
    assert np.max(np.abs(u - (linear_u(lat, lon, hours) + level))) < TOL
    assert np.max(np.abs(v - (linear_v(lat, lon, hours) - level))) < TOL


def test_random_interior_points_pressure_altitude(europe: Path) -> None:
    wf = weather.load(europe, vertical="pressure")
    assert wf.vertical == "pressure"
    isa = aero.h_isa(np.array(LEVELS) * HPA)  # ISA pressure altitude of the levels [m]
    rng = np.random.default_rng(2)
    lat, lon, hours = _random_points(rng, 2000, (-10.0, 10.0))
    alt = rng.uniform(isa[0], isa[-1], lat.size)
    u, _ = wf.wind(lat, lon, alt, T0 + hours * 3600.0)
    level = np.interp(alt, isa, LEVEL_TERM)
    assert np.max(np.abs(u - (linear_u(lat, lon, hours) + level))) < TOL


def test_grid_nodes_and_level_altitudes_return_node_values(europe: Path) -> None:
    wf = weather.load(europe)
    raw = xr.open_dataset(europe, engine="cfgrib", backend_kwargs={"indexpath": ""})
    lat = raw.latitude.values[[0, 7, 40]]
    lon = raw.longitude.values[[0, 20, 40]]
    for i_step, hours in enumerate([0.0, 6.0, 12.0]):
        for k in range(len(HEIGHTS)):
            la, lo = np.meshgrid(lat, lon, indexing="ij")
            # the level altitude is the decoded geopotential height at the node (float32 z / g0)
            z = raw.z.isel(step=i_step, isobaricInhPa=k).sel(latitude=lat, longitude=lon)
            height = z.values.astype(np.float64) / G0
            u, v = wf.wind(la, lo, height, np.full(la.shape, T0 + hours * 3600))
            node = raw.u.isel(step=i_step, isobaricInhPa=k).sel(latitude=lat, longitude=lon)
            np.testing.assert_allclose(u, node.values, rtol=0, atol=1e-9)
            node_v = raw.v.isel(step=i_step, isobaricInhPa=k).sel(latitude=lat, longitude=lon)
            np.testing.assert_allclose(v, node_v.values, rtol=0, atol=1e-9)


def test_temperature_is_interpolated_too(europe: Path) -> None:
    wf = weather.load(europe)
    t = wf.temperature([50.0], [0.0], [HEIGHTS[2]], [T0])
    # the node formula at level 2: 288 - 6.5e-3 * 3000 + 0.01 * 50
    assert t[0] == pytest.approx(288.0 - 6.5e-3 * HEIGHTS[2] + 0.5, abs=1e-4)


def test_below_lowest_level_holds_it_and_above_top_is_outside(europe: Path) -> None:
    wf = weather.load(europe)
    u_low, _ = wf.wind([50.0, 50.0], [0.0, 0.0], [0.0, HEIGHTS[0]], [T0, T0])
    # 0 m is below the 1000 hPa level (100 m here): the level's value, 1 + 0.5 * 50 = 26 m/s
    assert u_low[0] == pytest.approx(26.0, abs=1e-4)
    assert u_low[0] == pytest.approx(u_low[1], abs=1e-6)
    with pytest.raises(weather.OutsideGridError) as err:
        wf.wind([50.0, 50.0], [0.0, 0.0], [1000.0, HEIGHTS[-1] + 1.0], [T0, T0])
    assert err.value.loc == ("points", 1, "altitude")


def test_ensemble_control_and_mean(tmp_path: Path) -> None:
    path = tmp_path / "ens.grib2"
    write_grib2(
        path,
        lats=np.arange(50.0, 39.5, -1.0),
        lons=np.arange(0.0, 10.01, 1.0),
        levels_hpa=[1000.0, 500.0],
        run=RUN,
        steps_h=[0, 6],
        fields={"u": _fields(False)["u"], "v": _fields(False)["v"]},
        members=[0, 1, 2, 3],
        member_offset=lambda n: 10.0 * n,  # member n is shifted by 10 n m/s
    )
    args = ([45.0], [5.0], [500.0], [T0 + 3 * 3600.0])
    u_ctrl, _ = weather.load(path).wind(*args)
    u_mean, _ = weather.load(path, ensemble="mean").wind(*args)
    # mean of the offsets 0, 10, 20, 30 is 15 m/s
    assert u_mean[0] - u_ctrl[0] == pytest.approx(15.0, abs=1e-4)
    assert any("control member" in n for n in weather.load(path).metadata.notes)


def test_forecast_split_over_files_equals_one_file(tmp_path: Path) -> None:
    common = dict(
        lats=np.arange(50.0, 39.5, -1.0),
        lons=np.arange(0.0, 10.01, 1.0),
        levels_hpa=LEVELS,
        run=RUN,
        fields=_fields(with_z=False),
    )
    write_grib2(tmp_path / "all.grib2", steps_h=[0, 6, 12], **common)
    parts = []
    for step in (12, 0, 6):  # deliberately out of order
        parts.append(tmp_path / f"step{step}.grib2")
        write_grib2(parts[-1], steps_h=[step], **common)
    one, split = weather.load(tmp_path / "all.grib2"), weather.load(parts)
    assert split.metadata.valid_times == one.metadata.valid_times
    rng = np.random.default_rng(3)
    lat, lon, hours = rng.uniform(40, 50, 500), rng.uniform(0, 10, 500), rng.uniform(0, 12, 500)
    alt = rng.uniform(200.0, 9000.0, 500)
    a = one.sample(lat, lon, alt, T0 + hours * 3600)
    b = split.sample(lat, lon, alt, T0 + hours * 3600)
    np.testing.assert_array_equal(a.u, b.u)
    np.testing.assert_array_equal(a.temperature, b.temperature)


def test_antimeridian_grid(tmp_path: Path) -> None:
    # 170E .. 170W, written as 170..190 (ecCodes stores 170 and 190 mod 360 = 190)
    path = tmp_path / "pacific.grib2"
    lons = np.arange(170.0, 190.01, 1.0)
    write_grib2(
        path,
        lats=np.arange(-10.0, 10.01, 1.0),  # south to north this time
        lons=lons,
        levels_hpa=[1000.0, 500.0],
        run=RUN,
        steps_h=[0, 6],
        fields={"u": _fields(False)["u"], "v": _fields(False)["v"]},
    )
    wf = weather.load(path)
    bbox = wf.metadata.bbox
    assert (bbox.lon_min, bbox.lon_max) == (170.0, -170.0)  # crosses the antimeridian
    # the same meridian in three conventions, and points either side of 180
    lon_q = np.array([-175.0, 185.0, 545.0, 179.5, -179.5])
    unwrapped = np.array([185.0, 185.0, 185.0, 179.5, 180.5])
    n = lon_q.size
    u, _ = wf.wind(np.zeros(n), lon_q, np.full(n, 100.0), np.full(n, T0 + 3600.0))
    expected = linear_u(np.zeros(n), unwrapped, np.ones(n)) + 0.0  # level 1000 hPa term is 0
    np.testing.assert_allclose(u, expected, atol=TOL)
    with pytest.raises(weather.OutsideGridError) as err:
        wf.wind([0.0, 0.0], [175.0, 160.0], [100.0, 100.0], [T0, T0])
    assert err.value.loc == ("points", 1, "lon")


def test_global_gaussian_grid_wraps_in_longitude(tmp_path: Path) -> None:
    n = 8
    lons = np.arange(4 * n) * 90.0 / n

    def u(la, lo, k, t):
        return 10.0 * np.cos(np.radians(lo)) + 0.1 * la + LEVEL_TERM[k]

    path = tmp_path / "gauss.grib2"
    lats = write_grib2(
        path,
        lons=lons,
        levels_hpa=[1000.0, 500.0],
        run=RUN,
        steps_h=[0],
        fields={"u": u, "v": u},
        gaussian_n=n,
    )
    wf = weather.load(path)
    assert wf.metadata.grid_type == "regular_gg"
    assert wf.metadata.bbox.lon_min == -180.0 and wf.metadata.bbox.lon_max == 180.0
    # at the Gaussian (irregular) latitudes and the nodes: exact node values
    la = np.array(lats[3:6])
    got, _ = wf.wind(la, np.full(3, 45.0), np.full(3, 100.0), np.full(3, T0))
    np.testing.assert_allclose(got, 10.0 * np.cos(np.radians(45.0)) + 0.1 * la, atol=1e-4)
    # between the last column (348.75) and 360: interpolates with the first column
    mid, _ = wf.wind([la[0]], [354.375], [100.0], [T0])
    ends = 10.0 * np.cos(np.radians([348.75, 0.0])) + 0.1 * la[0]
    assert mid[0] == pytest.approx(ends.mean(), abs=1e-4)
    # periodic: lon and lon - 360 give the same answer
    a, _ = wf.wind([10.0], [-30.0], [100.0], [T0])
    b, _ = wf.wind([10.0], [330.0], [100.0], [T0])
    assert a[0] == b[0]
    # a single-time file is held for +- 3 h, not beyond
    with pytest.raises(weather.OutsideGridError) as err:
        wf.wind([0.0], [0.0], [100.0], [T0 + 4 * 3600.0])
    assert err.value.loc == ("points", 0, "time")
