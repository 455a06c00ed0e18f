"""Tests of ETA windows, path selection and plan_flight (planner.plan, Ma §2-§4)."""

from __future__ import annotations

import json
from datetime import UTC, datetime, timedelta
from pathlib import Path

import eccodes
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from pyproj import Geod

import weather
from planner.aerodromes import runway_end
from planner.errors import InfeasibleTimeError, OutOfEnvelopeError, PathGeometryError
from planner.paths import ApproachPath, PathLibrary, PathWaypoint, Range
from planner.performance import performance
from planner.plan import (
    eta_window,
    eta_windows,
    field_elevation,
    field_position,
    plan_flight,
    prepare_path,
)
from planner.units import FT, KT, NM, to_posix
from planner.wind import CALM, SteadyWind
from radar_analysis.library_io import library_from_dict

DATA = Path(__file__).resolve().parents[1] / "data"
GEOD = Geod(ellps="WGS84")
# Ma Table 2: total distance [km] and nominal time [s] of the six PINOT paths
TABLE2 = [(140, 946), (149, 994), (160, 1112), (169, 1152), (189, 1352), (202, 1478)]
ENTRY = datetime(2013, 1, 2, 8, 0, tzinfo=UTC)


def table2_path(i: int, km: float, seconds: float, altitude: float = 0.0) -> ApproachPath:
    """A zig-zag path of ``km`` flown in ``seconds`` at constant ground speed, +-15 % range."""
    length, n = km * 1000.0, 6
    gs = length / seconds
    lon, lat = 121.5, 31.0
    pts = [(lat, lon)]
    for k in range(n):
        lon, lat, _ = GEOD.fwd(lon, lat, 20.0 if k % 2 else -20.0, length / n)
        pts.append((lat, lon))
    wps = tuple(
        PathWaypoint(
            lat=a,
            lon=b,
            altitude=Range(altitude, altitude, altitude),
            groundspeed=Range(0.85 * gs, gs, 1.15 * gs),
            distance_to_go=length * (1 - k / n),
        )
        for k, (a, b) in enumerate(pts)
    )
    return ApproachPath(id=f"path{i}", waypoints=wps, distance=length, nominal_time=seconds,
                        n_tracks=10)  # fmt: skip


def table2_library() -> PathLibrary:
    return PathLibrary("ZSPD", tuple(table2_path(i + 1, *r) for i, r in enumerate(TABLE2)))


def test_ma_example_selects_path5_and_converges() -> None:
    # Acceptance 1 (Ma §4.3): STA = entry + 1410 s -> path 5 (nominal 1352 s, error 58 s,
    # path 6's 1478 s is 68 s off); the iteration then meets the STA within 1 s.
    # Sea level, ISA, calm: CAS = TAS = the nominal ground speed, so the nominal times are
    # Table 2's (to 0.1 s: the path lengths are geodesic, the model's metric WGS-84 radii).
    lib = table2_library()
    sta = ENTRY + timedelta(seconds=1410)
    plan = plan_flight(lib, "A320", ENTRY, CALM, sta=sta, tolerance=1.0, elevation=0.0)
    assert plan.path_id == "path5"
    by_id = {c.path_id: c for c in plan.candidates}
    assert by_id["path5"].nominal_time_error == pytest.approx(-58.0, abs=0.1)
    assert by_id["path6"].nominal_time_error == pytest.approx(68.0, abs=0.1)
    assert [c.feasible for c in plan.candidates] == [False, False, False, False, True, True]
    assert plan.sap.history[0][1] - to_posix(sta) == pytest.approx(-58.0, abs=0.1)
    assert plan.sap.success
    assert abs(plan.sap.time_error) <= 1.0
    assert 1 <= plan.sap.nit <= 6
    # Ma eq. 5 in still air: SAP = 1 - 1352/1410 ... as ETA = T_nom (1 - SAP)
    assert plan.sap.sap == pytest.approx(1.0 - 1410.0 / 1352.0, abs=1e-3)


