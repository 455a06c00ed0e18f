"""Banded multivariate DTW compiled with numba, vectorised across pairs of series.

Same definition as dtaidistance's ``dtw_ndim.distance`` (and :mod:`radar_analysis.dtw`): the
cumulative cost ``C(i, j) = |a_i - b_j|^2 + min(C(i-1, j-1), C(i-1, j), C(i, j-1))`` with the
squared Euclidean inner distance summed over the channels in order, a Sakoe–Chiba band
``|i - j| <= half``, and the distance ``sqrt(C(L-1, L-1))``. The sums and minima are taken in
the same order as dtaidistance's C, so the results agree to rounding (tests: 1e-9 relative).

Why hand-written: dtaidistance computes one pair at a time, row by row, with a branch per cell;
here ``BATCH`` pairs advance through the band together, so the innermost loop runs over pairs
with no branch and compiles to SIMD instructions (measured side by side in
``benchmarks/radar_scale.py``). No maintained library offers a batched banded DTW_D; tslearn's
and sktime's numba kernels are one pair at a time as well.

Series have equal length L (the tracks are resampled to L points, :mod:`radar_analysis.prepare`)
and at most 3 channels (x, y, altitude).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, TypeVar, cast

import numba
import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]
F = TypeVar("F", bound=Callable[..., Any])

# Pairs advanced together: 16 doubles are four AVX2 registers per band cell (measured on this
# machine at N = 400, L = 100: 8 is 3x and 64 is 2x slower, 32 about equal).
BATCH = 16


def _jit(f: F) -> F:
    # cache=True: compiled once per source version into __pycache__ and loaded after that.
    return cast(F, numba.njit(cache=True, nogil=True)(f))


def _jit_parallel(f: F) -> F:
    return cast(F, numba.njit(cache=True, nogil=True, parallel=True)(f))


@_jit
def _batch(
    series: FloatArray,
    pi: IntArray,
    pj: IntArray,
    start: int,
    stop: int,
    half: int,
    out: FloatArray,
) -> None:  # pragma: no cover - compiled
    """DTW of the pairs ``(pi[k], pj[k])`` for k in [start, stop) (at most BATCH) into ``out``.

    ``series`` is (N, L, D) with D <= 3 (missing channels are zeros: they add exact zeros to
    the sums). The band of row i holds columns i-half..i+half at offsets 1..2·half+1 of the
    cumulative-cost row ``cost[i % 2]``; offsets 0 and 2·half+2 stay +inf (outside the band).
    """
    n_pairs = stop - start
    length = series.shape[1]
    dims = series.shape[2]
    width = 2 * half + 1
    a = np.zeros((length, 3, BATCH))
    b = np.zeros((length, 3, BATCH))
    for k in range(BATCH):
        kk = start + min(k, n_pairs - 1)  # pad a short last batch with its last pair
        for i in range(length):
            for c in range(dims):
                a[i, c, k] = series[pi[kk], i, c]
                b[i, c, k] = series[pj[kk], i, c]
    # Two rows (this one and the previous one), alternating: no array swap, so that LLVM
    # keeps the rows' layout and vectorises the loop over the pairs.
    cost = np.full((2, width + 2, BATCH), np.inf)
    cost[1, half + 1, :] = 0.0  # row -1: only the virtual cell (-1, -1), cost 0
    for i in range(length):
        p = i & 1
        q = 1 - p
        j_lo = max(0, i - half)
        j_hi = min(length - 1, i + half)
        o_lo = j_lo - i + half + 1
        o_hi = j_hi - i + half + 1
        for k in range(BATCH):
            cost[p, o_lo - 1, k] = np.inf  # column j_lo - 1: outside the band or the matrix
        for o in range(o_lo, o_hi + 1):
            j = o + i - half - 1
            for k in range(BATCH):
                t0 = a[i, 0, k] - b[j, 0, k]
                t1 = a[i, 1, k] - b[j, 1, k]
                t2 = a[i, 2, k] - b[j, 2, k]
                # (i-1, j-1) is at the same offset of the previous row, (i-1, j) one to the
                # right, (i, j-1) one to the left in this row; channels summed in order.
                m = min(cost[q, o, k], cost[q, o + 1, k])
                m = min(m, cost[p, o - 1, k])
                cost[p, o, k] = (t0 * t0 + t1 * t1 + t2 * t2) + m
        for o in range(o_hi + 1, width + 2):  # columns past the matrix's last one
            for k in range(BATCH):
                cost[p, o, k] = np.inf
        if i == 0:
            cost[1, half + 1, :] = np.inf
    last = (length - 1) & 1
    for k in range(n_pairs):
        out[start + k] = np.sqrt(cost[last, half + 1, k])


@_jit
def _pairs_serial(
    series: FloatArray, pi: IntArray, pj: IntArray, half: int
) -> FloatArray:  # pragma: no cover - compiled
    n = pi.size
    out = np.empty(n)
    for s in range(0, n, BATCH):
        _batch(series, pi, pj, s, min(s + BATCH, n), half, out)
    return out


@_jit_parallel
def _pairs_parallel(
    series: FloatArray, pi: IntArray, pj: IntArray, half: int
) -> FloatArray:  # pragma: no cover - compiled
    n = pi.size
    out = np.empty(n)
    n_batches = (n + BATCH - 1) // BATCH
    for b in numba.prange(n_batches):
        s = b * BATCH
        _batch(series, pi, pj, s, min(s + BATCH, n), half, out)
    return out


def pair_distances(
    series: FloatArray,
    pi: IntArray,
    pj: IntArray,
    half: int | None,
    parallel: bool = True,
) -> FloatArray:
    """DTW distances (module doc) of the pairs ``(series[pi[k]], series[pj[k]])``.

    ``series`` (N, L, D); ``half`` the band's half-width [points] (None: no band, i.e. L - 1);
    ``parallel`` spreads the batches over numba's threads (False inside a Dask task, whose
    worker already owns a core).
    """
    s = np.ascontiguousarray(series, dtype=np.float64)
    if s.ndim != 3 or s.shape[2] > 3:
        raise ValueError("series must be (N, L, D) with D <= 3")
    length = s.shape[1]
    h = length - 1 if half is None else min(int(half), length - 1)
    i = np.ascontiguousarray(pi, dtype=np.int64)
    j = np.ascontiguousarray(pj, dtype=np.int64)
    if i.size == 0:
        return np.empty(0)
    fn = _pairs_parallel if parallel else _pairs_serial
    return np.asarray(fn(s, i, j, h), dtype=np.float64)


def condensed_pairs(n: int, r0: int, r1: int) -> tuple[IntArray, IntArray]:
    """Row and column indices of rows r0..r1-1 of the upper triangle of an n x n matrix, in
    scipy's condensed order (row by row, columns i+1..n-1)."""
    rows = np.arange(r0, r1, dtype=np.int64)
    counts = n - 1 - rows
    pi = np.repeat(rows, counts)
    # Column = row + 1 + position within the row.
    starts = np.cumsum(counts) - counts
    pj = pi + 1 + (np.arange(pi.size, dtype=np.int64) - np.repeat(starts, counts))
    return pi, pj


def condensed_rows(
    series: FloatArray, r0: int, r1: int, half: int | None, parallel: bool = True
) -> FloatArray:
    """Rows r0..r1-1 of the condensed DTW matrix of ``series`` (contiguous in scipy's order)."""
    pi, pj = condensed_pairs(series.shape[0], r0, r1)
    return pair_distances(series, pi, pj, half, parallel)
