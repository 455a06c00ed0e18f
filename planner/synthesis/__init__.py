"""Erzberger & Pecsvaradi (1972) 4-D trajectory synthesis.

From waypoints, turn radii, airspeed ranges, the acceleration limit and assigned times, build a
path of lines and arcs (eqs. 1–28), a constant-angle altitude profile (eq. 29) and a
wind-compensated airspeed profile (eqs. 33–41) that meets the times, or say why it cannot.
Everything SI; see :func:`synthesize`.
"""

from __future__ import annotations

from planner.synthesis.commands import State
from planner.synthesis.commands import reference_state as _reference_state
from planner.synthesis.commands import sample as _sample
from planner.synthesis.core import synthesize
from planner.synthesis.frames import RunwayFrame
from planner.synthesis.model import (
    Command,
    Diagnostic,
    Piece,
    Segment,
    SpeedChangeRule,
    SynthesisParams,
    SynthesisResult,
    TimeWindow,
    TurnInfo,
    Waypoint,
    WaypointKind,
)
from planner.synthesis.speed import kinematics
from planner.synthesis.winds import WindProfile


def reference_state(result: SynthesisResult, t: float) -> State:
    """Reference state at time ``t`` [s], computed analytically from the command in force."""
    return _reference_state(result.segments, kinematics(result.segments), result.pieces, t)


def sample(result: SynthesisResult, interval: float) -> tuple[State, ...]:
    """Reference states every ``interval`` [s] from time 0, plus the final state."""
    return _sample(result.segments, kinematics(result.segments), result.pieces, interval)


__all__ = [
    "Command",
    "Diagnostic",
    "Piece",
    "RunwayFrame",
    "Segment",
    "SpeedChangeRule",
    "State",
    "SynthesisParams",
    "SynthesisResult",
    "TimeWindow",
    "TurnInfo",
    "Waypoint",
    "WaypointKind",
    "WindProfile",
    "reference_state",
    "sample",
    "synthesize",
]