def test_ma_example_tolerance_3s() -> None:
    # Ma's threshold: the loop stops as soon as |TimeError| <= 3 s
    lib = table2_library()
    sta = ENTRY + timedelta(seconds=1410)
    p1 = plan_flight(lib, "A320", ENTRY, CALM, sta=sta, tolerance=1.0, elevation=0.0)
    p3 = plan_flight(lib, "A320", ENTRY, CALM, sta=sta, tolerance=3.0, elevation=0.0)
    assert p3.sap.success and abs(p3.sap.time_error) <= 3.0
    assert p3.sap.nit <= p1.sap.nit
    # an STA 2 s from the nominal needs no iteration at 3 s, one at 1 s
    near = ENTRY + timedelta(seconds=1352 + 2)
    assert (
        plan_flight(lib, "A320", ENTRY, CALM, sta=near, tolerance=3.0, elevation=0.0).sap.nit == 0
    )
    assert (
        plan_flight(lib, "A320", ENTRY, CALM, sta=near, tolerance=1.0, elevation=0.0).sap.nit >= 1
    )


def test_sta_outside_every_window_is_infeasible() -> None:
    lib = table2_library()
    with pytest.raises(InfeasibleTimeError) as info:
        plan_flight(lib, "A320", ENTRY, CALM, sta=ENTRY + timedelta(seconds=600), elevation=0.0)
    win = info.value.extra["eta_window"]
    # the earliest of all: path 1 at +15 % speed = 946 / 1.15 s after entry
    earliest = datetime.fromisoformat(win["earliest"])
    assert (earliest - ENTRY).total_seconds() == pytest.approx(946 / 1.15, abs=0.5)
    assert info.value.loc == ("sta",)
    assert len(info.value.extra["candidates"]) == 6


@pytest.mark.parametrize("wind", [CALM, SteadyWind(12.0, -20.0), SteadyWind(-25.0, 5.0)])
def test_trajectory_consistency(wind: SteadyWind) -> None:
    # Acceptance 3 on path 4 (3000 m, so CAS != TAS) in steady winds
    lib = PathLibrary("ZSPD", (table2_path(4, 169, 1152, altitude=3000.0),))
    w = eta_window(lib.paths[0], "A320", ENTRY, wind, elevation=2950.0)
    sta = w.runway_earliest + 0.3 * (w.runway_latest - w.runway_earliest)
    plan = plan_flight(lib, "A320", ENTRY, wind, sta=sta, elevation=2950.0)
    tr = plan.trajectory
    assert tr.distance[plan.gate_index] == pytest.approx(169_000.0, rel=0.005)
    hdg, crs = np.radians(tr.heading), np.radians(tr.course)
    gs_e = tr.groundspeed * np.sin(crs) - (tr.tas * np.sin(hdg) + tr.wind_u)
    gs_n = tr.groundspeed * np.cos(crs) - (tr.tas * np.cos(hdg) + tr.wind_v)
    assert np.max(np.hypot(gs_e, gs_n)) < 0.5 * KT
    assert tr.time[0] == to_posix(ENTRY)
    assert abs(tr.time[-1] - to_posix(sta)) <= 1.0
    assert np.all(tr.tas > tr.cas)  # 3000 m: TAS above CAS
    assert plan.fuel > 0.0


def test_window_bounds_and_nominal_ordering() -> None:
    w = eta_window(table2_path(5, 189, 1352), "A320", ENTRY, CALM)
    assert w.runway_earliest < w.runway_nominal < w.runway_latest
    # calm, sea level: earliest = 1352/1.15, latest = 1352/0.85 (the +-15 % ranges)
    assert (w.runway_earliest - ENTRY).total_seconds() == pytest.approx(1352 / 1.15, abs=0.2)
    assert (w.runway_latest - ENTRY).total_seconds() == pytest.approx(1352 / 0.85, abs=0.2)
    assert w.sap_min == pytest.approx(1 - 1 / 0.85, abs=1e-9)


