"""Request/response models of the scheduling API (DESIGN.md §4 "Scheduling")."""

from __future__ import annotations

from datetime import UTC, datetime
from typing import Annotated, Any, ClassVar, Literal

import numpy as np
from numpy.typing import NDArray
from pydantic import (
    AwareDatetime,
    BaseModel,
    Field,
    JsonValue,
    ValidationInfo,
    field_validator,
    model_validator,
)

from app.errors import Unprocessable
from app.schemas.fuel import AdvisoryOut
from app.schemas.ids import (
    AircraftType,
    FixName,
    IcaoCode,
    ResourceId,
    RunwayId,
    WakeCategory,
)
from app.schemas.limits import (
    MAX_FEEDER_FIXES,
    MAX_GATES,
    MAX_RUNWAYS,
    MAX_RUNWAYS_IN_USE,
    MAX_SEPARATION_ROWS,
    MAX_SOLVE_AIRCRAFT,
    SOLVE_BODY_BYTES,
    MaxItems,
)
from app.schemas.references import check_airport_references, unknown_runways
from planner.scheduling.problem import LandingProblem, LandingSchedule, make_problem
from planner.scheduling.separation import SeparationRules, final_groundspeed, runway_separation
from planner.units import KT

Seconds = Annotated[float, Field(description="Time [s]")]
# Problem times on any origin: OR-Library instants are small, POSIX ones about 1.8e9 s.
ProblemTime = Annotated[float, Field(ge=-1e10, le=1e10, allow_inf_nan=False)]
CostRate = Annotated[float, Field(ge=0, le=1e6, allow_inf_nan=False)]
SeparationS = Annotated[float, Field(ge=0, le=86400, allow_inf_nan=False)]
# Instants of a live flight: wide enough for any replay, narrow enough that every derived
# time (+ hours of delay) stays a valid datetime.
_EPOCH = datetime(1970, 1, 1, tzinfo=UTC)
_END = datetime(2200, 1, 1, tzinfo=UTC)


class SolveAircraft(BaseModel):
    """One aircraft of a static landing problem (times in seconds on any common origin)."""

    id: ResourceId
    earliest_s: ProblemTime = Field(description="Earliest landing time [s]")
    target_s: ProblemTime = Field(description="Target landing time [s]")
    latest_s: ProblemTime = Field(description="Latest landing time [s]")
    cost_early_per_s: CostRate = Field(1.0, description="Cost per second early [1/s]")
    cost_late_per_s: CostRate = Field(1.0, description="Cost per second late [1/s]")
    wake_category: WakeCategory | None = Field(
        None, description="ICAO J/H/M/L or RECAT-EU A..F; needed when `separation` is given"
    )
    groundspeed_kt: float | None = Field(
        None, ge=30, le=400, description="Final-approach ground speed [kt]; default per category"
    )


