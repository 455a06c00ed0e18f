"""Arrival detection: which flights land on a runway of this airport, and on which.

A flight lands on a runway end when its last airborne points come down the end's extended
centreline to its threshold (:mod:`planner.aerodromes` gives the ends, from OurAirports):

- ``track_end="runway"`` (the data reach touchdown, e.g. the EIDW and the OpenSky ESGG cluster
  files): the last point is within ``threshold_window`` before the threshold or over the runway,
  at most ``max_threshold_height`` above the threshold; the points of the last ``final_window``
  before the threshold are within the lateral tolerance of the centreline and their course within
  ``heading_tolerance`` of the runway's;
- ``track_end="final"`` (a data set that stops on final approach by construction, e.g. the
  90-arrival ESGG day at 3,400-4,400 ft): the threshold is ahead, within ``final_max_distance``,
  the last point is within the lateral tolerance at its distance and not above the 3-degree
  glide path plus ``final_height_margin``, and the course over the last ``course_window`` is
  within ``final_heading_tolerance`` of the runway's. That tolerance is wide (120 deg) and the
  lateral angle 10 deg: such a data set is cut at a distance to go, so some flights end on the
  base turn (13 of the ESGG day's 90 end up to 116 deg off the runway's course and 1.2 NM from
  the centreline, 9-12 NM out); the threshold ahead and the best fit still pick the runway.

The lateral tolerance grows with the distance ``a`` before the threshold:
``lateral_tolerance + a * tan(lateral_angle)`` (150 m plus 5 deg by default: the localiser's
course sector is about +-2.5 deg, so a flight on it is well inside; ``final_lateral_angle``
for ``track_end="final"``).

The runway ends of every aerodrome within ``neighbour_radius`` are tested too, and a flight is
given to the end it fits best (lateral offset and course error, each over its tolerance): so a
flight landing at a neighbouring field is counted as ``other_airport`` and never learnt. The
others are classified, in this order, as ``other_airport``, ``stops_short`` (ends low near this
airport but not on a final), ``departure`` (climbs away) or ``overflight``. A flight that came low
on a final of this airport, climbed away by ``go_around_climb`` and then landed is a go-around:
its final landing is kept and it is flagged (and left out of learning by default, its time is
not a flow's).

Heights come from the tracks' barometric (standard-pressure) altitudes against the threshold's
elevation: off by about 27 ft per hPa of QNH - 1013 hPa, which the height margins absorb.
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from planner.aerodromes import RunwayEnd, aerodromes_near, runway_ends, runway_frame
from planner.units import DEG, FT, NM
from radar_analysis.segment import Airport, Track, crop_to_radius, distance_from

FloatArray = NDArray[np.float64]
TrackEnd = Literal["runway", "final"]

#: Reasons a flight segment is not learnt, as counted in the build report.
REASONS = ("other_airport", "stops_short", "departure", "overflight", "too_short", "go_around")


@dataclass(frozen=True)
class LandingCriteria:
    """The tolerances of the module doc (SI: m, rad, s)."""

    track_end: TrackEnd | None = None  # None: as the data set declares, else "runway"
    lateral_tolerance: float = 150.0
    lateral_angle: float = 5.0 * DEG
    heading_tolerance: float = 20.0 * DEG
    threshold_window: float = 2.0 * NM
    final_window: float = 4.0 * NM
    max_threshold_height: float = 1000.0 * FT
    final_max_distance: float = 25.0 * NM
    final_height_margin: float = 2000.0 * FT
    final_heading_tolerance: float = 120.0 * DEG
    final_lateral_angle: float = 10.0 * DEG
    course_window: float = 60.0
    go_around_climb: float = 1000.0 * FT
    neighbour_radius: float = 40.0 * NM
    stops_short_distance: float = 20.0 * NM
    stops_short_height: float = 5000.0 * FT


@dataclass(frozen=True)
class Landing:
    """Where a flight landed: the end (``airport_icao``, ``ident``), the last point's ``along``
    distance before the threshold [m], ``cross`` offset [m] and ``height`` above it [m], its
    ``score`` (the smaller the better), and ``go_around`` when it flew a missed approach first."""

    airport_icao: str
    runway: str
    along: float
    cross: float
    height: float
    score: float
    go_around: bool = False


@dataclass(frozen=True)
class ArrivalSelection:
    """The arrivals kept (tracks cropped to the radius) and their ``landings`` (same order); per
    flight segment not kept the reason (:data:`REASONS`); ``flagged`` lists go-arounds (kept or
    not, see ``include_go_arounds``); ``other_airports`` where the others landed."""

    arrivals: tuple[Track, ...]
    landings: tuple[Landing, ...]
    n_segments: int
    excluded: dict[str, str] = field(default_factory=dict)
    flagged: dict[str, str] = field(default_factory=dict)
    other_airports: dict[str, str] = field(default_factory=dict)

    @property
    def counts(self) -> dict[str, int]:
        """Segments not kept, by reason (every reason present, 0 when none)."""
        c = Counter(self.excluded.values())
        return {r: int(c.get(r, 0)) for r in REASONS}

    @property
    def runway_counts(self) -> dict[str, int]:
        """Arrivals kept per landing runway."""
        return dict(sorted(Counter(x.runway for x in self.landings).items()))

    @property
    def runway_of(self) -> dict[str, str]:
        """Each kept arrival's landing runway."""
        return {t.id: x.runway for t, x in zip(self.arrivals, self.landings, strict=True)}


