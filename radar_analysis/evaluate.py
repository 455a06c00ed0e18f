"""Evaluation protocol of the time-to-go predictors (issue 12, acceptance 3).

Flights are grouped in ``k`` folds of consecutive landing times (blocked cross-validation: each
fold is predicted by a library learnt from the other folds' arrivals only, so no flight's own
points and no flight of the same stretch of time inform its prediction), or, with
``split="time"``, the earlier ``train_fraction`` of the arrivals is learnt and the later part
predicted. For every predicted flight and horizon ``H`` (100 / 60 / 40 / 20 NM) its track so far
is cut at its first point within ``H`` of its landing threshold (a flight whose track starts
inside ``H`` is not predicted there: "where tracks reach"), and three predictors give the time
to go to the end of its track (the threshold for data that reach the runway; for a data set cut
on final, its end on final, so that the final leg every predictor would add equally is left
out):

- ``flow_median``: the median, over the training members of the path the flight is matched to,
  of their time from their own first point within ``H`` of the threshold to their end;
- ``nominal``: today's conditioned nominal (the match's ``time_to_go``,
  :mod:`radar_analysis.time_to_go`);
- ``learnt``: the learnt quantile model's P50 (:mod:`radar_analysis.eta_model`), with its
  P10..P90 interval.

Matching is conditioned on the flight's landing runway as the runway in use. The learnt model's
traffic-load feature is what the live schedule would know at that moment (:func:`traffic_load`):
the other arrivals already in contact (inside the radius, not landed), each at its own predicted
landing time from its track so far (the fold's library), never their real landing times. Errors are
predicted minus actual [s]; per horizon the median |error|, rms, bias (mean), P90 |error| and the
80 % interval's coverage, on the flights where the flow median has a vote.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from planner.aerodromes import RunwayEnd, runway_end, runway_ends
from planner.paths import PathLibrary
from planner.units import NM
from planner.wind import WindProvider
from radar_analysis.build import BuildParams, fit_time_models, learn_per_runway
from radar_analysis.errors import ClusteringError, RadarAnalysisError
from radar_analysis.fixes import FixTable
from radar_analysis.io import TrackTable
from radar_analysis.landing import select_arrivals
from radar_analysis.predict import (
    TrackPoints,
    TrafficLoad,
    added_final_leg,
    library_runways,
    predict,
)
from radar_analysis.prepare import PreparedTracks, prepare_tracks
from radar_analysis.segment import Track, airport_position, segment_flights

FloatArray = NDArray[np.float64]
HORIZONS_NM: tuple[float, ...] = (100.0, 60.0, 40.0, 20.0)


@dataclass(frozen=True)
class FlightPrediction:
    """One flight at one horizon: the ``actual`` time to go [s] and each predictor's."""

    flight_id: str
    horizon_nm: float
    actual: float
    flow_median: float
    nominal: float
    learnt: float
    learnt_p10: float
    learnt_p90: float
    path_id: str


@dataclass(frozen=True)
class Scores:
    """Error statistics [s] of one predictor at one horizon (``coverage``: share of actual
    times inside the 80 % interval, NaN for a point predictor)."""

    n: int
    median_abs: float
    rms: float
    bias: float
    p90_abs: float
    coverage: float = float("nan")


def scores(err: FloatArray, inside: FloatArray | None = None) -> Scores:
    """Statistics of errors ``err`` [s] (and interval hits ``inside``)."""
    e = np.asarray(err, dtype=np.float64)
    e = e[np.isfinite(e)]
    if e.size == 0:
        nan = float("nan")
        return Scores(0, nan, nan, nan, nan)
    a = np.abs(e)
    cov = float(np.mean(inside)) if inside is not None and np.size(inside) else float("nan")
    return Scores(
        n=int(e.size),
        median_abs=float(np.median(a)),
        rms=float(np.sqrt(np.mean(e * e))),
        bias=float(np.mean(e)),
        p90_abs=float(np.percentile(a, 90)),
        coverage=cov,
    )


@dataclass(frozen=True)
class Dataset:
    """The arrivals of a track table, selected once: ``full`` uncut segments by id (for the
    tracks so far), ``prepared`` (cropped and resampled), each one's ``runway`` and landing
    ``end_time`` [s], in time order."""

    airport_icao: str
    full: dict[str, Track]
    prepared: PreparedTracks
    runway_of: dict[str, str]
    end_time: FloatArray


