"""Ward hierarchical clustering of DTW distances (Ma §4.1, ref. [12]).

Ward's criterion is defined for Euclidean distances; here scipy's Lance–Williams Ward update is
applied to the condensed DTW matrix. That is a documented heuristic (scikit-learn's
``AgglomerativeClustering`` refuses Ward on a precomputed matrix for that reason): the merge
heights are not variances any more, but the merge order still joins the groups whose union
grows least, which separates traffic flows well (acceptance test 4 checks it on synthetic flows).

The number of clusters, when not given, is chosen with silhouettes (scikit-learn,
``metric="precomputed"``) of the DTW matrix, not with the largest gap in the merge heights: on
real days the flows differ in length (ESGG: 25 NM from the south, 70 NM from the north-east) and
DTW distances grow with length, so both the top merge-height gap and the mean silhouette are
dominated by the one long flow against the rest and pick k = 2, merging distinct short flows.
The rule used is scale-free per cluster: the largest k in ``k_range`` for which every path
cluster (outliers excluded) has a mean silhouette ≥ ``min_cluster_silhouette`` (0.5, Kaufman &
Rousseeuw's "reasonable structure"). Splitting a real flow in two gives two halves with low
silhouettes, so the rule stops at the true flows (acceptance test 4); a merged pair of flows
still passes, so it keeps going to the finest partition that is well separated. Merging flows
costs an AMAN more (the medoid misrepresents one of them) than splitting one (matching picks
either half). If no k passes, the k with the best mean silhouette is used.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.cluster.hierarchy import fcluster, linkage
from scipy.spatial.distance import squareform
from sklearn.metrics import silhouette_samples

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


def _silhouettes(
    square: FloatArray, labels: IntArray, min_cluster_size: int
) -> tuple[float, float]:
    """Mean silhouette over path members and the lowest per-cluster mean (outliers excluded)."""
    ids, counts = np.unique(labels, return_counts=True)
    big = np.isin(labels, ids[counts >= min_cluster_size])
    if not 1 < np.unique(labels[big]).size < int(big.sum()):
        return float("nan"), float("nan")
    lab = labels[big]
    s = silhouette_samples(square[np.ix_(big, big)], lab, metric="precomputed")
    per = [float(s[lab == c].mean()) for c in np.unique(lab)]
    return float(s.mean()), min(per)


def cluster_tracks(
    condensed: FloatArray,
    n_clusters: int | None = None,
    k_range: tuple[int, int] = (2, 12),
    min_cluster_size: int = 3,
    min_cluster_silhouette: float = 0.5,
) -> Clustering:
    """Cluster N tracks from their condensed DTW matrix with Ward linkage.

    ``n_clusters`` fixes the number of Ward clusters, else silhouettes choose it in ``k_range``
    (inclusive; rule in the module doc). Ward clusters with fewer than ``min_cluster_size``
    members are outliers (label -1); the others are renumbered 0.. by decreasing size.
    """
    z = ward_linkage(condensed)
    square = squareform(condensed, checks=False)
    n = square.shape[0]
    scores: dict[int, float] = {}
    if n_clusters is None:
        lo, hi = k_range[0], min(k_range[1], n - 1)
        if hi < lo:
            raise ClusteringError(f"too few tracks ({n}) to choose a number of clusters")
        worst: dict[int, float] = {}
        for k in range(lo, hi + 1):
            lab_k = np.asarray(fcluster(z, k, criterion="maxclust") - 1, dtype=np.intp)
            scores[k], worst[k] = _silhouettes(square, lab_k, min_cluster_size)
        passing = [k for k, w in worst.items() if w >= min_cluster_silhouette]
        valid = {k: v for k, v in scores.items() if np.isfinite(v)}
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
