"""Request/response models of ``POST /v1/trajectories/min-fuel`` and the schedule's advisories.

Aviation units at the boundary (in every field name); ``to_domain``/``from_domain`` convert
with ``planner.units``.
"""

from __future__ import annotations

import math
from typing import Annotated, Literal

from pydantic import AwareDatetime, BaseModel, Field, model_validator

from app.schemas.ids import AircraftType, ResourceId
from app.schemas.limits import MAX_ROUTE_POINTS, MaxItems
from app.schemas.plans import AltitudeFt, Mach, MassKg
from planner.fuel.absorption import Advice
from planner.fuel.model import EnergyModel
from planner.fuel.optimum import MinFuelProblem, MinFuelProfile, default_limits
from planner.fuel.programmes import Limits
from planner.fuel.wind import RouteWind, route_length, route_wind
from planner.units import DEG, FT, KT, NM, m_to_ft, m_to_nm, ms_to_kt
from planner.wind import SteadyWind, WindProvider


class RoutePointIn(BaseModel):
    """A route point (WGS-84)."""

    lat_deg: float = Field(ge=-90, le=90)
    lon_deg: float = Field(ge=-180, le=180)


class CruiseLimitsIn(BaseModel):
    """Cruise limits (GD eq. 6: h_min1, h_max1 and the Mach range of the cruise)."""

    mach_min: Mach = 0.5
    mach_max: Mach | None = Field(None, description="Default: the type's MMO")
    altitude_min_ft: AltitudeFt = 20000.0
    altitude_max_ft: AltitudeFt | None = Field(None, description="Default: the type's ceiling")

    @model_validator(mode="after")
    def _ordered(self) -> CruiseLimitsIn:
        if self.mach_max is not None and self.mach_max <= self.mach_min:
            raise ValueError("mach_max must be above mach_min")
        if self.altitude_max_ft is not None and self.altitude_max_ft <= self.altitude_min_ft:
            raise ValueError("altitude_max_ft must be above altitude_min_ft")
        return self


class UniformWindIn(BaseModel):
    """A steady wind, the same everywhere."""

    speed_kt: float = Field(ge=0, le=300)
    direction_from_deg: float = Field(ge=0, le=360, description="Meteorological direction")