def _write_grib(path: Path, u: float, v: float) -> None:
    """Uniform-wind GRIB2 (u, v, ISA t on 850-500 hPa), 1 deg grid over 56-60 N, 10-14 E."""
    with path.open("wb") as f:
        for lev in (850, 700, 600, 500):
            t_isa = 288.15 * (lev / 1013.25) ** 0.190263  # ISA temperature at that pressure
            for name, val in (("u", u), ("v", v), ("t", t_isa)):
                gid = eccodes.codes_grib_new_from_samples("regular_ll_pl_grib2")
                for key, x in (
                    ("dataDate", 20190410), ("dataTime", 1200), ("Ni", 5), ("Nj", 5),
                    ("latitudeOfFirstGridPointInDegrees", 60.0),
                    ("latitudeOfLastGridPointInDegrees", 56.0),
                    ("longitudeOfFirstGridPointInDegrees", 10.0),
                    ("longitudeOfLastGridPointInDegrees", 14.0),
                    ("iDirectionIncrementInDegrees", 1.0), ("jDirectionIncrementInDegrees", 1.0),
                    ("typeOfLevel", "isobaricInhPa"), ("level", lev), ("shortName", name),
                ):  # fmt: skip
                    eccodes.codes_set(gid, key, x)
                eccodes.codes_set_values(gid, np.full(25, float(val)))
                eccodes.codes_write(gid, f)
                eccodes.codes_release(gid)


def test_uniform_headwind_grib_grows_eta_analytically(tmp_path: Path) -> None:
    # Acceptance 4: a straight northbound path at 3000 m through GRIBs of calm and of a uniform
    # 50 kt north wind (same temperatures). With TAS = L / T_calm, the headwind ETA is
    # L / (TAS - 50 kt) exactly; the model must grow the nominal ETA by that within 1 s.
    lon1, lat1, _ = GEOD.fwd(12.0, 56.5, 0.0, 150_000.0)
    wps = tuple(
        PathWaypoint(
            lat=a,
            lon=b,
            altitude=Range(3000.0, 3000.0, 3000.0),
            groundspeed=Range(120.0, 140.0, 160.0),
            distance_to_go=d,
        )
        for a, b, d in ((56.5, 12.0, 150_000.0), (lat1, lon1, 0.0))
    )
    path = ApproachPath(id="north", waypoints=wps, distance=150_000.0, nominal_time=0.0, n_tracks=1)
    _write_grib(tmp_path / "calm.grib2", 0.0, 0.0)
    _write_grib(tmp_path / "head.grib2", 0.0, -50.0 * KT)
    calm, head = weather.load(tmp_path / "calm.grib2"), weather.load(tmp_path / "head.grib2")
    entry = datetime(2019, 4, 10, 12, 0, tzinfo=UTC)
    # elevation 2950 m: the path ends < 1000 ft above the "field", so no final is appended
    w0 = eta_window(path, "A320", entry, calm, elevation=2950.0)
    w1 = eta_window(path, "A320", entry, head, elevation=2950.0)
    prep = prepare_path(path, performance("A320"), elevation=2950.0)
    length_at_alt = prep.sampled.length * (1 + 3000.0 / 6.39e6)  # R + h of Ma eqs. 9-10
    t_calm = (w0.runway_nominal - entry).total_seconds()
    tas = length_at_alt / t_calm
    growth = length_at_alt / (tas - 50.0 * KT) - t_calm
    assert (w1.runway_nominal - w0.runway_nominal).total_seconds() == pytest.approx(growth, abs=1.0)
    assert growth > 100.0  # a real effect, ~ 50 kt on ~ 280 kt TAS over 150 km


@pytest.fixture(scope="module")
def esgg_library() -> PathLibrary:
    with (DATA / "planner" / "esgg_path_library.json").open() as f:
        return library_from_dict(json.load(f))


@pytest.fixture(scope="module")
def era5() -> weather.WindField:
    return weather.load(DATA / "weather" / "esgg_weather_190410.nc")


