"""Matching a live flight's partial track to a path library (open-end DTW).

The track so far is compared with the beginning of each path by open-end DTW (the warping path
ends at the track's last point anywhere along the path), so a flight 40 NM out is matched to the
first part of its flow, not to the whole path. The best path gives the distance to go (the last
point projected onto the path near the DTW end index) and the nominal time to go along that path's
speed profile (Ma §4.3: the nominal speed profile time).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from planner.paths import ApproachPath, PathLibrary
from radar_analysis.dtw import open_end_distance
from radar_analysis.errors import EmptyLibraryError, RadarAnalysisError
from radar_analysis.prepare import LocalProjection, arc_length, resample_along

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class MatchCandidate:
    """One path's match: ``distance`` [m] RMS DTW distance per query point, ``distance_to_go``
    [m] along the path from the matched point, ``nominal_time_to_go`` [s]."""

    path_id: str
    distance: float
    distance_to_go: float
    nominal_time_to_go: float


@dataclass(frozen=True)
class MatchResult:
    """The best candidate's fields and every candidate, best first."""

    path_id: str
    distance: float
    distance_to_go: float
    nominal_time_to_go: float
    candidates: tuple[MatchCandidate, ...]


@dataclass(frozen=True)
class _Reference:
    path: ApproachPath
    xyz: FloatArray  # (m, 3) densified path [m]
    dtg: FloatArray  # (m,) distance to go [m]
    spacing: float  # [m]


def _reference(path: ApproachPath, proj: LocalProjection, n_points: int) -> _Reference:
    x, y = proj.to_xy(path.lat, path.lon)
    alt = np.array([w.altitude.median for w in path.waypoints])
    rx, ry, (ralt,), length = resample_along(x, y, (alt,), n_points)
    dtg = length - arc_length(rx, ry)
    return _Reference(path, np.column_stack([rx, ry, ralt]), dtg, length / (n_points - 1))


def nominal_time_to_go(path: ApproachPath, distance_to_go: float) -> float:
    """Time to go [s] from ``distance_to_go`` [m] on the path's nominal speed profile.

    A path without a profile (hand-made) is flown at its mean nominal speed.
    """
    if path.speed_profile is not None:
        return float(path.speed_profile.time_to_go_at(distance_to_go))
    return path.nominal_time * distance_to_go / path.distance if path.distance > 0 else 0.0


def _project_end(ref: _Reference, point: FloatArray, j: int, half_width: int) -> float:
    """Distance to go [m] of ``point`` (x, y) projected on the reference segments near ``j``."""
    lo, hi = max(0, j - half_width), min(ref.xyz.shape[0] - 1, j + half_width)
    a = ref.xyz[lo:hi, :2]
    b = ref.xyz[lo + 1 : hi + 1, :2]
    ab = b - a
    seg2 = np.maximum((ab**2).sum(axis=1), 1e-9)
    t = np.clip(((point[None, :] - a) * ab).sum(axis=1) / seg2, 0.0, 1.0)
    foot = a + t[:, None] * ab
    k = int(np.argmin(np.hypot(*(foot - point[None, :]).T)))
    return float(ref.dtg[lo + k] - t[k] * (ref.dtg[lo + k] - ref.dtg[lo + k + 1]))


def match_track(
    library: PathLibrary,
    lat: FloatArray,
    lon: FloatArray,
    altitude: FloatArray,
    center: tuple[float, float],
    n_points: int = 100,
) -> MatchResult:
    """Match a partial track (lat, lon [deg], altitude [m], in time order) to the library.

    ``center`` (lat, lon) [deg] is the airport the library's plane is centred on. Each path is
    densified to ``n_points``; the track is resampled at the same spacing and compared with
    open-end DTW. Leading track points farther from the airport than the path's farthest point
    (+2 NM) are ignored for that path, since the path starts where the learnt tracks entered.
    """
    if not library.paths:
        raise EmptyLibraryError("the path library has no paths", loc=("path_library_id",))
    if lat.size < 2:
        raise RadarAnalysisError("a track to match needs at least two points", loc=("points",))
    proj = LocalProjection(*center)
    qx, qy = proj.to_xy(lat, lon)
    r = np.hypot(qx, qy)
    cands: list[MatchCandidate] = []
    for path in library.paths:
        ref = _reference(path, proj, n_points)
        rmax = float(np.hypot(ref.xyz[:, 0], ref.xyz[:, 1]).max()) + 2.0 * 1852.0
        outside = np.flatnonzero(r > rmax)
        first = int(outside[-1]) + 1 if outside.size else 0
        if qx.size - first < 2:
            first = qx.size - 2
        sx, sy, sa = qx[first:], qy[first:], altitude[first:]
        qlen = float(arc_length(sx, sy)[-1])
        n_q = int(np.clip(round(qlen / max(ref.spacing, 1.0)) + 1, 2, 4 * n_points))
        rx, ry, (ra,), _ = resample_along(sx, sy, (sa,), n_q)
        m = open_end_distance(np.column_stack([rx, ry, ra]), ref.xyz)
        dtg = _project_end(ref, np.array([sx[-1], sy[-1]]), m.end_index, max(3, n_points // 10))
        cands.append(
            MatchCandidate(
                path_id=path.id,
                distance=m.distance / np.sqrt(n_q),
                distance_to_go=dtg,
                nominal_time_to_go=nominal_time_to_go(path, dtg),
            )
        )
    cands.sort(key=lambda c: c.distance)
    best = cands[0]
    return MatchResult(
        best.path_id, best.distance, best.distance_to_go, best.nominal_time_to_go, tuple(cands)
    )
