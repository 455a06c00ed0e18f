"""The prediction API the live schedule calls: which path (and runway) a flight is on, with
what probability, and its time to go to the threshold as P10 / P50 / P90.

``predict(library, track, runways_in_use, traffic_load, wind)``:

1. only the paths of the runways in use are candidates (all paths when none is given); a
   runway the airport does not have raises :class:`~planner.aerodromes.UnknownRunwayError`
   naming it, one the library has no path for raises :class:`NoPathForRunwayError`;
2. the track so far is matched to each candidate by open-end DTW (:mod:`radar_analysis.match`);
   each candidate's probability is its prior (the share of the library's arrivals its path
   carries) times a Gaussian likelihood of its RMS DTW distance, ``exp(-(d / s)^2 / 2)``, with the
   scale ``s`` the larger of the best distance and ``match_scale`` (1 NM): paths the track
   matches about as well as the best share the probability, worse ones get little;
3. each candidate's time to go is the library's learnt quantile model
   (:mod:`radar_analysis.eta_model`, P10/P50/P90) when the library carries one, else the
   conditioned nominal (:mod:`radar_analysis.time_to_go`) with an interval from the nominal's
   residual quantiles measured at build time (or +-10 % when the library has none);
4. times run to the runway threshold: a library learnt from tracks that end on final (a data
   set's declared ``track_end="final"``) has paths ending short of it, and the rest of the final
   (the path end to the threshold, :func:`final_leg`) is added, flown at the path end's median
   ground speed times what is left there of the flight's own speed deviation
   (:func:`end_speed_factor`).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray
from pyproj import Geod

from planner.aerodromes import RunwayEnd, UnknownRunwayError, runway_end, runway_ends
from planner.paths import ApproachPath, PathLibrary
from planner.units import NM
from planner.wind import WindProvider
from radar_analysis.errors import RadarAnalysisError
from radar_analysis.match import MatchCandidate, MatchResult, match_track, time_model_of
from radar_analysis.segment import airport_position
from radar_analysis.time_to_go import TimeToGoModel

FloatArray = NDArray[np.float64]
_GEOD = Geod(ellps="WGS84")

#: Method names reported with a prediction.
LEARNT = "learnt-quantiles"
NOMINAL = "conditioned-nominal"


class NoPathForRunwayError(RadarAnalysisError):
    """None of the runways in use has a path in the library."""


@dataclass(frozen=True)
class TrackPoints:
    """A flight's track so far, in time order: ``time`` [POSIX s], ``lat``/``lon`` [deg],
    ``altitude`` [m]; optional ``groundspeed`` [m/s] and ``vertical_rate`` [m/s] per point."""

    time: FloatArray
    lat: FloatArray
    lon: FloatArray
    altitude: FloatArray
    groundspeed: FloatArray | None = None
    vertical_rate: FloatArray | None = None


@dataclass(frozen=True)
class TrafficLoad:
    """Other arrivals due at each runway: ``by_runway[ident] = (n_20min, n_40min)``, the number
    of other flights whose predicted landing is within 20 / 40 min of the prediction time."""

    by_runway: Mapping[str, tuple[int, int]]

    def at(self, runway: str | None) -> tuple[float, float]:
        """Counts at ``runway`` (NaN, NaN when unknown)."""
        if runway is None or runway not in self.by_runway:
            return (float("nan"), float("nan"))
        a, b = self.by_runway[runway]
        return (float(a), float(b))


@dataclass(frozen=True)
class TimeToGo:
    """Time to go to the threshold [s]: median ``p50`` and the 80 % interval ``p10``..``p90``."""

    p10: float
    p50: float
    p90: float


@dataclass(frozen=True)
class Candidate:
    """One candidate path: ``probability`` in 0..1 (the candidates' sum to 1), ``runway``,
    RMS DTW ``distance`` [m], ``distance_to_go`` [m] along the path, ``time_to_go`` to the
    runway threshold and ``nominal_time_to_go`` [s] to the path's end on its profile."""

    path_id: str
    runway: str | None
    probability: float
    distance: float
    distance_to_go: float
    time_to_go: TimeToGo
    nominal_time_to_go: float


@dataclass(frozen=True)
class Prediction:
    """The prediction for one flight: the candidates (most probable first), the best one's
    ``path_id``, ``runway``, ``distance_to_go`` [m] and ``time_to_go``; ``method`` says whether
    the learnt model or the conditioned nominal gave the times; ``runways_considered`` the
    runways whose paths were candidates; ``match`` the underlying DTW match."""

    path_id: str
    runway: str | None
    distance_to_go: float
    time_to_go: TimeToGo
    nominal_time_to_go: float
    candidates: tuple[Candidate, ...]
    method: str
    runways_considered: tuple[str, ...]
    match: MatchResult


def library_runways(library: PathLibrary) -> tuple[str, ...]:
    """The runways the library's paths land on (sorted; a path without one is left out)."""
    return tuple(sorted({p.runway for p in library.paths if p.runway}))


def validate_runways(
    library: PathLibrary, runways: Iterable[str], ends: Iterable[RunwayEnd] | None = None
) -> tuple[str, ...]:
    """The runway idents normalised to the airport's spelling; raises
    :class:`~planner.aerodromes.UnknownRunwayError` for one the airport does not have (its
    runway ends from the data set, or ``ends``) and that no path of the library lands on."""
    pool = tuple(ends) if ends is not None else runway_ends(library.airport_icao)
    known = set(library_runways(library))
    out: list[str] = []
    for r in runways:
        ident = r.strip().upper()
        if ident in known:
            out.append(ident)
            continue
        out.append(runway_end(library.airport_icao, ident, pool).ident)
    return tuple(dict.fromkeys(out))


def restrict_to_runways(library: PathLibrary, runways: Iterable[str]) -> PathLibrary:
    """The library with only the paths landing on ``runways`` (already validated)."""
    want = set(runways)
    paths = tuple(p for p in library.paths if p.runway in want)
    if not paths:
        have = ", ".join(library_runways(library)) or "none"
        raise NoPathForRunwayError(
            f"the library has no path for runway(s) {', '.join(sorted(want))} "
            f"(its paths land on: {have})",
            loc=("runways_in_use",),
            extra={
                "runways_in_use": sorted(want),
                "library_runways": list(library_runways(library)),
            },
        )
    return replace(library, paths=paths)


def candidate_probabilities(
    library: PathLibrary, candidates: tuple[MatchCandidate, ...], match_scale: float = 1.0 * NM
) -> FloatArray:
    """Probability of each candidate (module doc, step 2)."""
    d = np.array([c.distance for c in candidates], dtype=np.float64)
    n = np.array([max(library.path(c.path_id).n_tracks, 1) for c in candidates], dtype=np.float64)
    scale = max(float(np.min(d)), match_scale)
    logp = np.log(n / n.sum()) - 0.5 * (d / scale) ** 2
    p = np.exp(logp - logp.max())
    return np.asarray(p / p.sum(), dtype=np.float64)


def final_leg(path: ApproachPath, ends: Iterable[RunwayEnd], speed_factor: float = 1.0) -> float:
    """Time [s] from the path's end to its runway's threshold (among ``ends``) at the end's
    median ground speed times ``speed_factor`` (the flight's own deviation from the flow that
    is left at the path's end, :func:`end_speed_factor`); 0 when the path reaches the
    threshold (within 0.5 NM) or its runway is not known."""
    if not path.runway or not path.waypoints:
        return 0.0
    try:
        end = runway_end("", path.runway, ends)
    except UnknownRunwayError:
        return 0.0
    last = path.waypoints[-1]
    _, _, d = _GEOD.inv(last.lon, last.lat, end.lon, end.lat)
    if d <= 0.5 * NM:
        return 0.0
    return float(d) / max(last.groundspeed.median * speed_factor, 30.0)


def added_final_leg(
    library: PathLibrary,
    path: ApproachPath,
    candidate: MatchCandidate,
    ends: Iterable[RunwayEnd],
    time_model: TimeToGoModel | None = None,
) -> float:
    """The final leg [s] that :func:`predict` adds to ``candidate``'s time to the end of
    ``path``: :func:`final_leg` at the flight's own speed still left there
    (:func:`end_speed_factor`; ``time_model`` default: the library's). Whoever takes the leg
    back off a prediction (the evaluation, radar_analysis.evaluate) takes this one."""
    tm = time_model_of(library, time_model)
    factor = end_speed_factor(candidate.speed_ratio, candidate.distance_to_go, tm)
    return final_leg(path, ends, factor)


def end_speed_factor(speed_ratio: float, distance_to_go: float, model: TimeToGoModel) -> float:
    """The flight's speed over the flow's still left at the path's end: its ratio now decays
    over ``model.speed_decay`` as in the conditioned nominal (Ma eq. 3, module
    :mod:`radar_analysis.time_to_go`); 1 when speed is ignored. A flight 2 NM from the path's
    end flies its final at nearly its own speed, one 40 NM out at nearly the flow's."""
    if model.speed_decay <= 0.0 or not np.isfinite(speed_ratio):
        return 1.0
    return float(1.0 + (speed_ratio - 1.0) * np.exp(-max(distance_to_go, 0.0) / model.speed_decay))


def _nominal_interval(library: PathLibrary, t: float) -> TimeToGo:
    """The conditioned nominal ``t`` [s] with the relative residual quantiles stored at build
    time (``clustering["time_model"]["residual_quantiles"]``: q10, q90 of actual/predicted)."""
    tm = library.clustering.get("time_model")
    q = tm.get("residual_quantiles") if isinstance(tm, dict) else None
    lo, hi = (
        (float(q[0]), float(q[1])) if isinstance(q, list | tuple) and len(q) == 2 else (0.9, 1.1)
    )
    return TimeToGo(p10=t * min(lo, 1.0), p50=t, p90=t * max(hi, 1.0))


def predict(
    library: PathLibrary,
    track: TrackPoints,
    runways_in_use: Iterable[str] | None = None,
    traffic_load: TrafficLoad | None = None,
    wind: WindProvider | None = None,
    runway_ends_override: Iterable[RunwayEnd] | None = None,
    time_model: TimeToGoModel | None = None,
) -> Prediction:
    """Predict the path, runway and time to go of a flight from its track so far (module doc).

    ``runways_in_use``: runway idents (None or empty: every path is a candidate);
    ``traffic_load``: other arrivals due per runway (features of the learnt model; unknown when
    None); ``wind``: a covering forecast for the headwind along the remaining path (unknown when
    None); ``runway_ends_override``: the airport configuration's runway ends, if it overrides
    the data set's; ``time_model`` the conditioned nominal's model (default: the library's).
    Raises ``ValueError`` when the library's stored learnt model is malformed.
    """
    if track.lat.size < 2:
        raise RadarAnalysisError("a track to predict needs at least two points", loc=("points",))
    from radar_analysis import eta_model  # a cycle: eta_model trains on match results

    rw = tuple(runways_in_use or ())
    considered = library_runways(library)
    lib = library
    if rw:
        considered = validate_runways(library, rw, runway_ends_override)
        lib = restrict_to_runways(library, considered)
    center = _center(library)
    n_points = int(library.clustering.get("resample_points") or 100)
    t = np.asarray(track.time, dtype=np.float64)
    time = t if t.size == track.lat.size and t[-1] - t[0] > 1.0 else None
    m = match_track(
        lib,
        track.lat,
        track.lon,
        track.altitude,
        center,
        n_points,
        time=time,
        groundspeed=track.groundspeed,
        model=time_model,
    )
    probs = candidate_probabilities(lib, m.candidates)
    model = eta_model.stored_model(library)
    ends = (
        tuple(runway_ends_override)
        if runway_ends_override is not None
        else runway_ends(library.airport_icao)
    )
    paths = [lib.path(c.path_id) for c in m.candidates]
    if model is not None:
        times = model.predict_many(
            lib, list(zip(paths, m.candidates, strict=True)), track, traffic_load, wind
        )
    else:
        times = [_nominal_interval(library, c.time_to_go) for c in m.candidates]
    cands: list[Candidate] = []
    tm = time_model_of(library, time_model)
    for c, p, path, ttg in zip(m.candidates, probs, paths, times, strict=True):
        leg = added_final_leg(library, path, c, ends, tm)
        if leg > 0.0:
            ttg = TimeToGo(p10=ttg.p10 + leg, p50=ttg.p50 + leg, p90=ttg.p90 + leg)
        cands.append(
            Candidate(
                path_id=c.path_id,
                runway=path.runway,
                probability=float(p),
                distance=c.distance,
                distance_to_go=c.distance_to_go,
                time_to_go=ttg,
                nominal_time_to_go=c.nominal_time_to_go,
            )
        )
    cands.sort(key=lambda c: -c.probability)
    best = cands[0]
    return Prediction(
        path_id=best.path_id,
        runway=best.runway,
        distance_to_go=best.distance_to_go,
        time_to_go=best.time_to_go,
        nominal_time_to_go=best.nominal_time_to_go,
        candidates=tuple(cands),
        method=LEARNT if model is not None else NOMINAL,
        runways_considered=considered,
        match=m,
    )


def _center(library: PathLibrary) -> tuple[float, float]:
    """The plane centre the library was learnt in (stored at build), else the airport's
    reference point."""
    c = library.clustering
    if "airport_lat" in c and "airport_lon" in c:
        return float(c["airport_lat"]), float(c["airport_lon"])
    a = airport_position(library.airport_icao)
    return a.lat, a.lon