def _course(along: FloatArray, cross: FloatArray) -> float:
    """Course error [rad] of a run of points in a runway frame (0: flying down the centreline
    towards the threshold)."""
    da, dc = along[-1] - along[0], cross[-1] - cross[0]
    if math.hypot(da, dc) < 50.0:
        return math.nan
    return abs(math.atan2(dc, -da))


def _lateral(c: LandingCriteria, along: FloatArray, final: bool = False) -> FloatArray:
    angle = c.final_lateral_angle if final else c.lateral_angle
    return c.lateral_tolerance + np.maximum(along, 0.0) * math.tan(angle)


def fit_end(track: Track, end: RunwayEnd, c: LandingCriteria) -> Landing | None:
    """The landing of ``track`` on ``end`` if it meets the module doc's criteria, else None."""
    elev = end.elevation if math.isfinite(end.elevation) else 0.0
    a, x = runway_frame(end, track.lat, track.lon)
    h = track.altitude - elev
    a_end, x_end, h_end = float(a[-1]), float(x[-1]), float(h[-1])
    j0 = int(np.searchsorted(track.time, track.time[-1] - c.course_window, side="left"))
    j0 = min(j0, track.time.size - 2)
    if c.track_end != "final":
        if not (-end.length - 500.0 <= a_end <= c.threshold_window):
            return None
        if h_end > c.max_threshold_height:
            return None
        fin = np.flatnonzero((a >= 0.0) & (a <= c.final_window))
        # The last contiguous run of final points (an earlier pass is a go-around's).
        if fin.size >= 2:
            run = (
                fin[fin >= fin[np.flatnonzero(np.diff(fin) > 1)[-1] + 1]]
                if np.any(np.diff(fin) > 1)
                else fin
            )
            lat_ok = np.abs(x[run]) <= _lateral(c, a[run])
            if lat_ok.mean() < 0.9:
                return None
            err = _course(a[run], x[run])
        else:
            err = _course(a[j0:], x[j0:])
        if not math.isfinite(err) or err > c.heading_tolerance:
            return None
        tol_h = c.heading_tolerance
    else:
        if not (0.0 < a_end <= c.final_max_distance):
            return None
        if h_end > a_end * math.tan(3.0 * DEG) + c.final_height_margin:
            return None
        err = _course(a[j0:], x[j0:])
        if not math.isfinite(err) or err > c.final_heading_tolerance:
            return None
        tol_h = c.final_heading_tolerance
    tol_x = float(_lateral(c, np.array([a_end]), c.track_end == "final")[0])
    if abs(x_end) > tol_x:
        return None
    score = abs(x_end) / tol_x + err / tol_h
    return Landing(end.airport_icao, end.ident, a_end, x_end, h_end, score)


