"""Leave-one-out time-to-go error on the ESGG arrivals (issue 4, acceptance 2).

Each of the 90 ESGG arrivals is left out in turn: the library (paths and time-to-go model) is
learnt from the other 89 and the flight's track up to its prediction point is matched
(tests/radar_analysis/loo.py). The prediction point is its first point inside 40 NM or, for a
flight whose track begins inside 40 NM, its second point (the first with a speed). Two sets:

- ``beyond40``: the flights whose track begins beyond 40 NM (37), predicted at 40 NM;
- ``all``: all 90, each at min(40 NM, its second point).

Three predictors, compared on the flights where the baseline has votes: ``conditioned`` (the
match's ``time_to_go``: the nominal profile conditioned on the flight's speed and altitude),
``nominal`` (the path's nominal time to go alone) and ``flow_median`` (the median actual time of
the matched path's other members from the same distance from the airport). Errors are predicted
minus actual time to the end of the track [s]; sigma is the sample standard deviation.

Before this benchmark's predictor work (medoid-integral profile, no state), the 37 flights of
``beyond40`` gave median -12.9 s, median |error| 31.2 s, sigma 44.9 s; flow median 25.0 s and
41.2 s.
"""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parents[1]))

from planner.units import NM
from radar_analysis.build import BuildParams, build_path_library
from radar_analysis.io import read_tracks
from radar_analysis.presets import PRESETS
from radar_analysis.segment import airport_position
from tests.radar_analysis.loo import compare, leave_one_out, stats

DATA = Path(__file__).parents[1] / "tests" / "data" / "tracks"


def main() -> None:
    table = read_tracks(DATA / "ESGG_190410_actual_trajectories_with_IDs.csv", PRESETS["esgg"])
    airport = airport_position("ESGG")
    params = BuildParams(snap_to_fixes=False)
    built = build_path_library(table, "ESGG", params)
    model = built.library.clustering["time_model"]
    print(f"radar_match_time_model_speed_decay: {model['speed_decay'] / NM:.1f} NM")
    print(f"radar_match_time_model_altitude_time: {model['altitude_time'] * 304.8:.2f} s/kft")
    print(f"radar_match_time_model_speed_window: {model['speed_window']:.0f} s")
    flights = leave_one_out(built, airport, 40.0 * NM, params=params)
    sets = {
        "beyond40": [f for f in flights if f.start_radius > 40.0 * NM],
        "all": flights,
    }
    for set_name, chosen in sets.items():
        print(f"radar_match_{set_name}_n_flights: {len(chosen)} flights")
        every = stats([f.conditioned - f.actual for f in chosen])
        # The conditioned predictor on every flight of the set, baseline votes or not.
        print(f"radar_match_{set_name}_conditioned_every_median_error: {every.median:.1f} s")
        print(
            f"radar_match_{set_name}_conditioned_every_median_abs_error: {every.median_abs:.1f} s"
        )
        print(f"radar_match_{set_name}_conditioned_every_sigma: {every.sigma:.1f} s")
        for predictor, st in compare(chosen).items():
            key = f"radar_match_{set_name}_{predictor}"
            print(f"{key}_n: {st.n} flights")
            print(f"{key}_median_error: {st.median:.1f} s")
            print(f"{key}_median_abs_error: {st.median_abs:.1f} s")
            print(f"{key}_sigma: {st.sigma:.1f} s")


if __name__ == "__main__":
    main()
