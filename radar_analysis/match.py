"""Matching a live flight's partial track to a path library (open-end DTW).

The track so far is compared with the beginning of each path by open-end DTW (the warping path
ends at the track's last point anywhere along the path), so a flight 40 NM out is matched to the
first part of its flow, not to the whole path. The best path gives the distance to go (the last
point projected onto the path near the DTW end index; a flight still short of the path's entry
adds its distance to the entry), the nominal time to go on that path's profile (Ma §4.3: the
nominal speed profile time; the members' median time from there) and the time to go conditioned
on the flight's own speed and altitude (:mod:`radar_analysis.time_to_go`).
"""

from __future__ import annotations

from collections import OrderedDict
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from planner.atmosphere import tas_to_cas
from planner.paths import ApproachPath, PathLibrary
from planner.units import NM
from radar_analysis.along_path import project_point_distance_to_go
from radar_analysis.dtw import open_end_distance
from radar_analysis.errors import EmptyLibraryError, RadarAnalysisError
from radar_analysis.prepare import LocalProjection, arc_length, resample_along
from radar_analysis.time_to_go import (
    TimeToGoModel,
    nominal_time,
)

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class MatchCandidate:
    """One path's match: ``distance`` [m] RMS DTW distance per query point, ``distance_to_go``
    [m] along the path from the matched point, ``nominal_time_to_go`` [s] on the path's profile,
    ``time_to_go`` [s] conditioned on the flight's state, with its ``speed_ratio`` (flight over
    flow, 1 when the track has no times) and ``altitude_excess`` [m] over the path's median."""

    path_id: str
    distance: float
    distance_to_go: float
    nominal_time_to_go: float
    time_to_go: float = float("nan")
    speed_ratio: float = 1.0
    altitude_excess: float = 0.0


@dataclass(frozen=True)
class MatchResult:
    """The best candidate's fields and every candidate, best first."""

    path_id: str
    distance: float
    distance_to_go: float
    nominal_time_to_go: float
    candidates: tuple[MatchCandidate, ...]
    time_to_go: float = float("nan")
    speed_ratio: float = 1.0
    altitude_excess: float = 0.0


@dataclass(frozen=True)
class _Reference:
    path: ApproachPath
    xyz: FloatArray  # (m, 3) densified path [m]
    dtg: FloatArray  # (m,) distance to go [m]
    spacing: float  # [m]
    rmax: float  # farthest point from the plane's centre [m]
    # the path's waypoints' distance to go [m] and median altitude [m], increasing distance
    # (path_altitude's interpolation table), made once per path rather than at every match
    wdtg_up: FloatArray
    walt_up: FloatArray


def _reference(path: ApproachPath, proj: LocalProjection, n_points: int) -> _Reference:
    x, y = proj.to_xy(path.lat, path.lon)
    alt = np.array([w.altitude.median for w in path.waypoints])
    rx, ry, (ralt,), length = resample_along(x, y, (alt,), n_points)
    dtg = length - arc_length(rx, ry)
    rmax = float(np.hypot(rx, ry).max())
    wdtg = np.array([w.distance_to_go for w in path.waypoints])
    return _Reference(
        path,
        np.column_stack([rx, ry, ralt]),
        dtg,
        length / (n_points - 1),
        rmax,
        np.ascontiguousarray(wdtg[::-1]),
        np.ascontiguousarray(alt[::-1]),
    )


#: Densified paths by the identity of the path (kept alive here, so an id is never reused
#: while cached), with the plane centre and density they were made for: a live feed matches
#: every flight every few seconds against the same paths (a library restricted to the
#: runways in use is a new library of the same path objects).
_REFERENCES: OrderedDict[int, tuple[ApproachPath, tuple[float, float], int, _Reference]] = (
    OrderedDict()
)
_REFERENCES_MAX = 512


