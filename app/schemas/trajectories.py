"""Schemas of ``POST /v1/trajectories/synthesize`` (Erzberger 4-D trajectory synthesis).

Aviation units at the boundary (ft, kt, kt/s, deg, s), converted here with ``planner.units``;
the library is SI. Frame: runway-centred (origin at touchdown, x along the landing direction,
y to the right, headings clockwise from +x). Without a ``runway`` the frame's +x counts as true
north for the wind direction (the paper's convention: runway heading 0°).
"""

from __future__ import annotations

import itertools
import json
import math
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import BaseModel, Field, model_validator

from app.schemas.limits import MAX_SYNTHESIS_WAYPOINTS, MAX_WIND_LEVELS, MaxItems
from planner.synthesis import (
    RunwayFrame,
    SpeedChangeRule,
    State,
    SynthesisParams,
    SynthesisResult,
    Waypoint,
    WaypointKind,
    WindProfile,
)
from planner.units import DEG, FT, KT, KT_S, NM, uv_from_wind
from planner.wind import CALM, SteadyWind, WindProvider

EXAMPLE_FILE = (
    Path(__file__).resolve().parent.parent / "demo" / "synthesis" / "erzberger_example.json"
)
EXAMPLE: dict[str, Any] = json.loads(EXAMPLE_FILE.read_text(encoding="utf-8"))

AltitudeFt = Annotated[float, Field(ge=-1500, le=60000, description="Altitude [ft]")]
SpeedKt = Annotated[float, Field(ge=30, le=1000, description="Airspeed [kt]")]
HeadingDeg = Annotated[
    float, Field(ge=-360, le=360, description="Heading [deg], clockwise from +x")
]


class WaypointIn(BaseModel):
    """A waypoint: x/y in the runway frame, or lat/lon with a ``runway``."""

    x_ft: float | None = Field(
        None, ge=-3e6, le=3e6, description="Along the landing direction [ft]"
    )
    y_ft: float | None = Field(
        None, ge=-3e6, le=3e6, description="Right of the landing direction [ft]"
    )
    lat_deg: float | None = Field(None, ge=-90, le=90, description="Latitude [deg WGS-84]")
    lon_deg: float | None = Field(None, ge=-180, le=180, description="Longitude [deg WGS-84]")
    altitude_ft: AltitudeFt
    kind: Literal["initial", "ordinary", "final_heading"]
    turn_radius_ft: float | None = Field(None, ge=100, le=500000, description="Turn radius [ft]")
    speed_min_kt: SpeedKt
    speed_max_kt: SpeedKt
    time_s: float | None = Field(
        None,
        ge=0,
        le=86400,
        description="Assigned time [s] after the initial position (end of turn)",
    )

    @model_validator(mode="after")
    def _one_position(self) -> WaypointIn:
        xy = self.x_ft is not None and self.y_ft is not None
        ll = self.lat_deg is not None and self.lon_deg is not None
        if xy == ll:
            raise ValueError("give either x_ft and y_ft, or lat_deg and lon_deg")
        if self.speed_min_kt > self.speed_max_kt:
            raise ValueError("speed_min_kt exceeds speed_max_kt")
        return self


class WindIn(BaseModel):
    """Steady wind (meteorological: the direction it blows from, true)."""

    speed_kt: float = Field(ge=0, le=300)
    direction_from_deg: float = Field(ge=-360, le=360)


class WindLevelIn(WindIn):
    """One level of a wind profile."""

    altitude_ft: AltitudeFt


class RunwayIn(BaseModel):
    """The runway frame's origin (threshold/touchdown) and true landing heading."""

    threshold_lat_deg: float = Field(ge=-90, le=90)
    threshold_lon_deg: float = Field(ge=-180, le=180)
    heading_deg: float = Field(ge=0, le=360, description="True heading of the landing direction")


