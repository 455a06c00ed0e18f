"""Airspeed conversions (CAS, Mach, TAS) at a pressure altitude with a forecast temperature.

Pressure comes from the ISA at the pressure altitude (openap.aero), temperature from the
forecast (or the ISA where there is none). We do not pass openap's ``dT`` because openap shifts
the whole column with it (pressure changes too, as for a geometric height) and clips it to
[-25, 15] K; our altitudes are pressure altitudes (barometric ADS-B, GRIB pressure levels), so
only the temperature - hence density and speed of sound - may depart from the ISA. The
compressible (Saint-Venant) formulas are the same as openap's ``cas2tas``/``tas2cas``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray
from openap import aero

FloatArray = NDArray[np.float64]

R_AIR = 287.05287  # specific gas constant of dry air [J/(kg K)] (ISA)
GAMMA = 1.4  # ratio of specific heats [-]
P0 = 101325.0  # ISA sea-level pressure [Pa]
RHO0 = 1.225  # ISA sea-level density [kg/m^3]


# openap.aero.atmos's tropopause and stratosphere constants (module-level there, not exported)
_TROPOPAUSE = 11000.0  # [m]
_T_STRAT = 216.65  # [K]
_RHO_EXPONENT = 4.256848030018761  # -g0 / (beta R) - 1
_STRAT_SCALE = 6341.552161  # density scale height above the tropopause [m]


def isa(altitude: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """ISA static pressure [Pa] and temperature [K] at pressure altitude ``altitude`` [m].

    openap.aero.atmos with ``dT = 0``: its operations, constants and order, so the results are
    the same to the bit (tests/planner/test_atmosphere.py compares them), without its math
    backend's dispatch and its ``np.clip`` of ``dT`` (~25 us on a Python scalar, most of a
    conversion's cost), and with one pass for both. Hand written because it is a hot path:
    a live prediction converts a few speeds per candidate path.
    """
    h = np.asarray(altitude, dtype=np.float64)
    t0 = aero.T0
    temp = np.maximum(t0 + aero.beta * h, _T_STRAT)
    dh_strat = np.maximum(0.0, h - _TROPOPAUSE)
    rho = aero.rho0 * np.power(temp / t0, _RHO_EXPONENT) * np.exp(-dh_strat / _STRAT_SCALE)
    return np.asarray(rho * aero.R * temp, dtype=np.float64), np.asarray(temp, dtype=np.float64)


def isa_pressure(altitude: ArrayLike) -> FloatArray:
    """ISA static pressure [Pa] at pressure altitude ``altitude`` [m] (openap.aero's:
    :func:`isa`)."""
    return isa(altitude)[0]


def isa_temperature(altitude: ArrayLike) -> FloatArray:
    """ISA static temperature [K] at pressure altitude ``altitude`` [m] (openap.aero's:
    :func:`isa`)."""
    return isa(altitude)[1]


def _temperature(altitude: ArrayLike, temperature: ArrayLike | None) -> FloatArray:
    if temperature is None:
        return isa_temperature(altitude)
    return np.asarray(temperature, dtype=np.float64)


def speed_of_sound(temperature: ArrayLike) -> FloatArray:
    """Speed of sound [m/s] at static temperature ``temperature`` [K]."""
    return np.sqrt(GAMMA * R_AIR * np.asarray(temperature, dtype=np.float64))


def impact_factor(cas: ArrayLike, pressure: ArrayLike) -> FloatArray:
    """``(1 + qc/p)^(2/7) - 1`` [-] of ``cas`` [m/s] at static ``pressure`` [Pa].

    The part of the CAS-to-TAS conversion (Saint-Venant) that does not depend on the
    temperature: ``TAS = sqrt(7 R T x)`` (:func:`tas_from_impact`), since ``p / rho = R T``.
    A speed schedule flown many times through changing temperatures needs it once.
    """
    c = np.asarray(cas, dtype=np.float64)
    p = np.asarray(pressure, dtype=np.float64)
    qc = P0 * ((1.0 + RHO0 * c * c / (7.0 * P0)) ** 3.5 - 1.0)
    return np.asarray((1.0 + qc / p) ** (2.0 / 7.0) - 1.0)


def tas_from_impact(factor: ArrayLike, temperature: ArrayLike) -> FloatArray:
    """True airspeed [m/s] from :func:`impact_factor` and the static ``temperature`` [K]."""
    return np.asarray(np.sqrt(7.0 * R_AIR * np.asarray(temperature) * np.asarray(factor)))


def cas_to_tas(
    cas: ArrayLike,
    altitude: ArrayLike,
    temperature: ArrayLike | None = None,
    *,
    pressure: ArrayLike | None = None,
) -> FloatArray:
    """True airspeed [m/s] from ``cas`` [m/s] at ``altitude`` [m, pressure altitude].

    ``temperature`` [K] is the static air temperature (ISA when None); ``pressure`` [Pa] the
    ISA pressure at ``altitude`` when the caller has it already (a path flown many times).
    """
    p = isa_pressure(altitude) if pressure is None else np.asarray(pressure, dtype=np.float64)
    return tas_from_impact(impact_factor(cas, p), _temperature(altitude, temperature))


def tas_to_cas(
    tas: ArrayLike, altitude: ArrayLike, temperature: ArrayLike | None = None
) -> FloatArray:
    """Calibrated airspeed [m/s] from ``tas`` [m/s] at ``altitude`` [m]; ``temperature`` [K]."""
    p, t_isa = isa(altitude)
    rho = p / (R_AIR * (t_isa if temperature is None else np.asarray(temperature, np.float64)))
    tas = np.asarray(tas, dtype=np.float64)
    qc = p * ((1.0 + rho * tas * tas / (7.0 * p)) ** 3.5 - 1.0)
    return np.asarray(np.sqrt(7.0 * P0 / RHO0 * ((qc / P0 + 1.0) ** (2.0 / 7.0) - 1.0)))


def mach_to_tas(
    mach: ArrayLike, altitude: ArrayLike, temperature: ArrayLike | None = None
) -> FloatArray:
    """True airspeed [m/s] from Mach [-] at ``altitude`` [m]; ``temperature`` [K] (ISA if None)."""
    return np.asarray(mach, dtype=np.float64) * speed_of_sound(_temperature(altitude, temperature))


def tas_to_mach(
    tas: ArrayLike, altitude: ArrayLike, temperature: ArrayLike | None = None
) -> FloatArray:
    """Mach [-] from ``tas`` [m/s] at ``altitude`` [m]; ``temperature`` [K] (ISA if None)."""
    return np.asarray(tas, dtype=np.float64) / speed_of_sound(_temperature(altitude, temperature))