def _references(
    library: PathLibrary, center: tuple[float, float], n_points: int
) -> list[_Reference]:
    """The library's paths densified to ``n_points`` in the plane centred on ``center``."""
    out = []
    proj: LocalProjection | None = None
    for path in library.paths:
        hit = _REFERENCES.get(id(path))
        if hit is not None and hit[0] is path and hit[1] == center and hit[2] == n_points:
            _REFERENCES.move_to_end(id(path))
            out.append(hit[3])
            continue
        proj = proj or LocalProjection(*center)
        ref = _reference(path, proj, n_points)
        _REFERENCES[id(path)] = (path, center, n_points, ref)
        out.append(ref)
    while len(_REFERENCES) > _REFERENCES_MAX:
        _REFERENCES.popitem(last=False)
    return out


def nominal_time_to_go(path: ApproachPath, distance_to_go: float) -> float:
    """Time to go [s] from ``distance_to_go`` [m] on the path's nominal profile (Ma §4.3).

    Beyond the path's entry the extra distance is flown at the entry's nominal ground speed. A
    path without a profile (hand-made) is flown at its mean nominal speed.
    """
    if path.speed_profile is not None:
        return float(nominal_time(path.speed_profile, np.array(distance_to_go)))
    return path.nominal_time * distance_to_go / path.distance if path.distance > 0 else 0.0


def _project_end(ref: _Reference, point: FloatArray, j: int, half_width: int) -> float:
    """Distance to go [m] of ``point`` (x, y) projected on the reference segments near ``j``.

    The path's first segment is extended backwards (and its last forwards) when they are in
    reach: a flight before the entry is that much farther out than the path's length.
    """
    last = ref.xyz.shape[0] - 1
    lo, hi = max(0, j - half_width), min(last, j + half_width)
    d = project_point_distance_to_go(
        float(point[0]),
        float(point[1]),
        ref.xyz[lo : hi + 1, 0],
        ref.xyz[lo : hi + 1, 1],
        ref.dtg[lo : hi + 1],
        extend=(lo == 0, hi == last),
    )
    return max(d, 0.0)


def _join(ref: _Reference, point: FloatArray, dtg: float, beyond: float) -> float:
    """Distance to go [m] of a flight off its path: if ``point`` (x, y) lies more than
    ``beyond`` [m] from the path at its projected ``dtg`` [m], the shortest way to join the path
    and follow it, ``min_j |point - path_j| + dtg_j``; else ``dtg`` unchanged.

    A flight that matches no flow well (an outlier's route, a vector far off the flow) would
    otherwise be put wherever the DTW happened to end, possibly at the far end of a long path.
    """
    xy = ref.xyz[:, :2]
    if dtg <= ref.dtg[0]:
        foot = np.array(
            [np.interp(dtg, ref.dtg[::-1], xy[::-1, 0]), np.interp(dtg, ref.dtg[::-1], xy[::-1, 1])]
        )
    else:  # on the first segment's extension before the entry
        u = xy[0] - xy[1]
        foot = xy[0] + u / max(float(np.hypot(*u)), 1e-9) * (dtg - ref.dtg[0])
    if float(np.hypot(*(point - foot))) <= beyond:
        return dtg
    return float(np.min(np.hypot(*(xy - point[None, :]).T) + ref.dtg))


def time_model_of(library: PathLibrary, model: TimeToGoModel | None = None) -> TimeToGoModel:
    """The given model, else the library's learnt one (``clustering["time_model"]``), else the
    default."""
    if model is not None:
        return model
    stored = library.clustering.get("time_model")
    return TimeToGoModel.from_dict(stored) if isinstance(stored, dict) else TimeToGoModel()