class SolveIn(BaseModel):
    """Stateless what-if solver input."""

    aircraft: Annotated[list[SolveAircraft], MaxItems(MAX_SOLVE_AIRCRAFT, "aircraft")] = Field(
        min_length=1
    )
    separation_s: (
        Annotated[
            list[Annotated[list[SeparationS], MaxItems(MAX_SEPARATION_ROWS, "columns")]],
            MaxItems(MAX_SEPARATION_ROWS, "rows"),
        ]
        | None
    ) = Field(None, description="Full separation matrix [s], row = leader, column = follower")
    separation: Literal["icao", "recat_eu"] | None = None
    runways: int = Field(1, ge=1, le=10)
    method: Literal["fcfs", "cps", "optimal"] = "optimal"
    max_shift: int = Field(2, ge=0, le=6, description="CPS maximum position shift")
    time_limit_s: float = Field(10.0, gt=0, le=600, description="Solver time limit [s]")

    MAX_BODY_BYTES: ClassVar[int] = SOLVE_BODY_BYTES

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

    def to_domain(self) -> LandingProblem:
        """The landing problem: times as given [s], separations in seconds.

        ``separation_s`` as given (422 unless n x n), else the ``separation`` scheme's
        runway separations between the aircraft's wake categories at their final-approach
        ground speeds (422 for a category the scheme does not know).
        """
        return make_problem(
            [a.earliest_s for a in self.aircraft],
            [a.target_s for a in self.aircraft],
            [a.latest_s for a in self.aircraft],
            self._separation(),
            cost_early=[a.cost_early_per_s for a in self.aircraft],
            cost_late=[a.cost_late_per_s for a in self.aircraft],
            n_runways=self.runways,
            ids=[a.id for a in self.aircraft],
        )

    def _separation(self) -> NDArray[np.float64]:
        """``S_ij`` [s], row = leader, column = follower."""
        n = len(self.aircraft)
        if self.separation_s is not None:
            if len(self.separation_s) != n or any(len(row) != n for row in self.separation_s):
                raise Unprocessable(f"separation_s must be {n}x{n}", loc=("body", "separation_s"))
            return np.asarray(self.separation_s, dtype=np.float64)
        rules = SeparationRules(scheme=self.separation or "icao")
        cats = []
        for i, a in enumerate(self.aircraft):
            if a.wake_category not in rules.categories:
                raise Unprocessable(
                    f"wake_category must be one of {rules.categories} without separation_s",
                    loc=("body", "aircraft", i, "wake_category"),
                )
            cats.append(a.wake_category)
        gs = final_groundspeed(cats, rules)
        given = [a.groundspeed_kt for a in self.aircraft]
        gs = np.array([g * KT if g is not None else d for g, d in zip(given, gs, strict=True)])
        return runway_separation(cats, rules, gs)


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

    @classmethod
    def from_domain(cls, problem: LandingProblem, res: LandingSchedule, elapsed: float) -> SolveOut:
        """The landings in landing order (runways numbered from 1); ``elapsed`` [s]."""
        return cls(
            landings=[
                Landing(
                    id=problem.ids[i], runway=int(res.runway[i]) + 1, time_s=float(res.times[i])
                )
                for i in res.order()
            ],
            cost=res.cost,
            method=res.method,
            optimal=res.optimal,
            gap=res.gap,
            feasible=res.feasible,
            message=res.message,
            elapsed_s=elapsed,
        )


class RunwayConfig(BaseModel):
    """A landing runway."""

    id: RunwayId
    threshold_lat_deg: float = Field(ge=-90, le=90)
    threshold_lon_deg: float = Field(ge=-180, le=180)
    heading_deg: float = Field(ge=0, lt=360, description="True heading of the landing direction")
    gate_distance_nm: float = Field(
        10.0, gt=0, le=40, description="Gate (merge point / FAF) distance to threshold [NM]"
    )
    elevation_ft: float | None = Field(
        None, ge=-1500, le=20000, description="Threshold elevation [ft] (null: not known)"
    )


class FeederFix(BaseModel):
    """A feeder fix (metering fix) of an arrival flow."""

    name: FixName
    lat_deg: float = Field(ge=-90, le=90)
    lon_deg: float = Field(ge=-180, le=180)
    distance_to_threshold_nm: float = Field(gt=0, le=300, description="Along the path [NM]")
    runway: RunwayId | None = Field(None, description="The runway its flow lands on")


