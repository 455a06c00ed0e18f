"""Request/response models of the scheduling API (DESIGN.md §4 "Scheduling")."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import AwareDatetime, BaseModel, Field

Seconds = Annotated[float, Field(description="Time [s]")]


class SolveAircraft(BaseModel):
    """One aircraft of a static landing problem (times in seconds on any common origin)."""

    id: str
    earliest_s: float = Field(description="Earliest landing time [s]")
    target_s: float = Field(description="Target landing time [s]")
    latest_s: float = Field(description="Latest landing time [s]")
    cost_early_per_s: float = Field(1.0, ge=0, description="Cost per second early [1/s]")
    cost_late_per_s: float = Field(1.0, ge=0, description="Cost per second late [1/s]")
    wake_category: str | None = Field(
        None, description="ICAO J/H/M/L or RECAT-EU A..F; needed when `separation` is given"
    )
    groundspeed_kt: float | None = Field(
        None, gt=0, le=400, description="Final-approach ground speed [kt]; default per category"
    )


class SolveIn(BaseModel):
    """Stateless what-if solver input."""

    aircraft: list[SolveAircraft] = Field(min_length=1, max_length=1000)
    separation_s: list[list[float]] | None = Field(
        None, description="Full separation matrix [s], row = leader, column = follower"
    )
    separation: Literal["icao", "recat_eu"] | None = None
    runways: int = Field(1, ge=1, le=10)
    method: Literal["fcfs", "cps", "optimal"] = "optimal"
    max_shift: int = Field(2, ge=0, le=6, description="CPS maximum position shift")
    time_limit_s: float = Field(10.0, gt=0, le=600, description="Solver time limit [s]")

    model_config = {
        "json_schema_extra": {
            "examples": [
                {
                    "aircraft": [
                        {"id": "A", "earliest_s": 0, "target_s": 60, "latest_s": 600},
                        {"id": "B", "earliest_s": 0, "target_s": 70, "latest_s": 600},
                    ],
                    "separation_s": [[0, 90], [120, 0]],
                    "runways": 1,
                    "method": "optimal",
                }
            ]
        }
    }


class Landing(BaseModel):
    """Assigned landing."""

    id: str
    runway: int
    time_s: float


class SolveOut(BaseModel):
    """Solver result."""

    landings: list[Landing]
    cost: float
    method: str
    optimal: bool
    gap: float | None = None
    feasible: bool
    message: str
    elapsed_s: float


class RunwayConfig(BaseModel):
    """A landing runway."""

    id: str
    threshold_lat_deg: float = Field(ge=-90, le=90)
    threshold_lon_deg: float = Field(ge=-180, le=180)
    heading_deg: float = Field(ge=0, lt=360, description="True heading of the landing direction")
    gate_distance_nm: float = Field(
        10.0, gt=0, le=40, description="Gate (merge point / FAF) distance to threshold [NM]"
    )


class FeederFix(BaseModel):
    """A feeder fix (metering fix) of an arrival flow."""

    name: str
    lat_deg: float = Field(ge=-90, le=90)
    lon_deg: float = Field(ge=-180, le=180)
    distance_to_threshold_nm: float = Field(gt=0, le=300, description="Along the path [NM]")
    runway: str | None = None


class AirportIn(BaseModel):
    """Airport configuration for the live schedule."""

    runways: list[RunwayConfig] = Field(min_length=1)
    gates: list[dict[str, object]] = Field(default_factory=list)
    feeder_fixes: list[FeederFix] = Field(default_factory=list)
    separation: Literal["icao", "recat_eu"] = "icao"
    path_library_id: str | None = None
    freeze_horizon_s: float = Field(1200.0, ge=0, le=7200)
    max_path_stretch_s: float = Field(180.0, ge=0, le=1800)
    gate_spacing_nm: float = Field(5.0, gt=0, le=20)


class AirportOut(AirportIn):
    """Stored airport configuration."""

    icao: str


class FlightIn(BaseModel):
    """A flight registered with an airport's live schedule.

    Until the flight has a plan (POST /v1/plans), its window comes from here: the explicit
    ``gate_earliest``/``gate_latest`` if given, else a default controllability margin
    (-5 %/+15 % of the flight times).
    """

    airport_icao: str = Field(min_length=4, max_length=4)
    aircraft_type: str = Field(min_length=2, max_length=4)
    wake_category: str | None = None
    feeder_fix: str | None = None
    runway: str | None = None
    eta_feeder: AwareDatetime
    eta_gate: AwareDatetime | None = None
    eta_runway: AwareDatetime | None = None
    gate_earliest: AwareDatetime | None = None
    gate_latest: AwareDatetime | None = None
    final_groundspeed_kt: float | None = Field(None, gt=0, le=300)

    model_config = {
        "json_schema_extra": {
            "examples": [
                {
                    "airport_icao": "ESGG",
                    "aircraft_type": "A320",
                    "feeder_fix": "LOBBI",
                    "eta_feeder": "2019-04-10T08:00:00Z",
                }
            ]
        }
    }


class FlightOut(FlightIn):
    """A stored flight."""

    callsign: str


class FlightList(BaseModel):
    """Collection of flights."""

    items: list[FlightOut]


class Absorption(BaseModel):
    """Where the delay goes [s]."""

    speed_s: float
    path_stretch_s: float
    holding_s: float


class SequenceEntry(BaseModel):
    """One flight of the schedule."""

    callsign: str
    runway: str
    position: int
    eta_gate: AwareDatetime
    sta_gate: AwareDatetime
    eta_runway: AwareDatetime
    sta_runway: AwareDatetime
    delay_s: float
    absorption: Absorption
    frozen: bool
    plan: dict[str, object] | None = Field(
        None, description="The 4-D plan meeting the STAs (from /v1/plans) when available"
    )


class ScheduleOut(BaseModel):
    """The latest schedule version of an airport."""

    airport_icao: str
    version: int
    generated_at: AwareDatetime
    freeze_horizon_s: float
    sequence: list[SequenceEntry]