def test_esgg_convergence_across_windows(
    esgg_library: PathLibrary, era5: weather.WindField
) -> None:
    # Acceptance 2: every path of the ESGG library, STAs across its runway window (11 points
    # from earliest to latest) in the ERA5 winds of 2019-04-10: all converge within 6
    # iterations at 1 s; STAs 30 s outside -> InfeasibleTimeError carrying the window.
    entry = datetime(2019, 4, 10, 13, 0, tzinfo=UTC)
    nits = []
    for p in esgg_library.paths:
        w = eta_window(p, "A320", entry, era5, airport_icao="ESGG")
        span = w.runway_latest - w.runway_earliest
        assert span.total_seconds() > 30.0
        for frac in np.linspace(0.0, 1.0, 11):
            sta = w.runway_earliest + frac * span
            plan = plan_flight(esgg_library, "A320", entry, era5, sta=sta, path_id=p.id)
            assert plan.sap.success, (p.id, frac, plan.sap)
            assert abs(plan.sap.time_error) <= 1.0
            nits.append(plan.sap.nit)
            # the final heads for the airport: it ends near the runway 03 threshold
            end = plan.trajectory.lat[-1], plan.trajectory.lon[-1]
            assert GEOD.inv(12.2538, 57.6366, end[1], end[0])[2] < 2.0 * NM
        for sta in (
            w.runway_earliest - timedelta(seconds=30),
            w.runway_latest + timedelta(seconds=30),
        ):
            with pytest.raises(InfeasibleTimeError) as info:
                plan_flight(esgg_library, "A320", entry, era5, sta=sta, path_id=p.id)
            assert "eta_window" in info.value.extra
    assert max(nits) <= 6


def test_esgg_gate_target_and_selection(esgg_library: PathLibrary, era5: weather.WindField) -> None:
    entry = datetime(2019, 4, 10, 9, 30, tzinfo=UTC)
    w = eta_window(esgg_library.path("P2"), "A320", entry, era5, airport_icao="ESGG")
    plan = plan_flight(
        esgg_library, "A320", entry, era5, sta_gate=w.gate_nominal + timedelta(seconds=20)
    )
    assert plan.target == "gate"
    assert abs((plan.eta_gate - plan.sta).total_seconds()) <= 1.0
    assert plan.eta_runway > plan.eta_gate
    # the selected path is one of the feasible ones with the smallest nominal error
    feas = [c for c in plan.candidates if c.feasible]
    assert plan.path_id == min(feas, key=lambda c: abs(c.nominal_time_error)).path_id


def test_eta_windows_match_single_windows(
    esgg_library: PathLibrary, era5: weather.WindField
) -> None:
    # the scheduler's batch call: same windows as one call per path (ESGG elevation 506 ft
    # from openap's airport table, as plan_flight uses), to 0.05 s (one wind pass each)
    entry = datetime(2019, 4, 10, 18, 0, tzinfo=UTC)
    batch = eta_windows(esgg_library, "A320", entry, era5)
    for w, p in zip(batch, esgg_library.paths, strict=True):
        one = eta_window(p, "A320", entry, era5, airport_icao="ESGG")
        assert w.path_id == p.id
        for a, b in zip(
            w.at("runway") + w.at("gate"), one.at("runway") + one.at("gate"), strict=True
        ):
            assert abs((a - b).total_seconds()) < 0.05
    # the elevation matters: a field at 0 ft lengthens the final approach
    low = eta_window(esgg_library.paths[0], "A320", entry, era5, elevation=0.0)
    assert low.runway_nominal > batch[0].runway_nominal
    assert low.gate_nominal == pytest.approx(batch[0].gate_nominal, abs=timedelta(seconds=0.05))


@settings(max_examples=40, deadline=None)
@given(st.floats(-25.0, 25.0), st.floats(-25.0, 25.0), st.floats(0.0, 1.0))
def test_any_sta_in_window_converges(u: float, v: float, frac: float) -> None:
    # Invariant: for any steady wind and any STA inside the window, the safeguarded Newton
    # meets it within 1 s in at most 6 iterations, and time runs forward along the trajectory
    path = table2_path(3, 160, 1112, altitude=4000.0)
    lib = PathLibrary("ZSPD", (path,))
    wind = SteadyWind(u, v)
    w = eta_window(path, "A320", ENTRY, wind, elevation=0.0)
    sta = w.runway_earliest + frac * (w.runway_latest - w.runway_earliest)
    plan = plan_flight(lib, "A320", ENTRY, wind, sta=sta, elevation=0.0)
    assert plan.sap.success
    assert abs(plan.sap.time_error) <= 1.0
    assert plan.sap.nit <= 6
    assert np.all(np.diff(plan.trajectory.time) > 0)
    assert plan.eta_gate < plan.eta_runway


