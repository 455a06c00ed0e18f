"""Clustering at scale: sample, cluster, assign (issue 16), optionally on Dask.

All-pairs DTW is O(N²) in time and memory. Up to ``ScaleParams.exact_max`` tracks per runway
(3,000: a condensed matrix of 4.5 M distances, 36 MB, and its 72 MB square form for the
silhouettes) the exact path of :class:`~radar_analysis.estimator.PathLearner` runs unchanged.
Above it the full matrix is never built:

1. **Sample** ``sample_size`` tracks (2,000) stratified by entry sector (the bearing of the
   track's first point from the airport, ``n_sectors`` bins of equal angle): every sector gets
   ``min_per_sector`` tracks (30) or all it has, the rest is shared in proportion to the
   sectors' sizes. 2,000 keeps the sample's matrix at 2 M distances (16 MB, 32 MB square; a
   few seconds of DTW) while a flow carrying 1% of a runway's arrivals still gets ~20 members,
   far above ``min_cluster_size`` and enough for a stable per-cluster mean silhouette (its
   standard error over n members is below 0.1 / sqrt(n/20)); the floor per sector keeps a
   rare entry direction from being drawn with fewer members than a cluster needs.
2. **Cluster** the sample exactly as the exact path does (Ward + silhouette choice of k,
   :func:`~radar_analysis.cluster.cluster_tracks`) and take up to ``representatives`` (8)
   representatives per cluster: its members' own Ward hierarchy (scipy's linkage of the
   cluster's block of the sample matrix) cut into that many sub-clusters of at least
   ``min_per_representative`` (20) sample members, and each sub-cluster's medoid. One medoid
   stands for a Ward cluster as a ball around it; a Ward cluster is not a ball (flows fan out
   and merge, and their boundary is where the two groups' spreads meet), so a track near a
   boundary was often nearer the neighbouring flow's medoid. Several representatives spread
   over the cluster follow its shape, as a nearest-neighbour rule on the sample would, at a
   fraction of its cost. Why 8 and 20: the assignment's lower bounds and exact DTWs grow about
   linearly in the number of centres (20,000 copies of the ESGG day: 44 centres for 7 flows,
   the assignment 9.9 s against 3.0 s with one medoid each, benchmarks/radar_scale.py), small
   beside the sample's DTW and the time model; a sub-cluster of 20 keeps each representative
   the medoid of a group rather than one noisy track (the ~20 members step 1 keeps for a small
   flow).
3. **Assign** every other track to the cluster of its nearest representative by DTW, pruned with
   lower bounds: for a track q and a representative c, ``LB(q, c) = |q_0 - c_0|² + |q_{L-1} -
   c_{L-1}|² + Σ_{0<i<L-1} dist²(q_i, envelope_i(c))`` (LB_Kim's end points, which every warping
   path matches, plus LB_Keogh's envelope term, Keogh & Ratanamahatana 2005 eq. 10 with the
   per-channel envelope of Rakthanmanon et al. 2012 for DTW_D), a lower bound of the squared DTW
   cost: the rows are distinct cells of the path. The exact DTW is computed to the
   representative with the least bound, then only to those whose bound is below the best
   distance found: the assignment is exactly the nearest representative, with most exact DTWs
   skipped. Every assigned track joins a path: the outliers are the sample's own small
   clusters, as the exact path's are its small Ward clusters. With ``radius_outliers`` a track
   farther from its nearest representative than every sample member of that cluster is from
   its own nearest representative of the cluster (the cluster's radius) is an outlier too; not
   by default: by exchangeability a member of a flow drawn outside a sample of n of its members
   lies beyond the sample's largest distance with probability 1/(n+1), so the rule drops about
   that share of every flow's assigned tracks, all from its tail, which pulls the 2.5 / 97.5 %
   range ends inward where the exact path, which has no such rule, keeps them.
4. **Re-estimate** each path's representative (the medoid rule of the exact path among the
   sample members, with the length percentiles of all members), its waypoint ranges and speed
   profile from all its members
   (:func:`~radar_analysis.extract.extract_path`, the exact path's own code) and the time
   model from all of them (:func:`~radar_analysis.time_to_go.fit_time_model`).

Dask (``dask.distributed``): the sample's DTW row blocks, the assignment chunks and the
per-path statistics are Dask tasks, and progress is the count of finished futures
(``as_completed``). A :class:`DaskSession` connects to ``scheduler`` (``AMAN_DASK_SCHEDULER``
in the service) or starts a ``LocalCluster`` on this machine, lazily: only a build that needs it
(the scaled path, or ``dask=True``) pays the cluster's start-up.
"""