def arrivals(table: TrackTable, airport_icao: str, params: BuildParams) -> Dataset:
    """Select and prepare the arrivals as :func:`~radar_analysis.build.build_path_library`
    does, sorted by landing time."""
    airport = airport_position(airport_icao)
    segs = segment_flights(table, params.max_gap, params.min_points)
    landing = params.landing
    if landing.track_end is None:
        end = "final" if table.track_end == "final" else "runway"
        landing = replace(landing, track_end=end)  # type: ignore[arg-type]
    sel = select_arrivals(
        segs, airport, params.radius, landing, params.min_points, params.include_go_arounds
    )
    order = np.argsort([t.time[-1] for t in sel.arrivals], kind="stable")
    tracks = [sel.arrivals[i] for i in order]
    prepared = prepare_tracks(tracks, airport, params.resample_points)
    by_id = {s.id: s for s in segs}
    return Dataset(
        airport_icao=airport.icao,
        full={t.id: by_id[t.id] for t in tracks},
        prepared=prepared,
        runway_of={t.id: sel.runway_of[t.id] for t in tracks},
        end_time=np.array([t.time[-1] for t in tracks]),
    )


def _learn(
    data: Dataset,
    train: NDArray[np.intp],
    params: BuildParams,
    fixes: FixTable | None,
    wind: WindProvider | None,
) -> PathLibrary:
    sub = data.prepared.subset(train)
    rw = {k: data.runway_of[k] for k in sub.ids}
    lib, _, _ = learn_per_runway(sub, rw, data.airport_icao, params, fixes)
    airport = airport_position(data.airport_icao)
    clustering = {**lib.clustering, "airport_lat": airport.lat, "airport_lon": airport.lon}
    return fit_time_models(replace(lib, clustering=clustering), sub, rw, params, wind)


def _time_within(track: Track, lat: float, lon: float, radius: float) -> int | None:
    """Index of the track's first point within ``radius`` [m] of (lat, lon), None if the track
    starts inside it or never gets there."""
    from radar_analysis.segment import Airport, distance_from

    r = distance_from(Airport("", lat, lon, 0.0), track.lat, track.lon)
    inside = np.flatnonzero(r <= radius)
    if inside.size == 0 or inside[0] == 0:
        return None
    return int(inside[0])


def _flow_median(
    data: Dataset, members: Sequence[str], horizon: float, end_lat: float, end_lon: float
) -> float:
    times = []
    for m in members:
        t = data.full.get(m)
        if t is None:
            continue
        k = _time_within(t, end_lat, end_lon, horizon)
        if k is not None:
            times.append(t.time[-1] - t.time[k])
    return float(np.median(times)) if times else float("nan")


def _cut(track: Track, t_now: float) -> TrackPoints | None:
    """The track's points up to ``t_now`` [s] (None with fewer than two)."""
    k = int(np.searchsorted(track.time, t_now, side="right"))
    if k < 2:
        return None
    sl = slice(0, k)
    return TrackPoints(track.time[sl], track.lat[sl], track.lon[sl], track.altitude[sl])


def traffic_load(
    data: Dataset, lib: PathLibrary, own: str, t_now: float, ends: Sequence[RunwayEnd]
) -> TrafficLoad:
    """The live schedule's view at ``t_now`` [s] for flight ``own``: every other arrival in
    contact then (its first point inside the radius passed, not landed) at its predicted
    landing time (conditioned nominal to the path's end plus the final leg predict adds, from
    its track so far), counted per runway when due within 20 / 40 min (:class:`TrafficLoad`,
    as the service builds it from its schedule's ETAs)."""
    have = set(library_runways(lib))
    counts: dict[str, list[int]] = {r: [0, 0] for r in have}
    for j, fid in enumerate(data.prepared.ids):
        if fid == own or not (data.prepared.time[j, 0] <= t_now < data.end_time[j]):
            continue
        rwy = data.runway_of[fid]
        track = _cut(data.full[fid], t_now) if rwy in have else None
        if track is None:
            continue
        try:
            p = predict(lib, track, [rwy])
        except RadarAnalysisError:
            continue
        best = p.match.candidates[[c.path_id for c in p.match.candidates].index(p.path_id)]
        eta = t_now + best.time_to_go + added_final_leg(lib, lib.path(p.path_id), best, ends)
        for k, window in enumerate((1200.0, 2400.0)):
            if t_now <= eta <= t_now + window:
                counts[rwy][k] += 1
    return TrafficLoad({r: (c[0], c[1]) for r, c in counts.items()})


