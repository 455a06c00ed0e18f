"""Live schedule: reschedule on every update, never moving an STA inside the freeze horizon.

Real AMANs (e.g. the TMA of CTAS, MAESTRO) freeze the STAs of flights close to the runway so
controllers' clearances stay valid. Here a flight whose previous STA at the runway lies within
``freeze_horizon`` of ``now`` (or that was frozen before) keeps its gate and runway times; all
other flights are rescheduled by time-distance blocking (FCFS at the feeder fix, Erzberger &
Pecsvaradi 1972) around them.

ETA windows come from the planner when the flight is on a path of the airport's library
(:func:`tie_to_path`, :func:`planned_window`: earliest/latest achievable gate and threshold
times from the SAP bounds, Ma §2-§4); otherwise :func:`default_window` derives one from the
flight's nominal ETAs with controllability margins. After scheduling, :func:`plan_to_meet`
gives each flight on a path the 4-D plan that meets its STA (DESIGN §1: path selection + SAP
-> ETA window -> scheduler -> planner again).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, fields, replace
from datetime import datetime, timedelta
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike
from pyproj import Geod

from planner.paths import ApproachPath, PathLibrary
from planner.performance import performance
from planner.plan import (
    FlightPlan,
    eta_window,
    field_position,
    plan_flight,
    prepare_path,
    runway_threshold,
)
from planner.scheduling.blocking import Arrivals, BlockingSchedule, schedule_blocking
from planner.scheduling.separation import (
    SeparationRules,
    gate_separation,
    runway_separation,
)
from planner.units import NM, to_posix
from planner.wind import WindProvider


@dataclass(frozen=True)
class LiveFlight:
    """One flight of the live schedule (SI, POSIX seconds).

    Attributes:
        callsign: identifier.
        runway: runway index in the airport configuration.
        wake_category: category in the airport's separation scheme.
        eta_feeder: estimated time at the feeder fix [s].
        eta_gate: nominal time at the gate [s].
        eta_runway: nominal time at the threshold [s].
        gate_earliest: earliest achievable gate time [s].
        gate_latest: latest gate time by speed control [s].
        final_min: shortest flight time gate -> threshold [s].
        final_max: longest flight time gate -> threshold [s].
        final_groundspeed: final-approach ground speed [m/s] (with headwind when known).
        gate_groundspeed: ground speed at the gate [m/s].
        feeder_distance: distance feeder fix -> threshold along the path [m].
        gate_distance: distance gate -> threshold [m].
    """

    callsign: str
    runway: int
    wake_category: str
    eta_feeder: float
    eta_gate: float
    eta_runway: float
    gate_earliest: float
    gate_latest: float
    final_min: float
    final_max: float
    final_groundspeed: float
    gate_groundspeed: float
    feeder_distance: float
    gate_distance: float


def default_window(
    eta_feeder: float,
    eta_gate: float,
    eta_runway: float,
    *,
    speedup: float = 0.05,
    slowdown: float = 0.15,
) -> tuple[float, float, float, float]:
    """A controllability window from nominal ETAs when no planner window is available.

    Speed control can shorten the feeder->gate and gate->threshold flight times by
    ``speedup`` and stretch them by ``slowdown`` (fractions), typical TMA figures (about -5 %
    / +15 % of the flight time).

    Args:
        eta_feeder: time at the feeder fix [s].
        eta_gate: nominal gate time [s].
        eta_runway: nominal threshold time [s].
        speedup: fraction of the flight time that can be gained [-].
        slowdown: fraction of the flight time that can be lost [-].

    Returns:
        (gate_earliest [s], gate_latest [s], final_min [s], final_max [s]).
    """
    upstream = max(eta_gate - eta_feeder, 0.0)
    final = max(eta_runway - eta_gate, 0.0)
    return (
        eta_gate - speedup * upstream,
        eta_gate + slowdown * upstream,
        final * (1.0 - speedup),
        final * (1.0 + slowdown),
    )


@dataclass(frozen=True)
class LiveSchedule:
    """A version of the live schedule.

    Attributes:
        generated_at: when it was computed [POSIX s].
        freeze_horizon: horizon used [s].
        flights: the flights, in the order of the arrays in ``result``.
        result: gate/runway times and absorption per flight.
    """

    generated_at: float
    freeze_horizon: float
    flights: tuple[LiveFlight, ...]
    result: BlockingSchedule

    def index(self) -> dict[str, int]:
        """Callsign -> position in ``flights``."""
        return {f.callsign: i for i, f in enumerate(self.flights)}


def to_arrivals(
    flights: Sequence[LiveFlight],
    rules: SeparationRules,
    *,
    max_path_stretch: float = 180.0,
    frozen_gate: ArrayLike | None = None,
    frozen_runway: ArrayLike | None = None,
) -> Arrivals:
    """Arrays for :func:`schedule_blocking` with the wake and gate separation matrices.

    Args:
        flights: the flights.
        rules: separation scheme and spacings.
        max_path_stretch: delay path stretching can absorb [s]; holding takes the rest.
        frozen_gate: fixed gate times [s] (NaN = free).
        frozen_runway: fixed runway times [s] (NaN = free).
    """
    n = len(flights)
    cats = [f.wake_category for f in flights]

    def col(name: str) -> np.ndarray[tuple[int], np.dtype[np.float64]]:
        return np.array([getattr(f, name) for f in flights], dtype=np.float64).reshape(n)

    nan = np.full(n, np.nan)
    return Arrivals(
        ids=tuple(f.callsign for f in flights),
        eta_feeder=col("eta_feeder"),
        eta_gate=col("eta_gate"),
        eta_runway=col("eta_runway"),
        gate_earliest=col("gate_earliest"),
        gate_latest=col("gate_latest"),
        final_min=col("final_min"),
        final_max=col("final_max"),
        runway=np.array([f.runway for f in flights], dtype=np.int64).reshape(n),
        runway_separation=runway_separation(cats, rules, col("final_groundspeed")),
        gate_separation=gate_separation(rules, col("gate_groundspeed")),
        frozen_gate=nan if frozen_gate is None else np.asarray(frozen_gate, dtype=np.float64),
        frozen_runway=(
            nan.copy() if frozen_runway is None else np.asarray(frozen_runway, dtype=np.float64)
        ),
        max_path_stretch=np.full(n, float(max_path_stretch)),
    )


def reschedule(
    flights: Sequence[LiveFlight],
    rules: SeparationRules,
    *,
    now: float,
    freeze_horizon: float = 1200.0,
    previous: LiveSchedule | Mapping[str, tuple[float, float, bool]] | None = None,
    max_path_stretch: float = 180.0,
) -> LiveSchedule:
    """A new schedule version after any change (new, updated or removed flight).

    A flight present in ``previous`` keeps its STAs when it was frozen there or its STA at the
    threshold lies within ``freeze_horizon`` after ``now``; everyone else is rescheduled.

    Args:
        flights: every flight of the airport now.
        rules: separation rules.
        now: current time [POSIX s].
        freeze_horizon: time before touchdown inside which STAs never move [s].
        previous: the previous schedule version, or its times as ``{callsign: (sta_gate [s],
            sta_runway [s], frozen)}`` (what a stored version keeps), if any.
        max_path_stretch: path-stretch capacity per flight [s].
    """
    n = len(flights)
    fg = np.full(n, np.nan)
    fr = np.full(n, np.nan)
    prev: Mapping[str, tuple[float, float, bool]] = {}
    if isinstance(previous, LiveSchedule):
        res = previous.result
        prev = {
            f.callsign: (float(res.sta_gate[p]), float(res.sta_runway[p]), bool(res.frozen[p]))
            for p, f in enumerate(previous.flights)
        }
    elif previous is not None:
        prev = previous
    for i, f in enumerate(flights):
        old = prev.get(f.callsign)
        if old is not None and (old[2] or old[1] <= now + freeze_horizon):
            fg[i], fr[i] = old[0], old[1]
    arrivals = to_arrivals(
        flights, rules, max_path_stretch=max_path_stretch, frozen_gate=fg, frozen_runway=fr
    )
    result = schedule_blocking(arrivals)
    return LiveSchedule(float(now), float(freeze_horizon), tuple(flights), result)


def update_flight(flights: Sequence[LiveFlight], flight: LiveFlight) -> tuple[LiveFlight, ...]:
    """The flight list with ``flight`` added or replacing the one with its callsign."""
    out = [f for f in flights if f.callsign != flight.callsign]
    out.append(replace(flight))
    return tuple(out)


# ---------------------------------------------------- windows and plans from the planner

ENTRY_RADIUS = 5.0 * NM  # a flight's entry point this close to a path's first waypoint flies it [m]
_GEOD = Geod(ellps="WGS84")


@dataclass(frozen=True)
class PathTie:
    """Which path of the airport's library a flight flies, and why.

    Attributes:
        path: the path.
        method: ``"path_id"`` (the flight named it) or ``"nearest_entry"`` (its first waypoint
            is the nearest to the flight's position or feeder fix).
        entry_offset: distance from the flight's point to the path's first waypoint [m]; NaN
            when the flight named its path without giving a point.
    """

    path: ApproachPath
    method: Literal["path_id", "nearest_entry"]
    entry_offset: float


def tie_to_path(
    library: PathLibrary,
    *,
    path_id: str | None = None,
    point: tuple[float, float] | None = None,
    radius: float = ENTRY_RADIUS,
) -> PathTie | None:
    """The path a flight flies: the one it names, else the one whose entry is nearest.

    Args:
        library: the airport's path library.
        path_id: the path the flight names, if any (None when the library has no such path).
        point: (lat [deg], lon [deg]) where the flight is at its entry time: its position or
            its feeder fix.
        radius: largest distance from ``point`` to a path's first waypoint [m].

    Returns:
        The tie, or None when the flight is not on any path of the library.
    """
    offsets = np.full(len(library.paths), np.nan)
    if point is not None and library.paths:
        first = np.array([[p.waypoints[0].lat, p.waypoints[0].lon] for p in library.paths])
        n = first.shape[0]
        _, _, dist = _GEOD.inv(np.full(n, point[1]), np.full(n, point[0]), first[:, 1], first[:, 0])
        offsets = np.asarray(dist, dtype=np.float64)
    if path_id is not None:
        for k, p in enumerate(library.paths):
            if p.id == path_id:
                return PathTie(p, "path_id", float(offsets[k]))
        return None
    if point is None or not library.paths:
        return None
    k = int(np.argmin(offsets))
    if offsets[k] > radius:
        return None
    return PathTie(library.paths[k], "nearest_entry", float(offsets[k]))


@dataclass(frozen=True)
class PlannedWindow:
    """A flight's ETA window from the planner, in the scheduler's terms (SI, POSIX seconds).

    Attributes:
        path_id: the path flown.
        eta_feeder: entry time at the path's first waypoint [s].
        eta_gate: nominal gate time (SAP 0) [s]; the gate is the path's last waypoint.
        eta_runway: nominal threshold time [s].
        gate_earliest: gate time at SAP_max [s].
        gate_latest: gate time at SAP_min [s].
        runway_earliest: threshold time at SAP_max [s].
        runway_latest: threshold time at SAP_min [s].
        feeder_distance: ground distance entry -> threshold along the path and its final [m].
        gate_distance: ground distance gate -> threshold (the final approach) [m].
        gate_groundspeed: nominal ground speed at the gate (the last waypoint's median) [m/s].
    """

    path_id: str
    eta_feeder: float
    eta_gate: float
    eta_runway: float
    gate_earliest: float
    gate_latest: float
    runway_earliest: float
    runway_latest: float
    feeder_distance: float
    gate_distance: float
    gate_groundspeed: float

    @property
    def final_range(self) -> tuple[float, float]:
        """(shortest, longest) gate -> threshold flight time [s].

        The final is flown at the type's approach speeds whatever the SAP (planner.plan), so
        it only varies with the wind met at different times. Taking it from the fastest and the
        slowest flights makes the scheduler's threshold window exactly the planner's.
        """
        fast = self.runway_earliest - self.gate_earliest
        slow = self.runway_latest - self.gate_latest
        return min(fast, slow), max(fast, slow)

    def to_json(self) -> dict[str, float | str]:
        """The fields as a JSON object (what a stored schedule version keeps)."""
        return {name: getattr(self, name) for name in _WINDOW_FIELDS}

    @classmethod
    def from_json(cls, d: Mapping[str, float | str]) -> PlannedWindow:
        """Inverse of :meth:`to_json`."""
        return cls(str(d["path_id"]), *(float(d[name]) for name in _WINDOW_FIELDS[1:]))


_WINDOW_FIELDS = tuple(f.name for f in fields(PlannedWindow))  # path_id first


def planned_window(
    path: ApproachPath,
    aircraft_type: str,
    entry_time: datetime,
    wind: WindProvider,
    *,
    elevation: float,
    airport_icao: str | None = None,
) -> PlannedWindow:
    """:func:`planner.plan.eta_window` of ``path`` with the distances the schedule needs.

    Args:
        path: the path flown.
        aircraft_type: ICAO type.
        entry_time: time at the path's first waypoint (UTC).
        wind: the forecast (or calm air).
        elevation: runway threshold elevation [m] (as for :func:`planner.plan.plan_flight`).
        airport_icao: the airport the final heads for (the library's, as in ``plan_flight``).
    """
    w = eta_window(
        path, aircraft_type, entry_time, wind, elevation=elevation, airport_icao=airport_icao
    )
    aim = field_position(airport_icao) if airport_icao else None
    end = runway_threshold(airport_icao, path.runway)
    prepared = prepare_path(
        path, performance(aircraft_type), elevation=elevation, aim=aim, threshold=end
    )
    s = prepared.sampled.distance
    return PlannedWindow(
        path_id=path.id,
        eta_feeder=to_posix(entry_time),
        eta_gate=to_posix(w.gate_nominal),
        eta_runway=to_posix(w.runway_nominal),
        gate_earliest=to_posix(w.gate_earliest),
        gate_latest=to_posix(w.gate_latest),
        runway_earliest=to_posix(w.runway_earliest),
        runway_latest=to_posix(w.runway_latest),
        feeder_distance=float(s[prepared.runway]),
        gate_distance=float(s[prepared.runway] - s[prepared.gate]),
        gate_groundspeed=float(path.waypoints[-1].groundspeed.median),
    )


def planned_flight(
    callsign: str,
    window: PlannedWindow,
    *,
    runway: int,
    wake_category: str,
    final_groundspeed: float,
) -> LiveFlight:
    """The scheduler's view of a flight whose window comes from the planner.

    Args:
        callsign: identifier.
        window: the planner's window (:func:`planned_window`).
        runway: runway index in the airport configuration.
        wake_category: category in the airport's separation scheme.
        final_groundspeed: final-approach ground speed for the wake separation [m/s].
    """
    f_lo, f_hi = window.final_range
    return LiveFlight(
        callsign=callsign,
        runway=runway,
        wake_category=wake_category,
        eta_feeder=window.eta_feeder,
        eta_gate=window.eta_gate,
        eta_runway=window.eta_runway,
        gate_earliest=window.gate_earliest,
        gate_latest=window.gate_latest,
        final_min=f_lo,
        final_max=f_hi,
        final_groundspeed=final_groundspeed,
        gate_groundspeed=window.gate_groundspeed,
        feeder_distance=window.feeder_distance,
        gate_distance=window.gate_distance,
    )


def plan_to_meet(
    library: PathLibrary,
    path_id: str,
    aircraft_type: str,
    entry_time: datetime,
    wind: WindProvider,
    *,
    sta_runway: datetime,
    upstream_delay: float = 0.0,
    tolerance: float = 1.0,
    elevation: float | None = None,
) -> FlightPlan:
    """The 4-D plan that meets a scheduled flight's STA at the threshold (DESIGN §1 step 4).

    The delay the schedule absorbs before the gate by path stretching or holding at the feeder
    fix (:class:`~planner.scheduling.blocking.BlockingSchedule`) is flown first: the flight
    enters its path ``upstream_delay`` later; the SAP iteration of
    :func:`planner.plan.plan_flight` then meets ``sta_runway`` on that path.

    Args:
        library: the airport's library.
        path_id: the path the flight flies.
        aircraft_type: ICAO type.
        entry_time: time at the path's first waypoint without the absorbed delay (UTC).
        wind: the forecast (or calm air).
        sta_runway: scheduled time at the threshold (UTC).
        upstream_delay: path stretch + holding before the entry [s].
        tolerance: |ETA - STA| to reach [s].
        elevation: threshold elevation [m] (default: the library airport's).

    Raises:
        InfeasibleTimeError: the STA is outside the path's window from the delayed entry.
    """
    return plan_flight(
        library,
        aircraft_type,
        entry_time + timedelta(seconds=upstream_delay),
        wind,
        sta=sta_runway,
        path_id=path_id,
        tolerance=tolerance,
        elevation=elevation,
    )