from __future__ import annotations

import importlib
import itertools
import math
import os
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, TypeVar

import numpy as np
from numpy.typing import NDArray
from scipy.cluster.hierarchy import fcluster
from scipy.ndimage import maximum_filter1d, minimum_filter1d
from scipy.spatial.distance import squareform

from planner.paths import ApproachPath
from radar_analysis.cluster import Clustering, medoid, ward_linkage
from radar_analysis.dtw import ProgressCallback, distance_matrix, row_blocks, window_points
from radar_analysis.dtw_kernel import condensed_rows, pair_distances
from radar_analysis.extract import ExtractionParams, extract_path
from radar_analysis.fixes import FixTable
from radar_analysis.prepare import PreparedTracks

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]
T = TypeVar("T")


@dataclass(frozen=True)
class ScaleParams:
    """When and how the sample–cluster–assign path runs (module doc).

    ``exact_max``: tracks per runway up to which the exact path runs (the largest N whose full
    DTW matrix is held); ``sample_size``, ``n_sectors``, ``min_per_sector``: the stratified
    sample; ``representatives`` per cluster at most, each for at least
    ``min_per_representative`` sample members (step 2); ``chunk``: tracks per assignment task;
    ``dask``: None uses Dask for the scaled path only, True for every DTW matrix too, False
    never; ``scheduler``: a Dask scheduler address (None: a ``LocalCluster`` of ``n_workers``
    single-threaded worker processes, default one per core); ``seed`` of the sample;
    ``radius_outliers``: assigned tracks beyond their cluster's radius are outliers (step 3).
    """

    exact_max: int = 3000
    sample_size: int = 2000
    n_sectors: int = 16
    min_per_sector: int = 30
    representatives: int = 8
    min_per_representative: int = 20
    radius_outliers: bool = False
    chunk: int = 4000
    dask: bool | None = None
    scheduler: str | None = None
    n_workers: int | None = None
    processes: bool = True
    seed: int = 0


def _distributed() -> Any:
    """``dask.distributed``, imported on first use (untyped: held as Any)."""
    return importlib.import_module("distributed")


