"""Where a surveillance-tracked flight will land and when: path, runway and its ETA (P50, 80%).

THIN ADAPTER over the path library's matching (``radar_analysis.match.match_track``, the same
call as ``POST /v1/path-libraries/{id}/match``), to be swapped for issue 12's prediction API
(runway-conditioned match with candidate probabilities and a learnt P10/P50/P90 time to go)
when it lands on main. What it does today:

- candidates: the library's paths of the runways in use (every path when no path carries a
  runway: the libraries learnt before issue 12 are unlabelled);
- time to go: the matched path's time to its end, conditioned on the flight's speed and
  altitude (the library's time model), plus the rest of the way from the path's end to the
  runway threshold at the final-approach ground speed (the ESGG tracks, and so its paths, end
  on final at 3,400-4,400 ft, about 10 NM out);
- interval: the match's P10/P90 when the library's model gives them, else none (``None``).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from app.services.path_library_store import library_center, time_model
from app.services.surveillance_tracks import LiveTrack
from planner.paths import PathLibrary
from planner.surveillance import distance_from
from radar_analysis.errors import RadarAnalysisError
from radar_analysis.match import match_track

MODEL = "match_track+final"  # names the prediction in the schedule entries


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
        if labelled and runways_in_use:
            paths = tuple(p for p in labelled if p.runway in runways_in_use)
        self.library = replace(library, paths=paths)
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
        span = float(track.time[-1] - track.time[0])
        gs = track.groundspeed if np.isfinite(track.groundspeed[-1]) else None
        try:
            m = match_track(
                self.library,
                track.lat,
                track.lon,
                track.altitude,
                self.center,
                self.n_points,
                time=track.time if span > 1.0 else None,
                groundspeed=gs,
                model=self.model,
            )
        except RadarAnalysisError:
            return None
        ttg = m.time_to_go if np.isfinite(m.time_to_go) else m.nominal_time_to_go
        final = self._final.get(m.path_id, 0.0)
        extra = final / final_groundspeed
        low = getattr(m, "time_to_go_p10", None)
        high = getattr(m, "time_to_go_p90", None)
        return Prediction(
            path_id=m.path_id,
            runway=self._runway.get(m.path_id),
            distance_to_go=float(m.distance_to_go + final),
            time_to_go=float(ttg + extra),
            time_to_go_low=None if low is None else float(low + extra),
            time_to_go_high=None if high is None else float(high + extra),
            probability=getattr(m, "probability", None),
            at=float(track.time[-1]),
        )