class MinFuelIn(BaseModel):
    """A minimum-fuel flight of given range within a given time (Grevtsov & Dymchenko §2).

    Give ``range_nm`` (with ``track_deg`` for a wind) or a ``route``; at most one of
    ``required_time_s`` and ``lambda_t_kg_s`` (neither: no time constraint, lambda_t = 0).
    The wind is ``wind`` (uniform) or the stored forecast ``grib_id`` at ``departure_time``
    along the ``route``.
    """

    aircraft_type: AircraftType
    mass_kg: MassKg | None = Field(None, description="Initial mass; default 80 % of MTOW")
    range_nm: float | None = Field(None, gt=0, le=4000)
    route: Annotated[list[RoutePointIn], MaxItems(MAX_ROUTE_POINTS, "route points")] | None = Field(
        None, min_length=2
    )
    track_deg: float = Field(0.0, ge=0, le=360, description="Track of a range-only flight")
    initial_altitude_ft: AltitudeFt = 1500.0
    initial_cas_kt: float = Field(180.0, ge=100, le=400)
    final_altitude_ft: AltitudeFt = 1500.0
    final_cas_kt: float = Field(180.0, ge=100, le=400)
    cruise: CruiseLimitsIn = Field(default_factory=CruiseLimitsIn)
    required_time_s: float | None = Field(None, gt=0, le=86400)
    lambda_t_kg_s: float | None = Field(
        None, ge=-50, le=50, description="Time price [kg/s] (GD's lambda_t, lambda_m = -1)"
    )
    wind: UniformWindIn | None = None
    grib_id: ResourceId | None = Field(
        None, description="Stored forecast for the wind along `route`"
    )
    departure_time: AwareDatetime | None = Field(None, description="For `grib_id`")

    model_config = {
        "json_schema_extra": {
            "examples": [
                {
                    "aircraft_type": "A320",
                    "mass_kg": 65000,
                    "range_nm": 540,
                    "required_time_s": 4800,
                }
            ]
        }
    }

    @model_validator(mode="after")
    def _consistent(self) -> MinFuelIn:
        if (self.range_nm is None) == (self.route is None):
            raise ValueError("give exactly one of range_nm and route")
        if self.required_time_s is not None and self.lambda_t_kg_s is not None:
            raise ValueError("give at most one of required_time_s and lambda_t_kg_s")
        if self.grib_id is not None and (self.route is None or self.departure_time is None):
            raise ValueError("grib_id needs a route and a departure_time")
        if self.grib_id is not None and self.wind is not None:
            raise ValueError("give at most one of wind and grib_id")
        return self

    def route_length(self) -> float:
        """The flight's range [m]."""
        if self.route is not None:
            return route_length([p.lat_deg for p in self.route], [p.lon_deg for p in self.route])
        assert self.range_nm is not None
        return self.range_nm * NM

    def route_wind(self, provider: WindProvider | None) -> RouteWind:
        """The wind along the route: the forecast's, the uniform one, or calm."""
        if provider is None and self.wind is None:
            return RouteWind.uniform()
        if self.route is None:
            assert self.wind is not None
            rel = (self.wind.direction_from_deg + 180.0 - self.track_deg) * DEG
            w = self.wind.speed_kt * KT
            return RouteWind.uniform(w * math.cos(rel), w * math.sin(rel))
        if provider is None:
            assert self.wind is not None
            d = self.wind.direction_from_deg * DEG
            w = self.wind.speed_kt * KT
            provider = SteadyWind(-w * math.sin(d), -w * math.cos(d))
        t = self.departure_time.timestamp() if self.departure_time else 0.0
        return route_wind(
            provider, [p.lat_deg for p in self.route], [p.lon_deg for p in self.route], t
        )

    def to_domain(self, m: EnergyModel, wind: RouteWind) -> MinFuelProblem:
        """The planner's problem in SI."""
        from planner.atmosphere import cas_to_tas

        lim = default_limits(m)
        c = self.cruise
        limits = Limits(
            mach_min=c.mach_min,
            mach_max=min(c.mach_max or lim.mach_max, m.mmo),
            altitude_min=c.altitude_min_ft * FT,
            altitude_max=min((c.altitude_max_ft or 1e9) * FT, m.ceiling),
        )
        mass = self.mass_kg if self.mass_kg is not None else 0.8 * m.perf.masses.mtow
        h0, hf = self.initial_altitude_ft * FT, self.final_altitude_ft * FT
        return MinFuelProblem(
            model=m,
            mass=mass,
            range=self.route_length(),
            limits=limits,
            wind=wind,
            initial_altitude=h0,
            initial_tas=float(cas_to_tas(self.initial_cas_kt * KT, h0)),
            final_altitude=hf,
            final_tas=float(cas_to_tas(self.final_cas_kt * KT, hf)),
        )


class PhaseOut(BaseModel):
    """One phase's fuel and time."""

    fuel_kg: float
    time_s: float


class WindowOut(BaseModel):
    """Reachable flight times [s] within the cruise limits."""

    earliest_s: float
    latest_s: float


class ProfilePointOut(BaseModel):
    """A point of the profile (energy-state: lift = weight, the speed follows the energy)."""

    distance_nm: float
    time_s: float
    altitude_ft: float
    tas_kt: float
    mach: float
    mass_kg: float
    phase: Literal["climb", "cruise", "descent"]


_PHASES: tuple[Literal["climb", "cruise", "descent"], ...] = ("climb", "cruise", "descent")


