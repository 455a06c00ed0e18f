"""Positions along a path: distance to go of track points and the members' time to go (Ma §4.3).

Ma §4.3 gives each horizontal path a total distance and the time to fly it on the nominal speed
profile (Table 2). Here both are read off the member tracks themselves: every member point is
projected onto the path's polyline, which gives its distance to go *along the path* (not along
the member's own, possibly vectored, track), and the member's time to go to the path's end is
read at each distance to go. The median over the members of those times is the path's nominal
time-to-go profile; a member that was vectored or held near a point therefore counts with the
time it really took from there, which the medoid's geometry alone cannot show.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]


def project_distance_to_go(
    px: FloatArray,
    py: FloatArray,
    wx: FloatArray,
    wy: FloatArray,
    dtg: FloatArray,
    search_fraction: float | None = 0.25,
    extend: tuple[bool, bool] = (True, True),
) -> FloatArray:
    """Distance to go [m] along the polyline ``wx, wy`` [m] of track points ``px, py`` (M, L).

    ``dtg`` (W,) is the polyline vertices' distance to go [m], decreasing to 0. Each point is
    projected onto its nearest segment; with ``search_fraction`` only the segments within that
    fraction of the path around the point's own fraction along its track (index / (L - 1)) are
    candidates, so that a point on a downwind leg is not put on the parallel final. With
    ``extend``, the first segment is extended backwards and the last forwards, so that a point
    before the path's entry gets more than the path's length and a point past its end a negative
    distance (pass False for a piece cut out of a longer polyline). Rows are made
    non-increasing along the track (a running minimum): a track does not fly backwards along its
    flow, and the projection's jitter on a turn must not make it appear to.

    Rows are independent: they are computed ``rows_per_chunk`` at a time so that the (M, L, S)
    temporaries stay bounded (~40 MB each) for a path with tens of thousands of members.
    """
    px, py = np.asarray(px, dtype=np.float64), np.asarray(py, dtype=np.float64)
    rows_per_chunk = max(1, 5_000_000 // max(px.shape[-1] * max(wx.size - 1, 1), 1))
    if px.ndim == 2 and px.shape[0] > rows_per_chunk:
        return np.concatenate(
            [
                _project(
                    px[s : s + rows_per_chunk],
                    py[s : s + rows_per_chunk],
                    wx,
                    wy,
                    dtg,
                    search_fraction,
                    extend,
                )
                for s in range(0, px.shape[0], rows_per_chunk)
            ]
        )
    return _project(px, py, wx, wy, dtg, search_fraction, extend)


def project_point_distance_to_go(
    px: float,
    py: float,
    wx: FloatArray,
    wy: FloatArray,
    dtg: FloatArray,
    extend: tuple[bool, bool] = (True, True),
) -> float:
    """:func:`project_distance_to_go` of a single point (x, y) [m] without the segment
    window (``search_fraction=None``): the same arithmetic on the segments alone, so the
    same float (tests/radar_analysis/test_along_path.py), without the (M, L, S) machinery
    that costs ten times the projection for one point (a live match projects one per path).
    """
    abx, aby, seg2, lo, hi = _segments(wx, wy, extend)
    dx = px - wx[:-1]
    dy = py - wy[:-1]
    t = np.clip((dx * abx + dy * aby) / seg2, lo, hi)
    dx -= t * abx
    dy -= t * aby
    k = int(np.argmin(dx * dx + dy * dy))
    return float(dtg[k] - t[k] * (dtg[k] - dtg[k + 1]))


def _segments(
    wx: FloatArray, wy: FloatArray, extend: tuple[bool, bool]
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
    """The path's segment vectors (x, y) [m], their squared lengths [m^2] (floored) and the
    bounds of the projection parameter per segment: [0, 1], opened before the first segment
    and after the last where ``extend`` says."""
    abx, aby = np.diff(wx), np.diff(wy)
    seg2 = np.maximum(abx**2 + aby**2, 1e-9)
    lo = np.zeros(abx.size)
    hi = np.ones(abx.size)
    if extend[0]:
        lo[0] = -np.inf
    if extend[1]:
        hi[-1] = np.inf
    return abx, aby, seg2, lo, hi


def _project(
    px: FloatArray,
    py: FloatArray,
    wx: FloatArray,
    wy: FloatArray,
    dtg: FloatArray,
    search_fraction: float | None,
    extend: tuple[bool, bool],
) -> FloatArray:
    """:func:`project_distance_to_go` of one chunk of rows."""
    abx, aby, seg2, lo, hi = _segments(wx, wy, extend)
    dx = px[..., None] - wx[:-1]  # (M, L, S) from each segment's start
    dy = py[..., None] - wy[:-1]
    t = np.clip((dx * abx + dy * aby) / seg2, lo, hi)
    dx -= t * abx
    dy -= t * aby
    d2 = dx * dx + dy * dy
    if search_fraction is not None:
        total = max(float(dtg[0]), 1e-9)
        own = np.linspace(0.0, 1.0, px.shape[-1])[:, None]  # (L, 1) along the track
        seg_lo = 1.0 - dtg[:-1] / total  # fraction along the path at each segment's start
        seg_hi = 1.0 - dtg[1:] / total
        far = (seg_hi[None, :] < own - search_fraction) | (seg_lo[None, :] > own + search_fraction)
        d2 += np.where(far, np.inf, 0.0)  # (L, S), broadcast over the tracks
    k = np.argmin(d2, axis=-1)
    tk = np.take_along_axis(t, k[..., None], axis=-1)[..., 0]
    out = dtg[k] - tk * (dtg[:-1] - dtg[1:])[k]
    return np.asarray(np.minimum.accumulate(out, axis=-1), dtype=np.float64)


def _count_le(xp: FloatArray, x: FloatArray) -> NDArray[np.intp]:
    """Per row of sorted ``xp`` (M, L), how many entries are <= each ``x`` (G,): a row-wise
    ``searchsorted(side="right")`` without a loop over rows.

    ``x`` is common to all rows, so each entry of ``xp`` is located in ``x`` once (one
    ``searchsorted`` of all M x L entries) and the counts are a cumulative histogram per row.
    """
    m, n = xp.shape
    order = np.argsort(x, kind="stable")
    xs = x[order]
    g = xs.size
    # xp[r, l] <= xs[j]  <=>  searchsorted(xs, xp[r, l], "left") <= j
    pos = np.searchsorted(xs, xp.ravel(), side="left").reshape(m, n)
    hist = np.bincount((pos + (g + 1) * np.arange(m)[:, None]).ravel(), minlength=m * (g + 1))
    counts = np.cumsum(hist.reshape(m, g + 1), axis=1)[:, :g]
    out = np.empty((m, g), dtype=np.intp)
    out[:, order] = counts
    return out


def interp_rows(x: FloatArray, xp: FloatArray, *fps: FloatArray) -> list[FloatArray]:
    """Row-wise ``np.interp``: ``x`` (G,) against each row of ``xp`` and of each ``fps`` (M, L).

    Rows of ``xp`` must be increasing; outside a row's span the value is NaN (no extrapolation).
    The bracketing indices are found once for all ``fps``.
    """
    m, n = xp.shape
    idx = _count_le(xp, x)
    inside = ((idx > 0) & (idx < n)) | (x[None, :] == xp[:, -1:])
    i1 = np.clip(idx, 1, n - 1)
    rows = np.arange(m)[:, None]
    x0, x1 = xp[rows, i1 - 1], xp[rows, i1]
    w = np.where(x1 > x0, (x[None, :] - x0) / np.where(x1 > x0, x1 - x0, 1.0), 0.0)
    out = []
    for fp in fps:
        f0, f1 = fp[rows, i1 - 1], fp[rows, i1]
        out.append(np.where(inside, f0 + w * (f1 - f0), np.nan))
    return out


def _strict(dtg: FloatArray) -> FloatArray:
    """Rows made strictly decreasing: a plateau (the running minimum of a point that lagged)
    keeps the first time the member reached that distance."""
    return dtg - np.arange(dtg.shape[1])[None, :] * 1e-6


def _end_time(
    dtg: FloatArray, time: FloatArray, groundspeed: FloatArray, t0: FloatArray
) -> FloatArray:
    """Time at distance 0 from its interpolation ``t0`` (M, 1), extended for short members."""
    v_last = np.maximum(groundspeed[:, -1:], 1.0)
    return np.where(np.isfinite(t0), t0, time[:, -1:] + dtg[:, -1:] / v_last)


def time_at_end(dtg: FloatArray, time: FloatArray, groundspeed: FloatArray) -> FloatArray:
    """Time [s] (M, 1) at which each member reaches the path's end (projected distance 0).

    ``dtg`` (M, L) from :func:`project_distance_to_go`, ``time`` [s] and ``groundspeed`` [m/s]
    (M, L). A member that stopped short of the end (surveillance ended a fraction of a mile
    early) is extended to it at its last ground speed.
    """
    (t0,) = interp_rows(np.zeros(1), _strict(dtg)[:, ::-1], time[:, ::-1])
    return _end_time(dtg, time, groundspeed, t0)


def member_time_to_go(
    dtg: FloatArray,
    time: FloatArray,
    groundspeed: FloatArray,
    grid: FloatArray,
    start_tolerance: float = 0.0,
) -> tuple[FloatArray, FloatArray]:
    """Each member's time to go [s] to the path's end and ground speed [m/s] at ``grid`` [m].

    ``dtg`` (M, L) is the members' projected distance to go (:func:`project_distance_to_go`),
    ``time`` [s] and ``groundspeed`` [m/s] (M, L) their samples. The time to go at distance d is
    the time from the member's first reaching d to its reaching the path's end (distance 0). The
    ends are extended at the member's ground speed there: a member that stopped short of the
    path's end (surveillance ended a fraction of a mile early) all the way to it, and a member
    that began after the path's entry by up to ``start_tolerance`` [m] (tracks cropped at a
    radius start on a circle, so half of them begin just inside the medoid's entry). Grid points
    farther out are NaN (no vote).
    """
    xp, tp, gp = _strict(dtg)[:, ::-1], time[:, ::-1], groundspeed[:, ::-1]
    v_first = np.maximum(groundspeed[:, :1], 1.0)
    v_last = np.maximum(groundspeed[:, -1:], 1.0)
    # The end's time is read in the same pass as the grid's (one index search for all three).
    t_all, g_at = interp_rows(np.append(grid, 0.0), xp, tp, gp)
    t_end = _end_time(dtg, time, groundspeed, t_all[:, -1:])
    t_at, g_at = t_all[:, :-1], g_at[:, :-1]
    g = grid[None, :]
    gap = g < dtg[:, -1:]  # between a short member's end and the path's end
    t_at = np.where(gap, t_end - g / v_last, t_at)
    g_at = np.where(gap, v_last, g_at)
    lead = (g > dtg[:, :1]) & (g <= dtg[:, :1] + start_tolerance)
    t_at = np.where(lead, time[:, :1] - (g - dtg[:, :1]) / v_first, t_at)
    g_at = np.where(lead, v_first, g_at)
    return t_end - t_at, g_at


def nanmedian_columns(a: FloatArray) -> FloatArray:
    """Median of each column of ``a`` (M, G) over its finite entries; NaN for an empty column.

    Equal to ``np.nanmedian(a, axis=0)``, whose small-array path goes through masked arrays and
    costs more than the rest of a path's profile.
    """
    srt = np.sort(a, axis=0)  # NaNs sort last
    cnt = np.isfinite(a).sum(axis=0)
    lo = np.maximum((cnt - 1) // 2, 0)
    hi = np.maximum(cnt // 2, 0)
    cols = np.arange(a.shape[1])
    med = 0.5 * (srt[lo, cols] + srt[hi, cols])
    return np.where(cnt > 0, med, np.nan)
