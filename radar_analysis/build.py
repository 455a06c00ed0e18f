"""The whole learning pipeline: track table → arrivals → prepared tracks → path library."""

from __future__ import annotations

from dataclasses import dataclass, field, replace

from planner.paths import PathLibrary
from planner.units import NM
from radar_analysis.dtw import ProgressCallback
from radar_analysis.errors import NoArrivalsError
from radar_analysis.estimator import PathLearner
from radar_analysis.extract import ExtractionParams
from radar_analysis.fixes import FixTable, openap_fixes
from radar_analysis.io import TrackTable
from radar_analysis.prepare import PreparedTracks, prepare_tracks
from radar_analysis.segment import (
    ArrivalCriteria,
    ArrivalSelection,
    airport_position,
    segment_flights,
    select_arrivals,
)
from radar_analysis.time_to_go import TimeToGoModel


@dataclass(frozen=True)
class BuildParams:
    """Parameters of :func:`build_path_library`: ``radius`` [m] of the crop around the airport,
    ``max_gap`` [s] splitting flights, the clustering and extraction settings; ``time_model``
    conditions matched flights' time to go on their state and, with ``learn_time_model``, its
    decay and altitude term are learnt from the arrivals (``fit_time_model``)."""

    radius: float = 60.0 * NM
    n_clusters: int | None = None
    k_range: tuple[int, int] = (2, 12)
    min_cluster_size: int = 3
    min_cluster_silhouette: float = 0.5
    dtw_window_fraction: float | None = 0.1
    resample_points: int = 100
    max_gap: float = 300.0
    min_points: int = 10
    criteria: ArrivalCriteria = field(default_factory=ArrivalCriteria)
    extraction: ExtractionParams = field(default_factory=ExtractionParams)
    snap_to_fixes: bool = True
    time_model: TimeToGoModel = field(default_factory=TimeToGoModel)
    learn_time_model: bool = True


@dataclass(frozen=True)
class BuildResult:
    """The library, the fitted estimator and the arrivals it was learnt from."""

    library: PathLibrary
    learner: PathLearner
    selection: ArrivalSelection
    prepared: PreparedTracks


def learn_library(
    prepared: PreparedTracks,
    airport_icao: str,
    params: BuildParams | None = None,
    runway: str | None = None,
    fixes: FixTable | None = None,
    progress: ProgressCallback | None = None,
) -> tuple[PathLibrary, PathLearner]:
    """The library of already prepared arrivals: DTW + Ward + extraction (Ma §4.1–4.3), then the
    time-to-go model learnt from the same tracks, in ``clustering["time_model"]``.

    ``fixes`` is used as given (None: no snapping). :func:`build_path_library` calls it after
    reading, selecting and preparing; a leave-one-out evaluation calls it on subsets.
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
    ).fit(prepared, progress)
    # The learner fits (or keeps) the time-to-go model itself, so the library it holds and the
    # one returned are the same object: estimator and service answer alike.
    return learner.library_, learner


def build_path_library(
    table: TrackTable,
    airport_icao: str,
    params: BuildParams | None = None,
    runway: str | None = None,
    fixes: FixTable | None = None,
    progress: ProgressCallback | None = None,
) -> BuildResult:
    """Learn the approach paths of ``airport_icao`` from a track table (Ma §4.1–4.3).

    Raises :class:`NoArrivalsError` when no track is an arrival into the airport. ``fixes``
    defaults to openap's fix database when ``params.snap_to_fixes``. The library's
    ``clustering["time_model"]`` holds the time-to-go model that matching applies
    (:mod:`radar_analysis.time_to_go`).
    """
    p = params or BuildParams()
    airport = airport_position(airport_icao)
    segments = segment_flights(table, p.max_gap, p.min_points)
    sel = select_arrivals(segments, airport, p.radius, p.criteria, p.min_points)
    if not sel.arrivals:
        raise NoArrivalsError(
            f"no arrival into {airport.icao} among {sel.n_segments} flight segments "
            f"(an arrival ends within {p.criteria.end_distance / NM:.0f} NM, low, "
            "after descending)",
            loc=("airport_icao",),
            extra={"n_segments": sel.n_segments},
        )
    prepared = prepare_tracks(sel.arrivals, airport, p.resample_points)
    if fixes is None and p.snap_to_fixes:
        fixes = openap_fixes()
    library, learner = learn_library(prepared, airport.icao, p, runway, fixes, progress)
    clustering = dict(library.clustering)
    clustering.update(
        {
            "radius_m": p.radius,
            "n_segments": sel.n_segments,
            "n_not_arrivals": sel.n_not_arrivals,
            "n_too_short": sel.n_too_short,
            "airport_lat": airport.lat,
            "airport_lon": airport.lon,
        }
    )
    library = replace(library, clustering=clustering)
    return BuildResult(library=library, learner=learner, selection=sel, prepared=prepared)
