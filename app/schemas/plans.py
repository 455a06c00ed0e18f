"""Request/response models of ``POST /v1/plans`` and ``POST /v1/descents/cas-mach-cas``.

Aviation units at the boundary (in every field name); ``to_domain``/``from_domain`` helpers
convert with ``planner.units``.
"""

from __future__ import annotations

import math
from datetime import UTC, datetime
from typing import Annotated, Any, Literal

import numpy as np
import shapely
import shapely.errors
import shapely.geometry
from pydantic import AwareDatetime, BaseModel, Field, field_validator, model_validator

from app.schemas.ids import AircraftType, Callsign, ResourceId
from app.schemas.limits import MAX_NO_GO_AREAS
from app.schemas.reroutes import (
    CorridorWidthNm,
    GridStepNm,
    SafetyDistanceNm,
    area_velocity,
    check_lonlat,
    check_vertices,
)
from planner.descent import DescentConditions, DescentSolution
from planner.flyaround import FlyAroundParams, GeoArea
from planner.kinematics import Trajectory
from planner.paths import ApproachPath
from planner.performance import AircraftPerformance
from planner.plan import Candidate, EtaWindow, FlightPlan
from planner.units import DEG, FT, KT, NM, from_posix, m_to_ft, m_to_nm, ms_to_kt, to_posix

AltitudeFt = Annotated[float, Field(ge=-1500, le=60000, description="Pressure altitude [ft]")]
Mach = Annotated[float, Field(gt=0.1, lt=1.0, description="Mach number [-]")]
MassKg = Annotated[
    float,
    Field(
        ge=1000,
        le=700000,
        description="Aircraft mass [kg]; must lie in the type's OEW..MTOW (default 90 % of its "
        "MLW)",
    ),
]
ENTRY_TIME_RANGE = (datetime(1970, 1, 1, tzinfo=UTC), datetime(3000, 1, 1, tzinfo=UTC))


# --------------------------------------------------------------------------- plans


class FlyAroundIn(BaseModel):
    """How paths are rerouted around ``no_go_areas`` (planner.flyaround)."""

    safety_distance_nm: SafetyDistanceNm = 5.0
    corridor_width_nm: CorridorWidthNm = 3.0
    grid_step_nm: GridStepNm = 1.0

    def to_domain(self, path: ApproachPath, entry: datetime) -> FlyAroundParams:
        """Parameters for splicing ``path``: its mean nominal speed and altitude."""
        wps = path.waypoints
        return FlyAroundParams(
            safety_distance=self.safety_distance_nm * NM,
            corridor_width=self.corridor_width_nm * NM,
            grid_step=self.grid_step_nm * NM,
            speed=max(1.0, float(np.mean([w.groundspeed.median for w in wps]))),
            altitude=float(np.mean([w.altitude.median for w in wps])),
            start_time=to_posix(entry),
        )


def geo_areas(collection: dict[str, Any]) -> list[GeoArea]:
    """GeoJSON FeatureCollection of (Multi)Polygons -> planner GeoAreas.

    A feature's ``properties.speed_kt`` and ``track_deg`` make it a moving area. Raises
    ``Unprocessable`` naming the offending feature.
    """
    from app.errors import Unprocessable

    loc: tuple[str | int, ...] = ("body", "no_go_areas")
    if collection.get("type") != "FeatureCollection" or not isinstance(
        collection.get("features"), list
    ):
        raise Unprocessable("no_go_areas must be a GeoJSON FeatureCollection", loc=loc)
    if len(collection["features"]) > MAX_NO_GO_AREAS:
        raise Unprocessable(
            f"too many no-go areas: at most {MAX_NO_GO_AREAS} are allowed, got "
            f"{len(collection['features'])}",
            loc=(*loc, "features"),
        )
    out = []
    vertices = 0
    for i, feat in enumerate(collection["features"]):
        floc = (*loc, "features", i)
        if not isinstance(feat, dict):
            raise Unprocessable(f"feature {i}: not a GeoJSON Feature object", loc=floc)
        try:
            geom = shapely.geometry.shape(feat["geometry"])
        except (KeyError, TypeError, ValueError, AttributeError, shapely.errors.GEOSException):
            raise Unprocessable(f"feature {i}: not a GeoJSON geometry", loc=floc) from None
        if geom.geom_type not in ("Polygon", "MultiPolygon") or geom.is_empty:
            raise Unprocessable(
                f"feature {i}: a Polygon or MultiPolygon is required, got {geom.geom_type}",
                loc=floc,
            )
        check_lonlat(geom, i, (*floc, "geometry"))
        vertices += check_vertices(geom, vertices, i, (*floc, "geometry"))
        props = feat.get("properties") or {}
        if not isinstance(props, dict):
            raise Unprocessable(
                f"feature {i}: properties must be an object", loc=(*floc, "properties")
            )
        out.append(GeoArea(geom, velocity=area_velocity(props, i, floc)))
    return out


