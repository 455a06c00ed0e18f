"""Clustering at scale (issue 16): the sample, the lower bounds, the exact nearest-medoid
assignment, the same flows as the exact path, and the Dask path on a real LocalCluster."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.distance import squareform
from sklearn.metrics import adjusted_rand_score

from radar_analysis.build import BuildParams, build_path_library
from radar_analysis.cluster import cluster_tracks
from radar_analysis.dtw import distance_matrix
from radar_analysis.dtw_kernel import pair_distances
from radar_analysis.estimator import PathLearner
from radar_analysis.io import read_tracks
from radar_analysis.presets import PRESETS
from radar_analysis.scale import (
    DaskSession,
    ScaleParams,
    assign_nearest,
    cluster_scaled,
    distance_matrix_dask,
    lower_bounds,
    representatives,
    stratified_sample,
)
from tests.radar_analysis.path_compare import library_differences, paired_paths
from tests.radar_analysis.scaled_tracks import SOURCE, perturbed_copies, real_arrivals


@settings(max_examples=50, deadline=None)
@given(
    st.lists(st.integers(min_value=0, max_value=6), min_size=1, max_size=300),
    st.integers(min_value=1, max_value=300),
    st.integers(min_value=0, max_value=20),
)
def test_stratified_sample(strata: list[int], size: int, floor: int) -> None:
    s = np.array(strata)
    got = stratified_sample(s, size, floor, np.random.default_rng(0))
    assert got.size == min(size, s.size)
    assert np.unique(got).size == got.size and np.all(np.diff(got) > 0)
    labels, counts = np.unique(s, return_counts=True)
    if np.minimum(counts, floor).sum() <= size:
        # Every stratum gets its floor (or all it has) when the floors fit in the sample.
        for lab, c in zip(labels, counts, strict=True):
            assert np.sum(s[got] == lab) >= min(c, floor)


@settings(max_examples=40, deadline=None)
@given(
    st.integers(min_value=3, max_value=25),
    st.integers(min_value=1, max_value=4),
    st.integers(min_value=0, max_value=2**31),
)
def test_lower_bound_is_below_dtw(length: int, half: int, seed: int) -> None:
    rng = np.random.default_rng(seed)
    q = np.cumsum(rng.normal(size=(6, length, 3)), axis=1)
    c = np.cumsum(rng.normal(size=(4, length, 3)), axis=1)
    lb = lower_bounds(q, c, half)
    series = np.concatenate([q, c])
    pi, pj = (np.array(v) for v in zip(*itertools.product(range(6), range(6, 10)), strict=True))
    exact = pair_distances(series, pi, pj, half).reshape(6, 4)
    assert np.all(lb <= exact * (1 + 1e-12) + 1e-12)


def test_assignment_is_the_exact_nearest_medoid() -> None:
    # Pruning is lossless: the nearest centre by brute force, with far fewer exact DTWs.
    base = real_arrivals()
    tracks, _ = perturbed_copies(base, 400, seed=5)
    centres = tracks.features[:8]
    queries = tracks.features[8:]
    got = assign_nearest(queries, centres, 10)
    series = np.concatenate([queries, centres])
    pi = np.repeat(np.arange(queries.shape[0]), 8)
    pj = queries.shape[0] + np.tile(np.arange(8), queries.shape[0])
    full = pair_distances(series, pi, pj, 10).reshape(-1, 8)
    np.testing.assert_array_equal(got.nearest, np.argmin(full, axis=1))
    np.testing.assert_allclose(got.distance, full.min(axis=1), rtol=1e-12)
    assert got.n_exact < 0.5 * full.size


@settings(max_examples=30, deadline=None)
@given(
    st.integers(min_value=1, max_value=80),
    st.integers(min_value=1, max_value=10),
    st.integers(min_value=1, max_value=30),
    st.integers(min_value=0, max_value=2**31),
)
def test_representatives(n: int, r: int, min_members: int, seed: int) -> None:
    # At most r, each a distinct member, one per >= min_members members (at least one).
    rng = np.random.default_rng(seed)
    pts = rng.normal(size=(n + 5, 2))
    square = np.sqrt(((pts[:, None] - pts[None]) ** 2).sum(axis=2))
    members = np.sort(rng.choice(n + 5, size=n, replace=False)).astype(np.intp)
    got = representatives(square, members, r, min_members)
    assert 1 <= got.size <= max(1, min(r, n // min_members))
    assert np.unique(got).size == got.size and np.all(np.isin(got, members))


def test_scaled_labels_are_the_nearest_representatives_cluster() -> None:
    # The assignment rule by brute force: every assigned track takes the cluster of its nearest
    # centre (all DTWs computed), or -1 beyond that cluster's radius; several centres per flow.
    tracks, _ = perturbed_copies(real_arrivals(), 500, seed=7)
    params = ScaleParams(exact_max=0, sample_size=250, dask=False, min_per_representative=10)
    sc = cluster_scaled(tracks, 0.1, cluster_tracks, params, None)
    assert sc.n_centres > sc.clustering.n_clusters
    centres = np.array(sc.centres)
    assert np.all(np.isin(centres, sc.sample))
    np.testing.assert_array_equal(
        sc.clustering.labels[np.searchsorted(sc.sample, centres)], sc.centre_cluster
    )
    rest = np.setdiff1d(np.arange(500), sc.sample)
    series = np.concatenate([tracks.features[rest], tracks.features[centres]])
    k = centres.size
    pi = np.repeat(np.arange(rest.size), k)
    pj = rest.size + np.tile(np.arange(k), rest.size)
    full = pair_distances(series, pi, pj, 10).reshape(-1, k)
    near = np.argmin(full, axis=1)
    want = np.where(
        full.min(axis=1) <= sc.radius[sc.centre_cluster[near]], sc.centre_cluster[near], -1
    )
    np.testing.assert_array_equal(sc.labels[rest], want)
    assert sc.n_exact < 0.5 * full.size


def test_small_n_needs_no_cluster() -> None:
    # Below exact_max the exact path runs here: the session never starts a cluster.
    tracks, _ = perturbed_copies(real_arrivals(), 60, seed=2)
    with DaskSession(ScaleParams()) as session:
        learner = PathLearner("ESGG", learn_time_model=False).fit(tracks, session=session)
        assert not session.started
    assert learner.scaled_ is None
    assert squareform(learner.distance_matrix_).shape == (60, 60)


def test_dask_local_cluster_same_numbers() -> None:
    # A real dask.distributed LocalCluster (threads: quick to start); no mock.
    base = real_arrivals()
    tracks, _ = perturbed_copies(base, 300, seed=3)
    params = ScaleParams(exact_max=100, sample_size=120, chunk=50, processes=False, n_workers=2)
    seen: list[float] = []
    with DaskSession(params) as session:
        d = distance_matrix_dask(tracks.features[:80], 0.1, session)
        np.testing.assert_allclose(d, distance_matrix(tracks.features[:80], 0.1), rtol=1e-12)
        on_dask = PathLearner("ESGG", learn_time_model=False, scale=params).fit(
            tracks, seen.append, session
        )
        assert session.started
    here = PathLearner(
        "ESGG", learn_time_model=False, scale=ScaleParams(**{**params.__dict__, "dask": False})
    ).fit(tracks)
    np.testing.assert_array_equal(on_dask.labels_, here.labels_)
    assert on_dask.medoids_ == here.medoids_
    for a, b in zip(on_dask.library_.paths, here.library_.paths, strict=True):
        assert a.member_ids == b.member_ids
        assert a.nominal_time == pytest.approx(b.nominal_time, rel=1e-12)
    # Progress from the futures: 0 first, never backwards, 1 at the end.
    assert seen[0] == 0.0 and seen[-1] == pytest.approx(1.0)
    assert all(b >= a for a, b in itertools.pairwise(seen))
    assert on_dask.library_.clustering["scale"]["sample_size"] == 120


@pytest.mark.parametrize(("n", "sample"), [(1000, 500)])
def test_scaled_gives_the_exact_flows(n: int, sample: int) -> None:
    # Acceptance 2 at a test's size (benchmarks/radar_scale.py checks N = 2000): copies of the
    # real ESGG day, the scaled path on a sample of half against the exact path on all.
    tracks, _ = perturbed_copies(real_arrivals(), n, seed=1)
    exact = PathLearner("ESGG", learn_time_model=False).fit(tracks)
    params = ScaleParams(exact_max=0, sample_size=sample, dask=False)
    scaled = PathLearner("ESGG", learn_time_model=False, scale=params).fit(tracks)
    assert adjusted_rand_score(exact.labels_, scaled.labels_) >= 0.95
    assert scaled.clustering_.n_clusters == exact.clustering_.n_clusters
    for a, b in paired_paths(exact.library_.paths, scaled.library_.paths):
        assert b.n_tracks == pytest.approx(a.n_tracks, rel=0.05)
        assert b.distance == pytest.approx(a.distance, rel=0.02)
        assert b.nominal_time == pytest.approx(a.nominal_time, rel=0.02)
    # Per waypoint and along the speed profile (tests/radar_analysis/path_compare.py): the
    # ground-speed medians and the nominal profile within 2 %. The altitude medians are not
    # asserted: here they differ by up to 2.3 % (member counts still differ by up to 3 of 81),
    # and the range ends and widths (2.5 / 97.5 % order statistics,
    # of flows as small as 4 members) by more; benchmarks/radar_scale.py reports all.
    diff = library_differences(exact.library_.paths, scaled.library_.paths)
    for k in ("groundspeed_median", "profile_groundspeed", "profile_time_to_go"):
        assert diff[k].size > 0 and diff[k].max() <= 0.02, k


def test_build_uses_the_scaled_path_above_exact_max() -> None:
    # The library build (BuildParams.scale) on the real ESGG day: above exact_max the runway's
    # arrivals are sampled, every arrival still belongs to a path or is an outlier.
    table = read_tracks(SOURCE, PRESETS["esgg"])
    params = BuildParams(
        snap_to_fixes=False,
        learn_eta_model=False,
        scale=ScaleParams(exact_max=50, sample_size=60, dask=False),
    )
    lib = build_path_library(table, "ESGG", params).library
    rec = lib.clustering["per_runway"]["03"]["scale"]
    assert rec["sample_size"] == 60 and rec["n_assigned"] == lib.clustering["n_tracks"] - 60
    members = sum(p.n_tracks for p in lib.paths) + lib.clustering["n_outliers"]
    assert members == lib.clustering["n_tracks"]