def folds(n: int, k: int) -> list[NDArray[np.intp]]:
    """``k`` blocks of consecutive indices 0..n-1 (time order)."""
    return [np.asarray(b, dtype=np.intp) for b in np.array_split(np.arange(n), k)]


def evaluate(
    data: Dataset,
    params: BuildParams,
    horizons_nm: Sequence[float] = HORIZONS_NM,
    split: Literal["folds", "time"] = "folds",
    k: int = 5,
    train_fraction: float = 0.7,
    fixes: FixTable | None = None,
    wind: WindProvider | None = None,
    train_share: float = 1.0,
    seed: int = 0,
) -> list[FlightPrediction]:
    """Predictions of every test flight at every horizon it reaches (module doc).

    ``train_share`` < 1 learns from a random share of each training set (learning curves)."""
    n = len(data.prepared)
    if split == "time":
        cut = round(train_fraction * n)
        splits = [(np.arange(cut), np.arange(cut, n))]
    else:
        blocks = folds(n, k)
        splits = [
            (np.concatenate([b for j, b in enumerate(blocks) if j != i]), blocks[i])
            for i in range(len(blocks))
        ]
    rng = np.random.default_rng(seed)
    ends = {e.ident: e for e in runway_ends(data.airport_icao)}
    out: list[FlightPrediction] = []
    for train, test in splits:
        if train_share < 1.0:
            m = max(round(train_share * train.size), params.min_cluster_size)
            train = np.sort(rng.choice(train, size=min(m, train.size), replace=False))
        try:
            lib = _learn(data, train.astype(np.intp), params, fixes, wind)
        except ClusteringError:
            continue
        have = {p.runway for p in lib.paths}
        for i in test:
            fid = data.prepared.ids[int(i)]
            rwy = data.runway_of[fid]
            if rwy not in have:
                continue
            t = data.full[fid]
            end = ends.get(rwy) or runway_end(data.airport_icao, rwy)
            for h in horizons_nm:
                kk = _time_within(t, end.lat, end.lon, h * NM)
                if kk is None or kk < 2:
                    continue
                sl = slice(0, kk + 1)
                track = TrackPoints(t.time[sl], t.lat[sl], t.lon[sl], t.altitude[sl])
                load = traffic_load(data, lib, fid, float(t.time[kk]), list(ends.values()))
                pred = predict(lib, track, [rwy], traffic_load=load, wind=wind)
                path = lib.path(pred.path_id)
                best = pred.match.candidates[
                    [c.path_id for c in pred.match.candidates].index(pred.path_id)
                ]
                leg = added_final_leg(lib, path, best, ends.values())
                out.append(
                    FlightPrediction(
                        flight_id=fid,
                        horizon_nm=h,
                        actual=float(t.time[-1] - t.time[kk]),
                        flow_median=_flow_median(data, path.member_ids, h * NM, end.lat, end.lon),
                        nominal=best.time_to_go,
                        learnt=pred.time_to_go.p50 - leg,
                        learnt_p10=pred.time_to_go.p10 - leg,
                        learnt_p90=pred.time_to_go.p90 - leg,
                        path_id=pred.path_id,
                    )
                )
    return out


def table(preds: Sequence[FlightPrediction], horizon_nm: float) -> dict[str, Scores]:
    """Scores of the three predictors at one horizon, on the flights where the flow median has
    a vote."""
    rows = [p for p in preds if p.horizon_nm == horizon_nm and np.isfinite(p.flow_median)]
    act = np.array([p.actual for p in rows])
    lo = np.array([p.learnt_p10 for p in rows])
    hi = np.array([p.learnt_p90 for p in rows])
    inside = ((act >= lo) & (act <= hi)).astype(np.float64) if rows else None
    return {
        "flow_median": scores(np.array([p.flow_median for p in rows]) - act),
        "nominal": scores(np.array([p.nominal for p in rows]) - act),
        "learnt": scores(np.array([p.learnt for p in rows]) - act, inside),
    }
