"""A scikit-learn-style estimator: ``fit`` tracks → path library; ``match`` a partial track.

Parameters are stored in ``__init__`` only; what is learnt lives in attributes with a trailing
underscore (``distance_matrix_``, ``clustering_``, ``labels_``, ``medoids_``, ``time_model_``,
``library_``). ``fit`` learns the time-to-go model as :func:`radar_analysis.build.learn_library`
does and stores it in ``library_.clustering["time_model"]``, so ``match`` on the estimator and on
the saved library (the service's ``POST .../match``) give the same answers.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from typing import Any, Self

import numpy as np
from numpy.typing import NDArray
from scipy.spatial.distance import squareform

from planner.paths import PathLibrary
from radar_analysis.cluster import Clustering, cluster_tracks, medoid
from radar_analysis.dtw import ProgressCallback
from radar_analysis.extract import ExtractionParams
from radar_analysis.fixes import FixTable
from radar_analysis.match import MatchResult, match_track
from radar_analysis.prepare import PreparedTracks
from radar_analysis.scale import (
    DaskSession,
    ScaledClustering,
    ScaleParams,
    cluster_scaled,
    matrix,
    path_statistics,
    split_progress,
)
from radar_analysis.segment import Track
from radar_analysis.time_to_go import TimeToGoModel, fit_time_model

FloatArray = NDArray[np.float64]


class PathLearner:
    """Learn approach paths with DTW + Ward (Ma §4.1) and match live tracks to them.

    ``n_clusters``: number of Ward clusters, or None to choose it by silhouette in ``k_range``;
    ``min_cluster_size``: smaller clusters are outliers; ``dtw_window_fraction``: Sakoe–Chiba
    half-width as a fraction of the resampled length (None: no window); ``fixes``: named points
    to snap waypoints to (None: no snapping); ``time_model``: how a matched flight's state
    conditions its time to go (None: the default :class:`TimeToGoModel`), its decay, altitude
    term and speed window learnt from the member tracks when ``learn_time_model``
    (:func:`fit_time_model`; its ``ratio_limits`` are kept); ``scale``: above
    ``scale.exact_max`` tracks, sample–cluster–assign instead of the full DTW matrix, and when
    Dask is used (:mod:`radar_analysis.scale`; None: the defaults).
    """

    def __init__(
        self,
        airport_icao: str,
        n_clusters: int | None = None,
        k_range: tuple[int, int] = (2, 12),
        min_cluster_size: int = 3,
        min_cluster_silhouette: float = 0.5,
        dtw_window_fraction: float | None = 0.1,
        extraction: ExtractionParams | None = None,
        fixes: FixTable | None = None,
        runway: str | None = None,
        time_model: TimeToGoModel | None = None,
        learn_time_model: bool = True,
        scale: ScaleParams | None = None,
    ) -> None:
        self.airport_icao = airport_icao
        self.n_clusters = n_clusters
        self.k_range = k_range
        self.min_cluster_size = min_cluster_size
        self.min_cluster_silhouette = min_cluster_silhouette
        self.dtw_window_fraction = dtw_window_fraction
        self.extraction = extraction
        self.fixes = fixes
        self.runway = runway
        self.time_model = time_model
        self.learn_time_model = learn_time_model
        self.scale = scale

    def fit(
        self,
        tracks: PreparedTracks,
        progress: ProgressCallback | None = None,
        session: DaskSession | None = None,
    ) -> Self:
        """Cluster the prepared tracks, extract one path per cluster and learn the time model.

        Up to ``scale.exact_max`` tracks from their full DTW matrix, ``progress`` being the
        fraction of DTW pairs done; above it by sample–cluster–assign (progress: 90% the
        clustering, 10% the per-path statistics). ``session`` is the Dask session to use when
        Dask is wanted (``scale.dask``); without one, one is opened for this fit and closed.
        """
        scale = self.scale or ScaleParams()
        scaled = len(tracks) > scale.exact_max
        wants_dask = scale.dask is True or (scale.dask is None and scaled)
        own = DaskSession(scale) if wants_dask and session is None else None
        dask = (session or own) if wants_dask else None
        try:
            self._fit(tracks, progress, dask, scaled, scale)
        finally:
            if own is not None:
                own.close()
        return self

    def _fit(
        self,
        tracks: PreparedTracks,
        progress: ProgressCallback | None,
        dask: DaskSession | None,
        scaled: bool,
        scale: ScaleParams,
    ) -> None:
        def cluster(d: FloatArray) -> Clustering:
            return cluster_tracks(
                d, self.n_clusters, self.k_range, self.min_cluster_size, self.min_cluster_silhouette
            )

        sc: ScaledClustering | None = None
        if scaled:
            cb_cluster, cb_paths = split_progress(progress, (0.0, 0.9, 1.0))
            sc = cluster_scaled(tracks, self.dtw_window_fraction, cluster, scale, dask, cb_cluster)
            d, clus, labels, medoids = sc.sample_matrix, sc.clustering, sc.labels, sc.medoids
        else:
            cb_paths = None
            d = matrix(tracks.features, self.dtw_window_fraction, dask, progress)
            clus = cluster(d)
            labels = clus.labels
            square = squareform(d, checks=False)
            medoids = tuple(
                medoid(square, np.flatnonzero(labels == c).astype(np.intp), tracks.length)
                for c in range(clus.n_clusters)
            )
            del square
        params = self.extraction or ExtractionParams()
        t0 = time.perf_counter()
        paths = path_statistics(tracks, labels, medoids, self.fixes, params, dask, cb_paths)
        t1 = time.perf_counter()
        self.distance_matrix_ = d
        self.clustering_: Clustering = clus
        self.labels_ = labels
        self.medoids_ = medoids
        self.scaled_ = sc
        self.center_ = (tracks.projection.lat0, tracks.projection.lon0)
        self.n_points_ = tracks.features.shape[1]
        base = self.time_model or TimeToGoModel()
        self.time_model_ = fit_time_model(tracks, paths, base) if self.learn_time_model else base
        # Wall time of the stages [s] (benchmarks/radar_scale.py prints them).
        self.stage_seconds_ = {
            **(sc.seconds if sc is not None else {}),
            "path_statistics": t1 - t0,
            "time_model": time.perf_counter() - t1,
        }
        summary = self._clustering_summary(tracks, clus, labels)
        if sc is not None:
            summary["scale"] = sc.summary(scale)
        self.library_ = PathLibrary(
            airport_icao=self.airport_icao,
            paths=tuple(paths),
            runway=self.runway,
            clustering={**summary, "time_model": self.time_model_.to_dict()},
        )

    def _clustering_summary(
        self, tracks: PreparedTracks, clus: Clustering, labels: NDArray[np.intp]
    ) -> dict[str, Any]:
        outliers = [tracks.ids[i] for i in np.flatnonzero(labels < 0)]
        return {
            "method": "dtw-ward",
            "n_clusters": clus.n_clusters,
            "silhouette": clus.silhouette,
            "k_selection": "given" if self.n_clusters is not None else "per-cluster silhouette",
            "min_cluster_silhouette": self.min_cluster_silhouette,
            "silhouettes": {str(k): v for k, v in clus.silhouettes.items()},
            "dtw_window_fraction": self.dtw_window_fraction,
            "resample_points": int(tracks.features.shape[1]),
            "min_cluster_size": self.min_cluster_size,
            "n_tracks": len(tracks),
            "n_outliers": len(outliers),
            "outlier_ids": outliers,
        }

    def match(self, track: Track) -> MatchResult:
        """Match a partial track (the flight so far) to the learnt paths (open-end DTW).

        The time to go is conditioned on the flight's speed over its last ``speed_window``
        seconds (its own times and positions) and altitude with the learnt ``time_model_``.
        """
        return match_track(
            self.library_,
            track.lat,
            track.lon,
            track.altitude,
            self.center_,
            self.n_points_,
            time=track.time,
            model=self.time_model_,
        )

    def predict(self, tracks: Sequence[Track]) -> list[str]:
        """The id of the best-matching path for each partial track."""
        return [self.match(t).path_id for t in tracks]
