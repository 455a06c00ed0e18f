"""Schemas of ``POST /v1/simulations``: a reference flown closed loop in fast time.

Aviation units at the boundary (ft, kt, NM, deg, s), converted here with ``planner.units``;
planner.simulation is SI. The reference is a 4-D plan request (``POST /v1/plans`` body) or an
Erzberger synthesis request (``POST /v1/trajectories/synthesize`` body); the truth wind is the
reference's own wind (or another stored forecast) plus optional errors.
"""

from __future__ import annotations

import math
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import BaseModel, Field, model_validator

from app.schemas.ids import AircraftType, ResourceId
from app.schemas.plans import PlanIn
from app.schemas.trajectories import EXAMPLE as SYNTHESIS_EXAMPLE
from app.schemas.trajectories import SynthesisIn
from planner.simulation import InitialOffset, SimulationResult, WindErrorSpec
from planner.units import DEG, FT, KT, NM, m_to_ft, ms_to_kt, uv_from_wind


class ReferenceIn(BaseModel):
    """What to fly: exactly one of a plan request and a synthesis request."""

    plan: PlanIn | None = None
    synthesis: SynthesisIn | None = None

    @model_validator(mode="after")
    def _exactly_one(self) -> ReferenceIn:
        if (self.plan is None) == (self.synthesis is None):
            raise ValueError("give exactly one of plan and synthesis")
        return self


class UniformErrorIn(BaseModel):
    """A constant wind added to the truth (E72's "constant wind error")."""

    speed_kt: float = Field(ge=0, le=100)
    direction_from_deg: float = Field(ge=0, le=360)


class RandomErrorIn(BaseModel):
    """A spatially correlated random wind error (Gaussian covariance; random Fourier modes)."""

    sigma_kt: float = Field(ge=0, le=40, description="RMS of each component [kt]")
    correlation_length_nm: float = Field(80.0, ge=1, le=2000, description="Horizontal [NM]")
    vertical_length_ft: float = Field(6500.0, ge=100, le=100000, description="Vertical [ft]")
    time_scale_s: float | None = Field(10800.0, ge=60, le=1e7, description="None: steady")
    seed: int = Field(0, ge=0, le=2**32 - 1)

    def to_domain(self, lat0: float, lon0: float) -> WindErrorSpec:
        """The planner's spec, centred at ``lat0``, ``lon0`` [deg]."""
        return WindErrorSpec(
            sigma=self.sigma_kt * KT,
            length=self.correlation_length_nm * NM,
            height=self.vertical_length_ft * FT,
            time_scale=self.time_scale_s,
            seed=self.seed,
            lat0=lat0,
            lon0=lon0,
        )


class TruthWindIn(BaseModel):
    """The wind the aircraft actually meets: ``grib_id`` (another stored forecast/analysis;
    default: the reference's own wind) plus ``uniform_error`` and/or ``random_error``."""

    grib_id: ResourceId | None = Field(
        None, description="Truth field; default: the reference's wind"
    )
    uniform_error: UniformErrorIn | None = None
    random_error: RandomErrorIn | None = None

    def uniform_uv(self) -> tuple[float, float] | None:
        """The uniform error (u, v) [m/s], if any."""
        if self.uniform_error is None:
            return None
        e = self.uniform_error
        return uv_from_wind(e.speed_kt * KT, e.direction_from_deg)


class OffsetIn(BaseModel):
    """Initial errors against the reference (E72 Fig. 9's initial conditions)."""

    along_ft: float = Field(0.0, ge=-30000, le=30000, description="Ahead of the reference")
    cross_ft: float = Field(0.0, ge=-30000, le=30000, description="Right of the reference")
    heading_deg: float = Field(0.0, ge=-90, le=90, description="Right of the reference")
    altitude_ft: float = Field(0.0, ge=-5000, le=5000)
    airspeed_kt: float = Field(0.0, ge=-100, le=100)

    def to_domain(self) -> InitialOffset:
        """SI offsets."""
        return InitialOffset(
            along=self.along_ft * FT,
            cross=self.cross_ft * FT,
            heading=self.heading_deg * DEG,
            altitude=self.altitude_ft * FT,
            airspeed=self.airspeed_kt * KT,
        )


StepS = Annotated[float, Field(ge=0.1, le=5.0, description="Integration step [s]")]

EXAMPLE: dict[str, Any] = {
    "reference": {"synthesis": SYNTHESIS_EXAMPLE},
    "truth_wind": {"uniform_error": {"speed_kt": 10, "direction_from_deg": 0}},
    "time_control": True,
    "wind_estimator": False,
    "step_s": 0.5,
    "output_interval_s": 10,
}


class SimulationIn(BaseModel):
    """A fast-time closed-loop run (planner.simulation; Erzberger & Pecsvaradi 1972)."""

    model_config = {"json_schema_extra": {"examples": [EXAMPLE]}}

    reference: ReferenceIn
    aircraft_type: AircraftType | None = Field(
        None,
        description="openap type flown (forces, envelope); default: the plan's type, or E72's "
        "STOL autopilot model without forces for a synthesis",
    )
    mass_kg: float | None = Field(None, ge=1000, le=700000)
    truth_wind: TruthWindIn = Field(default_factory=TruthWindIn)
    time_control: bool = Field(True, description="E72 along-track (time) feedback on")
    wind_estimator: bool = Field(False, description="Estimate the wind error in flight")
    initial_offset: OffsetIn = Field(default_factory=OffsetIn)
    step_s: StepS = 1.0
    output_interval_s: float = Field(10.0, ge=0.1, le=600, description="Between samples [s]")