def _went_around(track: Track, end: RunwayEnd, c: LandingCriteria) -> bool:
    """Whether the track was low on this end's final (within ``final_window``, below
    ``max_threshold_height`` + the glide path) and then climbed by ``go_around_climb`` before
    its end."""
    elev = end.elevation if math.isfinite(end.elevation) else 0.0
    a, x = runway_frame(end, track.lat, track.lon)
    h = track.altitude - elev
    low = (
        (a >= -end.length)
        & (a <= c.final_window)
        & (np.abs(x) <= _lateral(c, a))
        & (h <= c.max_threshold_height + np.maximum(a, 0.0) * math.tan(3.0 * DEG))
    )
    idx = np.flatnonzero(low)
    if idx.size == 0:
        return False
    # After each low point, the highest the track climbs before the end.
    later_max = np.maximum.accumulate(h[::-1])[::-1]
    climb = later_max[idx] - h[idx]
    return bool(np.any(climb >= c.go_around_climb))


def _best(track: Track, ends: Sequence[RunwayEnd], c: LandingCriteria) -> Landing | None:
    fits = [f for e in ends if (f := fit_end(track, e, c)) is not None]
    return min(fits, key=lambda f: f.score) if fits else None


def neighbour_ends(airport: Airport, radius: float) -> tuple[RunwayEnd, ...]:
    """Runway ends of the other aerodromes within ``radius`` [m] of ``airport``."""
    out: list[RunwayEnd] = []
    for a in aerodromes_near(airport.lat, airport.lon, radius):
        if a.ident.upper() != airport.icao.upper():
            out.extend(runway_ends(a.ident))
    return tuple(out)


def classify(
    track: Track,
    airport: Airport,
    ends: Sequence[RunwayEnd],
    others: Sequence[RunwayEnd],
    c: LandingCriteria,
) -> tuple[Landing | None, str | None]:
    """The flight's landing on this airport (with its go-around flag), or None and the reason
    (module doc)."""
    if len(track) < 2:
        return None, "too_short"
    best = _best(track, [*ends, *others], c)
    if best is not None and best.airport_icao == airport.icao:
        end = next(e for e in ends if e.ident == best.runway)
        if _went_around(track, end, c):
            best = Landing(**{**best.__dict__, "go_around": True})
        return best, None
    if best is not None:
        return best, "other_airport"
    r_end = float(distance_from(airport, track.lat[-1:], track.lon[-1:])[0])
    h = track.altitude - airport.elevation
    if r_end <= c.stops_short_distance and h[-1] <= c.stops_short_height:
        return None, "stops_short"
    climb_end = float(h[-1] - h[0])
    if climb_end >= c.go_around_climb and h[-1] >= float(np.max(h)) - 500.0 * FT:
        return None, "departure"
    return None, "overflight"


def select_arrivals(
    tracks: Sequence[Track],
    airport: Airport,
    radius: float,
    criteria: LandingCriteria | None = None,
    min_points: int = 10,
    include_go_arounds: bool = False,
    ends: Sequence[RunwayEnd] | None = None,
) -> ArrivalSelection:
    """The arrivals that land on a runway of ``airport`` (module doc), each cropped to
    ``radius`` [m], with the reason every other segment was not kept. ``ends`` overrides the data
    set's runway ends (an airport configuration's)."""
    c = criteria or LandingCriteria()
    mine = tuple(ends) if ends is not None else runway_ends(airport.icao)
    others = neighbour_ends(airport, c.neighbour_radius)
    kept: list[Track] = []
    landings: list[Landing] = []
    excluded: dict[str, str] = {}
    flagged: dict[str, str] = {}
    other_airports: dict[str, str] = {}
    for t in tracks:
        landing, reason = classify(t, airport, mine, others, c)
        if reason == "other_airport" and landing is not None:
            other_airports[t.id] = f"{landing.airport_icao} {landing.runway}"
        if landing is None or reason is not None:
            excluded[t.id] = reason or "overflight"
            continue
        if landing.go_around:
            flagged[t.id] = "go_around"
            if not include_go_arounds:
                excluded[t.id] = "go_around"
                continue
        cropped = crop_to_radius(t, airport, radius)
        if cropped is None or len(cropped) < min_points:
            excluded[t.id] = "too_short"
            continue
        kept.append(cropped)
        landings.append(landing)
    return ArrivalSelection(
        tuple(kept), tuple(landings), len(tracks), excluded, flagged, other_airports
    )
