"""Where a surveillance-tracked flight will land and when: path, runway and its ETA (P50, 80%).

The live schedule's use of issue 12's prediction API (``radar_analysis.predict.predict``): the
flight's track so far is matched to the library's paths of the runways in use (every path when
none is set, or when the library's paths carry no runway), each candidate gets its
probability, and the best one's time to go to the runway threshold comes as P10/P50/P90 from
the library's learnt quantile model (else the conditioned nominal with its residual interval).
The runway ends are the airport configuration's (whose default is the registry data set,
planner.aerodromes); the traffic load is the live schedule's own: the other flights predicted
to land on the same runway within 20 / 40 min.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from app.schemas.schedule import AirportIn
from app.services.surveillance_tracks import LiveTrack
from planner.aerodromes import RunwayEnd, UnknownRunwayError
from planner.paths import PathLibrary
from planner.surveillance import distance_from
from planner.units import DEG, FT
from radar_analysis.errors import RadarAnalysisError
from radar_analysis.predict import TrackPoints, TrafficLoad, library_runways, predict

LOAD_WINDOWS_S = (1200.0, 2400.0)  # the traffic-load features' horizons [s]


@dataclass(frozen=True)
class Prediction:
    """A flight's predicted landing (SI).

    Attributes:
        path_id: the most probable path.
        runway: its runway, if the library labels it.
        distance_to_go: along the path, then straight to the threshold [m].
        time_to_go: median (P50) time to the threshold from the track's newest point [s].
        time_to_go_low: P10 [s].
        time_to_go_high: P90 [s].
        probability: the path's probability among the candidates.
        at: the newest point's time [POSIX s] (the ETA is ``at + time_to_go``).
        model: what predicted the times (``learnt-quantiles`` or ``conditioned-nominal``).
    """

    path_id: str
    runway: str | None
    distance_to_go: float
    time_to_go: float
    time_to_go_low: float | None
    time_to_go_high: float | None
    probability: float | None
    at: float
    model: str


def runway_ends_of(icao: str, airport: AirportIn) -> tuple[RunwayEnd, ...]:
    """The airport configuration's runways as runway ends (SI) for the prediction API."""
    return tuple(
        RunwayEnd(
            airport_icao=icao,
            ident=r.id,
            lat=r.threshold_lat_deg,
            lon=r.threshold_lon_deg,
            elevation=math.nan if r.elevation_ft is None else r.elevation_ft * FT,
            heading=r.heading_deg * DEG,
            length=0.0,
        )
        for r in airport.runways
    )


def traffic_load(
    etas: Mapping[str, tuple[str | None, float]], callsign: str, at: float
) -> TrafficLoad:
    """Other flights (``etas``: callsign -> (runway, ETA [POSIX s])) due per runway within
    20 / 40 min of ``at`` (the reference of :class:`TrafficTable`)."""
    by: dict[str, list[int]] = {}
    for cs, (runway, eta) in etas.items():
        if cs == callsign or runway is None:
            continue
        counts = by.setdefault(runway, [0, 0])
        for k, horizon in enumerate(LOAD_WINDOWS_S):
            if at <= eta <= at + horizon:
                counts[k] += 1
    return TrafficLoad({r: (c[0], c[1]) for r, c in by.items()})


