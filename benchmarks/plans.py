"""Planner benchmark: plan latency, SAP convergence and the real-day ESGG prediction error.

Figures printed as ``name: value unit``:

1. Latency: one plan (selection over the 6 paths of Ma Table 2, laid out near ESGG at
   3000 m, + SAP iteration + trajectory) in the ERA5 winds of 2019-04-10 (a GRIB-derived
   NetCDF read by ``weather.load``), median over repeated STAs; 100 such plans in a row. The
   same for the real 5-path ESGG library.
2. Convergence over the ESGG library: iterations for STAs across each path's window.
3. Real day (acceptance 5): each ESGG arrival of 2019-04-10 flown along the library path of
   its cluster, from the point nearest the path's start to its last point, with SAP = 0 in the
   ERA5 winds; predicted minus actual time (median, sigma), and the SAP each flight would have
   needed to match its actual time (speed bounds lifted so the SAP is not clipped).

Aircraft types are not in the track file: every flight is planned as an A320 (the type only
enters through the envelope clipping of the library's speeds).
"""

from __future__ import annotations

import contextlib
import dataclasses
import json
import statistics
import time
from datetime import UTC, datetime
from pathlib import Path

import numpy as np
import pandas as pd
from pyproj import Geod

import weather
from planner.descent import DescentConditions, descent_profile, solve_descent
from planner.errors import InfeasibleTimeError
from planner.kinematics import fly
from planner.paths import ApproachPath, PathLibrary, PathWaypoint, Range
from planner.performance import performance
from planner.plan import PreparedPath, eta_window, field_elevation, plan_flight, prepare_path
from planner.sap import solve_sap
from planner.units import FT, KT, NM
from radar_analysis.library_io import library_from_dict

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "tests" / "data"
GEOD = Geod(ellps="WGS84")
TABLE2 = [(140, 946), (149, 994), (160, 1112), (169, 1152), (189, 1352), (202, 1478)]
TYPE = "A320"


def table2_library() -> PathLibrary:
    """Ma's six paths as zig-zags southwards from 58.97 N 11.0 E at 1000 m, so that each path
    and its 3 deg final stay inside the ERA5 box (57..59 N)."""
    paths = []
    for i, (km, secs) in enumerate(TABLE2):
        length, n = km * 1000.0, 6
        gs = length / secs
        lon, lat = 11.0, 58.97
        pts = [(lat, lon)]
        for k in range(n):
            lon, lat, _ = GEOD.fwd(lon, lat, 160.0 if k % 2 else 200.0, length / n)
            pts.append((lat, lon))
        wps = tuple(
            PathWaypoint(
                lat=a,
                lon=b,
                altitude=Range(1000.0, 1000.0, 1000.0),
                groundspeed=Range(0.85 * gs, gs, 1.15 * gs),
                distance_to_go=length * (1 - k / n),
            )
            for k, (a, b) in enumerate(pts)
        )
        paths.append(ApproachPath(f"path{i + 1}", wps, length, secs, 10))
    return PathLibrary("ESGG", tuple(paths))


def _latency(lib: PathLibrary, wind: weather.WindField, entry: datetime, label: str) -> None:
    windows = [eta_window(p, TYPE, entry, wind, airport_icao=lib.airport_icao) for p in lib.paths]
    early = min(w.runway_earliest for w in windows)
    late = max(w.runway_latest for w in windows)
    stas = [early + (late - early) * f for f in np.linspace(0.05, 0.95, 100)]
    plan_flight(lib, TYPE, entry, wind, sta=windows[0].runway_nominal)  # warm caches
    times, cpu, ok = [], [], 0
    for sta in stas:
        t0, c0 = time.perf_counter(), time.process_time()
        try:
            plan_flight(lib, TYPE, entry, wind, sta=sta)
            ok += 1
        except InfeasibleTimeError:  # an STA in a gap between windows: a 422, still timed
            pass
        times.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    t0, c0 = time.perf_counter(), time.process_time()
    for sta in stas:
        with contextlib.suppress(InfeasibleTimeError):
            plan_flight(lib, TYPE, entry, wind, sta=sta)
    total, total_cpu = time.perf_counter() - t0, time.process_time() - c0
    # wall time on a shared 2-core machine includes waiting for the CPU; process time is
    # what the plan costs
    print(f"{label}_one_plan_median: {statistics.median(times) * 1e3:.2f} ms")
    print(f"{label}_one_plan_cpu_median: {statistics.median(cpu) * 1e3:.2f} ms")
    print(f"{label}_one_plan_p90: {np.percentile(times, 90) * 1e3:.2f} ms")
    print(f"{label}_100_plans: {total:.3f} s")
    print(f"{label}_100_plans_cpu: {total_cpu:.3f} s")
    print(f"{label}_plans_feasible: {ok} of {len(stas)}")


