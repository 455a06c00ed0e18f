"""Tests of the kinematic point-mass model (planner.kinematics, Ma eqs. 9-11)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from pyproj import Geod

from planner.errors import PathGeometryError
from planner.kinematics import flight_times, fly, radii_of_curvature, sample_path, stack_paths
from planner.units import KT
from planner.wind import CALM, SteadyWind

GEOD = Geod(ellps="WGS84")


def test_radii_of_curvature_known_values() -> None:
    # WGS-84: R_M(0) = a(1-e2) = 6335439.327 m, R_T(0) = a, both = a/sqrt(1-e2) = 6399593.626 m
    # at the poles (standard geodesy values)
    r_m, r_t = radii_of_curvature(np.array([0.0, 90.0]))
    assert r_m[0] == pytest.approx(6335439.327, abs=1e-3)
    assert r_t[0] == pytest.approx(6378137.0, abs=1e-6)
    assert r_m[1] == pytest.approx(6399593.626, abs=1e-3)
    assert r_t[1] == pytest.approx(6399593.626, abs=1e-3)


def test_sampled_length_equals_geodesic() -> None:
    # a 3-leg path of ~100 km near Gothenburg; pyproj's geodesic lengths are the reference
    lat = np.array([57.2, 57.5, 57.55, 57.65])
    lon = np.array([11.6, 11.9, 12.2, 12.27])
    sp = sample_path(lat, lon, spacing=500.0)
    geodesic = sum(GEOD.inv(lon[i], lat[i], lon[i + 1], lat[i + 1])[2] for i in range(3))
    assert sp.length == pytest.approx(geodesic, rel=1e-5)
    # equal parts in lat/lon: segment lengths vary by the change of cos(lat) along a leg
    assert np.all(np.diff(sp.distance) <= 500.0 * 1.01)
    assert list(sp.waypoint_index[[0, -1]]) == [0, sp.lat.size - 1]
    assert sp.lat[sp.waypoint_index] == pytest.approx(lat)


def test_coincident_waypoints_rejected() -> None:
    with pytest.raises(PathGeometryError):
        sample_path(np.array([57.0, 57.0]), np.array([12.0, 12.0]))


def _north_path() -> tuple[np.ndarray, np.ndarray]:
    lon2, lat2, _ = GEOD.fwd(12.0, 57.0, 0.0, 100_000.0)
    return np.array([57.0, lat2]), np.array([12.0, lon2])


def test_headwind_time_is_analytic() -> None:
    # flying due north at sea level (CAS = TAS in ISA) into a 50 kt north wind: the time is
    # length (at altitude 0) / (TAS - 50 kt) exactly
    lat, lon = _north_path()
    sp = sample_path(lat, lon)
    tas = 140.0
    wind = SteadyWind(u=0.0, v=-50 * KT)
    tr = fly(sp, np.zeros_like(sp.lat), np.full(sp.lat.shape, tas), 0.0, wind)
    assert float(tr.duration) == pytest.approx(sp.length / (tas - 50 * KT), abs=1e-3)
    calm = fly(sp, np.zeros_like(sp.lat), np.full(sp.lat.shape, tas), 0.0, CALM)
    assert float(calm.duration) == pytest.approx(sp.length / tas, abs=1e-3)


@settings(max_examples=30, deadline=None)
@given(
    st.floats(-40.0, 40.0), st.floats(-40.0, 40.0), st.floats(110.0, 200.0), st.floats(0.0, 9000.0)
)
def test_groundspeed_is_tas_plus_wind(u: float, v: float, cas: float, alt: float) -> None:
    # Invariant (acceptance 3): the ground-velocity vector equals the air-velocity vector
    # (TAS along the heading) plus the wind, and it points along the path's course
    lat = np.array([57.0, 57.3, 57.4])
    lon = np.array([11.8, 12.0, 12.5])
    sp = sample_path(lat, lon)
    tr = fly(sp, np.full(sp.lat.shape, alt), np.full(sp.lat.shape, cas), 1.5e9, SteadyWind(u, v))
    hdg, crs = np.radians(tr.heading), np.radians(tr.course)
    air_e, air_n = tr.tas * np.sin(hdg), tr.tas * np.cos(hdg)  # level flight: V_h = TAS
    gs_e, gs_n = tr.groundspeed * np.sin(crs), tr.groundspeed * np.cos(crs)
    assert np.max(np.abs(gs_e - (air_e + u))) < 0.5 * KT
    assert np.max(np.abs(gs_n - (air_n + v))) < 0.5 * KT
    assert np.all(np.diff(tr.time) > 0)
    assert tr.time[0] == 1.5e9


def test_stacked_schedules_match_single_runs() -> None:
    lat, lon = _north_path()
    sp = sample_path(lat, lon)
    alt = np.linspace(3000.0, 1000.0, sp.lat.size)
    cas = np.stack([np.full(sp.lat.shape, 120.0), np.full(sp.lat.shape, 160.0)])
    wind = SteadyWind(10.0, -5.0)
    both = fly(sp, alt, cas, 0.0, wind)
    one = fly(sp, alt, cas[1], 0.0, wind)
    assert both.time[1] == pytest.approx(one.time, abs=1e-9)
    assert both.time[0, -1] > both.time[1, -1]


def test_sensitivity_is_eq7_in_still_air() -> None:
    # Ma eq. 7: dETA/dSAP = -sum LegTime in still air (SAP = 0): here d time / d ln V
    lat, lon = _north_path()
    sp = sample_path(lat, lon)
    cas = np.linspace(150.0, 120.0, sp.lat.size)
    tr = fly(sp, np.zeros_like(sp.lat), cas, 0.0, CALM, speed_scaled=np.ones(sp.lat.size, bool))
    assert tr.d_time_d_speed_scale[-1] == pytest.approx(-float(tr.duration), rel=1e-9)


def test_stacked_paths_match_single_paths() -> None:
    # stack_paths pads the shorter path with zero-length segments, which add no time
    a = sample_path(np.array([57.0, 57.5]), np.array([12.0, 12.1]))
    b = sample_path(np.array([57.0, 57.2, 57.3]), np.array([11.5, 11.8, 12.2]))
    st_ = stack_paths([a, b])
    st_ = dataclasses.replace(
        st_,
        lat=st_.lat[:, None],
        lon=st_.lon[:, None],
        distance=st_.distance[:, None],
        course=st_.course[:, None],
    )
    n = st_.lat.shape[-1]
    alt = np.full((2, 1, n), 2000.0)
    cas = np.full((2, 2, n), 130.0)
    cas[:, 1] = 150.0
    wind = SteadyWind(7.0, -12.0)
    both = fly(st_, alt, cas, 100.0, wind)
    for k, p in enumerate((a, b)):
        one = fly(p, np.full(p.lat.size, 2000.0), cas[k, :, : p.lat.size], 100.0, wind)
        assert both.time[k, :, : p.lat.size] == pytest.approx(one.time, abs=1e-9)
        assert both.time[k, :, -1] == pytest.approx(one.time[:, -1], abs=1e-9)


@settings(max_examples=20, deadline=None)
@given(st.floats(-40.0, 40.0), st.floats(-40.0, 40.0), st.integers(1, 3))
def test_flight_times_are_the_trajectory_s_times(u: float, v: float, passes: int) -> None:
    # flight_times (the ETA windows') computes exactly the times fly's trajectory carries
    lat, lon = _north_path()
    sp = sample_path(lat, lon)
    alt = np.linspace(3000.0, 1000.0, sp.lat.size)
    cas = np.stack([np.full(sp.lat.shape, 120.0), np.full(sp.lat.shape, 160.0)])
    wind = SteadyWind(u, v)
    times = flight_times(sp, alt, cas, 1.5e9, wind, passes=passes)
    np.testing.assert_array_equal(times, fly(sp, alt, cas, 1.5e9, wind, passes=passes).time)


def test_wind_triangle_with_the_course_sine_and_cosine_given_is_the_same() -> None:
    from planner.kinematics import _wind_triangle

    rng = np.random.default_rng(11)
    vh, course = rng.uniform(80.0, 250.0, 50), rng.uniform(-np.pi, np.pi, 50)
    u, v = rng.uniform(-40.0, 40.0, (2, 50))
    given = _wind_triangle(vh, course, u, v, (np.sin(course), np.cos(course)))
    for a, b in zip(_wind_triangle(vh, course, u, v), given, strict=True):
        assert np.array_equal(a, b)
