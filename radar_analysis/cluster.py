"""Ward hierarchical clustering of DTW distances (Ma §4.1, ref. [12]).

Ward's criterion is defined for Euclidean distances; here scipy's Lance–Williams Ward update is
applied to the condensed DTW matrix. That is a documented heuristic (scikit-learn's
``AgglomerativeClustering`` refuses Ward on a precomputed matrix for that reason): the merge
heights are not variances any more, but the merge order still joins the groups whose union
grows least, which separates traffic flows well (acceptance test 4 checks it on synthetic flows).

The number of clusters, when not given, is chosen with silhouettes of the DTW matrix (Rousseeuw's
definition, as scikit-learn's ``silhouette_samples(metric="precomputed")``, computed for every k
from one matrix product), not with the largest gap in the merge heights: on
real days the flows differ in length (ESGG: 25 NM from the south, 70 NM from the north-east) and
DTW distances grow with length, so both the top merge-height gap and the mean silhouette are
dominated by the one long flow against the rest and pick k = 2, merging distinct short flows.
The rule used is scale-free per cluster: the largest k in ``k_range`` for which every path
cluster (outliers excluded) has a mean silhouette ≥ ``min_cluster_silhouette`` (0.5, Kaufman &
Rousseeuw's "reasonable structure"). Splitting a real flow in two gives two halves with low
silhouettes, so the rule stops at the true flows (acceptance test 4); a merged pair of flows
still passes, so it keeps going to the finest partition that is well separated. Merging flows
costs an AMAN more (the medoid misrepresents one of them) than splitting one (matching picks
either half). A k also passes only if the tracks it makes outliers (Ward clusters below
``min_cluster_size``) are at most ``max_outlier_fraction`` (10 %) of them: the silhouettes are
of path clusters only, so a fine cut that breaks a small flow into pieces below the minimum
size passes on the clusters left, while the whole flow becomes outliers and the library loses
its path (ESGG OpenSky runway-03 set: with 28 tracks, k = 12 kept 15 of them in three
clusters, the 4 arrivals of the 70-NM north-eastern flow and 9 others as outliers; its flights
were then matched to a southern path and put ~20 NM short along it). If no k passes, the k
with the best mean silhouette among those within the outlier limit (else among all) is used.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.cluster.hierarchy import fcluster, linkage
from scipy.spatial.distance import squareform

from radar_analysis.errors import ClusteringError

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]


@dataclass(frozen=True)
class Clustering:
    """Labels per track (0..n_clusters-1 for paths, -1 for outliers) and how they were chosen.

    ``raw_labels`` are the Ward clusters before small ones were marked outliers;
    ``silhouettes`` maps each tried k to its silhouette.
    """

    labels: IntArray
    raw_labels: IntArray
    n_clusters: int
    silhouette: float | None
    silhouettes: dict[int, float]
    linkage: FloatArray


def ward_linkage(condensed: FloatArray) -> FloatArray:
    """Ward linkage matrix (scipy format) of a condensed DTW matrix (heuristic; module doc)."""
    return np.asarray(linkage(condensed, method="ward"), dtype=np.float64)


def _silhouettes_for_all_k(
    square: FloatArray, partitions: dict[int, IntArray], min_cluster_size: int
) -> tuple[dict[int, float], dict[int, float]]:
    """Mean silhouette over path members and lowest per-cluster mean, for every partition.

    Rousseeuw's silhouette (a = mean DTW distance to the own cluster's other members, b = least
    mean distance to another cluster, s = (b - a) / max(a, b), 0 for a singleton), over the
    members of clusters with at least ``min_cluster_size`` tracks only: equal to
    scikit-learn's ``silhouette_samples(metric="precomputed")`` on that submatrix (NaN when
    fewer than two such clusters, or when they hold every track as singletons).

    All partitions at once: their indicator matrices side by side (N x P·k_max, 132 columns for
    k = 2..12) multiply the square matrix once (BLAS, O(N^2 P k_max)), which gives every track's
    summed distance to every cluster of every partition; the rest is O(N P k_max) array work.
    scikit-learn's per-k calls each read the N^2 matrix and copy its member block instead.
    """
    ks = list(partitions)
    lab = np.stack([partitions[k] for k in ks])  # (P, N)
    n_part, n = lab.shape
    kmax = int(lab.max()) + 1
    onehot = np.zeros((n_part, n, kmax))
    np.put_along_axis(onehot, lab[:, :, None], 1.0, axis=2)
    sums = (square @ onehot.transpose(1, 0, 2).reshape(n, n_part * kmax)).reshape(n, n_part, kmax)
    sums = sums.transpose(1, 0, 2)  # (P, N, k_max)
    counts = onehot.sum(axis=1)  # (P, k_max)
    big = counts >= min_cluster_size
    member = np.take_along_axis(big, lab, axis=1)
    n_own = np.take_along_axis(counts, lab, axis=1)
    a = np.take_along_axis(sums, lab[:, :, None], axis=2)[:, :, 0] / np.maximum(n_own - 1, 1)
    mean_to = np.where(big[:, None, :], sums / np.maximum(counts, 1)[:, None, :], np.inf)
    own = np.arange(kmax)[None, None, :] == lab[:, :, None]
    b = np.where(own, np.inf, mean_to).min(axis=2)
    den = np.maximum(a, b)
    ok = member & (n_own > 1) & (den > 0) & np.isfinite(b)
    sil = np.where(ok, (b - a) / np.where(ok, den, 1.0), 0.0)
    n_members = member.sum(axis=1)
    flat = (lab + kmax * np.arange(n_part)[:, None]).ravel()
    per_sum = np.bincount(flat, weights=sil.ravel(), minlength=n_part * kmax)
    per = np.where(big, per_sum.reshape(n_part, kmax) / np.maximum(counts, 1), np.inf)
    n_big = big.sum(axis=1)
    valid = (n_big > 1) & (n_big < n_members)
    mean_all = np.where(valid, sil.sum(axis=1) / np.maximum(n_members, 1), np.nan)
    worst_all = np.where(valid, per.min(axis=1), np.nan)
    mean = {k: float(mean_all[i]) for i, k in enumerate(ks)}
    worst = {k: float(worst_all[i]) for i, k in enumerate(ks)}
    return mean, worst


def _silhouettes(
    square: FloatArray, labels: IntArray, min_cluster_size: int
) -> tuple[float, float]:
    """:func:`_silhouettes_for_all_k` of one partition."""
    mean, worst = _silhouettes_for_all_k(square, {0: labels}, min_cluster_size)
    return mean[0], worst[0]


def _cut_levels(z: FloatArray, ks: range) -> dict[int, IntArray]:
    """Flat clusters of the Ward tree for every k in ``ks``: ``fcluster(z, k, "maxclust")``.

    For a tree whose top merge heights increase strictly, k clusters are the subtrees left when
    the top k - 1 merges are undone: each leaf's cluster is its highest ancestor below them,
    found for all leaves by pointer jumping (log2 N gathers per k, no Python loop over nodes).
    With ties or inversions among the heights, ``fcluster`` itself decides (its threshold rule
    can then give fewer than k clusters).
    """
    n = z.shape[0] + 1
    top = z[-max(ks[-1], 1) :, 2]
    if np.any(np.diff(z[:, 2]) < 0) or np.any(np.diff(top) <= 0):
        return {k: np.asarray(fcluster(z, k, criterion="maxclust") - 1, dtype=np.intp) for k in ks}
    parent = np.arange(2 * n - 1)
    merged = z[:, :2].astype(np.intp)
    parent[merged[:, 0]] = parent[merged[:, 1]] = n + np.arange(n - 1)
    # Merge node n + j is the (n - 2 - j)-th from the top; leaves rank below every merge.
    rank = np.concatenate([np.full(n, n), (n - 2) - np.arange(n - 1)])
    n_jumps = int(np.ceil(np.log2(2 * n))) + 1
    out: dict[int, IntArray] = {}
    for k in ks:
        step = np.where(rank[parent] >= k - 1, parent, np.arange(2 * n - 1))
        for _ in range(n_jumps):
            step = step[step]
        out[k] = np.unique(step[:n], return_inverse=True)[1].astype(np.intp)
    return out


def n_outliers(labels: IntArray, min_cluster_size: int) -> int:
    """Number of tracks in clusters of ``labels`` with fewer than ``min_cluster_size`` members."""
    counts = np.bincount(np.asarray(labels, dtype=np.intp))
    return int(counts[counts < min_cluster_size].sum())


def cluster_tracks(
    condensed: FloatArray,
    n_clusters: int | None = None,
    k_range: tuple[int, int] = (2, 12),
    min_cluster_size: int = 3,
    min_cluster_silhouette: float = 0.5,
    max_outlier_fraction: float = 0.1,
) -> Clustering:
    """Cluster N tracks from their condensed DTW matrix with Ward linkage.

    ``n_clusters`` fixes the number of Ward clusters, else silhouettes choose it in ``k_range``
    (inclusive; rule in the module doc, with ``max_outlier_fraction`` the share of tracks a
    chosen k may make outliers). Ward clusters with fewer than ``min_cluster_size`` members are
    outliers (label -1); the others are renumbered 0.. by decreasing size.
    """
    z = ward_linkage(condensed)
    square = squareform(condensed, checks=False)
    n = square.shape[0]
    scores: dict[int, float] = {}
    if n_clusters is None:
        lo, hi = k_range[0], min(k_range[1], n - 1)
        if hi < lo:
            raise ClusteringError(f"too few tracks ({n}) to choose a number of clusters")
        partitions = _cut_levels(z, range(lo, hi + 1))
        scores, worst = _silhouettes_for_all_k(square, partitions, min_cluster_size)
        few = {
            k: n_outliers(lab, min_cluster_size) <= max_outlier_fraction * n
            for k, lab in partitions.items()
        }
        passing = [k for k, w in worst.items() if w >= min_cluster_silhouette and few[k]]
        valid = {k: v for k, v in scores.items() if np.isfinite(v) and few[k]} or {
            k: v for k, v in scores.items() if np.isfinite(v)
        }
        k_best = max(passing) if passing else max(valid, key=lambda k: valid[k]) if valid else lo
    else:
        if not 1 <= n_clusters <= n:
            raise ClusteringError(
                f"n_clusters={n_clusters} needs 1..{n} tracks", loc=("n_clusters",)
            )
        k_best = n_clusters
    raw = np.asarray(fcluster(z, k_best, criterion="maxclust") - 1, dtype=np.intp)
    ids, counts = np.unique(raw, return_counts=True)
    order = ids[np.argsort(-counts, kind="stable")]
    labels = np.full(n, -1, dtype=np.intp)
    next_label = 0
    for c in order:
        members = raw == c
        if members.sum() >= min_cluster_size:
            labels[members] = next_label
            next_label += 1
    sil = scores.get(k_best)
    if sil is None:
        sil = _silhouettes(square, raw, min_cluster_size)[0]
    return Clustering(
        labels=labels,
        raw_labels=raw,
        n_clusters=next_label,
        silhouette=float(sil) if np.isfinite(sil) else None,
        silhouettes=scores,
        linkage=z,
    )


def medoid(square: FloatArray, members: IntArray, length: FloatArray | None = None) -> int:
    """Index of the member with the least summed DTW distance to the other members.

    With ``length`` [m] (per track), only members whose path length lies in the members'
    middle 30% (35th-65th percentile) are candidates: the representative must be typical in
    length as well as in shape, since its length and nominal time are the path's Table 2
    columns (Ma §4.3).
    """
    sub = square[np.ix_(members, members)]
    cost = sub.sum(axis=1)
    if length is not None and members.size >= 4:
        q1, q3 = np.percentile(length[members], [35.0, 65.0])
        cost = np.where((length[members] >= q1) & (length[members] <= q3), cost, np.inf)
    return int(members[int(np.argmin(cost))])
