"""Leave-one-out matching error on the ESGG arrivals (issue 4, acceptance 2).

For each ESGG arrival whose track reaches beyond 40 NM from the airport, the library is learnt
from the other 89 arrivals; the flight's track up to its first point inside 40 NM is matched
(open-end DTW) and the nominal time to go compared with the actual time from that point to the
track's end. The flow-median predictor (the median actual time to go from 40 NM of the other
members of the matched path) is the baseline the issue asks to beat.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from planner.units import NM
from radar_analysis.build import BuildParams, build_path_library
from radar_analysis.io import read_tracks
from radar_analysis.match import match_track
from radar_analysis.presets import PRESETS
from radar_analysis.segment import Track, airport_position, distance_from, segment_flights

DATA = Path(__file__).parents[1] / "tests" / "data" / "tracks"
CUT = 40.0 * NM


def _cut(track: Track, r: np.ndarray) -> int | None:
    inside = np.flatnonzero(r <= CUT)
    if r[0] <= CUT or inside.size == 0:
        return None
    return int(inside[0])


def main() -> None:
    table = read_tracks(DATA / "ESGG_190410_actual_trajectories_with_IDs.csv", PRESETS["esgg"])
    airport = airport_position("ESGG")
    flights = {t.id: t for t in segment_flights(table)}
    full = build_path_library(table, "ESGG", BuildParams(snap_to_fixes=False))
    errors, baseline = [], []
    for fid in full.prepared.ids:
        t = flights[fid]
        r = distance_from(airport, t.lat, t.lon)
        k = _cut(t, r)
        if k is None:
            continue
        rest = table.frame[table.frame["flight_id"] != fid]
        sub = build_path_library(
            type(table)(rest.reset_index(drop=True), table.report),
            "ESGG",
            BuildParams(snap_to_fixes=False),
        )
        res = match_track(
            sub.library,
            t.lat[: k + 1],
            t.lon[: k + 1],
            t.altitude[: k + 1],
            (airport.lat, airport.lon),
        )
        actual = t.time[-1] - t.time[k]
        errors.append(res.nominal_time_to_go - actual)
        path = sub.library.path(res.path_id)
        others = []
        for m in path.member_ids:
            o = flights[m]
            ko = _cut(o, distance_from(airport, o.lat, o.lon))
            if ko is not None:
                others.append(o.time[-1] - o.time[ko])
        if others:
            baseline.append(float(np.median(others)) - actual)
    e = np.array(errors)
    b = np.array(baseline)
    print(f"radar_match_n_flights: {e.size} flights")
    print(f"radar_match_median_error: {np.median(e):.1f} s")
    print(f"radar_match_median_abs_error: {np.median(np.abs(e)):.1f} s")
    print(f"radar_match_sigma: {np.std(e, ddof=1):.1f} s")
    print(f"radar_match_flow_median_baseline_median_abs_error: {np.median(np.abs(b)):.1f} s")
    print(f"radar_match_flow_median_baseline_sigma: {np.std(b, ddof=1):.1f} s")


if __name__ == "__main__":
    main()
