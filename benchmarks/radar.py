"""Clustering scaling (issue 4, acceptance 5): DTW matrix + Ward + extraction vs bare DTW.

Synthetic arrivals around 5 routes (tests/radar_analysis/synthetic.py's generator), resampled to
L = 100 points with 3 channels (x, y, altitude). For each N the bare
``dtw_ndim.distance_matrix_fast`` call (window 10%, parallel, compact) is timed against the
whole ``PathLearner.fit`` (blocked DTW with progress, Ward, silhouette choice of k, medoids,
RDP, ranges, speed profiles; no fix snapping). Peak RSS is the process's maximum resident set.
"""

from __future__ import annotations

import resource
import sys
import time
from pathlib import Path

import numpy as np
from dtaidistance import dtw_ndim

sys.path.insert(0, str(Path(__file__).parents[1]))

from radar_analysis.estimator import PathLearner
from radar_analysis.prepare import prepare_tracks
from tests.radar_analysis.synthetic import AIRPORT, make_tracks

SIZES = (200, 500, 1000, 2000)


def main() -> None:
    for n in SIZES:
        tracks, _ = make_tracks(5, per_route=n // 5, seed=n)
        prepared = prepare_tracks(tracks, AIRPORT, 100)
        t0 = time.perf_counter()
        dtw_ndim.distance_matrix_fast(
            np.ascontiguousarray(prepared.features), window=11, compact=True, parallel=True
        )
        bare = time.perf_counter() - t0
        t0 = time.perf_counter()
        PathLearner("ESGG", dtw_window_fraction=0.1).fit(prepared, progress=lambda f: None)
        whole = time.perf_counter() - t0
        rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
        print(f"radar_dtw_bare_n{n}: {bare:.2f} s")
        print(f"radar_pipeline_n{n}: {whole:.2f} s")
        print(f"radar_pipeline_over_bare_n{n}: {whole / bare:.2f} x")
        print(f"radar_peak_rss_after_n{n}: {rss:.0f} MB")


if __name__ == "__main__":
    main()