class AirportIn(BaseModel):
    """Airport configuration for the live schedule."""

    runways: Annotated[list[RunwayConfig], MaxItems(MAX_RUNWAYS, "runways")] = Field(
        default_factory=list,
        description="The landing runway ends; empty or left out on a PUT: the airport's runway "
        "ends from the registry data set (OurAirports, planner.aerodromes)",
    )
    gates: Annotated[list[dict[str, JsonValue]], MaxItems(MAX_GATES, "gates")] = Field(
        default_factory=list,
        description="Gates (merge points / final approach fixes) as kept with the "
        "configuration; each runway's gate distance is its gate_distance_nm",
    )
    feeder_fixes: Annotated[list[FeederFix], MaxItems(MAX_FEEDER_FIXES, "feeder fixes")] = Field(
        default_factory=list
    )
    separation: Literal["icao", "recat_eu"] = "icao"
    path_library_id: ResourceId | None = Field(
        None,
        description="Path library whose paths the arrivals fly: flights on one of its paths get "
        "their ETA windows and plans from the planner (else from the flight record)",
    )
    freeze_horizon_s: float = Field(1200.0, ge=0, le=7200)
    max_path_stretch_s: float = Field(180.0, ge=0, le=1800)
    gate_spacing_nm: float = Field(5.0, gt=0, le=20)
    plan_tolerance_s: float = Field(
        1.0, gt=0, le=30, description="|ETA - STA| the plans of scheduled flights reach [s]"
    )
    runways_in_use: (
        Annotated[list[RunwayId], MaxItems(MAX_RUNWAYS_IN_USE, "runways in use")] | None
    ) = Field(
        None,
        description="Ids of the runways arrivals land on now (null: every runway). A planner "
        "changes it with PUT /v1/airports/{icao}/runways-in-use; each change is a new schedule "
        "version. Surveillance-tracked flights are matched only to paths of these runways",
    )
    surveillance_radius_nm: float = Field(
        100.0,
        gt=0,
        le=300,
        description="Surveillance reports farther than this from the airport (the mean of its "
        "thresholds) are dropped; an inbound flight inside it joins the schedule [NM]",
    )
    track_timeout_s: float = Field(
        300.0,
        gt=0,
        le=3600,
        description="A surveillance-tracked flight without a report for this long (of the "
        "feed's time) leaves the schedule as lost [s]",
    )

    @model_validator(mode="after")
    def _references_known(self) -> AirportIn:
        if self.runways:
            check_airport_references(self)
        return self

    def runways_active(self) -> list[RunwayConfig]:
        """The runways in use (every runway when none is set), in configuration order."""
        if not self.runways_in_use:
            return list(self.runways)
        return [r for r in self.runways if r.id in self.runways_in_use]


def unknown_runway(runways: list[RunwayConfig], ids: list[str], loc: tuple[str | int, ...]) -> None:
    """422 naming the first id of ``ids`` that is no runway of ``runways`` (and the known ones)."""
    unknown_runways(runways, ids, loc)


class RunwaysInUseIn(BaseModel):
    """The runways arrivals land on now (a planner's change of the runway configuration)."""

    runways: Annotated[list[RunwayId], MaxItems(MAX_RUNWAYS_IN_USE, "runways")] = Field(
        min_length=1, description="Runway ids of the airport configuration"
    )
    time: AwareDatetime | None = Field(
        None,
        description="When the change is made (default: the server's clock); the new schedule's "
        "freeze horizon counts from it (a replay gives its own time)",
    )

    model_config = {"json_schema_extra": {"examples": [{"runways": ["03"]}]}}

    @model_validator(mode="after")
    def _plausible(self) -> RunwaysInUseIn:
        if self.time is not None and not _EPOCH <= self.time < _END:
            raise ValueError("time must lie in 1970 .. 2200")
        return self


class RunwaysInUseOut(BaseModel):
    """The runways in use and the schedule version that applied them."""

    airport_icao: str
    runways_in_use: list[str]
    version: int = Field(description="The schedule version stored by this change")


class AirportOut(AirportIn):
    """Stored airport configuration."""

    icao: str


class Position(BaseModel):
    """A flight's position (WGS-84)."""

    lat_deg: float = Field(ge=-90, le=90)
    lon_deg: float = Field(ge=-180, le=180)


_INSTANTS = ("eta_feeder", "time", "eta_gate", "eta_runway", "gate_earliest", "gate_latest")
# Which instants of a flight record each one may not precede.
_NOT_BEFORE: dict[str, tuple[str, ...]] = {
    "eta_gate": ("eta_feeder", "time"),
    "eta_runway": ("eta_feeder", "time", "eta_gate"),
    "gate_earliest": ("eta_feeder", "time"),
    "gate_latest": ("eta_feeder", "time", "gate_earliest"),
}


