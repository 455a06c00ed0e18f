"""Path extraction per cluster (Ma §4.1–4.3): representative track, waypoints, ranges, profile.

The representative of a cluster is its DTW medoid (a real flown track, so always flyable; a DTW
barycenter can cut corners). It is simplified to waypoints with Ramer–Douglas–Peucker in the
local plane (shapely's ``simplify`` without topology preservation is exactly RDP) and each
inner waypoint is snapped to the nearest named fix within a tolerance. Per waypoint, the
altitude and ground-speed ranges are robust percentiles over the members (Ma §4.2: "the
altitude and velocity range of each waypoint"); the nominal profile is, against distance to go
along the path, the members' median time to go and median ground speed (the nominal time of Ma
Table 2 is its value at the path's entry; :func:`speed_profile`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from shapely import LineString

from planner.paths import ApproachPath, PathWaypoint, Range, SpeedProfile
from planner.units import NM
from radar_analysis.along_path import (
    member_time_to_go,
    nanmedian_columns,
    project_distance_to_go,
)
from radar_analysis.fixes import FixTable
from radar_analysis.prepare import PreparedTracks, arc_length

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]


@dataclass(frozen=True)
class ExtractionParams:
    """``rdp_tolerance`` and ``snap_tolerance`` [m]; ``percentiles`` [%] of the ranges;
    ``search_fraction`` of the path around a waypoint where a member's nearest point is sought
    (and around a member point where its projection on the path is); ``start_tolerance`` [m]
    by which a member beginning after the path's entry still votes for the time to go there."""

    rdp_tolerance: float = 0.5 * NM
    snap_tolerance: float = 1.0 * NM
    percentiles: tuple[float, float] = (2.5, 97.5)
    search_fraction: float = 0.25
    start_tolerance: float = 1.0 * NM


def rdp_indices(x: FloatArray, y: FloatArray, tolerance: float) -> IntArray:
    """Indices of the vertices RDP keeps from the polyline x, y [m] at ``tolerance`` [m]."""
    simple = LineString(np.column_stack([x, y])).simplify(tolerance, preserve_topology=False)
    kept = np.asarray(simple.coords)
    # The kept vertices are copies of original ones: find each, in order.
    d = np.hypot(x[None, :] - kept[:, :1], y[None, :] - kept[:, 1:2])
    idx = np.unique(np.argmin(d, axis=1))
    return np.unique(np.concatenate(([0], idx, [x.size - 1]))).astype(np.intp)


