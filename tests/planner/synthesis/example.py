"""The worked example of Erzberger & Pecsvaradi (1972), corrected Table 1 (ERZBERGER_EXAMPLE.md
in the project's shared notes), in SI."""

from __future__ import annotations

from planner.synthesis import (
    SpeedChangeRule,
    SynthesisParams,
    SynthesisResult,
    Waypoint,
    synthesize,
)
from planner.synthesis import WaypointKind as K
from planner.units import FT, uv_from_wind
from planner.wind import SteadyWind

# kind, x ft, y ft, h ft, turn radius ft, airspeed range ft/s, assigned time s
TABLE1 = [
    (K.INITIAL, 1000, 0, 0, 4000, 135, 135, None),
    (K.ORDINARY, 5000, 0, 600, 4000, 203, 304, None),
    (K.FINAL_HEADING, 15000, 0, 2000, 4000, 203, 304, None),
    (K.ORDINARY, 3000, -3000, 1500, 4000, 135, 203, None),
    (K.ORDINARY, -1500, 4000, 1000, 3000, 110, 135, None),
    (K.FINAL_HEADING, -4500, 0, 590, 1500, 110, 135, 300.0),
    (K.FINAL_HEADING, 0, 0, 0, 1500, 110, 110, 350.0),
]


def waypoints(table: list[tuple] | None = None) -> list[Waypoint]:  # type: ignore[type-arg]
    return [
        Waypoint(x * FT, y * FT, h * FT, k, vmin * FT, vmax * FT, r * FT, t)
        for k, x, y, h, r, vmin, vmax, t in (table or TABLE1)
    ]


def run(
    wps: list[Waypoint] | None = None, rule: SpeedChangeRule = SpeedChangeRule.ANYWHERE
) -> SynthesisResult:
    u, v = uv_from_wind(25.0 * FT, 0.0)  # 25 ft/s from 0°: a headwind on the final heading
    return synthesize(
        wps or waypoints(),
        initial_heading=0.0,
        final_heading=0.0,
        initial_airspeed=135.0 * FT,
        params=SynthesisParams(accel=1.5 * FT, speed_change_rule=rule),
        wind=SteadyWind(u, v),
    )
