"""Clustering at scale (issue 16, acceptance 1-3): the DTW kernels side by side, the scaled
path against the exact one at N = 2000, and wall time / peak memory / Dask speed-up at
N = 1k, 5k, 20k, 100k.

Tracks: copies of the 90 real ESGG arrivals of 2019-04-10 (tests/data/tracks/, resampled to
L = 100 points by the library's own preparation), each copy perturbed as
tests/radar_analysis/scaled_tracks.py states: a time shift (whole days in 0..364 plus
U(-1 h, 1 h)), a speed scale U(0.95, 1.05) (ground speed times it, elapsed time divided by it),
a lateral offset N(0, 400 m) at the entry tapering to 0 at the last point plus a smooth
random walk (20 m steps), an altitude random walk (5 m steps); the length recomputed.

- ``kernel``: the condensed DTW matrix at N = 1000, L = 100, band 10% (half-width 10 points)
  with dtaidistance's C serial and ``parallel=True`` (OpenMP) and the numba kernel serial and
  parallel; the minimum of ``--repeats`` interleaved runs each, and the largest relative
  difference to dtaidistance.
- ``check``: N = 2000, the exact path against the scaled one forced onto a sample of 1000
  (``ScaleParams(exact_max=0, sample_size=1000, dask=False)``): adjusted Rand index, number
  of paths, and per path (paired by shared members) the relative differences of member count,
  distance and nominal time; then the per-waypoint altitude and ground-speed ranges (low,
  median, high and the width) and the nominal speed profile (ground speed; time to go relative
  to the nominal time), each relative to the exact path's value at the same fraction of the
  path (tests/radar_analysis/path_compare.py states how), with the largest difference, the
  share of points within 2 % and whether all are. Member counts are reported per path: tracks
  near a flow's boundary may be assigned to another path than the exact clustering put them
  in, which moves the counts more than the statistics.
- ``scale``: ``PathLearner.fit`` (DTW + Ward + silhouettes + assignment + per-path statistics +
  the time model; not the ETA quantile model, which is a separate fit) with the default
  ``ScaleParams`` (exact path up to 3000 tracks, no Dask; above, a sample of 2000 and a
  LocalCluster of 1, 2 or 4 single-threaded worker processes). Each run is a fresh process;
  peak memory is the largest sum of the resident sets of the process and its children (the
  Dask nanny and worker processes), sampled every 0.1 s with psutil; ``wall`` excludes making
  the tracks, includes the cluster's start-up.

The machine has 2 cores shared with other work: more than 2 workers cannot be faster, and
single timings swing (the interleaved minima of ``kernel`` are the least-disturbed runs).

Run: ``python -m benchmarks radar_scale [--n 1000,5000] [--workers 1,2] [--only kernel,check]``.
"""

from __future__ import annotations

import argparse
import contextlib
import multiprocessing as mp
import sys
import threading
import time
from pathlib import Path
from typing import Any

import numpy as np
import psutil
from dtaidistance import dtw_ndim
from sklearn.metrics import adjusted_rand_score

sys.path.insert(0, str(Path(__file__).parents[1]))

from radar_analysis.dtw_kernel import condensed_rows
from radar_analysis.estimator import PathLearner
from radar_analysis.scale import ScaleParams
from tests.radar_analysis.path_compare import library_differences, paired_paths
from tests.radar_analysis.scaled_tracks import perturbed_copies, real_arrivals

SIZES = (1000, 5000, 20000, 100000)


class PeakRss:
    """Largest summed RSS [MB] of this process and its children, sampled in a thread."""

    def __init__(self, every: float = 0.1) -> None:
        self.every = every
        self.peak = 0.0
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)

    def _sample(self) -> None:
        me = psutil.Process()
        total = me.memory_info().rss
        for c in me.children(recursive=True):
            with contextlib.suppress(psutil.Error):  # a worker may exit between the calls
                total += c.memory_info().rss
        self.peak = max(self.peak, total / 2**20)

    def _run(self) -> None:
        while not self._stop.is_set():
            self._sample()
            self._stop.wait(self.every)

    def __enter__(self) -> PeakRss:
        self._thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self._sample()
        self._stop.set()
        self._thread.join()


def kernel(repeats: int) -> None:
    tracks, _ = perturbed_copies(real_arrivals(), 1000, seed=1000)
    x = np.ascontiguousarray(tracks.features)
    condensed_rows(x[:40], 0, 40, 10, parallel=False)  # compile / load the cache first
    condensed_rows(x[:40], 0, 40, 10, parallel=True)
    runs: dict[str, list[float]] = {}
    out: dict[str, np.ndarray] = {}
    calls = {
        "dtaidistance_serial": lambda: dtw_ndim.distance_matrix_fast(
            x, window=11, compact=True, parallel=False
        ),
        "dtaidistance_parallel": lambda: dtw_ndim.distance_matrix_fast(
            x, window=11, compact=True, parallel=True
        ),
        "numba_serial": lambda: condensed_rows(x, 0, 1000, 10, parallel=False),
        "numba_parallel": lambda: condensed_rows(x, 0, 1000, 10, parallel=True),
    }
    for _ in range(repeats):
        for name, call in calls.items():
            t0 = time.perf_counter()
            out[name] = np.asarray(call(), dtype=np.float64)
            runs.setdefault(name, []).append(time.perf_counter() - t0)
    ref = out["dtaidistance_serial"]
    base = min(runs["dtaidistance_serial"])
    print("# kernel: N = 1000, L = 100, 3 channels, band 10% (|i-j| <= 10), 499500 pairs")
    for name, t in runs.items():
        diff = float(np.max(np.abs(out[name] - ref) / np.maximum(ref, 1e-300)))
        print(f"radar_scale_kernel_{name}: {min(t):.3f} s")
        print(f"radar_scale_kernel_{name}_speedup_vs_dtai_serial: {base / min(t):.2f} x")
        print(f"radar_scale_kernel_{name}_max_rel_diff: {diff:.1e}")