def member_samples(
    tracks: PreparedTracks,
    members: IntArray,
    wx: FloatArray,
    wy: FloatArray,
    frac: FloatArray,
    search_fraction: float,
) -> tuple[FloatArray, FloatArray]:
    """Altitude [m] and ground speed [m/s] (W, M) of each member at its point nearest each
    waypoint, searched within ``search_fraction`` of the path around the waypoint's fraction.
    Members are taken a chunk at a time (the (W, M, L) distances stay ~40 MB)."""
    n_points = tracks.features.shape[1]
    step = max(1, 5_000_000 // max(wx.size * n_points, 1))
    alt, gs = [], []
    for s in range(0, members.size, step):
        a, g = _member_samples_chunk(tracks, members[s : s + step], wx, wy, frac, search_fraction)
        alt.append(a)
        gs.append(g)
    return np.concatenate(alt, axis=1), np.concatenate(gs, axis=1)


def _member_samples_chunk(
    tracks: PreparedTracks,
    members: IntArray,
    wx: FloatArray,
    wy: FloatArray,
    frac: FloatArray,
    search_fraction: float,
) -> tuple[FloatArray, FloatArray]:
    f = tracks.features[members]  # (M, L, 3)
    n_points = f.shape[1]
    own = np.linspace(0.0, 1.0, n_points)
    d = np.hypot(f[None, :, :, 0] - wx[:, None, None], f[None, :, :, 1] - wy[:, None, None])
    far = np.abs(own[None, None, :] - frac[:, None, None]) > search_fraction
    d = np.where(far, np.inf, d)
    j = np.argmin(d, axis=2)  # (W, M)
    m = np.arange(members.size)[None, :]
    return f[m, j, 2], tracks.groundspeed[members][m, j]


def _ranges(values: FloatArray, percentiles: tuple[float, float]) -> list[Range]:
    """Robust range per row of ``values`` (W, M): the lower/higher order statistics at the
    percentiles (not interpolated, so that with few members the extremes stay inside and the
    coverage is at least the span) and the median; one percentile call for all rows."""
    lo = np.percentile(values, percentiles[0], axis=1, method="lower")
    hi = np.percentile(values, percentiles[1], axis=1, method="higher")
    med = np.median(values, axis=1)
    return [Range(float(a), float(m), float(b)) for a, m, b in zip(lo, med, hi, strict=True)]


def speed_profile(
    tracks: PreparedTracks,
    members: IntArray,
    wx: FloatArray,
    wy: FloatArray,
    dtg: FloatArray,
    n_points: int,
    search_fraction: float = 0.25,
    start_tolerance: float = 1.0 * NM,
) -> SpeedProfile:
    """Nominal profile of a path (Ma §4.3, Table 2): members' median time to go and ground speed.

    ``wx, wy`` [m] are the path's waypoints in the local plane and ``dtg`` [m] their distance to
    go. Every member point is projected onto the path (:mod:`radar_analysis.along_path`); at
    ``n_points`` distances to go from the path's length to 0, ``time_to_go`` [s] is the median
    over the members of their own time to go from there to the path's end and ``groundspeed``
    [m/s] the median of their ground speeds there. A member does not vote farther out than its
    start (+ ``start_tolerance`` [m], :func:`~radar_analysis.along_path.member_time_to_go`).

    The time is the median of the members' times, not the integral of the median speed: it
    keeps the track miles the flow really flew beyond the representative's geometry (vectors,
    path stretching), which the integral along the medoid's shorter path leaves out, and it is
    the predictor an AMAN compares with (the flow's median time from a point). It is made
    non-decreasing with the distance (a running maximum from the end): the set of voters
    changes where members begin, and a time to go must not shrink farther out.
    """
    grid = np.linspace(float(dtg[0]), 0.0, n_points)
    f = tracks.features[members]
    proj = project_distance_to_go(f[:, :, 0], f[:, :, 1], wx, wy, dtg, search_fraction)
    ttg, gs = member_time_to_go(
        proj, tracks.time[members], tracks.groundspeed[members], grid, start_tolerance
    )
    voted = np.isfinite(ttg).any(axis=0)
    # The medoid is a member and starts at the path's first point, so every grid point has a
    # vote unless snapping moved the entry; fill such a gap from the nearest voted point.
    first = int(np.argmax(voted))
    ttg_med = np.full(n_points, np.nan)
    gs_med = np.full(n_points, np.nan)
    ttg_med[voted] = nanmedian_columns(ttg[:, voted])
    gs_med[voted] = nanmedian_columns(gs[:, voted])
    gs_med[:first] = gs_med[first]
    gs_med = np.maximum(gs_med, 1.0)  # a zero speed is a stalled track, not a profile
    ttg_med[:first] = ttg_med[first] + (grid[:first] - grid[first]) / gs_med[first]
    ttg_med[-1] = 0.0
    ttg_med = np.maximum.accumulate(ttg_med[::-1])[::-1].copy()
    return SpeedProfile(distance_to_go=grid, groundspeed=gs_med, time_to_go=ttg_med)


def extract_path(
    path_id: str,
    tracks: PreparedTracks,
    members: IntArray,
    medoid_index: int,
    fixes: FixTable | None,
    params: ExtractionParams,
) -> ApproachPath:
    """The approach path of one cluster (members: indices into ``tracks``)."""
    proj = tracks.projection
    rep = tracks.features[medoid_index]
    idx = rdp_indices(rep[:, 0], rep[:, 1], params.rdp_tolerance)
    wx, wy = rep[idx, 0].copy(), rep[idx, 1].copy()
    names: list[str | None] = [None] * idx.size
    if fixes is not None and fixes.names:
        lat_c, lon_c = proj.lat0, proj.lon0
        for k, hit in enumerate(
            fixes.near(lat_c, lon_c).nearest(proj, wx, wy, params.snap_tolerance)
        ):
            # The ends stay where the tracks really begin and end (the radius crossing, the
            # last surveillance point): snapping them would change the path's length.
            if hit is not None and 0 < k < idx.size - 1:
                names[k] = hit[0]
                fx, fy = proj.to_xy(np.array([hit[1]]), np.array([hit[2]]))
                wx[k], wy[k] = fx[0], fy[0]
    # Two neighbours snapped to one fix would make a zero-length leg: keep the first.
    keep = np.ones(idx.size, dtype=bool)
    for k in range(1, idx.size):
        if names[k] is not None and names[k] == names[k - 1]:
            keep[k] = False
    wx, wy, idx = wx[keep], wy[keep], idx[keep]
    names = [n for n, k in zip(names, keep, strict=True) if k]
    s = arc_length(wx, wy)
    distance = float(s[-1])
    dtg = distance - s
    frac = idx / (rep.shape[0] - 1)
    alt, gs = member_samples(tracks, members, wx, wy, frac, params.search_fraction)
    lat, lon = proj.to_latlon(wx, wy)
    alt_r, gs_r = _ranges(alt, params.percentiles), _ranges(gs, params.percentiles)
    waypoints = tuple(
        PathWaypoint(
            lat=float(lat[k]),
            lon=float(lon[k]),
            altitude=alt_r[k],
            groundspeed=gs_r[k],
            distance_to_go=float(dtg[k]),
            name=names[k],
        )
        for k in range(wx.size)
    )
    profile = speed_profile(
        tracks, members, wx, wy, dtg, rep.shape[0], params.search_fraction, params.start_tolerance
    )
    return ApproachPath(
        id=path_id,
        waypoints=waypoints,
        distance=distance,
        nominal_time=float(profile.time_to_go[0]),
        n_tracks=int(members.size),
        speed_profile=profile,
        member_ids=tuple(tracks.ids[i] for i in members),
    )