class SynthesisIn(BaseModel):
    """Inputs of Erzberger's trajectory synthesizer (the paper's Table 1)."""

    model_config = {"json_schema_extra": {"examples": [EXAMPLE]}}

    waypoints: Annotated[list[WaypointIn], MaxItems(MAX_SYNTHESIS_WAYPOINTS, "waypoints")] = Field(
        min_length=2
    )
    initial_heading_deg: HeadingDeg = 0.0
    final_heading_deg: HeadingDeg = 0.0
    initial_airspeed_kt: SpeedKt
    accel_kt_s: float = Field(ge=0.05, le=20, description="Airspeed acceleration limit [kt/s]")
    max_bank_deg: float | None = Field(None, ge=1, le=75, description="Bank limit [deg]")
    fpa_min_deg: float = Field(-10.0, ge=-45, le=0)
    fpa_max_deg: float = Field(10.0, ge=0, le=45)
    wind: WindIn | None = None
    wind_profile: Annotated[list[WindLevelIn], MaxItems(MAX_WIND_LEVELS, "levels")] | None = Field(
        None, min_length=1, description="Wind by altitude (replaces `wind`), taken per segment"
    )
    runway: RunwayIn | None = None
    sample_interval_s: float | None = Field(None, gt=0.05, le=600)
    speed_change_rule: Literal["anywhere", "within_leg"] = "anywhere"

    @model_validator(mode="after")
    def _frame_needed(self) -> SynthesisIn:
        if self.runway is None and any(w.lat_deg is not None for w in self.waypoints):
            raise ValueError("waypoints in lat/lon need a runway")
        if self.wind is not None and self.wind_profile is not None:
            raise ValueError("give wind or wind_profile, not both")
        # The library checks these too (PlannerError); here they become field-located 422s.
        kinds = [w.kind for w in self.waypoints]
        if kinds[0] != "initial" or "initial" in kinds[1:]:
            raise ValueError("waypoint 0, and only waypoint 0, must be of kind initial")
        if self.waypoints[0].time_s is not None:
            raise ValueError("waypoint 0 is the initial position at time 0: no time_s")
        times = [w.time_s for w in self.waypoints if w.time_s is not None]
        if any(b <= a for a, b in itertools.pairwise(times)):
            raise ValueError("assigned times must increase along the route")
        if self.max_bank_deg is None and any(w.turn_radius_ft is None for w in self.waypoints[1:]):
            raise ValueError("give turn_radius_ft for every waypoint, or max_bank_deg")
        return self

    def frame(self) -> RunwayFrame | None:
        """The runway frame, if a runway was given."""
        if self.runway is None:
            return None
        r = self.runway
        return RunwayFrame(r.threshold_lat_deg, r.threshold_lon_deg, r.heading_deg * DEG)

    def to_domain(self) -> dict[str, Any]:
        """Keyword arguments of ``planner.synthesis.synthesize`` (SI)."""
        frame = self.frame()
        wps = []
        for w in self.waypoints:
            if w.x_ft is not None and w.y_ft is not None:
                x, y = w.x_ft * FT, w.y_ft * FT
            else:
                assert frame is not None and w.lat_deg is not None and w.lon_deg is not None
                xa, ya = frame.to_xy(w.lat_deg, w.lon_deg)
                x, y = float(xa), float(ya)
            wps.append(
                Waypoint(
                    x,
                    y,
                    w.altitude_ft * FT,
                    WaypointKind(w.kind),
                    w.speed_min_kt * KT,
                    w.speed_max_kt * KT,
                    None if w.turn_radius_ft is None else w.turn_radius_ft * FT,
                    w.time_s,
                )
            )
        wind: WindProvider = CALM
        if self.wind is not None:
            wind = SteadyWind(*uv_from_wind(self.wind.speed_kt * KT, self.wind.direction_from_deg))
        elif self.wind_profile is not None:
            levels = sorted(self.wind_profile, key=lambda lv: lv.altitude_ft)
            wind = WindProfile(
                tuple(lv.altitude_ft * FT for lv in levels),
                tuple(lv.speed_kt * KT for lv in levels),
                tuple(lv.direction_from_deg for lv in levels),
            )
        params = SynthesisParams(
            accel=self.accel_kt_s * KT_S,
            max_bank=None if self.max_bank_deg is None else self.max_bank_deg * DEG,
            fpa_min=self.fpa_min_deg * DEG,
            fpa_max=self.fpa_max_deg * DEG,
            speed_change_rule=SpeedChangeRule(self.speed_change_rule),
        )
        return {
            "waypoints": wps,
            "initial_heading": self.initial_heading_deg * DEG,
            "final_heading": self.final_heading_deg * DEG,
            "initial_airspeed": self.initial_airspeed_kt * KT,
            "params": params,
            "wind": wind,
            "frame": frame,
        }


# Library argument names (SI) -> request fields (aviation units), for PlannerError locations.
_FIELD = {
    "accel": "accel_kt_s",
    "initial_airspeed": "initial_airspeed_kt",
    "x": "x_ft",
    "y": "y_ft",
    "altitude": "altitude_ft",
    "speed_min": "speed_min_kt",
    "speed_max": "speed_max_kt",
    "turn_radius": "turn_radius_ft",
    "time": "time_s",
}


def http_loc(loc: tuple[str | int, ...] | None) -> tuple[str | int, ...]:
    """A synthesis error's ``loc`` as a path into this request body."""
    return ("body", *(_FIELD.get(p, p) if isinstance(p, str) else p for p in loc or ()))


class DiagnosticOut(BaseModel):
    """Why the synthesis is not feasible; waypoint indices are 0-based into the request."""

    waypoint_index: int
    waypoint_indices: list[int]
    code: str
    message: str


class CommandOut(BaseModel):
    """A command-table row (the paper's Table 2): state at ``t_s``, controls until the next."""

    t_s: float
    x_ft: float
    y_ft: float
    altitude_ft: float
    heading_deg: float
    groundspeed_kt: float
    airspeed_kt: float
    accel_kt_s: float
    turn_radius_ft: float | None
    turn: Literal["left", "right"] | None
    fpa_deg: float
    lat_deg: float | None = None
    lon_deg: float | None = None
    heading_true_deg: float | None = None


