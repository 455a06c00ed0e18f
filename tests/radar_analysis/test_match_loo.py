"""Leave-one-out time to go on the real ESGG arrivals against the flow-median predictor
(acceptance 2; the full report is ``python -m benchmarks radar_match``)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from planner.units import NM
from radar_analysis.build import BuildParams, build_path_library
from radar_analysis.io import read_tracks
from radar_analysis.presets import PRESETS
from radar_analysis.segment import airport_position, distance_from
from tests.radar_analysis.loo import compare, leave_one_out

DATA = Path(__file__).parents[1] / "data" / "tracks"


def test_matcher_beats_flow_median_leave_one_out() -> None:
    table = read_tracks(DATA / "ESGG_190410_actual_trajectories_with_IDs.csv", PRESETS["esgg"])
    airport = airport_position("ESGG")
    params = BuildParams(snap_to_fixes=False)
    built = build_path_library(table, "ESGG", params)
    # The subset is fixed by the acceptance wording, not by the results: every arrival whose
    # track begins beyond 40 NM (37 of the 90), predicted at its first point inside 40 NM.
    beyond = [
        i
        for i, t in enumerate(built.selection.arrivals)
        if distance_from(airport, t.lat[:1], t.lon[:1])[0] > 40.0 * NM
    ]
    assert len(beyond) == 37
    res = compare(leave_one_out(built, airport, 40.0 * NM, beyond, params))
    ours, base = res["conditioned"], res["flow_median"]
    assert ours.n == base.n == 37
    summary = {
        k: (round(v.median, 1), round(v.median_abs, 1), round(v.sigma, 1)) for k, v in res.items()
    }
    # Beat the flow median on both spread measures, and stay unbiased.
    assert ours.sigma < base.sigma, summary
    assert ours.median_abs < base.median_abs, summary
    assert abs(ours.median) < 10.0, summary
    assert np.isfinite([ours.sigma, base.sigma]).all()
