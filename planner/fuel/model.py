"""Energy-state point model of an aircraft on openap's drag, thrust and fuel flow.

Grevtsov & Dymchenko (GD) §2, eqs. 1-3: the state is the specific energy ``E = h + V^2/2g``
(eq. 2), the mass and the range; the controls are the altitude ``h`` (the speed follows from
``E``) and the thrust ``P``. Lift equals weight (``n_za = 1``), the tangential load factor is
``n_xa = (P - D)/(m g)`` (eq. 3) and ``dE/dt = n_xa V`` (eq. 1). Everything numeric comes from
openap: the clean drag polar with its compressibility (wave-drag) term, the maximum thrust
(``Thrust.cruise``, the climb law at zero vertical rate), the idle thrust
(``Thrust.descent_idle``) and the fuel flow at a thrust (``FuelFlow.at_thrust``). The wave-drag
term and ``Thrust.cruise`` as the thrust limit are what openap-top uses, so the anchor
comparison flies the same aircraft. Standard atmosphere; SI throughout.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import openap
from numpy.typing import ArrayLike, NDArray

from planner.atmosphere import cas_to_tas, tas_to_cas, tas_to_mach
from planner.performance import AircraftPerformance, _drag, _fuel, _thrust, performance
from planner.units import FT, G0, KT

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class EnergyModel:
    """openap's physics of one type in the energy approximation (GD eqs. 1-3).

    ``perf`` the type's performance data (envelope, masses), ``ceiling`` [m], ``vmo`` [m/s CAS],
    ``mmo`` [-], ``cas_min`` [m/s] the lowest CAS the programmes may fly (GD's q_com,min of
    eq. 6: openap's WRAP climb-CAS minimum, a speed airliners are flown at clean).
    """

    perf: AircraftPerformance
    ceiling: float
    vmo: float
    mmo: float
    cas_min: float

    @property
    def model(self) -> str:
        """The openap type whose data are used."""
        return self.perf.model

    def drag(self, mass: ArrayLike, tas: ArrayLike, altitude: ArrayLike) -> FloatArray:
        """Clean drag [N] with openap's wave-drag term, lift = weight (``n_za = 1``)."""
        d = _drag(self.model, wave_drag=True).clean(
            np.asarray(mass, dtype=np.float64),
            np.asarray(tas, dtype=np.float64) / KT,
            np.asarray(altitude, dtype=np.float64) / FT,
        )
        return np.asarray(d, dtype=np.float64)

    def max_thrust(self, tas: ArrayLike, altitude: ArrayLike) -> FloatArray:
        """Maximum (climb) thrust [N]: openap ``Thrust.cruise`` (GD's P_max of eq. 5)."""
        t = _thrust(self.model).cruise(
            np.asarray(tas, dtype=np.float64) / KT, np.asarray(altitude, dtype=np.float64) / FT
        )
        return np.asarray(t, dtype=np.float64)

    def idle_thrust(self, tas: ArrayLike, altitude: ArrayLike) -> FloatArray:
        """Idle thrust [N]: openap ``Thrust.descent_idle`` (GD's P_min of eq. 5)."""
        t = _thrust(self.model).descent_idle(
            np.asarray(tas, dtype=np.float64) / KT, np.asarray(altitude, dtype=np.float64) / FT
        )
        return np.asarray(t, dtype=np.float64)

    def fuel_flow(self, thrust: ArrayLike) -> FloatArray:
        """Fuel flow [kg/s] at total ``thrust`` [N] (openap ``FuelFlow.at_thrust``)."""
        t = np.asarray(thrust, dtype=np.float64)
        return np.asarray(_fuel(self.model).at_thrust(np.maximum(t, 0.0)), dtype=np.float64)

    def speed_limits(self, altitude: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """TAS bounds [m/s] at ``altitude`` [m]: CAS_min..min(VMO, MMO) (GD eq. 6, eq. 16)."""
        h = np.asarray(altitude, dtype=np.float64)
        lo = cas_to_tas(self.cas_min, h)
        hi = np.minimum(cas_to_tas(self.vmo, h), self.mmo * tas_to_mach_inv(h))
        return lo, hi


def tas_to_mach_inv(altitude: ArrayLike) -> FloatArray:
    """Speed of sound [m/s] at ``altitude`` [m] (ISA): the TAS of Mach 1."""
    h = np.asarray(altitude, dtype=np.float64)
    return np.asarray(1.0 / tas_to_mach(1.0, h))


def specific_energy(altitude: ArrayLike, tas: ArrayLike) -> FloatArray:
    """GD eq. 2: ``E = h + V^2 / 2g`` [m]."""
    v = np.asarray(tas, dtype=np.float64)
    return np.asarray(np.asarray(altitude, dtype=np.float64) + v * v / (2.0 * G0))


def speed_at(energy: ArrayLike, altitude: ArrayLike) -> FloatArray:
    """TAS [m/s] at specific energy ``energy`` and altitude [m] (eq. 2 inverted; NaN if h > E)."""
    de = np.asarray(energy, dtype=np.float64) - np.asarray(altitude, dtype=np.float64)
    with np.errstate(invalid="ignore"):
        return np.asarray(np.where(de >= 0.0, np.sqrt(2.0 * G0 * np.maximum(de, 0.0)), np.nan))


@lru_cache(maxsize=32)
def energy_model(icao: str) -> EnergyModel:
    """The energy model of ICAO type ``icao`` (openap, through its synonyms)."""
    perf = performance(icao)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        ac = openap.prop.aircraft(perf.model, use_synonym=True)
        wrap = openap.WRAP(perf.model, use_synonym=True)
        cas_min = float(wrap.climb_const_vcas()["minimum"]) * KT
    return EnergyModel(
        perf=perf,
        ceiling=float(ac["limits"]["ceiling"]),
        vmo=perf.envelope.vmo,
        mmo=perf.envelope.mmo,
        cas_min=cas_min,
    )


def cas(tas: ArrayLike, altitude: ArrayLike) -> FloatArray:
    """CAS [m/s] of ``tas`` [m/s] at ``altitude`` [m] (ISA)."""
    return tas_to_cas(tas, altitude)