class Predictor:
    """The prediction of one airport's library, conditioned on its runways in use."""

    def __init__(self, library: PathLibrary, icao: str, airport: AirportIn) -> None:
        self.library = library
        self.ends = runway_ends_of(icao, airport)
        labelled = set(library_runways(library))
        in_use = airport.runways_in_use or []
        # a library learnt before runways were labelled: every path stays a candidate
        self.runways = tuple(r for r in in_use if labelled) or None
        self._thresholds = {e.ident: (e.lat, e.lon) for e in self.ends}
        self._last = {
            p.id: (p.waypoints[-1].lat, p.waypoints[-1].lon, p.runway) for p in library.paths
        }

    def load(
        self, etas: Mapping[str, tuple[str | None, float]], callsign: str, at: float
    ) -> TrafficLoad:
        """Other flights (``etas``: callsign -> (runway, ETA [POSIX s])) due per runway
        within 20 / 40 min of ``at`` (:func:`traffic_load`)."""
        return traffic_load(etas, callsign, at)

    def table(self, etas: Mapping[str, tuple[str | None, float]]) -> TrafficTable:
        """``etas`` as a :class:`TrafficTable` (:meth:`load` for many flights of a batch)."""
        return TrafficTable(etas)

    def predict(self, track: LiveTrack, load: TrafficLoad | None) -> Prediction | None:
        """The flight's path and time to the threshold; None when the track is too short (a
        single point) or no path of the runways in use is a candidate."""
        if not self.library.paths or track.time.size < 2:
            return None
        gs = track.groundspeed if np.isfinite(track.groundspeed).all() else None
        points = TrackPoints(track.time, track.lat, track.lon, track.altitude, gs)
        try:
            p = predict(
                self.library, points, self.runways, load, None, runway_ends_override=self.ends
            )
        except (RadarAnalysisError, UnknownRunwayError, ValueError):
            return None
        ttg = p.time_to_go
        return Prediction(
            path_id=p.path_id,
            runway=p.runway,
            distance_to_go=p.distance_to_go + self._final(p.path_id),
            time_to_go=ttg.p50,
            time_to_go_low=ttg.p10,
            time_to_go_high=ttg.p90,
            probability=p.candidates[0].probability if p.candidates else None,
            at=float(track.time[-1]),
            model=p.method,
        )

    def _final(self, path_id: str) -> float:
        """Geodesic distance [m] from the path's end to its runway's threshold (0 unknown)."""
        lat, lon, runway = self._last[path_id]
        thr = self._thresholds.get(runway or "")
        if thr is None:
            return 0.0
        (d,) = distance_from(thr[0], thr[1], np.array([lat]), np.array([lon]))
        return float(d) if d > 0.5 * 1852.0 else 0.0


class TrafficTable:
    """The airport's flights' (runway, ETA [POSIX s]) as arrays: :meth:`Predictor.load` of
    each flight a batch predicts, one numpy pass over the flights instead of a Python loop
    (:func:`traffic_load` is the reference; tests/app/test_surveillance.py compares them)."""

    def __init__(self, etas: Mapping[str, tuple[str | None, float]]) -> None:
        self._row = {cs: i for i, cs in enumerate(etas)}
        self._codes: dict[str, int] = {}
        self._runway = np.array([self._code(r) for r, _ in etas.values()], dtype=np.int64)
        self._eta = np.array([e for _, e in etas.values()], dtype=np.float64)

    def _code(self, runway: str | None) -> int:
        if runway is None:
            return -1
        return self._codes.setdefault(runway, len(self._codes))

    def set(self, callsign: str, runway: str | None, eta: float) -> None:
        """The flight's new (runway, ETA) (a flight not in the table is added)."""
        i = self._row.get(callsign)
        if i is None:
            self._row[callsign] = i = self._eta.size
            self._runway = np.append(self._runway, -1)
            self._eta = np.append(self._eta, np.nan)
        self._runway[i], self._eta[i] = self._code(runway), eta

    def load(self, callsign: str, at: float) -> TrafficLoad:
        """:meth:`Predictor.load` of ``callsign`` at ``at`` [POSIX s]."""
        other = self._runway >= 0
        i = self._row.get(callsign)
        if i is not None:
            other[i] = False
        rw, eta = self._runway[other], self._eta[other]
        counts = [(eta >= at) & (eta <= at + h) for h in LOAD_WINDOWS_S]
        names = {c: r for r, c in self._codes.items()}
        by: dict[str, tuple[int, int]] = {}
        for code in np.unique(rw).tolist():
            on = rw == code
            n20, n40 = (int(np.count_nonzero(c & on)) for c in counts)
            by[names[code]] = (n20, n40)
        return TrafficLoad(by)