class FlightIn(BaseModel):
    """A flight registered with an airport's live schedule.

    Where the flight is at its entry time: at ``feeder_fix`` at ``eta_feeder``, or at
    ``position`` at ``time``.

    Its ETA window comes from the planner when the airport has a path library and the flight is
    on one of its paths: the path named by ``path_id``, else the path whose first waypoint is
    nearest ``position`` (or the feeder fix) within 5 NM; the entry time is then the time at the
    path's first waypoint. Otherwise the window comes from here: the explicit
    ``gate_earliest``/``gate_latest`` if given, else a default controllability margin
    (-5 %/+15 % of the flight times).
    """

    model_config = {
        "json_schema_extra": {
            "examples": [
                {
                    "airport_icao": "ESGG",
                    "aircraft_type": "A320",
                    "feeder_fix": "ENTRY-SW",
                    "eta_feeder": "2019-04-10T08:00:00Z",
                }
            ]
        }
    }

    airport_icao: IcaoCode
    aircraft_type: AircraftType
    wake_category: WakeCategory | None = None
    feeder_fix: FixName | None = Field(None, description="One of the airport's feeder fixes")
    position: Position | None = Field(
        None, description="Where the flight is at `time` (instead of a feeder fix)"
    )
    path_id: ResourceId | None = Field(
        None, description="The path of the airport's library the flight flies (else matched)"
    )
    runway: RunwayId | None = Field(None, description="One of the airport's runways")
    eta_feeder: AwareDatetime | None = Field(None, description="Time at the feeder fix")
    time: AwareDatetime | None = Field(None, description="Time at `position` (or eta_feeder)")
    eta_gate: AwareDatetime | None = Field(None, description="Not before the entry time")
    eta_runway: AwareDatetime | None = Field(
        None, description="Not before eta_gate (nor the entry time)"
    )
    gate_earliest: AwareDatetime | None = Field(None, description="Not before the entry time")
    gate_latest: AwareDatetime | None = Field(None, description="Not before gate_earliest")
    final_groundspeed_kt: float | None = Field(
        None, ge=30, le=300, description="Final-approach ground speed [kt]; default per category"
    )

    @field_validator(*_INSTANTS)
    @classmethod
    def _plausible(cls, t: datetime | None, info: ValidationInfo) -> datetime | None:
        if t is not None and not _EPOCH <= t < _END:
            raise ValueError(f"{info.field_name} must lie in 1970 .. 2200")
        return t

    @model_validator(mode="after")
    def _one_time(self) -> FlightIn:
        if (self.eta_feeder is None) == (self.time is None):
            raise ValueError("give exactly one of eta_feeder and time")
        return self

    @property
    def entry_time(self) -> datetime:
        """The time at the feeder fix or the position."""
        t = self.eta_feeder or self.time
        assert t is not None  # the validator guarantees one
        return t


class FlightPut(FlightIn):
    """The body of ``PUT /v1/flights/{callsign}``: a flight record whose instants are in time
    order (entry, then gate, then runway; the gate window after the entry), its runway and
    feeder fix among the airport's (checked against the configuration when it is stored)."""

    @field_validator("eta_gate", "eta_runway", "gate_earliest", "gate_latest")
    @classmethod
    def _in_time_order(cls, t: datetime | None, info: ValidationInfo) -> datetime | None:
        # each instant against the ones declared before it (info.data holds those that passed)
        if t is None:
            return t
        for before in _NOT_BEFORE[str(info.field_name)]:
            b = info.data.get(before)
            if b is not None and t < b:
                raise ValueError(
                    f"{info.field_name} ({t.isoformat()}) is before {before} ({b.isoformat()})"
                )
        return t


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


