"""Aircraft performance from openap: speed envelope, limits, masses, drag, idle thrust, fuel flow.

A thin adapter: everything numeric comes from the openap package (aircraft properties, the
WRAP kinematic envelope of Sun et al., the drag polars, thrust and fuel models). Types unknown to
openap are mapped through its synonym table; a type with neither data nor a synonym raises
:class:`~planner.errors.UnknownAircraftError` listing the supported types. All quantities SI.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import numpy as np
import openap
from numpy.typing import ArrayLike, NDArray
from openap import prop

from planner.errors import OutOfEnvelopeError, UnknownAircraftError
from planner.units import FPM, FT, G0, KT

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class SpeedRange:
    """A speed range [m/s] (CAS) or [-] (Mach) from WRAP: its minimum, default and maximum."""

    min: float
    default: float
    max: float


@dataclass(frozen=True)
class Envelope:
    """Speed envelope for the arrival phases (WRAP, Sun et al.), CAS [m/s] and Mach [-].

    ``descent_mach`` and ``descent_cas`` are the constant-Mach and constant-CAS parts of the
    WRAP descent; ``final_approach_cas`` and ``landing_cas`` the final approach and touchdown
    speeds; ``vmo`` [m/s CAS] and ``mmo`` [-] the structural limits.
    """

    descent_mach: SpeedRange
    descent_cas: SpeedRange
    final_approach_cas: SpeedRange
    landing_cas: SpeedRange
    vmo: float
    mmo: float

    @property
    def cas_min(self) -> float:
        """Lowest CAS [m/s] the planner may ask for (the WRAP final-approach minimum)."""
        return self.final_approach_cas.min


@dataclass(frozen=True)
class Masses:
    """Operating empty, maximum landing and maximum take-off masses [kg]."""

    oew: float
    mlw: float
    mtow: float

    @property
    def typical_landing(self) -> float:
        """A typical arrival mass [kg]: 90 % of MLW (our choice; openap gives no typical value)."""
        return 0.9 * self.mlw

    def contains(self, mass: float) -> bool:
        """Whether ``mass`` [kg] lies in OEW..MTOW, the range the type can weigh (NaN: no)."""
        return bool(self.oew <= mass <= self.mtow)


@dataclass(frozen=True)
class AircraftPerformance:
    """Performance data of one aircraft type.

    ``icao`` is the type asked for, ``model`` the openap type whose data are used (differs when a
    synonym was applied), ``wing_area`` [m^2], ``cd0`` and ``k`` the clean drag polar
    ``CD = cd0 + k CL^2``.
    """

    icao: str
    model: str
    name: str
    envelope: Envelope
    masses: Masses
    wing_area: float
    cd0: float
    k: float

    def check_mass(self, mass: float, *, loc: tuple[str | int, ...] = ("mass",)) -> float:
        """``mass`` [kg] if the type can weigh it (OEW..MTOW), else :class:`OutOfEnvelopeError`.

        The drag polar and the fuel model are fitted over that range; far outside it they
        return numbers without meaning (a 700 t A320 needs more thrust than its engines give).
        ``loc`` names the caller's field; ``extra["mass_range_kg"]`` holds the range.
        """
        m = self.masses
        if not m.contains(mass):
            raise OutOfEnvelopeError(
                f"mass {mass:.0f} kg is outside the {self.icao} range "
                f"{m.oew:.0f}..{m.mtow:.0f} kg (OEW..MTOW)",
                loc=loc,
                extra={"mass_range_kg": {"min": m.oew, "max": m.mtow}},
            )
        return float(mass)

    def drag(self, mass: ArrayLike, tas: ArrayLike, altitude: ArrayLike) -> FloatArray:
        """Clean-configuration drag [N] at ``mass`` [kg], ``tas`` [m/s], ``altitude`` [m]."""
        d = _drag(self.model).clean(mass, _kt(tas), _ft(altitude))
        return np.asarray(d, dtype=np.float64)

    def landing_drag(self, mass: ArrayLike, tas: ArrayLike, altitude: ArrayLike) -> FloatArray:
        """Drag [N] in the landing configuration (flaps 30 deg, gear down; openap nonclean)."""
        d = _drag(self.model).nonclean(mass, _kt(tas), _ft(altitude), 30.0, landing_gear=True)
        return np.asarray(d, dtype=np.float64)

    def idle_thrust(self, tas: ArrayLike, altitude: ArrayLike) -> FloatArray:
        """Total idle (descent) thrust [N] at ``tas`` [m/s] and ``altitude`` [m]."""
        t = _thrust(self.model).descent_idle(_kt(tas), _ft(altitude))
        return np.asarray(t, dtype=np.float64)

    def fuel_flow(
        self, mass: ArrayLike, tas: ArrayLike, altitude: ArrayLike, vs: ArrayLike = 0.0
    ) -> FloatArray:
        """Fuel flow [kg/s] in level or descending flight: ``vs`` [m/s], negative going down.

        openap's ``FuelFlow.enroute`` (thrust = drag + m g sin γ, then its fuel law at that
        thrust) with the thrust capped at :func:`_thrust_cap`: a thrust the engines cannot give
        has no fuel flow, and openap's smooth limiter overflows ``exp`` for thrust ratios above
        ~14 instead of saturating.
        """
        v = np.asarray(tas, dtype=np.float64)
        m = np.asarray(mass, dtype=np.float64)
        w = np.asarray(vs, dtype=np.float64)
        drag = np.asarray(_drag(self.model).clean(m, _kt(v), _ft(altitude), w / FPM))
        thrust = drag + m * G0 * np.sin(np.arctan2(w, v))
        return self._fuel_at_thrust(thrust)

    def max_thrust(self, tas: ArrayLike, altitude: ArrayLike) -> FloatArray:
        """Total maximum climb thrust [N] at ``tas`` [m/s] and ``altitude`` [m] (openap)."""
        t = _thrust(self.model).climb(_kt(tas), _ft(altitude), 0.0)
        return np.asarray(t, dtype=np.float64)

    def fuel_flow_at_thrust(self, thrust: ArrayLike) -> FloatArray:
        """Fuel flow [kg/s] at total net thrust ``thrust`` [N] (openap, capped as fuel_flow)."""
        return self._fuel_at_thrust(np.asarray(thrust, dtype=np.float64))

    def _fuel_at_thrust(self, thrust: FloatArray) -> FloatArray:
        capped = np.minimum(thrust, _thrust_cap(self.model))
        return np.asarray(_fuel(self.model).at_thrust(capped), dtype=np.float64)

    def idle_fuel_flow(self, tas: ArrayLike, altitude: ArrayLike) -> FloatArray:
        """Fuel flow [kg/s] at idle thrust (the descent)."""
        return self._fuel_at_thrust(self.idle_thrust(tas, altitude))


# openap's model API takes kt, ft and ft/min (its aero module is SI): convert here, once, so
# nothing else in the planner sees those units.
def _kt(tas: ArrayLike) -> FloatArray:
    return np.asarray(tas, dtype=np.float64) / KT


def _ft(altitude: ArrayLike) -> FloatArray:
    return np.asarray(altitude, dtype=np.float64) / FT


def supported_aircraft() -> list[str]:
    """ICAO types the performance model accepts (openap's own types plus its synonyms)."""
    return sorted({t.upper() for t in prop.available_aircraft(use_synonym=True)})


def _range(d: dict[str, Any], scale: float = 1.0) -> SpeedRange:
    return SpeedRange(
        min=float(d["minimum"]) * scale,
        default=float(d["default"]) * scale,
        max=float(d["maximum"]) * scale,
    )


@lru_cache(maxsize=64)
def performance(icao: str) -> AircraftPerformance:
    """Performance of the ICAO type ``icao`` (case-insensitive), through openap's synonyms.

    Raises :class:`UnknownAircraftError` (``loc=("aircraft_type",)``, ``extra`` with the
    ``supported_types``) when openap knows neither the type nor a synonym for it.
    """
    code = icao.strip().lower()
    try:
        # openap warns when it substitutes a synonym; that substitution is the documented
        # behaviour here (``model`` records it), so the warning is noise for our callers.
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            ac = prop.aircraft(code, use_synonym=True)
            wrap = openap.WRAP(code, use_synonym=True)
            model = _model_name(code)
            envelope = Envelope(
                descent_mach=_range(wrap.descent_const_mach()),
                descent_cas=_range(wrap.descent_const_vcas()),
                final_approach_cas=_range(wrap.finalapp_vcas()),
                landing_cas=_range(wrap.landing_speed()),
                vmo=float(ac["vmo"]) * KT,
                mmo=float(ac["mmo"]),
            )
    except (ValueError, KeyError, FileNotFoundError, RuntimeError) as exc:
        supported = supported_aircraft()
        raise UnknownAircraftError(
            f"unknown aircraft type {icao!r}; supported types: {', '.join(supported)}",
            loc=("aircraft_type",),
            extra={"supported_types": supported},
        ) from exc
    return AircraftPerformance(
        icao=icao.strip().upper(),
        model=model,
        name=str(ac["aircraft"]),
        envelope=envelope,
        masses=Masses(oew=float(ac["oew"]), mlw=float(ac["mlw"]), mtow=float(ac["mtow"])),
        wing_area=float(ac["wing"]["area"]),
        cd0=float(ac["drag"]["cd0"]),
        k=float(ac["drag"]["k"]),
    )


def _model_name(code: str) -> str:
    if code in prop.available_aircraft(use_synonym=False):
        return code
    syn = prop.aircraft_synonym.query("orig == @code")
    return str(syn.new.iloc[0]) if syn.shape[0] else code


# openap's model objects read CSV/YAML files on construction (tens of ms): build them once per
# type. They are immutable after construction, so sharing them is safe.
@lru_cache(maxsize=64)
def _drag(model: str, wave_drag: bool = False) -> Any:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return openap.Drag(model, wave_drag=wave_drag, use_synonym=True)


@lru_cache(maxsize=64)
def _thrust(model: str) -> Any:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return openap.Thrust(model, use_synonym=True)


@lru_cache(maxsize=64)
def _fuel(model: str) -> Any:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return openap.FuelFlow(model, use_synonym=True)


# openap's fuel law limits the thrust ratio r = T / (n T_max) smoothly to [0.03, 1.2]; we stop
# the thrust at that upper corner (the law is only fitted up to full thrust).
_MAX_THRUST_RATIO = 1.2


@lru_cache(maxsize=64)
def _thrust_cap(model: str) -> float:
    """Largest total thrust [N] passed to openap's fuel law: 1.2 x the engines' maximum."""
    f = _fuel(model)
    return _MAX_THRUST_RATIO * float(f.engine["max_thrust"]) * int(f.aircraft["engine"]["number"])
