"""The whole learning pipeline: track table → arrivals landing here, per runway → prepared tracks
→ per-runway paths → time models.

Arrivals are the flights that land on a runway of the airport (:mod:`radar_analysis.landing`);
each runway's arrivals are clustered on their own (paths are learnt per landing runway, not per
runway direction: parallel runways get their own paths, since a flow's final differs by runway
and matching is conditioned on the runways in use), path ids run P1, P2, ... over the runways in
order, and every path carries its runway. The conditioned nominal's time model is fitted on all
paths together, then the learnt quantile model (:mod:`radar_analysis.eta_model`) on its residual.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from planner.aerodromes import SOURCE, RunwayEnd
from planner.paths import ApproachPath, PathLibrary
from planner.units import NM
from planner.wind import WindProvider
from radar_analysis.dtw import ProgressCallback
from radar_analysis.errors import ClusteringError, NoArrivalsError, RadarAnalysisError
from radar_analysis.estimator import PathLearner
from radar_analysis.eta_model import (
    VERSION as ETA_VERSION,
)
from radar_analysis.eta_model import (
    EtaParams,
    fit_eta_model,
    residual_quantiles,
    training_samples,
    weighted_quantile,
)
from radar_analysis.extract import ExtractionParams
from radar_analysis.fixes import FixTable, openap_fixes
from radar_analysis.io import TrackTable
from radar_analysis.landing import ArrivalSelection, LandingCriteria, select_arrivals
from radar_analysis.prepare import PreparedTracks, prepare_tracks
from radar_analysis.scale import DaskSession, ScaleParams
from radar_analysis.segment import airport_position, segment_flights
from radar_analysis.time_to_go import TimeToGoModel, fit_time_model


@dataclass(frozen=True)
class BuildParams:
    """Parameters of :func:`build_path_library`: ``radius`` [m] of the crop around the airport,
    ``max_gap`` [s] splitting flights, the clustering (per runway; ``n_clusters`` too) and
    extraction settings; ``landing`` the arrival-detection tolerances and where the data's
    tracks end (:class:`~radar_analysis.landing.LandingCriteria`); ``include_go_arounds`` learns
    from flagged go-arounds too; ``time_model`` conditions matched flights' time to go on their
    state and, with ``learn_time_model``, its decay and altitude term are learnt from the
    arrivals (``fit_time_model``); ``learn_eta_model`` fits the quantile model with ``eta``;
    ``scale`` when a runway's arrivals are clustered by sample–cluster–assign and on Dask
    (:mod:`radar_analysis.scale`)."""

    radius: float = 60.0 * NM
    n_clusters: int | None = None
    k_range: tuple[int, int] = (2, 12)
    min_cluster_size: int = 3
    min_cluster_silhouette: float = 0.5
    dtw_window_fraction: float | None = 0.1
    resample_points: int = 100
    max_gap: float = 300.0
    min_points: int = 10
    landing: LandingCriteria = field(default_factory=LandingCriteria)
    include_go_arounds: bool = False
    extraction: ExtractionParams = field(default_factory=ExtractionParams)
    snap_to_fixes: bool = True
    time_model: TimeToGoModel = field(default_factory=TimeToGoModel)
    learn_time_model: bool = True
    learn_eta_model: bool = True
    eta: EtaParams = field(default_factory=EtaParams)
    scale: ScaleParams = field(default_factory=ScaleParams)


@dataclass(frozen=True)
class BuildResult:
    """The library, the fitted estimator of the last runway, the arrivals it was learnt from
    (``prepared``, all runways) and each arrival's landing runway."""

    library: PathLibrary
    learner: PathLearner
    selection: ArrivalSelection
    prepared: PreparedTracks
    runway_of: dict[str, str]


def learn_library(
    prepared: PreparedTracks,
    airport_icao: str,
    params: BuildParams | None = None,
    runway: str | None = None,
    fixes: FixTable | None = None,
    progress: ProgressCallback | None = None,
    session: DaskSession | None = None,
) -> tuple[PathLibrary, PathLearner]:
    """The library of already prepared arrivals of one runway: DTW + Ward + extraction (Ma
    §4.1–4.3), then the time-to-go model learnt from the same tracks, in
    ``clustering["time_model"]``; every path carries ``runway``.

    ``fixes`` is used as given (None: no snapping). :func:`build_path_library` calls it per
    runway after reading, selecting and preparing; a leave-one-out evaluation calls it on subsets.
    ``session``: the Dask session of the build (:class:`~radar_analysis.scale.DaskSession`).
    """
    p = params or BuildParams()
    learner = PathLearner(
        airport_icao=airport_icao,
        n_clusters=p.n_clusters,
        k_range=p.k_range,
        min_cluster_size=p.min_cluster_size,
        min_cluster_silhouette=p.min_cluster_silhouette,
        dtw_window_fraction=p.dtw_window_fraction,
        extraction=p.extraction,
        fixes=fixes,
        runway=runway,
        time_model=p.time_model,
        learn_time_model=p.learn_time_model,
        scale=p.scale,
    ).fit(prepared, progress, session)
    # The learner fits (or keeps) the time-to-go model itself, so the library it holds and the
    # one returned are the same object: estimator and service answer alike.
    lib = learner.library_
    if runway is not None:
        lib = replace(lib, paths=tuple(replace(q, runway=runway) for q in lib.paths))
        learner.library_ = lib
    return lib, learner


