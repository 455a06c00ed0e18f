"""Clustering scaling (issue 4, acceptance 5): DTW matrix + Ward + extraction vs bare DTW.

Synthetic arrivals around 5 routes (tests/radar_analysis/synthetic.py's generator), resampled to
L = 100 points with 3 channels (x, y, altitude). For each N the bare
``dtw_ndim.distance_matrix_fast`` call (window 10%, parallel, compact) is timed against the
whole ``PathLearner.fit`` (blocked DTW with progress, Ward, silhouette choice of k, medoids,
RDP, ranges, nominal profiles; no fix snapping).

The 2 cores are shared with other work, so single wall timings swing by 2x (the same DTW call
took 18-36 s at N = 2000 in one run). The two calls are interleaved ``repeats`` times and the
minimum of each is compared (the least-disturbed run of the same work); the median ratio of the
pairs is printed too, and the ratio of process CPU times (all threads: the work done, which
contention does not change; OpenMP's spin at barriers is in it). The non-DTW stages are timed
on their own from the bare call's matrix (``radar_stage_*``). Each N runs in a fresh process so
that its peak resident set (``ru_maxrss``) is its own; ``radar_rss_before_dtw`` is the resident
set after the tracks were generated, before any distance was computed.
"""

from __future__ import annotations

import multiprocessing as mp
import resource
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np
from dtaidistance import dtw_ndim
from scipy.spatial.distance import squareform

sys.path.insert(0, str(Path(__file__).parents[1]))

from radar_analysis.cluster import cluster_tracks, medoid
from radar_analysis.estimator import PathLearner
from radar_analysis.extract import ExtractionParams, extract_path
from radar_analysis.prepare import prepare_tracks
from tests.radar_analysis.synthetic import AIRPORT, make_tracks

SIZES = (200, 500, 1000, 2000)
REPEATS = {200: 5, 500: 3, 1000: 3, 2000: 2}


def _rss_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def _one(n: int, repeats: int, out: Any) -> None:
    """Time one N (in its own process) and put the figures on the ``out`` queue."""
    tracks, _ = make_tracks(5, per_route=n // 5, seed=n)
    prepared = prepare_tracks(tracks, AIRPORT, 100)
    feats = np.ascontiguousarray(prepared.features)
    rss0 = _rss_mb()
    bare, whole, bare_cpu, whole_cpu = [], [], [], []
    condensed = np.empty(0)
    for _ in range(repeats):
        t0, c0 = time.perf_counter(), time.process_time()
        condensed = np.asarray(
            dtw_ndim.distance_matrix_fast(feats, window=11, compact=True, parallel=True)
        )
        bare.append(time.perf_counter() - t0)
        bare_cpu.append(time.process_time() - c0)
        t0, c0 = time.perf_counter(), time.process_time()
        # DTW + Ward + extraction only (issue 4 acceptance 5); the time-to-go model fit that a
        # library build adds is timed separately below.
        PathLearner("ESGG", dtw_window_fraction=0.1, learn_time_model=False).fit(
            prepared, progress=lambda f: None
        )
        whole.append(time.perf_counter() - t0)
        whole_cpu.append(time.process_time() - c0)
    t0 = time.perf_counter()
    clus = cluster_tracks(condensed)
    t_cluster = time.perf_counter() - t0
    t0 = time.perf_counter()
    square = squareform(condensed, checks=False)
    for c in range(clus.n_clusters):
        members = np.flatnonzero(clus.labels == c).astype(np.intp)
        med = medoid(square, members, prepared.length)
        extract_path(f"P{c + 1}", prepared, members, med, None, ExtractionParams())
    t_extract = time.perf_counter() - t0
    out.put(
        {
            "n": n,
            "bare": bare,
            "whole": whole,
            "bare_cpu": bare_cpu,
            "whole_cpu": whole_cpu,
            "cluster": t_cluster,
            "extract": t_extract,
            "rss0": rss0,
            "rss": _rss_mb(),
        }
    )


def main() -> None:
    ctx = mp.get_context("spawn")
    for n in SIZES:
        q = ctx.Queue()
        proc = ctx.Process(target=_one, args=(n, REPEATS[n], q))
        proc.start()
        r = q.get()
        proc.join()
        bare, whole = np.array(r["bare"]), np.array(r["whole"])
        print(f"radar_dtw_bare_n{n}: {bare.min():.2f} s")
        print(f"radar_pipeline_n{n}: {whole.min():.2f} s")
        print(f"radar_pipeline_over_bare_n{n}: {whole.min() / bare.min():.2f} x")
        print(f"radar_pipeline_over_bare_median_pair_n{n}: {np.median(whole / bare):.2f} x")
        cpu_ratio = min(r["whole_cpu"]) / min(r["bare_cpu"])
        print(f"radar_dtw_bare_cpu_n{n}: {min(r['bare_cpu']):.2f} s")
        print(f"radar_pipeline_cpu_n{n}: {min(r['whole_cpu']):.2f} s")
        print(f"radar_pipeline_over_bare_cpu_n{n}: {cpu_ratio:.2f} x")
        print(f"radar_stage_ward_silhouettes_n{n}: {r['cluster']:.3f} s")
        print(f"radar_stage_medoids_extraction_n{n}: {r['extract']:.3f} s")
        print(f"radar_rss_before_dtw_n{n}: {r['rss0']:.0f} MB")
        print(f"radar_peak_rss_n{n}: {r['rss']:.0f} MB")


if __name__ == "__main__":
    main()