def _convergence(lib: PathLibrary, wind: weather.WindField, entry: datetime) -> None:
    nits, fails = [], 0
    for p in lib.paths:
        w = eta_window(p, TYPE, entry, wind, airport_icao=lib.airport_icao)
        for f in np.linspace(0.0, 1.0, 21):
            sta = w.runway_earliest + f * (w.runway_latest - w.runway_earliest)
            plan = plan_flight(lib, TYPE, entry, wind, sta=sta, path_id=p.id, tolerance=1.0)
            nits.append(plan.sap.nit)
            fails += int(not plan.sap.success)
    hist = np.bincount(nits)
    print(f"esgg_sap_plans: {len(nits)} plans")
    print(f"esgg_sap_not_converged: {fails} plans")
    print(f"esgg_sap_iterations_max: {max(nits)} iterations")
    print(f"esgg_sap_iterations_mean: {np.mean(nits):.2f} iterations")
    print("esgg_sap_iterations_histogram: " + " ".join(f"{i}:{n}" for i, n in enumerate(hist)))


def _nearest(prepared: PreparedPath, lat: float, lon: float) -> tuple[int, float]:
    s = prepared.sampled
    n = prepared.gate + 1
    _, _, d = GEOD.inv(np.full(n, lon), np.full(n, lat), s.lon[:n], s.lat[:n])
    i = int(np.argmin(d))
    return i, float(d[i])


def _real_day(lib: PathLibrary, wind: weather.WindField) -> None:
    cols = [
        "time_to_go",
        "timestamp",
        "flight",
        "dist_to_go",
        "mach",
        "tas",
        "cas",
        "alt_ft",
        "vrate",
        "lat",
        "lon",
        "cl",
        "cd",
        "ff",
        "fuel",
        "thrust",
    ]
    df = pd.read_csv(
        DATA / "tracks" / "ESGG_190410_actual_trajectories_with_IDs.csv", header=None, names=cols
    )
    perf = performance(TYPE)
    elev = field_elevation(lib.airport_icao)
    cluster = {m: p for p in lib.paths for m in p.member_ids}
    errors, saps, far = [], [], 0
    for fid, g in df.groupby("flight"):
        path = cluster.get(str(fid))
        if path is None:  # the clustering's outliers
            continue
        g = g.sort_values("timestamp")
        prep = prepare_path(path, perf, elevation=elev)
        # entry: the flight's point nearest the path's first waypoint
        _, _, d0 = GEOD.inv(
            g.lon.to_numpy(),
            g.lat.to_numpy(),
            np.full(len(g), prep.sampled.lon[0]),
            np.full(len(g), prep.sampled.lat[0]),
        )
        k0 = int(np.argmin(d0))
        i0, e0 = _nearest(prep, float(g.lat.iloc[k0]), float(g.lon.iloc[k0]))
        i1, e1 = _nearest(prep, float(g.lat.iloc[-1]), float(g.lon.iloc[-1]))
        if max(e0, e1) > 10_000.0 or i1 <= i0:
            far += 1
            continue
        actual = float(g.timestamp.iloc[-1] - g.timestamp.iloc[k0])
        t_entry = float(g.timestamp.iloc[k0])
        # lift the speed bounds so that the needed SAP is not hidden by clipping
        free = dataclasses.replace(
            prep, cas_min=np.full_like(prep.cas_min, 1.0), cas_max=np.full_like(prep.cas_max, 1e3)
        )

        def leg_time(
            sap: float,
            free: PreparedPath = free,
            i0: int = i0,
            i1: int = i1,
            t_entry: float = t_entry,
        ) -> tuple[float, float]:
            tr = fly(
                free.sampled,
                free.altitude,
                free.cas(sap),
                t_entry,
                wind,
                speed_scaled=free.active(sap),
            )
            t = tr.time - tr.time[i0] + t_entry  # enter sample i0 at the flight's entry time
            d = (tr.d_time_d_speed_scale[i1] - tr.d_time_d_speed_scale[i0]) / (1.0 - sap)
            return float(t[i1] - t_entry), float(d)

        predicted = leg_time(0.0)[0]
        errors.append(predicted - actual)
        res = solve_sap(leg_time, actual, -0.9, 0.6, tolerance=1.0)
        saps.append(res.sap if res.success else float("nan"))
    e = np.array(errors)
    s = np.array(saps)
    print(f"esgg_real_day_flights: {e.size} flights ({far} not matched to their path)")
    print(f"esgg_real_day_error_median: {np.median(e):.1f} s")
    print(f"esgg_real_day_error_mean: {np.mean(e):.1f} s")
    print(f"esgg_real_day_error_sigma: {np.std(e, ddof=1):.1f} s")
    print(f"esgg_real_day_abs_error_p90: {np.percentile(np.abs(e), 90):.1f} s")
    print(f"esgg_real_day_needed_sap_median: {np.nanmedian(s):.3f} -")
    print(f"esgg_real_day_needed_sap_p10: {np.nanpercentile(s, 10):.3f} -")
    print(f"esgg_real_day_needed_sap_p90: {np.nanpercentile(s, 90):.3f} -")
    print(f"esgg_real_day_needed_sap_unsolved: {int(np.isnan(s).sum())} flights")