def _scaled(progress: ProgressCallback | None, lo: float, hi: float) -> ProgressCallback | None:
    if progress is None:
        return None
    cb = progress
    return lambda f: cb(lo + (hi - lo) * f)


def learn_per_runway(
    prepared: PreparedTracks,
    runway_of: dict[str, str],
    airport_icao: str,
    params: BuildParams,
    fixes: FixTable | None,
    progress: ProgressCallback | None = None,
) -> tuple[PathLibrary, PathLearner, dict[str, Any]]:
    """One :func:`learn_library` per landing runway, joined into one library (paths P1, P2, ...
    in runway order), with the per-runway clustering summaries and the runways' shares. A runway
    with fewer arrivals than ``min_cluster_size`` gets no path (its arrivals are outliers).
    One Dask session serves all runways (started only if one needs it)."""
    with DaskSession(params.scale) as session:
        return _learn_per_runway(
            prepared, runway_of, airport_icao, params, fixes, progress, session
        )


def _learn_per_runway(
    prepared: PreparedTracks,
    runway_of: dict[str, str],
    airport_icao: str,
    params: BuildParams,
    fixes: FixTable | None,
    progress: ProgressCallback | None,
    session: DaskSession,
) -> tuple[PathLibrary, PathLearner, dict[str, Any]]:
    runways = sorted({runway_of[k] for k in prepared.ids})
    paths: list[ApproachPath] = []
    per_runway: dict[str, Any] = {}
    learner: PathLearner | None = None
    outliers: list[str] = []
    n_total = len(prepared)
    shares = []
    for i, rwy in enumerate(runways):
        idx = np.array(
            [j for j, k in enumerate(prepared.ids) if runway_of[k] == rwy], dtype=np.intp
        )
        sub = prepared.subset(idx)
        cb = _scaled(progress, i / len(runways), (i + 1) / len(runways))
        try:
            if len(sub) < max(params.min_cluster_size, 2):
                raise ClusteringError(f"{len(sub)} arrivals")
            lib, learner = learn_library(sub, airport_icao, params, rwy, fixes, cb, session)
        except ClusteringError as exc:
            per_runway[rwy] = {"n_tracks": len(sub), "n_clusters": 0, "note": exc.message}
            outliers.extend(sub.ids)
            shares.append(
                {"runway": rwy, "n_arrivals": len(sub), "share": len(sub) / n_total, "path_ids": []}
            )
            continue
        ids = []
        for q in lib.paths:
            new_id = f"P{len(paths) + 1}"
            ids.append(new_id)
            paths.append(replace(q, id=new_id))
        summary = {k: v for k, v in lib.clustering.items() if k != "time_model"}
        per_runway[rwy] = summary
        outliers.extend(summary.get("outlier_ids", []))
        shares.append(
            {"runway": rwy, "n_arrivals": len(sub), "share": len(sub) / n_total, "path_ids": ids}
        )
    if learner is None or not paths:
        counts = ", ".join(f"{r}: {v['n_tracks']}" for r, v in per_runway.items())
        raise ClusteringError(
            f"too few arrivals per runway to learn a path ({counts})",
            loc=("min_cluster_size",),
        )
    single = per_runway[runways[0]] if len(runways) == 1 else {}
    clustering: dict[str, Any] = {
        "method": "dtw-ward",
        "per_runway_clustering": True,
        "n_clusters": len(paths),
        "silhouette": single.get("silhouette"),
        "k_selection": "given" if params.n_clusters is not None else "per-cluster silhouette",
        "dtw_window_fraction": params.dtw_window_fraction,
        "resample_points": int(prepared.features.shape[1]),
        "min_cluster_size": params.min_cluster_size,
        "n_tracks": n_total,
        "n_outliers": len(outliers),
        "outlier_ids": outliers,
        "runways": shares,
        "per_runway": per_runway,
    }
    if single:
        clustering["silhouettes"] = single.get("silhouettes", {})
    library = PathLibrary(
        airport_icao=airport_icao,
        paths=tuple(paths),
        runway=runways[0] if len(runways) == 1 else None,
        clustering=clustering,
    )
    return library, learner, clustering


