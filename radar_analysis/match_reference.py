"""The per-candidate reference of :func:`radar_analysis.match.match_track` (the code it
replaced, kept unchanged): each candidate's state and conditioned time computed on its own,
one NumPy call per scalar. tests/radar_analysis/test_match_reference.py compares the two
(and the predictions built on them) on real cut tracks.
"""

from __future__ import annotations

import numpy as np

from planner.atmosphere import tas_to_cas
from planner.paths import ApproachPath, PathLibrary
from planner.units import NM
from radar_analysis.dtw import open_end_distance
from radar_analysis.errors import EmptyLibraryError, RadarAnalysisError
from radar_analysis.match import (
    FloatArray,
    MatchCandidate,
    MatchResult,
    _join,
    _project_end,
    _references,
    nominal_time_to_go,
    result_of,
    time_model_of,
)
from radar_analysis.prepare import LocalProjection, arc_length, resample_along
from radar_analysis.time_to_go import (
    TimeToGoModel,
    conditioned_time,
    nominal_groundspeed,
    path_altitude,
    speed_ratio,
)


def _state(
    path: ApproachPath,
    dtg: float,
    qx: FloatArray,
    qy: FloatArray,
    altitude: FloatArray,
    time: FloatArray | None,
    groundspeed: FloatArray | None,
    model: TimeToGoModel,
) -> tuple[float, float]:
    """Speed ratio (flight over flow) and altitude excess [m] of the flight at ``dtg`` [m].

    The ratio is of calibrated airspeeds (ground speeds taken as true airspeeds): over the
    track's last ``model.speed_window`` seconds (its own positions and times, so a derived
    ground speed's noise does not enter), else from the last ground speed, else 1.
    """
    profile = path.speed_profile
    h_path = path_altitude(path, np.array(dtg))
    dh = float(altitude[-1] - h_path)
    if profile is None:
        return 1.0, dh
    if time is not None and time.size == qx.size:
        j0 = int(np.searchsorted(time, time[-1] - model.speed_window, side="left"))
        j0 = min(j0, qx.size - 2)
        flown = float(arc_length(qx[j0:], qy[j0:])[-1])
        rho = speed_ratio(
            profile,
            np.array(dtg),
            np.array(flown),
            np.array(time[-1] - time[j0]),
            model.ratio_limits,
            np.array(altitude[-1]),
            h_path,
        )
        return float(rho), dh
    if groundspeed is not None and groundspeed.size and np.isfinite(groundspeed[-1]):
        v = nominal_groundspeed(profile, np.array(dtg))
        # Calibrated airspeeds (ISA), as in speed_ratio: the altitude's share of the deficit.
        cas = tas_to_cas(np.array([groundspeed[-1], v]), np.array([altitude[-1], h_path]))
        return float(np.clip(cas[0] / max(float(cas[1]), 1.0), *model.ratio_limits)), dh
    return 1.0, dh


def match_track_reference(
    library: PathLibrary,
    lat: FloatArray,
    lon: FloatArray,
    altitude: FloatArray,
    center: tuple[float, float],
    n_points: int = 100,
    time: FloatArray | None = None,
    groundspeed: FloatArray | None = None,
    model: TimeToGoModel | None = None,
    off_path: float = 10.0 * NM,
) -> MatchResult:
    """Match a partial track (lat, lon [deg], altitude [m], in time order) to the library.

    ``center`` (lat, lon) [deg] is the airport the library's plane is centred on. Each path is
    densified to ``n_points``; the track is resampled at the same spacing and compared with
    open-end DTW. Leading track points farther from the airport than the path's farthest point
    (+2 NM) are ignored for that path, since the path starts where the learnt tracks entered.

    ``time`` [s] (per point) or else ``groundspeed`` [m/s] give the flight's speed for the
    conditioned ``time_to_go``; ``model`` defaults to the library's learnt one
    (:func:`radar_analysis.time_to_go.fit_time_model`, stored by ``build_path_library``). A
    flight more than ``off_path`` [m] from a path at its matched point joins that path by the
    shortest way (:func:`_join`).
    """
    if not library.paths:
        raise EmptyLibraryError("the path library has no paths", loc=("path_library_id",))
    if lat.size < 2:
        raise RadarAnalysisError("a track to match needs at least two points", loc=("points",))
    tm = time_model_of(library, model)
    proj = LocalProjection(*center)
    qx, qy = proj.to_xy(lat, lon)
    r = np.hypot(qx, qy)
    cands: list[MatchCandidate] = []
    for path, ref in zip(library.paths, _references(library, center, n_points), strict=True):
        rmax = ref.rmax + 2.0 * NM
        outside = np.flatnonzero(r > rmax)
        first = int(outside[-1]) + 1 if outside.size else 0
        if qx.size - first < 2:
            first = qx.size - 2
        sx, sy, sa = qx[first:], qy[first:], altitude[first:]
        qlen = float(arc_length(sx, sy)[-1])
        n_q = int(np.clip(round(qlen / max(ref.spacing, 1.0)) + 1, 2, 4 * n_points))
        rx, ry, (ra,), _ = resample_along(sx, sy, (sa,), n_q)
        m = open_end_distance(np.column_stack([rx, ry, ra]), ref.xyz)
        last = np.array([sx[-1], sy[-1]])
        dtg = _project_end(ref, last, m.end_index, max(3, n_points // 10))
        dtg = _join(ref, last, dtg, off_path)
        # Never closer along the path than in a straight line to its end: where the open-end
        # DTW ends too far on (a track turning onto final across the path's last turn), the
        # projection near its end index put flights 6 NM out at the path's end (ESGG day).
        dtg = max(dtg, float(np.hypot(*(last - ref.xyz[-1, :2]))))
        nominal = nominal_time_to_go(path, dtg)
        rho, dh = _state(path, dtg, qx, qy, altitude, time, groundspeed, tm)
        conditioned = (
            nominal
            if path.speed_profile is None
            else float(
                conditioned_time(
                    path.speed_profile,
                    np.array(dtg),
                    np.array(rho),
                    np.array(dh),
                    tm.speed_decay,
                    tm.altitude_time,
                )[0]
            )
        )
        cands.append(
            MatchCandidate(
                path_id=path.id,
                distance=m.distance / np.sqrt(n_q),
                distance_to_go=dtg,
                nominal_time_to_go=nominal,
                time_to_go=conditioned,
                speed_ratio=rho,
                altitude_excess=dh,
            )
        )
    return result_of(cands)