class PlanIn(BaseModel):
    """A flight to plan: it enters the path library's paths at their first waypoint."""

    callsign: Callsign
    aircraft_type: AircraftType
    path_library_id: ResourceId
    path_id: ResourceId | None = Field(
        default=None, description="Force a path; else Ma §4.3 selects"
    )
    entry_time: AwareDatetime = Field(
        description="Time at the paths' first waypoint (UTC), from 1970 to 2999"
    )
    sta: AwareDatetime | None = Field(default=None, description="STA at the runway threshold")
    sta_gate: AwareDatetime | None = Field(
        default=None, description="STA at the gate (the paths' last waypoint), instead of sta"
    )
    grib_id: ResourceId | None = Field(
        default=None, description="Forecast to fly through; still air and ISA when absent"
    )
    tolerance_s: float = Field(default=1.0, gt=0, le=120, description="|ETA - STA| target [s]")
    max_iterations: int = Field(default=20, ge=1, le=100)
    mass_kg: MassKg | None = Field(default=None, description="Mass for the fuel estimate")
    no_go_areas: dict[str, Any] | None = Field(
        default=None,
        description="GeoJSON FeatureCollection of Polygons to fly around (Grevtsov §5); "
        "properties may carry speed_kt and track_deg for a moving area",
    )
    fly_around: FlyAroundIn | None = Field(
        default=None, description="Fly-around parameters (defaults when no_go_areas is given)"
    )
    trajectory_interval_s: float | None = Field(
        default=None,
        gt=0,
        le=3600,
        description="Sampling of the answer's trajectory [s]: the first sample at or after "
        "each multiple of this from the entry, plus the entry, the gate and the threshold; "
        "omitted: every sample of the integration (about one a kilometre)",
    )

    model_config = {
        "json_schema_extra": {
            "examples": [
                {
                    "callsign": "SAS123",
                    "aircraft_type": "A320",
                    "path_library_id": "demo-esgg",
                    "entry_time": "2019-04-10T13:00:00Z",
                    "sta": "2019-04-10T13:17:00Z",
                    "grib_id": "demo-esgg-era5",
                    "tolerance_s": 1.0,
                }
            ]
        }
    }

    @field_validator("entry_time")
    @classmethod
    def _plausible_entry(cls, t: datetime) -> datetime:
        # the trajectory's instants must stay representable (datetime stops at year 9999)
        if not ENTRY_TIME_RANGE[0] <= t < ENTRY_TIME_RANGE[1]:
            raise ValueError("entry_time must lie between 1970 and 2999")
        return t

    @model_validator(mode="after")
    def _one_target(self) -> PlanIn:
        if (self.sta is None) == (self.sta_gate is None):
            raise ValueError("give exactly one of sta and sta_gate")
        return self


class WindowOut(BaseModel):
    """Earliest and latest achievable times at the STA's point (and the nominal one)."""

    earliest: datetime
    nominal: datetime
    latest: datetime


class PathWindowOut(BaseModel):
    """A path's ETA window at the gate and at the runway."""

    gate_earliest: datetime
    gate_nominal: datetime
    gate_latest: datetime
    runway_earliest: datetime
    runway_nominal: datetime
    runway_latest: datetime
    sap_min: float
    sap_max: float

    @classmethod
    def from_domain(cls, w: EtaWindow) -> PathWindowOut:
        """From a planner EtaWindow."""
        return cls(
            gate_earliest=w.gate_earliest,
            gate_nominal=w.gate_nominal,
            gate_latest=w.gate_latest,
            runway_earliest=w.runway_earliest,
            runway_nominal=w.runway_nominal,
            runway_latest=w.runway_latest,
            sap_min=w.sap_min,
            sap_max=w.sap_max,
        )


class CandidateOut(BaseModel):
    """A path the selection considered."""

    path_id: str
    feasible: bool = Field(description="Whether its window contains the STA")
    nominal_time_error_s: float = Field(description="Nominal ETA - STA [s]")
    eta_window: PathWindowOut

    @classmethod
    def from_domain(cls, c: Candidate) -> CandidateOut:
        """From a planner Candidate."""
        return cls(
            path_id=c.path_id,
            feasible=c.feasible,
            nominal_time_error_s=c.nominal_time_error,
            eta_window=PathWindowOut.from_domain(c.window),
        )


class SelectionOut(BaseModel):
    """How the path was chosen."""

    method: Literal["requested", "closest_nominal_time"]
    candidates: list[CandidateOut]


class TrajectoryPointOut(BaseModel):
    """One 4-D trajectory sample."""

    time: datetime
    lat_deg: float
    lon_deg: float
    altitude_ft: float
    distance_nm: float = Field(description="Ground distance flown from the entry [NM]")
    tas_kt: float
    cas_kt: float
    mach: float
    groundspeed_kt: float
    heading_deg: float
    track_deg: float
    wind_u_kt: float
    wind_v_kt: float


