"""Live schedule: reschedule on every update, never moving an STA inside the freeze horizon.

Real AMANs (e.g. the TMA of CTAS, MAESTRO) freeze the STAs of flights close to the runway so
controllers' clearances stay valid. Here a flight whose previous STA at the runway lies within
``freeze_horizon`` of ``now`` (or that was frozen before) keeps its gate and runway times; all
other flights are rescheduled by time-distance blocking (FCFS at the feeder fix, Erzberger &
Pecsvaradi 1972) around them.

ETA windows normally come from the planner (earliest/latest achievable gate and threshold
times from the SAP bounds). Until a flight has a plan, :func:`default_window` derives a window
from its nominal ETAs with controllability margins.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import ArrayLike

from planner.scheduling.blocking import Arrivals, BlockingSchedule, schedule_blocking
from planner.scheduling.separation import (
    SeparationRules,
    gate_separation,
    runway_separation,
)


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
    previous: LiveSchedule | None = None,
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
        previous: the previous schedule version, if any.
        max_path_stretch: path-stretch capacity per flight [s].
    """
    n = len(flights)
    fg = np.full(n, np.nan)
    fr = np.full(n, np.nan)
    if previous is not None:
        prev_idx = previous.index()
        res = previous.result
        for i, f in enumerate(flights):
            p = prev_idx.get(f.callsign)
            if p is None:
                continue
            frozen = bool(res.frozen[p]) or res.sta_runway[p] <= now + freeze_horizon
            if frozen:
                fg[i], fr[i] = res.sta_gate[p], res.sta_runway[p]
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