def match_track(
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
    refs = _references(library, center, n_points)
    dists = np.empty(len(refs))
    dtgs = np.empty(len(refs))
    # the resampled query by (first point kept, number of points): paths of similar extent
    # and density share it
    queries: dict[tuple[int, int], FloatArray] = {}
    # the track from its first point kept: (length [m], its points without repeated
    # positions, their arc length) as resample_along takes them, once per first point
    parts: dict[int, tuple[float, FloatArray, FloatArray, FloatArray, FloatArray]] = {}
    for i, ref in enumerate(refs):
        rmax = ref.rmax + 2.0 * NM
        outside = np.flatnonzero(r > rmax)
        first = int(outside[-1]) + 1 if outside.size else 0
        if qx.size - first < 2:
            first = qx.size - 2
        sx, sy = qx[first:], qy[first:]
        part = parts.get(first)
        if part is None:
            keep = np.concatenate(([True], np.hypot(np.diff(sx), np.diff(sy)) > 0.0))
            kx, ky = sx[keep], sy[keep]
            part = parts[first] = (
                float(arc_length(sx, sy)[-1]),
                kx,
                ky,
                altitude[first:][keep],
                arc_length(kx, ky),
            )
        qlen, kx, ky, ka, ks = part
        n_q = min(max(round(qlen / max(ref.spacing, 1.0)) + 1, 2), 4 * n_points)
        q = queries.get((first, n_q))
        if q is None:
            # resample_along's resampling, from the cached arc length
            grid = np.linspace(0.0, ks[-1], n_q)
            q = queries[(first, n_q)] = np.column_stack(
                [np.interp(grid, ks, kx), np.interp(grid, ks, ky), np.interp(grid, ks, ka)]
            )
        m = open_end_distance(q, ref.xyz)
        last = np.array([sx[-1], sy[-1]])
        dtg = _project_end(ref, last, m.end_index, max(3, n_points // 10))
        dtg = _join(ref, last, dtg, off_path)
        # Never closer along the path than in a straight line to its end: where the open-end
        # DTW ends too far on (a track turning onto final across the path's last turn), the
        # projection near its end index put flights 6 NM out at the path's end (ESGG day).
        dtgs[i] = max(dtg, float(np.hypot(*(last - ref.xyz[-1, :2]))))
        dists[i] = m.distance / np.sqrt(n_q)
    nominal, conditioned, rho, dh = _states(refs, dtgs, qx, qy, altitude, time, groundspeed, tm)
    cands = [
        MatchCandidate(
            path_id=ref.path.id,
            distance=float(dists[i]),
            distance_to_go=float(dtgs[i]),
            nominal_time_to_go=float(nominal[i]),
            time_to_go=float(conditioned[i]),
            speed_ratio=float(rho[i]),
            altitude_excess=float(dh[i]),
        )
        for i, ref in enumerate(refs)
    ]
    return result_of(cands)


def result_of(cands: list[MatchCandidate]) -> MatchResult:
    """The match of the candidates: the nearest one's (smallest DTW distance) figures, with
    every candidate, nearest first."""
    cands.sort(key=lambda c: c.distance)
    best = cands[0]
    return MatchResult(
        path_id=best.path_id,
        distance=best.distance,
        distance_to_go=best.distance_to_go,
        nominal_time_to_go=best.nominal_time_to_go,
        candidates=tuple(cands),
        time_to_go=best.time_to_go,
        speed_ratio=best.speed_ratio,
        altitude_excess=best.altitude_excess,
    )


#: Fractions along the speed window's stretch and the conditioned time's legs (as in
#: radar_analysis.time_to_go.speed_ratio and conditioned_time, n_legs = 64).
_U_WINDOW = np.linspace(0.0, 1.0, 9)
_U_LEGS = np.linspace(0.0, 1.0, 65)
_U_SUM = _U_LEGS[:-1] + _U_LEGS[1:]


def _states(
    refs: list[_Reference],
    dtg: FloatArray,
    qx: FloatArray,
    qy: FloatArray,
    altitude: FloatArray,
    time: FloatArray | None,
    groundspeed: FloatArray | None,
    model: TimeToGoModel,
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """Nominal and conditioned time to go [s], speed ratio and altitude excess [m] of the
    flight at ``dtg`` [m] on each reference's path, all candidates at once.

    The same computation as, per candidate, :func:`nominal_time_to_go`,
    :func:`radar_analysis.time_to_go.speed_ratio` and ``conditioned_time`` (the per-candidate
    reference: radar_analysis.match_reference): the ratio is of calibrated airspeeds (ground
    speeds taken as true airspeeds) over the track's last ``model.speed_window`` seconds (its
    own positions and times, so a derived ground speed's noise does not enter), else from the
    last ground speed, else 1. Batched because a live feed predicts every flight every few
    seconds: one call per quantity instead of one per candidate and scalar.
    """
    k = len(refs)
    h_path = np.array([np.interp(dtg[i], r.wdtg_up, r.walt_up) for i, r in enumerate(refs)])
    dh = altitude[-1] - h_path
    rho = np.ones(k)
    nominal = np.empty(k)
    conditioned = np.empty(k)
    prof = [i for i, r in enumerate(refs) if r.path.speed_profile is not None]
    for i, r in enumerate(refs):
        if r.path.speed_profile is None:
            nominal[i] = conditioned[i] = nominal_time_to_go(r.path, float(dtg[i]))
    if not prof:
        return nominal, conditioned, rho, dh
    profiles = [refs[i].path.speed_profile for i in prof]
    d = dtg[prof]
    hp = h_path[prof]
    if time is not None and time.size == qx.size:
        j0 = int(np.searchsorted(time, time[-1] - model.speed_window, side="left"))
        j0 = min(j0, qx.size - 2)
        flown = float(arc_length(qx[j0:], qy[j0:])[-1])
        elapsed = float(time[-1] - time[j0])
        s = d[:, None] + flown * _U_WINDOW
        gs = np.stack(
            [
                np.interp(s[j], p.distance_to_go[::-1], p.groundspeed[::-1])
                for j, p in enumerate(profiles)
                if p is not None
            ]
        )
        t_nom = flown * np.trapezoid(1.0 / np.maximum(gs, 1.0), _U_WINDOW, axis=-1)
        ok = (elapsed > 1.0) & (t_nom > 0.0)
        v_flight = tas_to_cas(flown / (elapsed if elapsed > 1.0 else 1.0), altitude[-1])
        v_flow = tas_to_cas(flown / np.where(ok, t_nom, 1.0), hp)
        ratio = np.where(ok, v_flight / np.maximum(v_flow, 1e-9), 1.0)
        rho[prof] = np.clip(ratio, *model.ratio_limits)
    elif groundspeed is not None and groundspeed.size and np.isfinite(groundspeed[-1]):
        v = np.array(
            [
                np.interp(d[j], p.distance_to_go[::-1], p.groundspeed[::-1])
                for j, p in enumerate(profiles)
                if p is not None
            ]
        )
        # Calibrated airspeeds (ISA), as in speed_ratio: the altitude's share of the deficit.
        v_flight = tas_to_cas(groundspeed[-1], altitude[-1])
        rho[prof] = np.clip(v_flight / np.maximum(tas_to_cas(v, hp), 1.0), *model.ratio_limits)
    # The conditioned nominal (radar_analysis.time_to_go module doc) over 64 equal legs; its
    # first column is the nominal time to go from the flight.
    t_legs = np.stack(
        [nominal_time(p, d[j] * (1.0 - _U_LEGS)) for j, p in enumerate(profiles) if p is not None]
    )
    nominal[prof] = t_legs[:, 0]
    leg = t_legs[:, :-1] - t_legs[:, 1:]
    if model.speed_decay > 0.0:
        s_mid = d[:, None] * 0.5 * _U_SUM
        leg = leg / (1.0 + (rho[prof][:, None] - 1.0) * np.exp(-s_mid / model.speed_decay))
    conditioned[prof] = np.maximum(leg.sum(axis=1) + model.altitude_time * dh[prof], 0.0)
    return nominal, conditioned, rho, dh