class TimeWindowOut(BaseModel):
    """Achievable window at a time-controlled waypoint.

    ``t_min_s``/``t_max_s``: every interval flown fastest/slowest from the start (the paper's
    Tmin/Tmax); ``*_given_previous_s``: given the times met before (the check applied)."""

    waypoint_index: int
    t_min_s: float
    t_max_s: float
    t_assigned_s: float
    t_achieved_s: float
    t_min_given_previous_s: float
    t_max_given_previous_s: float
    speed_level: float


class TurnOut(BaseModel):
    """A turn and the largest bank angle it needs with the wind."""

    waypoint_index: int
    radius_ft: float
    direction: Literal["left", "right"]
    heading_change_deg: float
    max_bank_deg: float


class SampleOut(BaseModel):
    """Reference state at a sample time."""

    t_s: float
    x_ft: float
    y_ft: float
    altitude_ft: float
    heading_deg: float
    groundspeed_kt: float
    airspeed_kt: float
    bank_deg: float
    distance_nm: float
    lat_deg: float | None = None
    lon_deg: float | None = None


class SynthesisOut(BaseModel):
    """The synthesised 4-D trajectory, or why it cannot be flown."""

    feasible: bool
    diagnostics: list[DiagnosticOut]
    commands: list[CommandOut]
    time_windows: list[TimeWindowOut]
    turns: list[TurnOut]
    path_length_nm: float | None
    samples: list[SampleOut] | None = None

    @classmethod
    def from_domain(
        cls,
        res: SynthesisResult,
        frame: RunwayFrame | None,
        samples: tuple[State, ...] | None = None,
    ) -> SynthesisOut:
        """Convert a library result (SI) to the HTTP units."""
        lat: list[float | None] = [None] * len(res.commands)
        lon: list[float | None] = [None] * len(res.commands)
        if frame is not None and res.commands:
            la, lo = frame.to_latlon([c.x for c in res.commands], [c.y for c in res.commands])
            lat, lon = [float(v) for v in la], [float(v) for v in lo]
        commands = [
            CommandOut(
                t_s=c.t,
                x_ft=c.x / FT,
                y_ft=c.y / FT,
                altitude_ft=c.altitude / FT,
                heading_deg=math.degrees(c.heading),
                groundspeed_kt=c.groundspeed / KT,
                airspeed_kt=c.airspeed / KT,
                accel_kt_s=c.accel / KT_S,
                turn_radius_ft=None if c.turn_radius is None else c.turn_radius / FT,
                turn=c.turn,
                fpa_deg=math.degrees(c.fpa),
                lat_deg=lat[i],
                lon_deg=lon[i],
                heading_true_deg=None
                if frame is None
                else math.degrees(frame.true_heading(c.heading)),
            )
            for i, c in enumerate(res.commands)
        ]
        out_samples = None
        if samples is not None:
            sl: list[float | None] = [None] * len(samples)
            so: list[float | None] = [None] * len(samples)
            if frame is not None and samples:
                la, lo = frame.to_latlon([s.x for s in samples], [s.y for s in samples])
                sl, so = [float(v) for v in la], [float(v) for v in lo]
            out_samples = [
                SampleOut(
                    t_s=s.t,
                    x_ft=s.x / FT,
                    y_ft=s.y / FT,
                    altitude_ft=s.altitude / FT,
                    heading_deg=math.degrees(s.heading),
                    groundspeed_kt=s.groundspeed / KT,
                    airspeed_kt=s.airspeed / KT,
                    bank_deg=math.degrees(s.bank),
                    distance_nm=s.distance / NM,
                    lat_deg=sl[i],
                    lon_deg=so[i],
                )
                for i, s in enumerate(samples)
            ]
        return cls(
            feasible=res.feasible,
            diagnostics=[
                DiagnosticOut(
                    waypoint_index=d.waypoint_index,
                    waypoint_indices=list(d.waypoint_indices),
                    code=d.code,
                    message=d.message,
                )
                for d in res.diagnostics
            ],
            commands=commands,
            time_windows=[
                TimeWindowOut(
                    waypoint_index=w.waypoint_index,
                    t_min_s=w.t_min,
                    t_max_s=w.t_max,
                    t_assigned_s=w.t_assigned,
                    t_achieved_s=w.t_achieved,
                    t_min_given_previous_s=w.t_min_given_previous,
                    t_max_given_previous_s=w.t_max_given_previous,
                    speed_level=w.speed_level,
                )
                for w in res.time_windows
            ],
            turns=[
                TurnOut(
                    waypoint_index=t.waypoint_index,
                    radius_ft=t.radius / FT,
                    direction=t.direction,
                    heading_change_deg=math.degrees(t.heading_change),
                    max_bank_deg=math.degrees(t.max_bank),
                )
                for t in res.turns
            ],
            path_length_nm=(res.leg_end_s[-1] / NM) if res.leg_end_s else None,
            samples=out_samples,
        )