class MinFuelOut(BaseModel):
    """The minimum-fuel flight: fuel, time, the prices, the window and the profile."""

    aircraft_type: str
    model: str = Field(description="openap type whose data were used")
    mass_kg: float
    range_nm: float
    fuel_kg: float
    time_s: float
    time_error_s: float = Field(description="What the time closure could not meet [s]")
    lambda_t_kg_s: float = Field(description="Time price (GD lambda_t) [kg/s]")
    lambda_x_kg_per_m: float = Field(description="Range price (GD lambda_x, eq. 10) [kg/m]")
    climb: PhaseOut
    cruise: PhaseOut
    descent: PhaseOut
    top_of_climb_nm: float
    top_of_descent_nm: float
    cruise_altitude_ft: float
    cruise_mach: float
    cruise_tas_kt: float
    window: WindowOut
    profile: list[ProfilePointOut]

    @classmethod
    def from_domain(cls, body: MinFuelIn, p: MinFuelProblem, r: MinFuelProfile) -> MinFuelOut:
        """Aviation units of a solved profile."""
        return cls(
            aircraft_type=body.aircraft_type.upper(),
            model=p.model.model,
            mass_kg=p.mass,
            range_nm=m_to_nm(p.range),
            fuel_kg=r.fuel,
            time_s=r.time,
            time_error_s=r.time_error,
            lambda_t_kg_s=r.lambda_t,
            lambda_x_kg_per_m=r.lambda_x,
            climb=PhaseOut(fuel_kg=r.climb_fuel, time_s=r.climb_time),
            cruise=PhaseOut(fuel_kg=r.cruise_fuel, time_s=r.cruise_time),
            descent=PhaseOut(fuel_kg=r.descent_fuel, time_s=r.descent_time),
            top_of_climb_nm=m_to_nm(r.top_of_climb),
            top_of_descent_nm=m_to_nm(r.top_of_descent),
            cruise_altitude_ft=m_to_ft(r.cruise_altitude),
            cruise_mach=r.cruise_mach,
            cruise_tas_kt=ms_to_kt(r.cruise_tas),
            window=WindowOut(earliest_s=r.window[0], latest_s=r.window[1]),
            profile=[
                ProfilePointOut(
                    distance_nm=m_to_nm(float(r.distance[i])),
                    time_s=float(r.t[i]),
                    altitude_ft=m_to_ft(float(r.altitude[i])),
                    tas_kt=ms_to_kt(float(r.tas[i])),
                    mach=float(r.mach[i]),
                    mass_kg=float(r.mass[i]),
                    phase=_PHASES[int(r.phase[i])],
                )
                for i in range(r.distance.size)
            ],
        )


# --------------------------------------------------------------------------- advisories


class AdvisoryPartOut(BaseModel):
    """One action of a fuel-priced advisory."""

    action: Literal["cruise_speed", "descent_mach", "path_stretch", "holding"]
    where: str = Field(description="Where the action is flown")
    time_s: float = Field(description="Delay it absorbs [s]")
    fuel_kg: float = Field(description="Its extra fuel [kg] (negative: it saves fuel)")
    mach: float | None = None
    cas_kt: float | None = None
    altitude_ft: float
    distance_nm: float | None = Field(None, description="Path stretch: extra distance [NM]")


class AdvisoryOut(BaseModel):
    """The cheapest way to absorb the entry's delay, beside the current rule's split."""

    delay_s: float
    actions: list[AdvisoryPartOut]
    fuel_kg: float = Field(description="Extra fuel of the advised absorption [kg]")
    rule_fuel_kg: float = Field(description="The same delay absorbed by `absorption` [kg]")
    all_holding_fuel_kg: float = Field(description="The same delay all held [kg]")
    windows_s: dict[str, float] = Field(description="Most seconds each action can absorb")
    mass_kg: float = Field(description="Mass the fuel was priced at")
    horizon_nm: float = Field(description="Distance to the feeder fix where the advice starts")

    @classmethod
    def from_domain(cls, a: Advice, feeder_fix: str | None) -> AdvisoryOut:
        """Aviation units of an advice; ``feeder_fix`` names the fix in ``where``."""
        fix = f"feeder fix {feeder_fix}" if feeder_fix else "the feeder fix"
        where = {
            "cruise_speed": f"in cruise from {m_to_nm(a.horizon):.0f} NM before {fix}",
            "descent_mach": f"descent to {fix} (CAS - M* - CAS, idle)",
            "path_stretch": f"before {fix}",
            "holding": f"holding at {fix}",
        }
        return cls(
            delay_s=a.delay,
            actions=[
                AdvisoryPartOut(
                    action=p.kind,
                    where=where[p.kind],
                    time_s=p.time,
                    fuel_kg=p.fuel,
                    mach=p.mach,
                    cas_kt=None if p.cas is None else ms_to_kt(p.cas),
                    altitude_ft=m_to_ft(p.altitude),
                    distance_nm=None if p.distance is None else m_to_nm(p.distance),
                )
                for p in a.parts
            ],
            fuel_kg=a.fuel,
            rule_fuel_kg=a.rule_fuel,
            all_holding_fuel_kg=a.holding_fuel,
            windows_s={k: min(v, 86400.0) for k, v in a.windows.items()},
            mass_kg=a.mass,
            horizon_nm=m_to_nm(a.horizon),
        )