def trajectory_out(tr: Trajectory) -> list[TrajectoryPointOut]:
    """Serialise a 1-D planner trajectory."""
    cols = {
        "lat_deg": tr.lat,
        "lon_deg": tr.lon,
        "altitude_ft": m_to_ft(tr.altitude),
        "distance_nm": m_to_nm(tr.distance),
        "tas_kt": ms_to_kt(tr.tas),
        "cas_kt": ms_to_kt(tr.cas),
        "mach": tr.mach,
        "groundspeed_kt": ms_to_kt(tr.groundspeed),
        "heading_deg": tr.heading,
        "track_deg": tr.course,
        "wind_u_kt": ms_to_kt(tr.wind_u),
        "wind_v_kt": ms_to_kt(tr.wind_v),
    }
    rows = np.column_stack([np.round(c, 6) for c in cols.values()]).tolist()
    names = list(cols)
    return [
        TrajectoryPointOut(time=from_posix(t), **dict(zip(names, r, strict=True)))
        for t, r in zip(tr.time.tolist(), rows, strict=True)
    ]


class AdvisoryOut(BaseModel):
    """Advisory check: the flight flying this plan in fast time (planner.simulation), closed
    loop with time control through the plan's forecast. ``meets_sta``: the target point is
    crossed within ``tolerance_s`` of the STA and the aircraft can fly the reference."""

    meets_sta: bool
    tolerance_s: float
    target: Literal["runway", "gate"]
    time_error_s: float | None = Field(description="Flown minus STA at the target [s]")
    gate_time_error_s: float | None = Field(description="Flown minus planned at the gate [s]")
    threshold_time_error_s: float | None = Field(
        description="Flown minus planned at the threshold [s]"
    )
    flyable: bool
    reason: str | None
    max_cross_track_error_nm: float
    fuel_kg: float
    speed_limited_s: float = Field(
        description="Time flown with the airspeed rate at a limit (thrust, speedbrakes) [s]"
    )
    method: str


class PlanOut(BaseModel):
    """A 4-D plan that meets the STA."""

    callsign: str
    aircraft_type: str
    performance_model: str = Field(description="The openap type whose data were used")
    path_id: str
    target: Literal["runway", "gate"]
    selection: SelectionOut
    sap: float = Field(description="Speed adjustment parameter (Ma eq. 5)")
    sap_min: float
    sap_max: float
    iterations: int
    converged: bool
    message: str
    eta: datetime = Field(description="Predicted time at the STA's point")
    eta_gate: datetime
    eta_runway: datetime
    time_error_s: float = Field(description="ETA - STA [s]")
    eta_window: WindowOut
    fuel_kg: float
    mass_kg: float
    wind_source: str
    no_go_areas_applied: bool = False
    advisory: AdvisoryOut | None = Field(
        default=None,
        description="GET /v1/flights/{callsign}/plan only: does the flight flying this plan "
        "meet its STA (fast-time simulation)",
    )
    trajectory: list[TrajectoryPointOut]

    @classmethod
    def from_domain(
        cls,
        body: PlanIn,
        plan: FlightPlan,
        perf: AircraftPerformance,
        wind_source: str,
        no_go_applied: bool = False,
        *,
        with_trajectory: bool = True,
    ) -> PlanOut:
        """From a planner FlightPlan (``with_trajectory=False``: its trajectory left empty,
        for ``app.schemas.plan_json`` to write)."""
        e, n, lt = plan.window.at(plan.target)
        return cls(
            callsign=body.callsign,
            aircraft_type=perf.icao,
            performance_model=perf.model.upper(),
            path_id=plan.path_id,
            target=plan.target,
            selection=SelectionOut(
                method="requested" if body.path_id else "closest_nominal_time",
                candidates=[CandidateOut.from_domain(c) for c in plan.candidates],
            ),
            sap=plan.sap.sap,
            sap_min=plan.sap.sap_min,
            sap_max=plan.sap.sap_max,
            iterations=plan.sap.nit,
            converged=plan.sap.success,
            message=plan.sap.message,
            eta=from_posix(plan.sap.eta),
            eta_gate=plan.eta_gate,
            eta_runway=plan.eta_runway,
            time_error_s=plan.sap.time_error,
            eta_window=WindowOut(earliest=e, nominal=n, latest=lt),
            fuel_kg=plan.fuel,
            mass_kg=plan.mass,
            wind_source=wind_source,
            no_go_areas_applied=no_go_applied,
            trajectory=trajectory_out(plan.trajectory) if with_trajectory else [],
        )


# --------------------------------------------------------------------------- descents