def fit_time_models(
    library: PathLibrary,
    prepared: PreparedTracks,
    runway_of: dict[str, str],
    params: BuildParams,
    wind: WindProvider | None = None,
) -> PathLibrary:
    """The conditioned nominal's time model fitted on all paths together (with its residual
    quantiles) and, with ``params.learn_eta_model``, the learnt quantile model; both stored in
    the library's clustering (``time_model``, ``eta_model``)."""
    base = params.time_model
    tm = fit_time_model(prepared, library.paths, base) if params.learn_time_model else base
    clustering = dict(library.clustering)
    clustering["time_model"] = tm.to_dict()
    lib = replace(library, clustering=clustering)
    samples = training_samples(lib, prepared, runway_of, wind, params.eta.step, tm)
    oos = cross_fitted_ratios(library, prepared, runway_of, params)
    if oos is not None:
        clustering["time_model"]["residual_quantiles"] = list(oos[0])
        clustering["time_model"]["residual_quantiles_report"] = oos[1]
    else:
        clustering["time_model"]["residual_quantiles"] = list(residual_quantiles(samples))
        clustering["time_model"]["residual_quantiles_report"] = {"method": "in-sample"}
    if params.learn_eta_model:
        model = fit_eta_model(lib, samples, params.eta)
        if model is not None:
            clustering["eta_model"] = model.to_dict()
        else:
            clustering["eta_model_note"] = f"too few samples ({len(samples)}) to learn"
    return replace(library, clustering=clustering)


def cross_fitted_ratios(
    library: PathLibrary,
    prepared: PreparedTracks,
    runway_of: dict[str, str],
    params: BuildParams,
    cuts: int = 10,
) -> tuple[tuple[float, float], dict[str, Any]] | None:
    """The conditioned nominal's 80 % interval as ratios (low, high) of actual over predicted
    time to go, out of sample (split conformal, Vovk et al. 2005; Lei et al. 2018, JASA 113,
    "Distribution-free predictive inference for regression"): the arrivals are split into
    ``params.eta.calibration_folds`` consecutive groups by landing time; each group's flights
    are cut at ``cuts`` points from 10 % to 90 % along their tracks and predicted (matched, the
    conditioned nominal to the path's end; :func:`radar_analysis.predict.predict`) by paths and
    a time model learnt from the other groups only. Each flight weighs the same, and the
    quantiles are taken at the finite-sample levels of split conformal prediction counted in
    flights. None with too few arrivals (fewer than ``2 x min_cluster_size`` per group), more
    than ``params.eta.cross_fit_max_flights``, or no held-out flight predicted.

    In-sample residuals are those of flights the paths' medians were learnt from, and with few
    flights they are much too small (ESGG, development airport, ~18 training flights: the
    in-sample interval covered 60 % at 40 NM and 43 % at 20 NM out of sample). Fixes are not
    snapped to in the groups' libraries (the waypoints' names do not change a time)."""
    from radar_analysis.predict import TrackPoints, library_runways, predict

    k = params.eta.calibration_folds
    n = len(prepared)
    if k < 2 or n < 2 * k * params.min_cluster_size or n > params.eta.cross_fit_max_flights:
        return None
    order = np.argsort(prepared.time[:, -1], kind="stable")
    groups = np.array_split(order, k)
    center = {
        "airport_lat": library.clustering.get("airport_lat", prepared.projection.lat0),
        "airport_lon": library.clustering.get("airport_lon", prepared.projection.lon0),
    }
    ratios: list[float] = []
    weights: list[float] = []
    n_flights = 0
    for j, held in enumerate(groups):
        train = np.sort(np.concatenate([g for i, g in enumerate(groups) if i != j]))
        sub = prepared.subset(train.astype(np.intp))
        rw = {key: runway_of[key] for key in sub.ids}
        try:
            lib_j, _, _ = learn_per_runway(sub, rw, library.airport_icao, params, None)
        except ClusteringError:
            continue
        tm = (
            fit_time_model(sub, lib_j.paths, params.time_model)
            if params.learn_time_model
            else params.time_model
        )
        lib_j = replace(
            lib_j, clustering={**lib_j.clustering, **center, "time_model": tm.to_dict()}
        )
        have = set(library_runways(lib_j))
        n_pts = prepared.time.shape[1]
        at = np.unique(np.linspace(0.1 * (n_pts - 1), 0.9 * (n_pts - 1), cuts).astype(np.intp))
        for i in held:
            key = prepared.ids[int(i)]
            if runway_of[key] not in have:
                continue
            f = prepared.features[int(i)]
            lat, lon = prepared.projection.to_latlon(f[:, 0], f[:, 1])
            t = prepared.time[int(i)]
            r = []
            for c in at:
                sl = slice(0, int(c) + 1)
                try:
                    p = predict(
                        lib_j, TrackPoints(t[sl], lat[sl], lon[sl], f[sl, 2]), [runway_of[key]]
                    )
                except RadarAnalysisError:
                    continue
                best = next(x for x in p.match.candidates if x.path_id == p.path_id)
                if best.time_to_go > 1.0:
                    r.append((t[-1] - t[int(c)]) / best.time_to_go)
            if r:
                n_flights += 1
                ratios.extend(r)
                weights.extend([1.0 / len(r)] * len(r))
    if n_flights < 2:
        return None
    v, w = np.asarray(ratios), np.asarray(weights)
    alpha = (1.0 - params.eta.coverage) / 2.0
    # split conformal's finite-sample levels, counted in flights
    lo = weighted_quantile(v, w, max(0.0, alpha - (1.0 - alpha) / n_flights))
    hi = weighted_quantile(v, w, min(1.0, (1.0 - alpha) * (n_flights + 1) / n_flights))
    return (lo, hi), {
        "method": "split conformal, time-ordered groups of flights, each predicted by a "
        "library learnt without it",
        "folds": k,
        "n_flights": n_flights,
        "n_points": int(v.size),
        "target_coverage": params.eta.coverage,
    }