def _descent() -> None:
    # Acceptance 6: A320 from FL370 / M0.78, CAS - M* - CAS at idle; compare with Grevtsov
    # Fig. 3 (M* 0.44 -> 0.77 gave 42.4 -> 22.2 min for their medium-range airliner)
    perf = performance(TYPE)
    for end_ft, cas_kt in ((10000, 250), (3000, 250), (3000, 220)):
        c = DescentConditions(
            perf, 37000 * FT, 0.78, end_ft * FT, cas_kt * KT, perf.masses.typical_landing
        )
        t = [descent_profile(c, m) for m in (0.44, 0.77)]
        tag = f"a320_fl370_to_{end_ft}ft_{cas_kt}kt"
        print(f"{tag}_tdes_m044: {t[0].time / 60:.1f} min")
        print(f"{tag}_tdes_m077: {t[1].time / 60:.1f} min")
        print(f"{tag}_rdes_m044: {t[0].distance / NM:.1f} NM")
        print(f"{tag}_rdes_m077: {t[1].distance / NM:.1f} NM")
        sol = solve_descent(c)
        print(
            f"{tag}_window_default_bounds: {sol.window[0] / 60:.1f}-{sol.window[1] / 60:.1f} min "
            f"(M* {sol.mach_min:.3f}-{sol.mach_max:.3f})"
        )
    c = DescentConditions(perf, 37000 * FT, 0.78, 10000 * FT, 250 * KT, perf.masses.typical_landing)
    t0 = time.perf_counter()
    sol = solve_descent(c, required_time=1900.0, distance_to_go=200 * NM)
    print(f"a320_eq24_solve: {(time.perf_counter() - t0) * 1e3:.1f} ms (M* {sol.mach:.3f})")


def main() -> None:
    """Print the benchmark figures."""
    wind = weather.load(DATA / "weather" / "esgg_weather_190410.nc")
    with (DATA / "planner" / "esgg_path_library.json").open() as f:
        esgg = library_from_dict(json.load(f))
    entry = datetime(2019, 4, 10, 13, 0, tzinfo=UTC)
    _latency(table2_library(), wind, entry, "table2_6paths")
    _latency(esgg, wind, entry, "esgg_5paths")
    _convergence(esgg, wind, entry)
    _real_day(esgg, wind)
    _descent()


if __name__ == "__main__":
    main()