class EtaWindowOut(BaseModel):
    """The window the scheduler used for a flight, and where it came from."""

    source: Literal["planner", "flight_record", "surveillance"] = Field(
        description="planner: planner.plan.eta_window on the flight's path in the forecast "
        "wind; flight_record: the record's explicit or default window; surveillance: margins "
        "around the predicted ETA from the flight's newest position (see `prediction`)"
    )
    path_id: str | None = None
    path_match: Literal["path_id", "nearest_entry"] | None = Field(
        None, description="How the flight was tied to its path"
    )
    entry_offset_nm: float | None = Field(
        None, description="Distance from its position/feeder fix to the path's first waypoint"
    )
    wind_source: str | None = Field(
        None, description="grib:<id> (newest stored forecast covering the flight) or calm air"
    )
    gate_earliest: AwareDatetime
    gate_nominal: AwareDatetime
    gate_latest: AwareDatetime
    runway_earliest: AwareDatetime
    runway_nominal: AwareDatetime
    runway_latest: AwareDatetime
    note: str | None = Field(None, description="Why the planner's window was not used, if so")


class PlanSummary(BaseModel):
    """The 4-D plan meeting the flight's STA (full trajectory: GET /v1/flights/{callsign}/plan)."""

    path_id: str
    sap: float = Field(description="Speed adjustment parameter (Ma eq. 5)")
    iterations: int
    converged: bool
    entry_time: AwareDatetime = Field(
        description="Time it enters its path: entry + path stretch + holding at the feeder fix"
    )
    eta_gate: AwareDatetime
    eta_runway: AwareDatetime
    time_error_s: float = Field(description="eta_runway - sta_runway [s]")
    gate_time_error_s: float = Field(description="eta_gate - sta_gate [s]")
    fuel_kg: float
    wind_source: str


class EtaPrediction(BaseModel):
    """The learnt prediction of a surveillance-tracked flight's landing (its latest match)."""

    path_id: str = Field(description="The matched path of the airport's library")
    runway: str | None = Field(description="The path's runway, when the library labels it")
    eta_runway_p50: AwareDatetime = Field(description="Median predicted time at the threshold")
    eta_runway_p10: AwareDatetime | None = Field(
        description="Lower end of the 80% interval (null when the model gives none)"
    )
    eta_runway_p90: AwareDatetime | None = Field(
        description="Upper end of the 80% interval (null when the model gives none)"
    )
    time_to_go_s: float = Field(description="P50 time to the threshold from `at` [s]")
    distance_to_go_nm: float = Field(description="Along the path to the threshold [NM]")
    probability: float | None = Field(description="The path's probability among the candidates")
    at: AwareDatetime = Field(description="Time of the report the prediction was made from")
    model: str = Field(description="What predicted it")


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
    eta_window: EtaWindowOut | None = None
    plan: PlanSummary | None = Field(
        None, description="The 4-D plan meeting the STAs, for flights on a library path"
    )
    plan_note: str | None = Field(None, description="Why the flight has no plan, if so")
    prediction: EtaPrediction | None = Field(
        None,
        description="P50 and 80% interval of the ETA at the threshold from the flight's track "
        "(surveillance-tracked flights on a library path; null otherwise)",
    )
    advisory: AdvisoryOut | None = Field(
        None, description="The cheapest way to absorb the delay in fuel (beside `absorption`)"
    )
    fuel_kg: float | None = Field(None, description="Extra fuel of the advised absorption [kg]")


class ScheduleOut(BaseModel):
    """The latest schedule version of an airport."""

    airport_icao: str
    version: int
    generated_at: AwareDatetime
    freeze_horizon_s: float
    sequence: list[SequenceEntry]

    @classmethod
    def from_document(cls, icao: str, version: int, doc: dict[str, Any]) -> ScheduleOut:
        """A stored version's document without its private (``_``) keys."""
        return cls(
            airport_icao=icao,
            version=version,
            generated_at=doc["generated_at"],
            freeze_horizon_s=doc["freeze_horizon_s"],
            sequence=[
                {k: v for k, v in e.items() if not k.startswith("_")} for e in doc["sequence"]
            ],
        )
