"""Inputs and results of Erzberger 4-D trajectory synthesis (all SI: m, m/s, m/s², s, rad).

Frame: the runway-centred frame of Erzberger & Pecsvaradi (1972): origin at touchdown, x along
the landing direction, y to the right, headings clockwise from +x. Times are seconds after the
aircraft is at the initial waypoint (index 0).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import StrEnum


class WaypointKind(StrEnum):
    """Erzberger's waypoint types: the initial position, ordinary (corner rounded by a tangent
    arc) and final heading (passed at the end of the turn that sets the next heading)."""

    INITIAL = "initial"
    ORDINARY = "ordinary"
    FINAL_HEADING = "final_heading"


class SpeedChangeRule(StrEnum):
    """Where a speed change between two legs' levels may start.

    ``ANYWHERE`` (the paper's stated rule, our default): the change ends exactly at the end of
    the turn that closes the leg, wherever it must start; only where it cannot fit (it would
    overlap the previous change or start before the interval) does it start as soon as
    possible. ``WITHIN_LEG`` adds the rule "a speed change may not start before the leg it
    leaves", which reproduces the paper's printed Tmin more closely (see ERZBERGER_EXAMPLE.md).
    """

    ANYWHERE = "anywhere"
    WITHIN_LEG = "within_leg"


@dataclass(frozen=True, slots=True)
class Waypoint:
    """One input waypoint (Erzberger Table 1).

    ``x``, ``y`` [m] in the runway frame; ``altitude`` [m] reached at the end of the waypoint's
    turn (eq. 29); ``speed_min``/``speed_max`` [m/s] airspeed range valid from the end of this
    waypoint's turn to the end of the next one's; ``turn_radius`` [m] (None: from eq. 1 with
    ``SynthesisParams.max_bank``); ``time`` [s] the assigned arrival time (time-controlled
    waypoints must be final-heading waypoints or the last one).
    """

    x: float
    y: float
    altitude: float
    kind: WaypointKind
    speed_min: float
    speed_max: float
    turn_radius: float | None = None
    time: float | None = None


# Airspeed rate limits [m/s²] a synthesis may be asked for: from ~0.04 kt/s (gentler than any
# transport's speed change) to ~1.2 g. Outside them the analytic pieces degenerate: eq. 39's
# τ²·a/(2 V0) and the ramp lengths v²/(2a) overflow or lose every digit (a = 1e-300 m/s²).
ACCEL_MIN = 0.02
ACCEL_MAX = 12.0


@dataclass(frozen=True, slots=True)
class SynthesisParams:
    """Aircraft limits and algorithm settings.

    ``accel`` [m/s²] airspeed acceleration/deceleration limit (``ACCEL_MIN``..``ACCEL_MAX``,
    checked by :func:`~planner.synthesis.synthesize`); ``max_bank`` [rad] bank limit
    (eq. 1 radii and the bank check; None: no check); ``fpa_min``/``fpa_max`` [rad] permissible
    flight-path angles (eq. 29 check); ``time_tolerance`` [s] for the speed-level iteration;
    ``free_speed_level`` [-] the speed level λ flown where no time is assigned at all.
    """

    accel: float
    max_bank: float | None = None
    fpa_min: float = -0.17453292519943295  # -10 deg: steep STOL approaches (paper: -7.5 deg)
    fpa_max: float = 0.17453292519943295  # +10 deg
    speed_change_rule: SpeedChangeRule = SpeedChangeRule.ANYWHERE
    time_tolerance: float = 0.01
    free_speed_level: float = 1.0


@dataclass(frozen=True, slots=True)
class Diagnostic:
    """Why (part of) a synthesis is not feasible, naming the waypoints (0-based indices)."""

    code: str
    message: str
    waypoint_indices: tuple[int, ...]

    @property
    def waypoint_index(self) -> int:
        """The first waypoint named (the one the message is about)."""
        return self.waypoint_indices[0]


@dataclass(frozen=True, slots=True)
class Segment:
    """A straight line or circular arc of the horizontal path, with its leg's altitude profile.

    ``leg`` is the index of the waypoint whose end of turn closes the leg this segment belongs
    to; ``s0`` [m] path distance at its start; ``x0``, ``y0`` [m], ``heading0`` [rad] at its
    start; ``length`` [m]; ``turn`` [rad] signed heading change (>0 right, 0 for a straight);
    ``radius`` [m] (0 for a straight); ``h0`` [m] altitude at its start, ``fpa`` [rad] its
    leg's flight-path angle; ``wind_x``, ``wind_y`` [m/s] the steady wind (blowing towards +x,
    +y) used on it.
    """

    leg: int
    s0: float
    x0: float
    y0: float
    heading0: float
    length: float
    turn: float
    radius: float
    h0: float = 0.0
    fpa: float = 0.0
    wind_x: float = 0.0
    wind_y: float = 0.0

    @property
    def is_arc(self) -> bool:
        """Whether the segment is a circular arc."""
        return self.turn != 0.0


@dataclass(frozen=True, slots=True)
class Piece:
    """A stretch of constant controls inside one segment (one command interval or part of it).

    ``segment`` index; ``p0``, ``p1`` [m] distances from the segment's start; ``t0``, ``t1`` [s];
    ``v0`` [m/s] airspeed at its start, ``accel`` [m/s²] commanded airspeed rate (in turns the
    airspeed follows eq. 38 anchored at ``t0``, ``v0``).
    """

    segment: int
    p0: float
    p1: float
    t0: float
    t1: float
    v0: float
    accel: float


@dataclass(frozen=True, slots=True)
class Command:
    """One row of the command table (Erzberger Table 2): the state at ``t`` and the controls
    held until the next row.

    ``t`` [s], ``x``, ``y`` [m], ``altitude`` [m], ``heading`` [rad] (ground track),
    ``groundspeed``, ``airspeed`` [m/s], ``accel`` [m/s²], ``turn_radius`` [m] or None,
    ``turn`` "left"/"right"/None, ``fpa`` [rad].
    """

    t: float
    x: float
    y: float
    altitude: float
    heading: float
    groundspeed: float
    airspeed: float
    accel: float
    turn_radius: float | None
    turn: str | None
    fpa: float


@dataclass(frozen=True, slots=True)
class TimeWindow:
    """Earliest/latest arrival at a time-controlled waypoint.

    ``t_min``/``t_max`` [s]: flying every interval from the start at its fastest (λ = 1) or
    slowest (λ = 0) levels, as the paper's Table 2 footer. ``t_min_given_previous`` /
    ``t_max_given_previous`` [s]: the window given the profile actually flown up to the
    previous time-controlled waypoint; the assigned time is checked against this one.
    ``t_assigned``, ``t_achieved`` [s]; ``speed_level`` λ [-] of the interval ending here.
    """

    waypoint_index: int
    t_min: float
    t_max: float
    t_min_given_previous: float
    t_max_given_previous: float
    t_assigned: float
    t_achieved: float
    speed_level: float

    @property
    def feasible(self) -> bool:
        """Whether the assigned time lies inside the achievable window."""
        return self.t_min_given_previous <= self.t_assigned <= self.t_max_given_previous


@dataclass(frozen=True, slots=True)
class TurnInfo:
    """A turn of the path: waypoint, ``radius`` [m], ``direction``, ``heading_change`` [rad],
    ``max_bank`` [rad] the largest bank angle needed with the wind (φ = atan(Vg²/(g R)))."""

    waypoint_index: int
    radius: float
    direction: str
    heading_change: float
    max_bank: float


@dataclass(frozen=True, slots=True)
class SynthesisResult:
    """Result of :func:`planner.synthesis.synthesize` (typed like a scipy.optimize result).

    ``feasible`` is False when any diagnostic was raised; the commands are then those of the
    nearest achievable profile (times flown at the window's bound), or empty when the path
    itself cannot be built.
    """

    feasible: bool
    diagnostics: tuple[Diagnostic, ...]
    segments: tuple[Segment, ...] = ()
    pieces: tuple[Piece, ...] = ()
    commands: tuple[Command, ...] = ()
    time_windows: tuple[TimeWindow, ...] = ()
    turns: tuple[TurnInfo, ...] = ()
    leg_end_s: tuple[float, ...] = field(default=())