class DaskSession:
    """A Dask client made on first use and closed with the session (a context manager).

    ``scheduler`` names a running scheduler (``tcp://host:8786``); without one a
    ``LocalCluster`` is started (on loopback, LocalCluster's default; its HTTP server on a free
    port; one thread per worker: the DTW kernel is serial inside a task, the workers are the
    parallelism).
    """

    def __init__(self, params: ScaleParams | None = None) -> None:
        self.params = params or ScaleParams()
        # distributed is untyped: its client is held as Any.
        self._client: Any = None
        self._cluster: Any = None

    def client(self) -> Any:
        """The connected client (connects or starts the local cluster the first time)."""
        if self._client is None:
            # Imported here: distributed takes ~1 s to import, which the exact path (tests,
            # small libraries, the service's start-up) should not pay.
            dist = _distributed()

            p = self.params
            if p.scheduler:
                self._client = dist.Client(p.scheduler)
            else:
                self._cluster = dist.LocalCluster(
                    n_workers=p.n_workers or os.cpu_count() or 1,
                    threads_per_worker=1,
                    processes=p.processes,
                    # The scheduler's HTTP server starts even without a dashboard: a free
                    # port, not 8787 (another cluster on the machine may hold it).
                    dashboard_address="127.0.0.1:0",
                )
                self._client = dist.Client(self._cluster)
        return self._client

    @property
    def started(self) -> bool:
        """Whether a client exists (the cluster was needed)."""
        return self._client is not None

    def close(self) -> None:
        """Close the client and the local cluster, if any."""
        if self._client is not None:
            self._client.close()
            self._client = None
        if self._cluster is not None:
            self._cluster.close()
            self._cluster = None

    def __enter__(self) -> DaskSession:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def run_tasks(
    session: DaskSession,
    fn: Callable[..., T],
    args: Sequence[tuple[Any, ...]],
    weights: Sequence[float] | None = None,
    progress: ProgressCallback | None = None,
) -> list[T]:
    """``fn(*a)`` for every ``a`` in ``args`` as Dask tasks; results in ``args`` order.

    ``progress`` gets the weighted fraction of finished futures as they complete
    (``distributed.as_completed``), 0 first.
    """
    as_completed = _distributed().as_completed

    client = session.client()
    futures = [client.submit(fn, *a, pure=False) for a in args]
    index = {f.key: i for i, f in enumerate(futures)}
    w = np.ones(len(args)) if weights is None else np.asarray(weights, dtype=np.float64)
    total = max(float(w.sum()), 1e-12)
    out: list[Any] = [None] * len(args)
    done = 0.0
    if progress is not None:
        progress(0.0)
    for fut in as_completed(futures):
        i = index[fut.key]
        out[i] = fut.result()
        done += float(w[i])
        if progress is not None:
            progress(done / total)
        fut.release()
    return out


# --------------------------------------------------------------------------------------------
# DTW matrix as Dask tasks


def _rows_task(series: FloatArray, r0: int, r1: int, half: int | None) -> FloatArray:
    return condensed_rows(series, r0, r1, half, parallel=False)