class SimulationSampleOut(BaseModel):
    """One sample of the flown trajectory and its errors against the scheduled reference."""

    t_s: float = Field(description="Time from the reference's start [s]")
    lat_deg: float
    lon_deg: float
    altitude_ft: float
    tas_kt: float
    groundspeed_kt: float
    bank_deg: float
    throttle: float = Field(description="0 idle .. 1 maximum thrust (0 without forces)")
    along_error_ft: float = Field(description="Ahead of the scheduled reference [ft]")
    cross_error_ft: float = Field(description="Right of the reference path [ft]")
    altitude_error_ft: float


class SimulationOut(BaseModel):
    """What was flown and how well it met the reference."""

    reference_kind: Literal["plan", "synthesis"]
    aircraft_model: str = Field(description="openap type, or 'E72 STOL autopilot model'")
    truth_wind: str
    time_control: bool
    wind_estimator: bool
    gate_time_error_s: float | None = Field(
        description="Against the plan's (synthesis') gate time; late > 0; null when not reached"
    )
    threshold_time_error_s: float | None = Field(
        description="Against the plan's (synthesis') threshold time; late > 0; null when not "
        "reached"
    )
    reference_gate_delay_s: float = Field(
        description="How much later than the plan the flyable reference itself passes the "
        "gate: the plan's speed changes (its final starts at approach speed) flown at the "
        "airspeed-rate limit, the threshold time kept; 0 when the plan is flyable as timed"
    )
    reference_threshold_delay_s: float = Field(
        description="The same at the threshold (0 unless the plan's speeds cannot be re-timed)"
    )
    final_position_error_ft: float
    max_cross_track_error_ft: float
    max_altitude_error_ft: float
    max_bank_deg: float
    bank_limited_s: float = Field(description="Time at the bank limit [s]")
    bank_limit_deg: float
    speed_limited_s: float = Field(description="Time with the airspeed rate at a limit [s]")
    mean_throttle: float
    throttle_activity: float = Field(description="Sum of |throttle changes| between samples")
    fuel_kg: float
    steps: int
    samples: list[SimulationSampleOut]

    @classmethod
    def from_domain(
        cls,
        body: SimulationIn,
        kind: Literal["plan", "synthesis"],
        model: str,
        truth: str,
        res: SimulationResult,
        bank_limit: float,
        step: int,
        delays: tuple[float, float] = (0.0, 0.0),
    ) -> SimulationOut:
        """From a one-aircraft SimulationResult, keeping every ``step``-th sample; ``delays``
        [s] the reference's own lateness at the gate and the threshold."""
        sl = slice(None, None, max(1, step))
        cols = {
            "t_s": res.time[sl],
            "lat_deg": res.lat[0, sl],
            "lon_deg": res.lon[0, sl],
            "altitude_ft": m_to_ft(res.altitude[0, sl]),
            "tas_kt": ms_to_kt(res.tas[0, sl]),
            "groundspeed_kt": ms_to_kt(res.groundspeed[0, sl]),
            "bank_deg": np.degrees(res.bank[0, sl]),
            "throttle": res.throttle[0, sl],
            "along_error_ft": m_to_ft(res.along_error[0, sl]),
            "cross_error_ft": m_to_ft(res.cross_error[0, sl]),
            "altitude_error_ft": m_to_ft(res.altitude_error[0, sl]),
        }
        rows = np.column_stack([np.round(_finite(c), 6) for c in cols.values()]).tolist()
        names = list(cols)
        thr = res.throttle[0]
        return cls(
            reference_kind=kind,
            aircraft_model=model,
            truth_wind=truth,
            time_control=body.time_control,
            wind_estimator=body.wind_estimator,
            gate_time_error_s=_maybe(res.gate_time_error[0]),
            threshold_time_error_s=_maybe(res.end_time_error[0]),
            reference_gate_delay_s=round(max(delays[0], 0.0), 3),
            reference_threshold_delay_s=round(max(delays[1], 0.0), 3),
            final_position_error_ft=float(m_to_ft(_finite(res.position_error()[0, -1:]))[0]),
            max_cross_track_error_ft=float(m_to_ft(np.abs(_finite(res.cross_error[0])).max())),
            max_altitude_error_ft=float(m_to_ft(np.abs(_finite(res.altitude_error[0])).max())),
            max_bank_deg=math.degrees(float(res.max_bank[0])),
            bank_limited_s=float(res.bank_limited[0]),
            bank_limit_deg=round(math.degrees(bank_limit), 6),
            speed_limited_s=float(res.speed_limited[0]),
            mean_throttle=float(np.mean(thr)),
            throttle_activity=float(np.abs(np.diff(thr)).sum()),
            fuel_kg=float(res.fuel[0]),
            steps=res.steps,
            samples=[SimulationSampleOut(**dict(zip(names, r, strict=True))) for r in rows],
        )


def _finite(a: Any) -> Any:
    # a diverged run must not put NaN/inf into JSON; the library does not produce them, this
    # is the boundary's guarantee
    return np.nan_to_num(np.asarray(a, dtype=np.float64), nan=0.0, posinf=0.0, neginf=0.0)


def _maybe(x: float) -> float | None:
    return float(x) if math.isfinite(float(x)) else None
