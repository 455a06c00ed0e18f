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

# openap's Drag._cl weighs the mass with its own g0 (the same standard value as ours)
_OPENAP_G0 = float(openap.aero.g0)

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

    def dynamic_pressure_area(self, tas: ArrayLike, altitude: ArrayLike) -> FloatArray:
        """``q S`` [N] at ``tas`` [m/s] and ``altitude`` [m] (openap's ISA density, as its drag)."""
        v = np.asarray(tas, dtype=np.float64)
        rho = openap.aero.density(np.asarray(altitude, dtype=np.float64))
        return np.asarray(0.5 * rho * v * v * self.perf.wing_area, dtype=np.float64)

    def speed_limits(self, altitude: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """TAS bounds [m/s] at ``altitude`` [m]: CAS_min..min(VMO, MMO) (GD eq. 6, eq. 16)."""
        h = np.asarray(altitude, dtype=np.float64)
        lo = cas_to_tas(self.cas_min, h)
        hi = np.minimum(cas_to_tas(self.vmo, h), self.mmo * tas_to_mach_inv(h))
        return lo, hi


@dataclass(frozen=True)
class DragPolar:
    """openap's clean drag with its wave-drag term, on precomputed ``q S`` and Mach.

    ``D = q S (C_D0 + k C_L^2 + 20 max(M - M_crit, 0)^4)``, ``C_L = m g / (q S)``,
    ``M_crit = kappa/cos L - t/c / cos^2 L - 0.1 C_L / cos^3 L - 0.108`` with kappa = 0.95
    (openap ``Drag.clean(wave_drag=True)``: Gur et al. 2010, eqs. 15-18), the coefficients read
    from openap's polar and wing. Written out because the programmes' grids are rebuilt for
    each mass estimate on the same (h, V) points: openap recomputes the atmosphere and Mach at
    every call (~2 ms per 3,000 points, several calls per solve), here only the mass changes.
    ``tests/planner/fuel/test_model.py`` holds it equal to openap's.
    """

    cd0: float
    k: float
    mcrit0: float
    mcrit_cl: float

    def drag(self, mass: ArrayLike, qs: ArrayLike, mach: ArrayLike) -> FloatArray:
        """Drag [N] at ``mass`` [kg] (lift = weight), ``qs`` = q S [N], Mach ``mach``."""
        q = np.maximum(np.asarray(qs, dtype=np.float64), 1e-3)
        cl = np.asarray(mass, dtype=np.float64) * _OPENAP_G0 / q
        dm = np.maximum(
            np.asarray(mach, dtype=np.float64) - (self.mcrit0 - self.mcrit_cl * cl), 0.0
        )
        return np.asarray(q * (self.cd0 + 20.0 * dm**4 + self.k * cl * cl), dtype=np.float64)


@lru_cache(maxsize=32)
def drag_polar(model: str) -> DragPolar:
    """The :class:`DragPolar` of openap type ``model`` (its clean polar and wing geometry)."""
    d = _drag(model, wave_drag=True)
    sweep = float(d.aircraft["wing"]["sweep"]) * np.pi / 180.0
    tc = d.aircraft["wing"]["t/c"]
    tc = 0.12 if tc is None else float(tc)  # openap's default (Obert 2009)
    c = np.cos(sweep)
    return DragPolar(
        cd0=float(d.polar["clean"]["cd0"]),
        k=float(d.polar["clean"]["k"]),
        mcrit0=0.95 / c - tc / c**2 - 0.108,
        mcrit_cl=0.1 / c**3,
    )


@dataclass(frozen=True)
class FuelTable:
    """openap ``FuelFlow.at_thrust`` tabulated on ``thrust`` [N] (``flow`` [kg/s]), linear
    in between: the law is a smooth polynomial of the thrust ratio, and 4,000 samples up to
    1.2 x the engines' maximum keep the table within 1e-5 of it (test_model); a table lookup
    is ~30x cheaper than openap's call on the grids."""

    thrust: FloatArray
    flow: FloatArray

    def __call__(self, thrust: ArrayLike) -> FloatArray:
        """Fuel flow [kg/s] at total ``thrust`` [N]."""
        t = np.asarray(thrust, dtype=np.float64)
        return np.asarray(np.interp(t, self.thrust, self.flow), dtype=np.float64)


@lru_cache(maxsize=32)
def fuel_table(model: str) -> FuelTable:
    """The :class:`FuelTable` of openap type ``model``."""
    f = _fuel(model)
    top = 1.2 * float(f.engine["max_thrust"]) * int(f.aircraft["engine"]["number"])
    t = np.linspace(0.0, top, 4001)
    return FuelTable(t, np.asarray(f.at_thrust(t), dtype=np.float64))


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
