"""Dynamic time warping distances (Ma §4.1, ref. [11]) with dtaidistance's C implementation.

The DTW distance between two multivariate series a (n, d) and b (m, d) is
``sqrt(min over warping paths W of sum_{(i,j) in W} |a_i - b_j|^2)`` (dtaidistance's definition,
squared-Euclidean inner distance), with a Sakoe–Chiba band ``|i - j| <= window``.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from dtaidistance import dtw, dtw_ndim
from numpy.typing import NDArray

from radar_analysis.errors import ClusteringError

FloatArray = NDArray[np.float64]
ProgressCallback = Callable[[float], None]


def window_points(window_fraction: float | None, n_points: int) -> int | None:
    """Sakoe–Chiba half-width [points] for a window given as a fraction of the series length."""
    if window_fraction is None or window_fraction >= 1.0:
        return None
    return max(1, round(window_fraction * n_points))


def _row_blocks(n: int, n_blocks: int) -> list[tuple[int, int]]:
    """Row ranges whose upper-triangle pair counts are about equal (row i holds n-1-i pairs)."""
    pairs_before = np.cumsum(np.arange(n - 1, -1, -1))  # pairs in rows < i+1
    total = pairs_before[-1]
    edges = [0]
    for k in range(1, n_blocks):
        r = int(np.searchsorted(pairs_before, total * k / n_blocks)) + 1
        if edges[-1] < r < n:
            edges.append(r)
    edges.append(n)
    return list(itertools.pairwise(edges))


def distance_matrix(
    features: FloatArray,
    window_fraction: float | None = 0.1,
    progress: ProgressCallback | None = None,
    n_blocks: int = 10,
    min_block_pairs: int = 200_000,
) -> FloatArray:
    """Condensed DTW distance matrix (scipy ``pdist`` order) of N series ``features`` (N, L, d).

    Computed by ``dtw_ndim.distance_matrix_fast`` (C, OpenMP over all cores). With ``progress``,
    the upper triangle is computed in up to ``n_blocks`` row blocks of equal pair counts, of at
    least ``min_block_pairs`` pairs each, and ``progress`` is called with the fraction of pairs
    done after each block. Each block ends on an OpenMP barrier where the threads wait for the
    slowest one (measured: +3% CPU for 20 blocks at N = 2000, +2% for 5), so blocks are few and
    large: N = 200 and 500 are one block (their progress is not worth a barrier), N = 2000 is
    10. The blocks are written into one preallocated condensed array (no second copy).
    """
    if not dtw.try_import_c():
        # The pure-Python fallback is ~1000x slower; refuse rather than run for hours.
        raise ClusteringError("dtaidistance's C extension is not available")
    n, length, _ = features.shape
    if n < 2:
        raise ClusteringError("need at least two tracks for a distance matrix")
    series = np.ascontiguousarray(features, dtype=np.float64)
    half = window_points(window_fraction, length)
    # dtaidistance's ``window=w`` allows |i - j| < w: pass half-width + 1 for |i - j| <= half.
    window = None if half is None else half + 1
    if progress is None:
        out = dtw_ndim.distance_matrix_fast(series, window=window, compact=True, parallel=True)
        return np.asarray(out, dtype=np.float64)
    total = n * (n - 1) // 2
    out = np.empty(total)
    done = 0
    progress(0.0)
    blocks = max(1, min(n_blocks, total // max(min_block_pairs, 1)))
    for r0, r1 in _row_blocks(n, blocks):
        part = dtw_ndim.distance_matrix_fast(
            series, window=window, compact=True, parallel=True, block=((r0, r1), (0, n))
        )
        # Rows r0..r1-1 of the upper triangle are contiguous in scipy's condensed order.
        block = np.frombuffer(part, dtype=np.float64)
        out[done : done + block.size] = block
        done += block.size
        progress(done / total)
    return out


@dataclass(frozen=True)
class OpenEndMatch:
    """Open-end DTW of a query against a reference's beginning.

    ``distance`` is the DTW distance (same definition as :func:`distance_matrix`) of the whole
    query against the reference prefix ``[0, end_index]`` that minimises it.
    """

    distance: float
    end_index: int


def open_end_distance(query: FloatArray, reference: FloatArray) -> OpenEndMatch:
    """Open-end DTW: the query (n, d) matched to the best prefix of the reference (m, d).

    The warping path starts at both series' first points and ends at the query's last point,
    anywhere along the reference: the minimum over the last row of the cumulative-cost matrix,
    which dtaidistance's C ``warping_paths`` returns whole (square-rooted per cell).
    """
    q = np.ascontiguousarray(query, dtype=np.float64)
    r = np.ascontiguousarray(reference, dtype=np.float64)
    _, paths = dtw_ndim.warping_paths(q, r, use_c=True)
    last = np.asarray(paths[-1, 1:], dtype=np.float64)
    j = int(np.argmin(last))
    return OpenEndMatch(distance=float(last[j]), end_index=j)