@pytest.mark.parametrize("mass", [699999.0, 5e-324])
def test_mass_outside_the_type_range_is_refused_before_flying(mass: float) -> None:
    # fuzz regression: 699 999 kg for an A320 overflowed exp in openap's fuel law
    lib = table2_library()
    sta = ENTRY + timedelta(seconds=1410)
    with pytest.raises(OutOfEnvelopeError) as info:
        plan_flight(lib, "A320", ENTRY, CALM, sta=sta, mass=mass, elevation=0.0)
    assert info.value.loc == ("mass_kg",)
    plan = plan_flight(lib, "A320", ENTRY, CALM, sta=sta, mass=78000.0, elevation=0.0)
    assert plan.mass == 78000.0 and np.isfinite(plan.fuel) and plan.fuel > 0.0


def _to_the_reference_point(runway: str | None) -> PathLibrary:
    """An ESGG path from 25 NM south-west whose last waypoint lies at the airport reference
    point, 3000 ft above the field (ESGG: 506 ft): the degenerate final of issue 11."""
    arp = field_position("ESGG")
    assert arp is not None
    lon0, lat0, _ = GEOD.fwd(arp[1], arp[0], 210.0, 25 * NM)
    lon1, lat1, _ = GEOD.fwd(arp[1], arp[0], 210.0, 12 * NM)
    pts = [(lat0, lon0, 8000.0), (lat1, lon1, 5000.0), (arp[0], arp[1], 3500.0)]
    wps = tuple(
        PathWaypoint(lat=a, lon=b, altitude=Range(h * FT, h * FT, h * FT),
                     groundspeed=Range(180 * KT, 220 * KT, 250 * KT),
                     distance_to_go=(2 - k) * 12 * NM, name=("ARP" if k == 2 else None))
        for k, (a, b, h) in enumerate(pts)
    )  # fmt: skip
    path = ApproachPath(id="ARP", waypoints=wps, distance=25 * NM, nominal_time=400.0,
                        n_tracks=5, runway=runway)  # fmt: skip
    return PathLibrary("ESGG", (path,))


def test_a_path_ending_above_the_reference_point_without_a_runway_is_refused() -> None:
    lib = _to_the_reference_point(runway=None)
    with pytest.raises(PathGeometryError) as err:
        plan_flight(lib, "A320", ENTRY, CALM, sta=ENTRY + timedelta(seconds=600))
    # names the path and its last waypoint, and says why, instead of "the wind exceeds the
    # airspeed" in calm air after a 1 m final
    msg = err.value.message
    assert "path 'ARP'" in msg and "last waypoint 'ARP' (index 2" in msg
    assert "0.0 NM from the airport" in msg and "no final approach fits" in msg
    assert err.value.loc == ("path_id",)
    assert err.value.extra["last_waypoint"]["index"] == 2


def test_a_path_ending_above_the_reference_point_gets_its_final_from_the_threshold() -> None:
    lib = _to_the_reference_point(runway="03")
    end = runway_end("ESGG", "03")
    w = eta_windows(lib, "A320", ENTRY, CALM)[0]
    sta = w.runway_nominal
    plan = plan_flight(lib, "A320", ENTRY, CALM, sta=sta)
    traj = plan.trajectory
    # it lands on the threshold of 03, 50 ft above it, on time
    _, _, miss = GEOD.inv(traj.lon[-1], traj.lat[-1], end.lon, end.lat)
    assert miss < 1.0
    elev = field_elevation("ESGG")
    assert traj.altitude[-1] == pytest.approx(elev + 50 * FT, abs=0.01)
    assert abs(plan.sap.time_error) <= 1.0
    # the glide from 3500 ft starts where a 3° slope from the threshold meets that altitude
    glide_len = (3500 * FT - elev - 50 * FT) / np.tan(np.radians(3.0))
    to_go = traj.distance[-1] - traj.distance
    level = traj.altitude >= 3500 * FT - 0.01
    assert to_go[level].min() == pytest.approx(glide_len, rel=0.02)
    # and every ground speed is an airspeed's in calm air: nothing degenerate
    assert np.all(traj.groundspeed > 100 * KT)
    # the flight from the ARP out to the glide's start and back is in the window
    assert to_posix(w.runway_nominal) - to_posix(ENTRY) > 25 * NM / (250 * KT)
