"""Ward clustering of DTW distances on synthetic flows (acceptance 4)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.cluster.hierarchy import fcluster, linkage
from scipy.spatial.distance import pdist, squareform
from sklearn.metrics import adjusted_rand_score, silhouette_samples

from radar_analysis.cluster import _cut_levels, _silhouettes_for_all_k, cluster_tracks
from radar_analysis.dtw import distance_matrix
from radar_analysis.estimator import PathLearner
from radar_analysis.prepare import prepare_tracks
from tests.radar_analysis.synthetic import AIRPORT, make_tracks


@pytest.mark.parametrize(("n_routes", "seed"), [(4, 1), (5, 2), (6, 3)])
def test_synthetic_flows_recovered(n_routes: int, seed: int) -> None:
    tracks, truth = make_tracks(n_routes, per_route=25, seed=seed)
    prepared = prepare_tracks(tracks, AIRPORT, 100)
    learner = PathLearner("ESGG").fit(prepared)  # number of clusters chosen automatically
    # Acceptance 4 of issue 4: adjusted Rand index >= 0.95 against the generating routes.
    assert adjusted_rand_score(truth, learner.labels_) >= 0.95
    assert learner.clustering_.n_clusters == n_routes
    assert len(learner.library_.paths) == n_routes


def test_small_clusters_are_outliers() -> None:
    tracks, _ = make_tracks(3, per_route=10, seed=5)
    stray, _ = make_tracks(7, per_route=1, seed=9)  # one track on a route no one else flies
    prepared = prepare_tracks([*tracks, stray[5]], AIRPORT, 60)
    d = distance_matrix(prepared.features)
    clus = cluster_tracks(d, n_clusters=4, min_cluster_size=3)
    assert clus.n_clusters == 3
    assert clus.labels[-1] == -1
    assert (clus.labels[:-1] >= 0).all()


def test_given_number_of_clusters_is_kept() -> None:
    tracks, _ = make_tracks(4, per_route=8, seed=11)
    prepared = prepare_tracks(tracks, AIRPORT, 50)
    d = distance_matrix(prepared.features)
    clus = cluster_tracks(d, n_clusters=2, min_cluster_size=1)
    assert clus.n_clusters == 2
    assert clus.silhouettes == {}
    assert set(np.unique(clus.labels)) == {0, 1}


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_silhouettes_equal_scikit_learn(seed: int) -> None:
    rng = np.random.default_rng(seed)
    square = squareform(pdist(rng.normal(size=(60, 4))))
    # Partitions with clusters below the minimum size (2 and 1 tracks): they are outliers.
    parts = {k: rng.integers(0, k, size=60) for k in (2, 4, 7)}
    parts[9] = np.concatenate([rng.integers(0, 7, size=57), [7, 7, 8]])
    mean, worst = _silhouettes_for_all_k(square, parts, min_cluster_size=3)
    for k, lab in parts.items():
        ids, counts = np.unique(lab, return_counts=True)
        big = np.isin(lab, ids[counts >= 3])
        # Expected: scikit-learn on the members of the clusters of 3 tracks or more.
        s = silhouette_samples(square[np.ix_(big, big)], lab[big], metric="precomputed")
        assert mean[k] == pytest.approx(s.mean(), rel=1e-12, abs=1e-12)
        per = [s[lab[big] == c].mean() for c in np.unique(lab[big])]
        assert worst[k] == pytest.approx(min(per), rel=1e-12, abs=1e-12)


@pytest.mark.parametrize("seed", [0, 1])
def test_cut_levels_equal_fcluster(seed: int) -> None:
    rng = np.random.default_rng(seed)
    condensed = pdist(rng.normal(size=(80, 3)))
    z = linkage(condensed, method="ward")
    got = _cut_levels(z, range(2, 13))
    for k, lab in got.items():
        want = fcluster(z, k, criterion="maxclust")
        # The same partition (label numbers may differ): scipy's maxclust is the reference.
        assert adjusted_rand_score(want, lab) == 1.0
        assert np.unique(lab).size == k


def test_a_small_loose_flow_is_not_cut_into_outliers() -> None:
    """Two tight flows of 10 and a loose one of 4 (points of the plane, Euclidean, where Ward is
    exact): every cut past k = 3 breaks the loose flow into pieces below ``min_cluster_size``
    while the tight ones keep high silhouettes, so without the outlier limit the finest passing
    k makes the whole small flow outliers (its path lost)."""
    rng = np.random.default_rng(4)
    a = rng.normal((0.0, 0.0), 0.1, (10, 2))
    b = rng.normal((20.0, 0.0), 0.1, (10, 2))
    c = np.array([(10.0, 20.0), (16.0, 20.0), (10.0, 26.0), (16.0, 26.0)])
    d = pdist(np.vstack([a, b, c]))
    truth = np.repeat([0, 1, 2], [10, 10, 4])
    clus = cluster_tracks(d, k_range=(2, 6), min_cluster_size=3)
    assert clus.n_clusters == 3
    assert adjusted_rand_score(truth, clus.labels) == 1.0
    blind = cluster_tracks(d, k_range=(2, 6), min_cluster_size=3, max_outlier_fraction=1.0)
    assert (blind.labels[20:] == -1).all()  # the rule without the limit (module doc)
    assert (blind.labels[:20] >= 0).all()