def distance_matrix_dask(
    features: FloatArray,
    window_fraction: float | None,
    session: DaskSession,
    progress: ProgressCallback | None = None,
    blocks_per_worker: int = 4,
) -> FloatArray:
    """:func:`radar_analysis.dtw.distance_matrix` with its row blocks (equal pair counts) as
    Dask tasks: the same numbers (the same kernel), one preallocated condensed array."""
    n, length, _ = features.shape
    series = np.ascontiguousarray(features, dtype=np.float64)
    half = window_points(window_fraction, length)
    client = session.client()
    n_workers = max(len(client.scheduler_info().get("workers", {})), 1)
    n_blocks = max(1, min(n - 1, blocks_per_worker * n_workers))
    blocks = row_blocks(n, n_blocks)
    [remote] = client.scatter([series], broadcast=True)
    sizes = [(r1 - r0) * (2 * n - r0 - r1 - 1) // 2 for r0, r1 in blocks]
    parts = run_tasks(
        session, _rows_task, [(remote, r0, r1, half) for r0, r1 in blocks], sizes, progress
    )
    return np.concatenate(parts) if parts else np.empty(0)


# --------------------------------------------------------------------------------------------
# Sampling


def entry_sectors(features: FloatArray, n_sectors: int) -> IntArray:
    """Sector 0..n_sectors-1 of each track's first point, by its bearing from the plane's
    origin (the airport), in bins of equal angle."""
    bearing = np.arctan2(features[:, 0, 0], features[:, 0, 1]) % (2.0 * math.pi)
    sector = (bearing / (2.0 * math.pi) * n_sectors).astype(np.intp)
    return np.asarray(np.minimum(sector, n_sectors - 1), dtype=np.intp)


def stratified_sample(
    strata: IntArray, size: int, floor: int, rng: np.random.Generator
) -> IntArray:
    """Sorted indices of ``size`` items drawn without replacement, stratified: each stratum
    gets ``min(floor, its size)``, the rest is shared in proportion to what the strata have
    left (largest remainders), drawn uniformly within each stratum."""
    labels, counts = np.unique(strata, return_counts=True)
    if size >= strata.size:
        return np.arange(strata.size, dtype=np.intp)
    base = np.minimum(counts, floor)
    if base.sum() > size:  # more strata than the floors fit: proportional only
        base = np.zeros_like(counts)
    left = counts - base
    extra = (size - base.sum()) * left / max(int(left.sum()), 1)
    take = base + np.floor(extra).astype(np.intp)
    short = size - int(take.sum())
    order = np.argsort(-(extra - np.floor(extra)), kind="stable")
    for i in order:
        if short <= 0:
            break
        if take[i] < counts[i]:
            take[i] += 1
            short -= 1
    picked = [
        rng.choice(np.flatnonzero(strata == lab), size=int(k), replace=False)
        for lab, k in zip(labels, take, strict=True)
        if k > 0
    ]
    return np.sort(np.concatenate(picked)).astype(np.intp)


# --------------------------------------------------------------------------------------------
# Representatives


def representatives(square: FloatArray, members: IntArray, r: int, min_members: int) -> IntArray:
    """Up to ``r`` representatives of one cluster (indices into ``square``, the first the
    sub-cluster medoid of the most members): the cluster's own Ward hierarchy (scipy's
    :func:`~radar_analysis.cluster.ward_linkage` of its block of the DTW matrix) cut into ``k =
    min(r, len(members) // min_members)`` clusters (at least 1), and the member of least summed
    DTW distance within each (:func:`~radar_analysis.cluster.medoid`)."""
    k = max(1, min(r, members.size // max(min_members, 1)))
    if k == 1 or members.size < 2:
        return np.array([medoid(square, members)], dtype=np.intp)
    block = square[np.ix_(members, members)]
    sub = fcluster(ward_linkage(squareform(block, checks=False)), k, "maxclust")
    groups = sorted((members[sub == g] for g in np.unique(sub)), key=lambda m: -m.size)
    return np.array([medoid(square, m) for m in groups], dtype=np.intp)


# --------------------------------------------------------------------------------------------
# Assignment with lower-bound pruning


def envelopes(series: FloatArray, half: int | None) -> tuple[FloatArray, FloatArray]:
    """Upper and lower Keogh envelopes (K, L, D) of series (K, L, D): the max and min over
    ``|i - j| <= half`` per channel (scipy's running filters; the edges clip the window)."""
    if half is None:
        hi = np.broadcast_to(series.max(axis=1, keepdims=True), series.shape).copy()
        lo = np.broadcast_to(series.min(axis=1, keepdims=True), series.shape).copy()
        return hi, lo
    size = 2 * half + 1
    hi = maximum_filter1d(series, size=size, axis=1, mode="nearest")
    lo = minimum_filter1d(series, size=size, axis=1, mode="nearest")
    return np.asarray(hi, dtype=np.float64), np.asarray(lo, dtype=np.float64)


def lower_bounds(queries: FloatArray, centres: FloatArray, half: int | None) -> FloatArray:
    """Lower bounds (Q, K) of the DTW distance between each query and each centre (module doc:
    LB_Kim's end points + LB_Keogh's inner rows, square-rooted)."""
    hi, lo = envelopes(centres, half)
    out = np.empty((queries.shape[0], centres.shape[0]))
    inner = queries[:, 1:-1]
    for k in range(centres.shape[0]):
        above = np.maximum(inner - hi[k, 1:-1], 0.0)
        below = np.maximum(lo[k, 1:-1] - inner, 0.0)
        keogh = (above * above + below * below).sum(axis=(1, 2))
        ends = ((queries[:, 0] - centres[k, 0]) ** 2).sum(axis=1) + (
            (queries[:, -1] - centres[k, -1]) ** 2
        ).sum(axis=1)
        out[:, k] = np.sqrt(keogh + ends)
    return out


@dataclass(frozen=True)
class Assignment:
    """Nearest centre of each query (``nearest``), its DTW ``distance``, and ``n_exact`` DTWs
    computed (of Q·K without pruning)."""

    nearest: IntArray
    distance: FloatArray
    n_exact: int


def assign_nearest(
    queries: FloatArray, centres: FloatArray, half: int | None, parallel: bool = True
) -> Assignment:
    """The nearest centre by DTW of every query, exactly, pruned with :func:`lower_bounds`:
    the exact DTW to the centre of least bound, then to every centre whose bound is below the
    best distance so far (a bound at or above it cannot win). Ties go to the lower index."""
    nq, nc = queries.shape[0], centres.shape[0]
    series = np.concatenate([queries, centres]).astype(np.float64, copy=False)
    lb = lower_bounds(queries, centres, half)
    first = np.argmin(lb, axis=1)
    rows = np.arange(nq)
    best = pair_distances(series, rows, nq + first, half, parallel)
    nearest = first.astype(np.intp)
    cand_q, cand_c = np.nonzero((lb < best[:, None]) & (np.arange(nc)[None, :] != first[:, None]))
    if cand_q.size:
        d = pair_distances(series, cand_q, nq + cand_c, half, parallel)
        # argmin over the computed distances (the others are +inf): the first of equal ones.
        full = np.full((nq, nc), np.inf)
        full[rows, first] = best
        full[cand_q, cand_c] = d
        nearest = np.argmin(full, axis=1).astype(np.intp)
        best = full[rows, nearest]
    return Assignment(nearest=nearest, distance=best, n_exact=nq + int(cand_q.size))


def _assign_task(queries: FloatArray, centres: FloatArray, half: int | None) -> Assignment:
    return assign_nearest(queries, centres, half, parallel=False)


def assign_all(
    features: FloatArray,
    index: IntArray,
    centres: FloatArray,
    half: int | None,
    chunk: int,
    session: DaskSession | None,
    progress: ProgressCallback | None = None,
) -> Assignment:
    """:func:`assign_nearest` of the tracks ``features[index]`` in chunks of ``chunk`` tracks,
    as Dask tasks with a session (each chunk scattered once), else here (numba's threads)."""
    n = index.size
    bounds = [(s, min(s + chunk, n)) for s in range(0, n, max(chunk, 1))]
    if session is None:
        parts = []
        for i, (s, e) in enumerate(bounds):
            parts.append(assign_nearest(features[index[s:e]], centres, half))
            if progress is not None:
                progress((i + 1) / len(bounds))
    else:
        client = session.client()
        [remote_c] = client.scatter([centres], broadcast=True)
        args = [(client.scatter(features[index[s:e]]), remote_c, half) for s, e in bounds]
        parts = run_tasks(session, _assign_task, args, [e - s for s, e in bounds], progress)
    if not parts:
        return Assignment(np.empty(0, dtype=np.intp), np.empty(0), 0)
    return Assignment(
        nearest=np.concatenate([p.nearest for p in parts]),
        distance=np.concatenate([p.distance for p in parts]),
        n_exact=sum(p.n_exact for p in parts),
    )


def matrix(
    features: FloatArray,
    window_fraction: float | None,
    session: DaskSession | None,
    progress: ProgressCallback | None = None,
) -> FloatArray:
    """The condensed DTW matrix, on Dask with a session, else here."""
    if session is None:
        return distance_matrix(features, window_fraction, progress)
    return distance_matrix_dask(features, window_fraction, session, progress)


@dataclass(frozen=True)
class ScaledClustering:
    """What :func:`cluster_scaled` found: the ``sample`` (indices into the tracks), its
    condensed DTW matrix and Ward ``clustering``; ``labels`` of every track (-1: outlier),
    each path's ``medoids`` (indices into the tracks: the representatives re-chosen with all
    members' lengths), the assignment's ``centres`` (indices into the tracks, several per
    cluster, step 2 of the module doc) and the cluster of each (``centre_cluster``), ``radius``
    [m] per cluster (the largest DTW distance of its sample members to their nearest centre of
    the cluster) and ``n_exact`` DTWs of ``n_assigned`` tracks against ``n_centres`` centres
    that the pruning left to compute."""

    sample: IntArray
    sample_matrix: FloatArray
    clustering: Clustering
    labels: IntArray
    medoids: tuple[int, ...]
    centres: tuple[int, ...]
    centre_cluster: IntArray
    radius: FloatArray
    n_assigned: int
    n_centres: int
    n_exact: int
    seconds: dict[str, float]

    def summary(self, params: ScaleParams) -> dict[str, Any]:
        """The library's ``clustering["scale"]`` record."""
        pairs = self.n_assigned * self.n_centres
        return {
            "method": "sample-cluster-assign",
            "exact_max": params.exact_max,
            "sample_size": int(self.sample.size),
            "sample_strata": f"entry sector ({params.n_sectors} bins), >= {params.min_per_sector}",
            "n_assigned": self.n_assigned,
            "n_centres": self.n_centres,
            "assignment": (
                f"cluster of the nearest of <= {params.representatives} Ward sub-cluster medoids"
                " per cluster by DTW, LB_Kim + LB_Keogh pruning"
                + ("; beyond the cluster's radius: outlier" if params.radius_outliers else "")
            ),
            "exact_dtw_fraction": self.n_exact / pairs if pairs else None,
        }


def cluster_scaled(
    tracks: PreparedTracks,
    window_fraction: float | None,
    cluster: Callable[[FloatArray], Clustering],
    params: ScaleParams,
    session: DaskSession | None,
    progress: ProgressCallback | None = None,
) -> ScaledClustering:
    """Steps 1-3 of the module doc: sample, ``cluster`` the sample's condensed DTW matrix
    (the exact path's :func:`~radar_analysis.cluster.cluster_tracks` with its parameters),
    assign the other tracks to the cluster of the nearest representative. Progress: 60% the
    sample's DTW, 40% the assignment."""
    n, length, _ = tracks.features.shape
    half = window_points(window_fraction, length)
    rng = np.random.default_rng(params.seed)
    strata = entry_sectors(tracks.features, params.n_sectors)
    sample = stratified_sample(strata, params.sample_size, params.min_per_sector, rng)
    cb_dtw, cb_assign = split_progress(progress, (0.0, 0.6, 1.0))
    t0 = time.perf_counter()
    d = matrix(tracks.features[sample], window_fraction, session, cb_dtw)
    t1 = time.perf_counter()
    clus = cluster(d)
    seconds = {"sample_dtw": t1 - t0, "sample_ward_silhouettes": time.perf_counter() - t1}
    square = squareform(d, checks=False)
    med_local = []
    reps: list[IntArray] = []
    radius = np.empty(clus.n_clusters)
    for c in range(clus.n_clusters):
        members = np.flatnonzero(clus.labels == c).astype(np.intp)
        med_local.append(medoid(square, members, tracks.length[sample]))
        rc = representatives(square, members, params.representatives, params.min_per_representative)
        reps.append(rc)
        radius[c] = float(square[np.ix_(rc, members)].min(axis=0).max())
    labels = np.full(n, -1, dtype=np.intp)
    labels[sample] = clus.labels
    rest = np.setdiff1d(np.arange(n), sample).astype(np.intp)
    n_exact = 0
    centre_local = np.concatenate(reps) if reps else np.empty(0, dtype=np.intp)
    owner = np.repeat(np.arange(len(reps)), [r.size for r in reps]).astype(np.intp)
    if med_local and rest.size:
        centres = np.ascontiguousarray(tracks.features[sample[centre_local]])
        t2 = time.perf_counter()
        a = assign_all(tracks.features, rest, centres, half, params.chunk, session, cb_assign)
        seconds["assignment"] = time.perf_counter() - t2
        cluster_of = owner[a.nearest]
        far = a.distance > radius[cluster_of] if params.radius_outliers else False
        labels[rest] = np.where(far, -1, cluster_of)
        n_exact = a.n_exact
        med_local = [
            _representative(square, clus.labels, labels, sample, tracks.length, c)
            for c in range(clus.n_clusters)
        ]
    elif cb_assign is not None:
        cb_assign(1.0)
    return ScaledClustering(
        sample=sample,
        sample_matrix=d,
        clustering=clus,
        labels=labels,
        medoids=tuple(int(sample[m]) for m in med_local),
        centres=tuple(int(sample[m]) for m in centre_local),
        centre_cluster=owner,
        radius=radius,
        n_assigned=int(rest.size),
        n_centres=int(centre_local.size),
        n_exact=n_exact,
        seconds=seconds,
    )


def _representative(
    square: FloatArray,
    sample_labels: IntArray,
    labels: IntArray,
    sample: IntArray,
    length: FloatArray,
    c: int,
) -> int:
    """The path's representative once every track is assigned: the sample member of cluster
    ``c`` with the least summed DTW distance to the cluster's sample members, among those whose
    length lies in the middle 30% of *all* members' lengths (the exact path's rule,
    :func:`~radar_analysis.cluster.medoid`, with the length percentiles of every member)."""
    members = np.flatnonzero(sample_labels == c).astype(np.intp)
    q1, q3 = np.percentile(length[labels == c], [35.0, 65.0])
    own = length[sample[members]]
    cost = square[np.ix_(members, members)].sum(axis=1)
    ok = (own >= q1) & (own <= q3)
    if members.size >= 4 and ok.any():
        cost = np.where(ok, cost, np.inf)
    return int(members[int(np.argmin(cost))])


def _path_task(
    path_id: str,
    members: PreparedTracks,
    medoid_index: int,
    fixes: FixTable | None,
    params: ExtractionParams,
) -> ApproachPath:
    every = np.arange(len(members), dtype=np.intp)
    return extract_path(path_id, members, every, medoid_index, fixes, params)


def path_statistics(
    tracks: PreparedTracks,
    labels: IntArray,
    medoids: Sequence[int],
    fixes: FixTable | None,
    params: ExtractionParams,
    session: DaskSession | None,
    progress: ProgressCallback | None = None,
) -> list[ApproachPath]:
    """One path per cluster c (members ``labels == c``, representative ``medoids[c]``) by
    :func:`~radar_analysis.extract.extract_path`; with a session, one Dask task per path that
    gets only its members' tracks (the same numbers: every statistic is over the members)."""
    members = [np.flatnonzero(labels == c).astype(np.intp) for c in range(len(medoids))]
    if session is None:
        out = []
        for c, m in enumerate(members):
            out.append(extract_path(f"P{c + 1}", tracks, m, medoids[c], fixes, params))
            if progress is not None:
                progress((c + 1) / len(members))
        return out
    client = session.client()
    subsets = client.scatter([tracks.subset(m) for m in members])
    [remote_fixes] = client.scatter([fixes], broadcast=True)
    args = [
        (f"P{c + 1}", subsets[c], int(np.searchsorted(m, medoids[c])), remote_fixes, params)
        for c, m in enumerate(members)
    ]
    return run_tasks(session, _path_task, args, [m.size for m in members], progress)


def _stage(progress: ProgressCallback, lo: float, hi: float) -> ProgressCallback:
    return lambda f: progress(lo + (hi - lo) * f)


def split_progress(
    progress: ProgressCallback | None, edges: Sequence[float]
) -> list[ProgressCallback | None]:
    """One callback per stage, mapping its 0..1 onto ``edges[i]..edges[i+1]`` of the whole."""
    return [
        None if progress is None else _stage(progress, lo, hi)
        for lo, hi in itertools.pairwise(edges)
    ]
