"""DTW correctness (acceptance 3): dtaidistance's C results and the numba kernel equal a plain
reference DTW, and each other to 1e-9."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from dtaidistance import dtw_ndim
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.distance import squareform

from radar_analysis.dtw import (
    distance_matrix,
    open_end_distance,
    open_end_distance_reference,
    window_points,
)
from radar_analysis.dtw_kernel import condensed_pairs, pair_distances


def reference_dtw(a: np.ndarray, b: np.ndarray, half: int | None = None) -> np.ndarray:
    """Plain O(nm) DTW: cumulative squared-Euclidean cost, band |i - j| <= half (textbook)."""
    n, m = len(a), len(b)
    cost = np.full((n + 1, m + 1), np.inf)
    cost[0, 0] = 0.0
    for i in range(1, n + 1):
        for j in range(1, m + 1):
            if half is not None and abs(i - j) > half:
                continue
            d = float(((a[i - 1] - b[j - 1]) ** 2).sum())
            cost[i, j] = d + min(cost[i - 1, j], cost[i, j - 1], cost[i - 1, j - 1])
    return cost


@pytest.mark.parametrize("fraction", [None, 0.1, 0.25])
def test_matrix_equals_reference(fraction: float | None) -> None:
    rng = np.random.default_rng(42)
    x = rng.normal(size=(6, 20, 3))
    got = distance_matrix(x, window_fraction=fraction)
    half = window_points(fraction, 20)
    want = [
        np.sqrt(reference_dtw(x[i], x[j], half)[-1, -1]) for i in range(6) for j in range(i + 1, 6)
    ]
    # Expected values from the reference above; 1e-9 relative covers float summation order.
    np.testing.assert_allclose(got, want, rtol=1e-9)


def test_window_changes_the_result() -> None:
    # Steps at index 10 and 20: unconstrained DTW realigns them (distance 0), a band of
    # half-width 1 (0.04 x 30) cannot reach 10 samples away.
    a = np.zeros((30, 3))
    b = np.zeros((30, 3))
    a[10:] = 1.0
    b[20:] = 1.0
    x = np.stack([a, b])
    assert distance_matrix(x, window_fraction=None)[0] == pytest.approx(0.0, abs=1e-12)
    assert distance_matrix(x, window_fraction=0.04)[0] > 1.0


@settings(max_examples=25, deadline=None)
@given(st.integers(min_value=2, max_value=9), st.integers(min_value=5, max_value=15))
def test_progress_blocks_equal_one_call(n: int, length: int) -> None:
    rng = np.random.default_rng(n * 100 + length)
    x = rng.normal(size=(n, length, 3))
    seen: list[float] = []
    blocked = distance_matrix(x, 0.2, progress=seen.append, n_blocks=4, min_block_pairs=1)
    np.testing.assert_allclose(blocked, distance_matrix(x, 0.2), rtol=1e-12)
    assert seen[0] == 0.0 and seen[-1] == pytest.approx(1.0)
    assert all(b >= a for a, b in itertools.pairwise(seen))
    assert squareform(blocked).shape == (n, n)


def test_open_end_equals_reference() -> None:
    rng = np.random.default_rng(7)
    for _ in range(5):
        q = rng.normal(size=(6, 3))
        r = rng.normal(size=(18, 3))
        cost = reference_dtw(q, r)
        got = open_end_distance(q, r)
        # Open end: the best cumulative cost over the last query row (reference above).
        assert got.distance == pytest.approx(np.sqrt(cost[-1, 1:].min()), rel=1e-9)
        assert got.end_index == int(np.argmin(cost[-1, 1:]))


@settings(max_examples=40, deadline=None)
@given(st.integers(2, 30), st.integers(2, 60), st.integers(1, 3), st.integers(0, 10_000))
def test_open_end_kernel_equals_dtaidistance(n: int, m: int, d: int, seed: int) -> None:
    rng = np.random.default_rng(seed)
    q, r = rng.normal(size=(n, d)) * 1e3, rng.normal(size=(m, d)) * 1e3
    got, ref = open_end_distance(q, r), open_end_distance_reference(q, r)
    assert got.distance == pytest.approx(ref.distance, rel=1e-9, abs=1e-9)
    assert got.end_index == ref.end_index


def test_open_end_finds_prefix() -> None:
    # The query is the first 10 points of the reference: it ends at index 9, distance 0.
    r = np.cumsum(np.ones((40, 3)), axis=0)
    got = open_end_distance(r[:10], r)
    assert got.end_index == 9
    assert got.distance == pytest.approx(0.0, abs=1e-12)


def test_small_matrix_is_one_block() -> None:
    # 30 series: 435 pairs, far below the default minimum block: progress 0 then 1 only.
    x = np.random.default_rng(3).normal(size=(30, 12, 3))
    seen: list[float] = []
    distance_matrix(x, 0.2, progress=seen.append)
    assert seen == [0.0, 1.0]


# --- the numba kernel (issue 16, acceptance 3): equal to dtaidistance's C to 1e-9 -----------


@settings(max_examples=60, deadline=None)
@given(
    n=st.integers(min_value=2, max_value=7),
    length=st.integers(min_value=2, max_value=30),
    dims=st.integers(min_value=1, max_value=3),
    fraction=st.one_of(st.none(), st.floats(min_value=0.0, max_value=1.0)),
    seed=st.integers(min_value=0, max_value=2**31),
)
def test_numba_kernel_equals_dtaidistance(
    n: int, length: int, dims: int, fraction: float | None, seed: int
) -> None:
    rng = np.random.default_rng(seed)
    x = rng.normal(scale=1e3, size=(n, length, dims)) + rng.normal(size=(n, 1, dims)) * 1e4
    got = distance_matrix(x, fraction, backend="numba")
    want = distance_matrix(x, fraction, backend="dtaidistance")
    # Same operations in the same order (dtw_kernel's doc): equal to rounding.
    np.testing.assert_allclose(got, want, rtol=1e-9, atol=1e-9)


@settings(max_examples=20, deadline=None)
@given(st.integers(min_value=2, max_value=40), st.integers(min_value=0, max_value=2**31))
def test_pair_kernel_any_pairs(n: int, seed: int) -> None:
    # Arbitrary (repeated, reversed, self) pairs, serial and parallel, against dtaidistance's
    # one-pair distance; more pairs than one batch, so that batches and the padded tail run.
    rng = np.random.default_rng(seed)
    x = rng.normal(size=(n, 12, 3))
    pi = rng.integers(0, n, size=37)
    pj = rng.integers(0, n, size=37)
    pairs = zip(pi, pj, strict=True)
    want = [dtw_ndim.distance(x[i], x[j], window=3, use_c=True) for i, j in pairs]
    for parallel in (False, True):
        got = pair_distances(x, pi, pj, 2, parallel=parallel)
        np.testing.assert_allclose(got, want, rtol=1e-9, atol=1e-12)


def test_numba_kernel_equals_plain_reference() -> None:
    # Independent of dtaidistance: the textbook DTW above, band half-width 2.
    rng = np.random.default_rng(11)
    x = rng.normal(size=(5, 17, 3))
    got = distance_matrix(x, window_fraction=2 / 17)
    half = window_points(2 / 17, 17)
    want = [
        np.sqrt(reference_dtw(x[i], x[j], half)[-1, -1]) for i in range(5) for j in range(i + 1, 5)
    ]
    np.testing.assert_allclose(got, want, rtol=1e-9)


def test_condensed_pairs_order() -> None:
    # Row blocks of the condensed matrix in scipy's order: rows 1..3 of a 5 x 5 matrix.
    pi, pj = condensed_pairs(5, 1, 4)
    got = list(zip(pi.tolist(), pj.tolist(), strict=True))
    assert got == [(1, 2), (1, 3), (1, 4), (2, 3), (2, 4), (3, 4)]
