"""Dynamic time warping distances (Ma §4.1, ref. [11]): the numba kernel of
:mod:`radar_analysis.dtw_kernel` by default, dtaidistance's C implementation as the reference.

The DTW distance between two multivariate series a (n, d) and b (m, d) is
``sqrt(min over warping paths W of sum_{(i,j) in W} |a_i - b_j|^2)`` (dtaidistance's definition,
squared-Euclidean inner distance), with a Sakoe–Chiba band ``|i - j| <= window``. Both backends
compute it with the same operations in the same order (equal to 1e-9, tests); the numba kernel
is the default because it is the faster on this machine (``benchmarks/radar_scale.py``, the
kernel table: dtaidistance serial, dtaidistance parallel and numba at N = 1000, L = 100).
"""

from __future__ import annotations

import itertools
from collections.abc import Callable
from dataclasses import dataclass
from typing import Literal

import numba
import numpy as np
from dtaidistance import dtw, dtw_ndim
from numpy.typing import NDArray

from radar_analysis.dtw_kernel import condensed_rows
from radar_analysis.errors import ClusteringError

FloatArray = NDArray[np.float64]
ProgressCallback = Callable[[float], None]
Backend = Literal["numba", "dtaidistance"]


def window_points(window_fraction: float | None, n_points: int) -> int | None:
    """Sakoe–Chiba half-width [points] for a window given as a fraction of the series length."""
    if window_fraction is None or window_fraction >= 1.0:
        return None
    return max(1, round(window_fraction * n_points))


def row_blocks(n: int, n_blocks: int) -> list[tuple[int, int]]:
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
    backend: Backend = "numba",
) -> FloatArray:
    """Condensed DTW distance matrix (scipy ``pdist`` order) of N series ``features`` (N, L, d).

    ``backend="numba"``: :func:`radar_analysis.dtw_kernel.condensed_rows` (numba threads over
    all cores); ``"dtaidistance"``: ``dtw_ndim.distance_matrix_fast`` (C, OpenMP over all
    cores), the reference. With ``progress``, the upper triangle is computed in up to
    ``n_blocks`` row blocks of equal pair counts, of at least ``min_block_pairs`` pairs each,
    and ``progress`` is called with the fraction of pairs done after each block. Each block
    ends on a barrier where the threads wait for the slowest one (measured with dtaidistance:
    +3% CPU for 20 blocks at N = 2000, +2% for 5), so blocks are few and large: N = 200 and
    500 are one block (their progress is not worth a barrier), N = 2000 is 10. The blocks are
    written into one preallocated condensed array (no second copy).
    """
    n, length, dims = features.shape
    if n < 2:
        raise ClusteringError("need at least two tracks for a distance matrix")
    if backend == "numba" and dims > 3:
        backend = "dtaidistance"  # the kernel's channels are x, y, altitude at most
    if backend == "dtaidistance" and not dtw.try_import_c():
        # The pure-Python fallback is ~1000x slower; refuse rather than run for hours.
        raise ClusteringError("dtaidistance's C extension is not available")
    series = np.ascontiguousarray(features, dtype=np.float64)
    half = window_points(window_fraction, length)
    # dtaidistance's ``window=w`` allows |i - j| < w: pass half-width + 1 for |i - j| <= half.
    window = None if half is None else half + 1

    def rows(r0: int, r1: int) -> FloatArray:
        if backend == "numba":
            return condensed_rows(series, r0, r1, half)
        part = dtw_ndim.distance_matrix_fast(
            series, window=window, compact=True, parallel=True, block=((r0, r1), (0, n))
        )
        return np.frombuffer(part, dtype=np.float64)

    if progress is None:
        return np.asarray(rows(0, n), dtype=np.float64)
    total = n * (n - 1) // 2
    out = np.empty(total)
    done = 0
    progress(0.0)
    blocks = max(1, min(n_blocks, total // max(min_block_pairs, 1)))
    for r0, r1 in row_blocks(n, blocks):
        # Rows r0..r1-1 of the upper triangle are contiguous in scipy's condensed order.
        block = rows(r0, r1)
        out[done : done + block.size] = block
        done += block.size
        progress(done / total)
    return out


@numba.njit(cache=True, nogil=True)
def _open_end_last_row(q: FloatArray, r: FloatArray) -> FloatArray:  # pragma: no cover - jit
    """The last row of the squared cumulative-cost matrix of query ``q`` against ``r``.

    dtaidistance's ``warping_paths`` builds the whole (n+1, m+1) matrix and takes a square
    root per cell; a live feed needs only the last row, for several paths per flight and
    report. Two rows, no band, the same recurrence and inner distance as dtaidistance.
    """
    n, d = q.shape
    m = r.shape[0]
    prev = np.full(m + 1, np.inf)
    prev[0] = 0.0
    cur = np.empty(m + 1)
    for i in range(n):
        cur[0] = np.inf
        for j in range(m):
            c = 0.0
            for k in range(d):
                t = q[i, k] - r[j, k]
                c += t * t
            best = prev[j]
            if prev[j + 1] < best:
                best = prev[j + 1]
            if cur[j] < best:
                best = cur[j]
            cur[j + 1] = c + best
        prev, cur = cur, prev
    return prev[1:]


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
    which dtaidistance's C ``warping_paths`` returns whole (square-rooted per cell); computed
    here by :func:`_open_end_last_row` (equal to it to 1e-9, tests).
    """
    q = np.ascontiguousarray(query, dtype=np.float64)
    r = np.ascontiguousarray(reference, dtype=np.float64)
    last = _open_end_last_row(q, r)
    j = int(np.argmin(last))
    return OpenEndMatch(distance=float(np.sqrt(last[j])), end_index=j)


def open_end_distance_reference(query: FloatArray, reference: FloatArray) -> OpenEndMatch:
    """:func:`open_end_distance` by dtaidistance's C ``warping_paths`` (the reference)."""
    q = np.ascontiguousarray(query, dtype=np.float64)
    r = np.ascontiguousarray(reference, dtype=np.float64)
    _, paths = dtw_ndim.warping_paths(q, r, use_c=True)
    last = np.asarray(paths[-1, 1:], dtype=np.float64)
    j = int(np.argmin(last))
    return OpenEndMatch(distance=float(last[j]), end_index=j)