class DescentWindIn(BaseModel):
    """A steady wind during the descent."""

    speed_kt: float = Field(ge=0, le=300)
    direction_from_deg: float = Field(ge=0, le=360, description="Meteorological direction")


class DescentIn(BaseModel):
    """A CAS - M* - CAS idle descent to plan (Grevtsov §4)."""

    aircraft_type: AircraftType
    cruise_altitude_ft: AltitudeFt
    cruise_mach: Mach
    end_altitude_ft: AltitudeFt
    cas_kt: float = Field(gt=80, lt=400, description="CAS of the final constant-CAS part [kt]")
    mach_min: Mach | None = None
    mach_max: Mach | None = None
    mass_kg: MassKg | None = None
    wind: DescentWindIn | None = None
    track_deg: float = Field(
        default=0.0, ge=0, le=360, description="Ground track of the descent (for the wind)"
    )
    required_time_s: float | None = Field(
        default=None, gt=0, le=86400, description="Required time to the end point from now [s]"
    )
    distance_to_go_nm: float | None = Field(
        default=None,
        gt=0,
        le=12000,
        description="Distance from here to the end point [NM] (eq. 24)",
    )

    model_config = {
        "json_schema_extra": {
            "examples": [
                {
                    "aircraft_type": "A320",
                    "cruise_altitude_ft": 37000,
                    "cruise_mach": 0.78,
                    "end_altitude_ft": 10000,
                    "cas_kt": 250,
                    "required_time_s": 2000,
                    "distance_to_go_nm": 200,
                }
            ]
        }
    }

    @model_validator(mode="after")
    def _ordered(self) -> DescentIn:
        if self.end_altitude_ft >= self.cruise_altitude_ft:
            raise ValueError("end_altitude_ft must be below cruise_altitude_ft")
        lo, hi = self.mach_min, self.mach_max
        if lo is not None and hi is not None and lo >= hi:
            raise ValueError("mach_min must be below mach_max")
        return self

    def to_domain(self, perf: AircraftPerformance) -> DescentConditions:
        """Planner DescentConditions in SI."""
        along = cross = 0.0
        if self.wind is not None:
            # wind blows towards direction_from + 180; relative to the track
            rel = (self.wind.direction_from_deg + 180.0 - self.track_deg) * DEG
            along = self.wind.speed_kt * KT * math.cos(rel)
            cross = self.wind.speed_kt * KT * math.sin(rel)
        return DescentConditions(
            perf=perf,
            cruise_altitude=self.cruise_altitude_ft * FT,
            cruise_mach=self.cruise_mach,
            end_altitude=self.end_altitude_ft * FT,
            cas=self.cas_kt * KT,
            mass=self.mass_kg if self.mass_kg is not None else perf.masses.typical_landing,
            wind_along=along,
            wind_cross=cross,
        )


class DescentWindowOut(BaseModel):
    """A time range [s]."""

    min_s: float
    max_s: float


class DescentRowOut(BaseModel):
    """T_des and R_des at one M*."""

    mach: float
    time_s: float
    distance_nm: float


class DescentOut(BaseModel):
    """M*, top of descent and time window (Grevtsov eq. 24, Fig. 3)."""

    mach: float
    top_of_descent_distance_nm: float = Field(description="R_des: TOD lies this far before the end")
    descent_time_s: float
    window: DescentWindowOut = Field(description="Descent time over [mach_min, mach_max]")
    table: list[DescentRowOut]
    success: bool
    message: str
    mach_min: float
    mach_max: float
    mass_kg: float
    fuel_kg: float
    arrival_window: DescentWindowOut | None = Field(
        default=None, description="Time to the end point (cruise + descent) when distance given"
    )
    cruise_groundspeed_kt: float = Field(description="Cruise ground speed needed")
    cruise_speed_change_kt: float = Field(description="Cruise-speed correction (0 inside)")

    @classmethod
    def from_domain(cls, s: DescentSolution, mass: float) -> DescentOut:
        """From a planner DescentSolution."""
        return cls(
            mach=s.mach,
            top_of_descent_distance_nm=s.top_of_descent_distance / NM,
            descent_time_s=s.descent_time,
            window=DescentWindowOut(min_s=s.window[0], max_s=s.window[1]),
            table=[DescentRowOut(mach=m, time_s=t, distance_nm=d / NM) for m, t, d in s.table],
            success=s.success,
            message=s.message,
            mach_min=s.mach_min,
            mach_max=s.mach_max,
            mass_kg=mass,
            fuel_kg=s.fuel,
            arrival_window=(
                DescentWindowOut(min_s=s.arrival_window[0], max_s=s.arrival_window[1])
                if s.arrival_window
                else None
            ),
            cruise_groundspeed_kt=s.cruise_groundspeed / KT,
            cruise_speed_change_kt=s.cruise_speed_change / KT,
        )