def check(n: int = 2000, sample: int = 1000) -> None:
    tracks, _ = perturbed_copies(real_arrivals(), n, seed=n)
    t0 = time.perf_counter()
    exact = PathLearner("ESGG").fit(tracks)
    t_exact = time.perf_counter() - t0
    t0 = time.perf_counter()
    params = ScaleParams(exact_max=0, sample_size=sample, dask=False)
    scaled = PathLearner("ESGG", scale=params).fit(tracks)
    t_scaled = time.perf_counter() - t0
    print(f"# check: N = {n}, exact path vs scaled path on a sample of {sample}")
    print(f"radar_scale_check_ari: {adjusted_rand_score(exact.labels_, scaled.labels_):.4f}")
    print(f"radar_scale_check_paths_exact: {exact.clustering_.n_clusters}")
    print(f"radar_scale_check_paths_scaled: {scaled.clustering_.n_clusters}")
    print(f"radar_scale_check_exact_wall: {t_exact:.2f} s")
    print(f"radar_scale_check_scaled_wall: {t_scaled:.2f} s")
    pairs = paired_paths(exact.library_.paths, scaled.library_.paths)
    worst = {"n_tracks": 0.0, "distance": 0.0, "nominal_time": 0.0}
    for a, b in pairs:
        same = len(set(a.member_ids) & set(b.member_ids))
        alike = a.lat.size == b.lat.size and bool(np.all(a.lat == b.lat) & np.all(a.lon == b.lon))
        print(
            f"radar_scale_check_path_{a.id}: members {a.n_tracks} exact, {b.n_tracks} scaled"
            f" ({same} shared), representative {'same' if alike else 'another'} track"
        )
        for k in worst:
            va, vb = float(getattr(a, k)), float(getattr(b, k))
            worst[k] = max(worst[k], abs(vb - va) / max(abs(va), 1e-9))
    for k, v in worst.items():
        verdict = "within 2 %" if v <= 0.02 else "NOT within 2 %"
        print(f"radar_scale_check_max_rel_diff_{k}: {100 * v:.2f} % ({verdict})")
    for k, d in library_differences(exact.library_.paths, scaled.library_.paths).items():
        if d.size == 0:
            print(f"radar_scale_check_max_rel_diff_{k}: n/a (no profile)")
            continue
        share = float(np.mean(d <= 0.02))
        verdict = "within 2 %" if d.max() <= 0.02 else "NOT within 2 %"
        print(
            f"radar_scale_check_max_rel_diff_{k}: {100 * d.max():.2f} % ({verdict};"
            f" {100 * share:.1f} % of {d.size} points within 2 %,"
            f" median {100 * float(np.median(d)):.2f} %)"
        )


def _one(n: int, workers: int, out: Any) -> None:
    tracks, _ = perturbed_copies(real_arrivals(), n, seed=n)
    params = ScaleParams(n_workers=workers)
    seen: list[float] = []
    with PeakRss() as rss:
        t0 = time.perf_counter()
        learner = PathLearner("ESGG", scale=params).fit(tracks, seen.append)
        wall = time.perf_counter() - t0
    sc = learner.library_.clustering.get("scale") or {}
    out.put(
        {
            "wall": wall,
            "rss": rss.peak,
            "paths": learner.clustering_.n_clusters,
            "exact_frac": sc.get("exact_dtw_fraction"),
            "scaled": bool(sc),
            "progress_calls": len(seen),
            "stages": learner.stage_seconds_,
        }
    )


def scale(sizes: list[int], workers: list[int]) -> None:
    ctx = mp.get_context("spawn")
    print("# scale: PathLearner.fit on N copies (one runway), default ScaleParams")
    for n in sizes:
        wall_1 = None
        for w in workers if n > ScaleParams().exact_max else [0]:
            q = ctx.Queue()
            proc = ctx.Process(target=_one, args=(n, max(w, 1), q))
            proc.start()
            r = q.get()
            proc.join()
            tag = f"n{n}_workers{w}" if r["scaled"] else f"n{n}_exact"
            print(f"radar_scale_wall_{tag}: {r['wall']:.2f} s")
            print(f"radar_scale_peak_rss_{tag}: {r['rss']:.0f} MB")
            print(f"radar_scale_paths_{tag}: {r['paths']}")
            for stage, sec in r["stages"].items():
                print(f"radar_scale_stage_{stage}_{tag}: {sec:.2f} s")
            if r["scaled"]:
                print(f"radar_scale_exact_dtw_fraction_{tag}: {r['exact_frac']:.3f}")
                if wall_1 is None and w == workers[0]:
                    wall_1 = r["wall"]
                print(
                    f"radar_scale_speedup_{tag}_vs_workers{workers[0]}: {wall_1 / r['wall']:.2f} x"
                )
            sys.stdout.flush()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--n", default=",".join(map(str, SIZES)), help="sizes, e.g. 1000,5000")
    ap.add_argument("--workers", default="1,2,4", help="Dask workers per scaled size")
    ap.add_argument("--only", default="kernel,check,scale", help="parts to run")
    ap.add_argument("--repeats", type=int, default=3, help="kernel table repeats")
    args = ap.parse_args()
    parts = set(args.only.split(","))
    print(f"radar_scale_cpu_count: {psutil.cpu_count()} cores (shared)")
    if "kernel" in parts:
        kernel(args.repeats)
    if "check" in parts:
        check()
    if "scale" in parts:
        scale([int(v) for v in args.n.split(",")], [int(v) for v in args.workers.split(",")])


if __name__ == "__main__":
    main()
