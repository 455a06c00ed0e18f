"""Point-mass aircraft of the fast-time model: limits and forces (Ma eqs. 12-14, openap).

Per aircraft (one array element each): the hard limits of E72's simulation model ("roll, roll
rate, airspeed, airspeed acceleration, flight path angle and flight path angle rate") and, for
an openap type, the forces of Ma eq. 12: drag from openap's clean polar
``CD = cd0 + k CL^2`` with ``CL = n m g / (q S)``, and the thrust range between openap's
descent idle and maximum climb thrust.

The polar is evaluated here on arrays of per-aircraft coefficients rather than through
openap's per-type ``Drag`` object: a step of 100 aircraft of mixed types would otherwise cost
one openap call per type and per step. The thrust limits are tabulated once per type on an
(altitude, TAS) grid from openap and interpolated bilinearly in the loop, for the same reason.
Fuel flow (openap's fuel law at the flown thrust) is evaluated after the run, one call per type
over the whole history (:func:`fuel_burnt`); the mass is held constant during a run (an
arrival burns ~1 % of its mass in 30 min, which moves the drag by less than that).

Limits stated (the paper's values are garbled or not given):

- bank 30 deg: E72 says its 25 deg reference bank is "almost equal to the bank angle limit"
  (the digits are lost in the OCR), so the limit is above 25 deg; 30 deg is the usual
  transport/autopilot limit.
- roll rate 5 deg/s (transport autopilots command 3-5 deg/s; E72's value is not given).
- airspeed acceleration 1 m/s^2 (~2 kt/s; the synthesis plans with 1.5 ft/s^2, the aircraft
  needs margin above the plan to null errors); thrust limits come on top for openap types.
- deceleration of at least 0.3 m/s^2 at idle whatever openap's drag says (speedbrakes; on a
  3 deg glide idle thrust and openap's landing-configuration drag alone leave about zero).
- flight-path angle -10..+10 deg and its rate through a load-factor margin of +-0.15 g
  (``gamma' = g (n cos(phi) - cos(gamma)) / V``, Ma eq. 13).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from planner.atmosphere import cas_to_tas
from planner.performance import performance
from planner.units import DEG, FT

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]

BANK_MAX = 30.0 * DEG
ROLL_RATE_MAX = 5.0 * DEG
ACCEL_MAX = 1.0
FPA_MIN, FPA_MAX = -10.0 * DEG, 10.0 * DEG
LOAD_FACTOR_MARGIN = 0.15
# Deceleration always available [m/s^2]: spoilers/speedbrakes, which openap's polars leave out;
# without them its landing configuration cannot slow a transport on a 3 deg glide at idle.
DECEL_DEVICES = 0.3
FLAP_FACTOR = 1.25  # landing configuration below 1.25 x WRAP's default final-approach CAS

# Thrust tables: altitude 0..13 km every 500 m, TAS 40..340 m/s every 10 m/s.
THRUST_ALT = np.arange(0.0, 13000.0 + 1.0, 500.0)
THRUST_TAS = np.arange(40.0, 340.0 + 1.0, 10.0)


@dataclass(frozen=True, eq=False)
class AircraftModel:
    """Limits and force data of ``n`` aircraft (arrays of shape (n,); SI).

    ``bank_max``, ``roll_rate_max`` [rad, rad/s]; ``accel_max`` [m/s^2]; ``fpa_min``,
    ``fpa_max`` [rad]; ``load_factor_margin`` [-]; ``cas_min``, ``cas_max`` [m/s] the airspeed
    envelope (CAS); ``flap_cas`` [m/s] the CAS below which the aircraft is in its landing
    configuration (flaps, gear: openap's non-clean drag); ``mass`` [kg]; ``cd0``, ``k``
    (clean) and ``cd0_landing``, ``k_landing`` the polars, ``wing_area`` [m^2] (NaN without
    forces); ``has_forces`` whether eq. 12's thrust/drag limits apply; ``idle``/``max_thrust``
    (n, altitudes, speeds) [N] tables; ``types`` the openap model of each aircraft ("" none).
    """

    bank_max: FloatArray
    roll_rate_max: FloatArray
    accel_max: FloatArray
    fpa_min: FloatArray
    fpa_max: FloatArray
    load_factor_margin: FloatArray
    cas_min: FloatArray
    cas_max: FloatArray
    flap_cas: FloatArray
    mass: FloatArray
    cd0: FloatArray
    k: FloatArray
    cd0_landing: FloatArray
    k_landing: FloatArray
    wing_area: FloatArray
    has_forces: BoolArray
    idle_thrust: FloatArray
    max_thrust: FloatArray
    types: tuple[str, ...]

    @property
    def n(self) -> int:
        """Number of aircraft."""
        return int(self.mass.size)

    def tas_limits(self, altitude: FloatArray) -> tuple[FloatArray, FloatArray]:
        """The envelope as TAS [m/s] at ``altitude`` [m] (ISA)."""
        return cas_to_tas(self.cas_min, altitude), cas_to_tas(self.cas_max, altitude)

    def thrust_limits(self, tas: FloatArray, altitude: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Idle and maximum thrust [N] of each aircraft at its ``tas`` [m/s], ``altitude`` [m]
        (bilinear in the tables; clamped to their ranges)."""
        ga, gv = THRUST_ALT, THRUST_TAS
        fa = np.clip((altitude - ga[0]) / (ga[1] - ga[0]), 0.0, ga.size - 1.000001)
        fv = np.clip((tas - gv[0]) / (gv[1] - gv[0]), 0.0, gv.size - 1.000001)
        ia, iv = fa.astype(np.intp), fv.astype(np.intp)
        wa, wv = fa - ia, fv - iv
        rows = np.arange(self.n)
        out = []
        for tab in (self.idle_thrust, self.max_thrust):
            t00, t01 = tab[rows, ia, iv], tab[rows, ia, iv + 1]
            t10, t11 = tab[rows, ia + 1, iv], tab[rows, ia + 1, iv + 1]
            out.append((1 - wa) * ((1 - wv) * t00 + wv * t01) + wa * ((1 - wv) * t10 + wv * t11))
        return out[0], out[1]


def stol(
    n: int,
    *,
    cas_min: float = 100.0 * FT,
    cas_max: float = 320.0 * FT,
    bank_max: float = BANK_MAX,
    roll_rate_max: float = ROLL_RATE_MAX,
) -> AircraftModel:
    """``n`` aircraft of E72's kind: autopilot response and hard limits only, no forces
    (the paper's "simplified model of the autopilot, autothrottle and aircraft dynamics");
    airspeed envelope ``cas_min``..``cas_max`` [m/s] (default 100..320 ft/s, around the
    example's 110..304 ft/s ranges)."""
    full = np.full(n, 1.0)
    nan = np.full(n, np.nan)
    empty = np.zeros((n, 1, 1))
    return AircraftModel(
        bank_max=full * bank_max,
        roll_rate_max=full * roll_rate_max,
        accel_max=full * ACCEL_MAX,
        fpa_min=full * FPA_MIN,
        fpa_max=full * FPA_MAX,
        load_factor_margin=full * LOAD_FACTOR_MARGIN,
        cas_min=full * cas_min,
        cas_max=full * cas_max,
        flap_cas=full * 0.0,
        mass=full * 10000.0,
        cd0=nan,
        k=nan,
        cd0_landing=nan,
        k_landing=nan,
        wing_area=nan,
        has_forces=np.zeros(n, dtype=bool),
        idle_thrust=empty,
        max_thrust=empty,
        types=("",) * n,
    )


def from_types(types: Sequence[str], masses: Sequence[float | None] | None = None) -> AircraftModel:
    """Aircraft of the given ICAO ``types`` (openap, through its synonyms) at ``masses`` [kg]
    (None: the type's typical landing mass). The CAS envelope is WRAP's landing (or
    final-approach, if lower) minimum to VMO; raises ``UnknownAircraftError`` or
    ``OutOfEnvelopeError`` (loc ``aircraft``, index)."""
    n = len(types)
    masses = list(masses) if masses is not None else [None] * n
    perfs = []
    for i, t in enumerate(types):
        try:
            perfs.append(performance(t))
        except Exception as exc:  # UnknownAircraftError: name the aircraft
            if hasattr(exc, "loc"):
                exc.loc = ("aircraft", i, "aircraft_type")
            raise
    mass = np.array(
        [
            p.masses.typical_landing if m is None else p.check_mass(m, loc=("aircraft", i, "mass"))
            for i, (p, m) in enumerate(zip(perfs, masses, strict=True))
        ]
    )
    tables = {p.model: _thrust_tables(p.icao) for p in perfs}
    polars = {p.model: _landing_polar(p.icao) for p in perfs}
    full = np.full(n, 1.0)
    return AircraftModel(
        bank_max=full * BANK_MAX,
        roll_rate_max=full * ROLL_RATE_MAX,
        accel_max=full * ACCEL_MAX,
        fpa_min=full * FPA_MIN,
        fpa_max=full * FPA_MAX,
        load_factor_margin=full * LOAD_FACTOR_MARGIN,
        # the plans end at WRAP's landing speeds, below its final-approach minimum
        cas_min=np.array([min(p.envelope.cas_min, p.envelope.landing_cas.min) for p in perfs]),
        cas_max=np.array([p.envelope.vmo for p in perfs]),
        flap_cas=np.array([FLAP_FACTOR * p.envelope.final_approach_cas.default for p in perfs]),
        mass=mass,
        cd0=np.array([p.cd0 for p in perfs]),
        k=np.array([p.k for p in perfs]),
        cd0_landing=np.array([polars[p.model][0] for p in perfs]),
        k_landing=np.array([polars[p.model][1] for p in perfs]),
        wing_area=np.array([p.wing_area for p in perfs]),
        has_forces=np.ones(n, dtype=bool),
        idle_thrust=np.stack([tables[p.model][0] for p in perfs]),
        max_thrust=np.stack([tables[p.model][1] for p in perfs]),
        types=tuple(p.icao for p in perfs),
    )


def _thrust_tables(icao: str) -> tuple[FloatArray, FloatArray]:
    p = performance(icao)
    a, v = np.meshgrid(THRUST_ALT, THRUST_TAS, indexing="ij")
    return p.idle_thrust(v, a), p.max_thrust(v, a)


def _landing_polar(icao: str) -> tuple[float, float]:
    """``cd0``, ``k`` of openap's landing-configuration drag, recovered from two lift
    coefficients at one speed (openap exposes the configuration drag only as a force)."""
    p = performance(icao)
    v, h = 70.0, 300.0
    q_s = 0.5 * 1.19 * v * v * p.wing_area  # ISA density at 300 m; it cancels below
    m = np.array([p.masses.oew, p.masses.mlw])
    d = p.landing_drag(m, v, h) - p.drag(m, v, h)  # the configuration's increment
    cl = m * 9.80665 / q_s
    cd = d / q_s + p.cd0 + p.k * cl * cl
    k = float((cd[1] - cd[0]) / (cl[1] ** 2 - cl[0] ** 2))
    return float(cd[0] - k * cl[0] ** 2), k


def drag(
    model: AircraftModel,
    tas: FloatArray,
    rho: FloatArray,
    load_factor: FloatArray,
    landing: BoolArray | bool = False,
) -> FloatArray:
    """Drag [N] of the polar at ``tas`` [m/s], density ``rho`` [kg/m^3] and load factor, in
    the clean or (where ``landing``) the landing configuration; 0 without forces."""
    q_s = 0.5 * rho * tas * tas * model.wing_area
    cl = load_factor * model.mass * 9.80665 / q_s
    cd0 = np.where(landing, model.cd0_landing, model.cd0)
    k = np.where(landing, model.k_landing, model.k)
    d = q_s * (cd0 + k * cl * cl)
    return np.where(model.has_forces, d, 0.0)


def fuel_burnt(model: AircraftModel, thrust: FloatArray, dt: float, live: BoolArray) -> FloatArray:
    """Fuel [kg] per aircraft from its thrust history ``thrust`` (n, steps) [N] over the
    steps where ``live`` (openap's fuel law, one call per type); 0 without forces."""
    out = np.zeros(model.n)
    for t in sorted(set(model.types) - {""}):
        rows = np.array([i for i, x in enumerate(model.types) if x == t])
        ff = performance(t).fuel_flow_at_thrust(np.maximum(thrust[rows], 0.0))
        out[rows] = (ff * live[rows]).sum(axis=1) * dt
    return out
