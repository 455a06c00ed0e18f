"""Where a surveillance-tracked flight will land and when: path, runway and its ETA (P50, 80%).

An adapter over issue 12's prediction API (``radar_analysis.predict.predict``, the same call as
``POST /v1/path-libraries/{id}/match``):

- candidates: the library's paths of the runways in use (every path when no path carries a
  runway: the libraries learnt before issue 12 are unlabelled), each with its probability;
- time to go: P10/P50/P90 from the library's learnt quantile model (the conditioned nominal and
  its residual quantiles for a library without one) to the path's end, plus the rest of the way
  from the path's end to the configured runway threshold at the final-approach ground speed
  (the ESGG tracks, and so its paths, end on final at 3,400-4,400 ft, about 10 NM out).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from app.services.path_library_store import library_center, time_model
from app.services.surveillance_tracks import LiveTrack
from planner.aerodromes import runway_ends
from planner.paths import PathLibrary
from planner.surveillance import distance_from
from radar_analysis.errors import RadarAnalysisError
from radar_analysis.predict import TrackPoints, final_leg
from radar_analysis.predict import predict as predict_eta

MODEL = "radar_analysis.predict+final"  # names the prediction in the schedule entries


@dataclass(frozen=True)
class Prediction:
    """A flight's predicted landing (SI).

    Attributes:
        path_id: the matched path.
        runway: the runway of the path, if the library labels it.
        distance_to_go: along the path and its final to the threshold [m].
        time_to_go: median (P50) time to the threshold from the track's newest point [s].
        time_to_go_low: P10 [s], None when the model gives no interval.
        time_to_go_high: P90 [s], None when the model gives no interval.
        probability: the matched path's probability among the candidates, if given.
        at: the newest point's time [POSIX s] (the ETA is ``at + time_to_go``).
    """

    path_id: str
    runway: str | None
    distance_to_go: float
    time_to_go: float
    time_to_go_low: float | None
    time_to_go_high: float | None
    probability: float | None
    at: float


class Predictor:
    """The prediction of one airport's library, conditioned on its runways in use.

    ``thresholds`` maps runway id -> (lat, lon) [deg] of the airport's configuration; a path
    without a runway label ends at ``default_runway``'s threshold.
    """

    def __init__(
        self,
        library: PathLibrary,
        runways_in_use: list[str] | None,
        thresholds: dict[str, tuple[float, float]],
        default_runway: str,
    ) -> None:
        labelled = [p for p in library.paths if p.runway is not None]
        paths = library.paths
        self.runways = list(runways_in_use) if labelled and runways_in_use else None
        if self.runways:
            paths = tuple(p for p in labelled if p.runway in self.runways)
        self.library = replace(library, paths=paths)
        self.ends = runway_ends(library.airport_icao)
        self.center = library_center(library)
        self.n_points = int(library.clustering.get("resample_points") or 100)
        self.model = time_model(library)
        self.thresholds = thresholds
        self.default_runway = default_runway
        self._final = {
            p.id: self._final_distance(p.waypoints[-1].lat, p.waypoints[-1].lon, p.runway)
            for p in paths
        }
        self._runway = {p.id: p.runway for p in paths}

    def _final_distance(self, lat: float, lon: float, runway: str | None) -> float:
        """Geodesic distance [m] from a path's last waypoint to its runway's threshold."""
        thr = self.thresholds.get(runway or self.default_runway)
        if thr is None:
            return 0.0
        (d,) = distance_from(thr[0], thr[1], np.array([lat]), np.array([lon]))
        return float(d)

    def predict(self, track: LiveTrack, final_groundspeed: float) -> Prediction | None:
        """The flight's path and time to the threshold; None without a candidate path or when
        the track is too short to match (a single point)."""
        if not self.library.paths or track.time.size < 2:
            return None
        gs = track.groundspeed if np.isfinite(track.groundspeed[-1]) else None
        try:
            pred = predict_eta(
                self.library,
                TrackPoints(
                    time=track.time,
                    lat=track.lat,
                    lon=track.lon,
                    altitude=track.altitude,
                    groundspeed=gs,
                ),
                time_model=self.model,
            )
        except (RadarAnalysisError, ValueError):
            return None
        best = pred.candidates[0]
        path = self.library.path(best.path_id)
        # The configured threshold and final-approach speed replace the data set's estimate.
        extra = self._final.get(best.path_id, 0.0) / final_groundspeed - final_leg(path, self.ends)
        t = best.time_to_go
        return Prediction(
            path_id=best.path_id,
            runway=self._runway.get(best.path_id),
            distance_to_go=float(best.distance_to_go + self._final.get(best.path_id, 0.0)),
            time_to_go=float(t.p50 + extra),
            time_to_go_low=float(t.p10 + extra),
            time_to_go_high=float(t.p90 + extra),
            probability=best.probability,
            at=float(track.time[-1]),
        )