def build_path_library(
    table: TrackTable,
    airport_icao: str,
    params: BuildParams | None = None,
    runway: str | None = None,
    fixes: FixTable | None = None,
    progress: ProgressCallback | None = None,
    wind: WindProvider | None = None,
    runway_ends: Sequence[RunwayEnd] | None = None,
) -> BuildResult:
    """Learn the approach paths of ``airport_icao`` from a track table (Ma §4.1–4.3), per
    landing runway, with the time models (module doc).

    Raises :class:`NoArrivalsError` when no track lands on a runway of the airport (its
    ``extra["excluded_by_reason"]`` counts why). ``runway`` keeps only the arrivals that landed
    on it; ``fixes`` defaults to openap's fix database when ``params.snap_to_fixes``; ``wind`` is a
    forecast covering the tracks (the headwind feature; None: unknown); ``runway_ends`` the
    airport configuration's runway ends when it overrides the data set's.
    """
    p = params or BuildParams()
    airport = airport_position(airport_icao)
    segments = segment_flights(table, p.max_gap, p.min_points)
    landing = p.landing
    if landing.track_end is None:
        end = "final" if table.track_end == "final" else "runway"
        landing = replace(landing, track_end=end)  # type: ignore[arg-type]
    sel = select_arrivals(
        segments, airport, p.radius, landing, p.min_points, p.include_go_arounds, runway_ends
    )
    arrivals = [
        (t, x)
        for t, x in zip(sel.arrivals, sel.landings, strict=True)
        if runway is None or x.runway == runway.upper()
    ]
    if not arrivals:
        counts = {k: v for k, v in sel.counts.items() if v}
        why = ", ".join(f"{k}: {v}" for k, v in counts.items()) or "no flight segments"
        rwy = f" runway {runway}" if runway else ""
        raise NoArrivalsError(
            f"no arrival into {airport.icao}{rwy} among {sel.n_segments} flight segments "
            f"(an arrival lands on one of its runways; not kept: {why})",
            loc=("airport_icao",),
            extra={"n_segments": sel.n_segments, "excluded_by_reason": sel.counts},
        )
    prepared = prepare_tracks([t for t, _ in arrivals], airport, p.resample_points)
    runway_of = {t.id: x.runway for t, x in arrivals}
    if fixes is None and p.snap_to_fixes:
        fixes = openap_fixes()
    library, learner, _ = learn_per_runway(prepared, runway_of, airport.icao, p, fixes, progress)
    clustering = dict(library.clustering)
    clustering.update(
        {
            "radius_m": p.radius,
            "n_segments": sel.n_segments,
            "n_arrivals": len(arrivals),
            "excluded_by_reason": sel.counts,
            "excluded_ids": sel.excluded,
            "flagged": sel.flagged,
            "other_airports": sel.other_airports,
            "track_end": landing.track_end,
            "runway_data": SOURCE,
            "eta_model_version": ETA_VERSION,
            "airport_lat": airport.lat,
            "airport_lon": airport.lon,
        }
    )
    library = replace(library, clustering=clustering)
    library = fit_time_models(library, prepared, runway_of, p, wind)
    learner.library_ = library
    return BuildResult(
        library=library, learner=learner, selection=sel, prepared=prepared, runway_of=runway_of
    )
