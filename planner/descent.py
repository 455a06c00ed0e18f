"""CAS - Mach M* - CAS idle descent within a specified time (Grevtsov & Dymchenko §4).

The descent from cruise (altitude ``h_cr``, Mach ``M_cr``) to an end altitude is flown at idle
thrust on the speed law "constant CAS - constant M* - constant CAS" (Grevtsov Fig. 2). High
up, where M* would be slower than the lower CAS bound of Grevtsov's eq. 6, that bound CAS1
is held (we take the minimum-drag speed of openap's polar, below which the speed is
unstable); then M* while the CAS rises; then the end CAS2 down to the end altitude. The top of
descent starts with the level change from the cruise Mach to the law's speed. In true
airspeed, at each altitude::

    V(h) = min(max(V_CAS1(h), V_M*(h)), V_CAS2(h))

The time and range follow from the energy approximation (Grevtsov eqs. 1-3): specific energy
``E = h + V^2/2g`` decreases at ``dE/dt = n_xa V`` with ``n_xa = (P_idle - D)/(m g)`` (lift =
weight, drag from openap's polar, idle thrust from openap), and the range grows at the ground
speed ``V_g = sqrt(V^2 - W^2 sin^2 psi) + W cos psi``. Integrating over energy rather than
altitude handles the level speed changes at the ends of the law naturally. ``T_des(M*)``
decreases with M*; eq. 24 ``T_des(M*) - R_des(M*)/V_cr = T - R/V_cr`` gives the M* meeting the
required time ``T`` from the current distance ``R`` (scipy ``brentq``), and the cruise speed
must change when its right side is outside the left side's range.

Standard atmosphere (as in Grevtsov's computations); a steady wind given by its along-track
(tail-wind positive) and cross-track components. All quantities SI.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import brentq

from planner.atmosphere import cas_to_tas, mach_to_tas, tas_to_cas, tas_to_mach
from planner.errors import InfeasibleTimeError, PlannerError
from planner.performance import AircraftPerformance
from planner.units import G0

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class DescentConditions:
    """The fixed data of a descent.

    ``cruise_altitude`` and ``end_altitude`` [m], ``cruise_mach`` [-], ``cas`` [m/s] the CAS
    of the last part of the law, ``mass`` [kg] (within the type's OEW..MTOW, else
    :class:`~planner.errors.OutOfEnvelopeError`), ``wind_along`` [m/s, tail wind positive] and
    ``wind_cross`` [m/s] along and across the ground track.
    """

    perf: AircraftPerformance
    cruise_altitude: float
    cruise_mach: float
    end_altitude: float
    cas: float
    mass: float
    wind_along: float = 0.0
    wind_cross: float = 0.0

    def __post_init__(self) -> None:
        # openap's polar and idle thrust mean nothing outside the type's masses (a mass near 0
        # makes n_xa overflow; one far above MTOW a descent that never ends)
        self.perf.check_mass(self.mass, loc=("mass_kg",))
        if not self.end_altitude < self.cruise_altitude:
            raise PlannerError(
                "the end altitude must lie below the cruise altitude", loc=("end_altitude_ft",)
            )

    def groundspeed(self, tas: FloatArray | float) -> FloatArray:
        """Ground speed [m/s] at true airspeed ``tas`` [m/s] (Grevtsov's ``V_g``).

        Raises :class:`PlannerError` (``loc=("wind",)``) where the wind leaves no progress
        along the track (a head wind or cross wind at least the airspeed): the descent's time
        and range would be meaningless.
        """
        v = np.asarray(tas, dtype=np.float64)
        along = v * v - self.wind_cross**2
        gs = np.sqrt(np.maximum(along, 0.0)) + self.wind_along
        if np.any(along <= 0.0) or np.any(gs <= 0.0):
            raise PlannerError(
                f"the wind ({np.hypot(self.wind_along, self.wind_cross):.0f} m/s) leaves no "
                f"ground speed at a true airspeed of {float(np.min(v)):.0f} m/s",
                loc=("wind",),
            )
        return gs

    @property
    def cruise_tas(self) -> float:
        """Cruise true airspeed [m/s] (ISA)."""
        return float(mach_to_tas(self.cruise_mach, self.cruise_altitude))

    @property
    def cruise_groundspeed(self) -> float:
        """Cruise ground speed ``V_cr`` [m/s] of eq. 24."""
        return float(self.groundspeed(self.cruise_tas))


@dataclass(frozen=True)
class DescentProfile:
    """One idle descent on the CAS - M* - CAS law.

    ``time`` [s] and ``distance`` [m] of the descent (T_des, R_des), ``fuel`` [kg], and the
    altitude [m], TAS [m/s], CAS [m/s] and Mach [-] samples from the top of descent (first) to
    the end (last).
    """

    mach: float
    time: float
    distance: float
    fuel: float
    altitude: FloatArray
    tas: FloatArray
    cas: FloatArray
    mach_profile: FloatArray


def min_drag_cas(c: DescentConditions) -> float:
    """Minimum-drag speed [m/s] as a CAS (~EAS at these speeds) at the descent mass.

    ``V_md = sqrt(2 m g / (rho0 S) * sqrt(k / cd0))`` for the polar ``CD = cd0 + k CL^2``.
    """
    p = c.perf
    return float(np.sqrt(2.0 * c.mass * G0 / (1.225 * p.wing_area) * np.sqrt(p.k / p.cd0)))


def speed_law(c: DescentConditions, mach: float, altitude: FloatArray) -> FloatArray:
    """True airspeed [m/s] of the CAS - M* - CAS law at ``altitude`` [m] (Grevtsov Fig. 2)."""
    v1 = cas_to_tas(min_drag_cas(c), altitude)
    vm = mach_to_tas(mach, altitude)
    v2 = cas_to_tas(c.cas, altitude)
    return np.asarray(np.minimum(np.maximum(v1, vm), v2))


def descent_profile(c: DescentConditions, mach: float, n: int = 200) -> DescentProfile:
    """T_des(M*) and R_des(M*) by integrating the energy equation (Grevtsov eqs. 1-3) at idle.

    ``mach`` [-] is M*; ``n`` altitude steps. Raises :class:`PlannerError` when idle thrust
    exceeds drag somewhere (no idle descent on this law) or M* exceeds the cruise Mach (the
    law would need an acceleration at the top, which idle thrust cannot give).
    """
    if mach > c.cruise_mach + 1e-9:
        raise PlannerError(
            f"M* {mach:.3f} above the cruise Mach {c.cruise_mach:.3f}", loc=("mach_max",)
        )
    h = np.linspace(c.cruise_altitude, c.end_altitude, n + 1)
    v = speed_law(c, mach, h)
    # prepend the cruise state: the law may start with a level speed change at the top
    h = np.concatenate(([c.cruise_altitude], h))
    v = np.concatenate(([c.cruise_tas], v))
    e = h + v * v / (2.0 * G0)
    de = np.diff(e)
    hm = 0.5 * (h[1:] + h[:-1])
    vm = 0.5 * (v[1:] + v[:-1])
    drag = c.perf.drag(c.mass, vm, hm)
    thrust = c.perf.idle_thrust(vm, hm)
    nxa = (thrust - drag) / (c.mass * G0)
    if np.any(nxa >= 0.0):
        raise PlannerError("idle thrust exceeds drag: no idle descent on this speed law")
    if np.any(de > 1e-6):
        raise PlannerError("the speed law gains energy: not flyable at idle thrust")
    dt = de / (nxa * vm)
    time = float(np.sum(dt))
    distance = float(np.sum(c.groundspeed(vm) * dt))
    fuel = float(np.sum(c.perf.idle_fuel_flow(vm, hm) * dt))
    return DescentProfile(
        mach=mach,
        time=time,
        distance=distance,
        fuel=fuel,
        altitude=h,
        tas=v,
        cas=tas_to_cas(v, h),
        mach_profile=tas_to_mach(v, h),
    )


@dataclass(frozen=True)
class DescentSolution:
    """Result of :func:`solve_descent`.

    ``mach`` [-] the chosen M*, ``descent_time`` [s] and ``top_of_descent_distance`` [m]
    (T_des, R_des: the top of descent lies that far before the end point), ``window`` [s] the
    descent-time range over [mach_min, mach_max]; ``arrival_window`` [s] the time to the end
    point from the current position (cruise + descent) when ``distance_to_go`` was given;
    ``table`` the (M*, T_des, R_des) samples; ``cruise_groundspeed`` [m/s] the cruise ground
    speed needed (differs from the planned one only when the required time lies outside the
    window: Grevtsov's cruise-speed correction, ``cruise_speed_change`` [m/s]).
    """

    success: bool
    message: str
    mach: float
    descent_time: float
    top_of_descent_distance: float
    fuel: float
    mach_min: float
    mach_max: float
    window: tuple[float, float]
    arrival_window: tuple[float, float] | None
    table: tuple[tuple[float, float, float], ...]
    cruise_groundspeed: float
    cruise_speed_change: float


def default_mach_bounds(c: DescentConditions) -> tuple[float, float]:
    """Default Mach bounds [M_min, M_max] [-] of the law.

    From the Mach of the end CAS at the end altitude (a lower M* would end the descent slower
    than the end CAS) to the cruise Mach capped by MMO.
    """
    lo = float(tas_to_mach(cas_to_tas(c.cas, c.end_altitude), c.end_altitude))
    hi = min(c.cruise_mach, c.perf.envelope.mmo)
    return lo, hi


def solve_descent(
    c: DescentConditions,
    *,
    mach_min: float | None = None,
    mach_max: float | None = None,
    required_time: float | None = None,
    distance_to_go: float | None = None,
    n_table: int = 12,
) -> DescentSolution:
    """M*, top of descent and time window of a CAS - M* - CAS descent (Grevtsov §4, eq. 24).

    ``required_time`` [s] from now to the end point and ``distance_to_go`` [m] from here: with
    both, eq. 24 is solved; with only the time, ``T_des(M*) = T``; with neither, M* is the
    WRAP default descent Mach (clipped to the bounds). Outside the achievable range M* stops
    at the nearer bound and the cruise ground speed that closes the gap is reported; a time
    that even an infinite cruise speed cannot meet raises :class:`InfeasibleTimeError`.
    """
    d_lo, d_hi = default_mach_bounds(c)
    m_lo = d_lo if mach_min is None else mach_min
    m_hi = d_hi if mach_max is None else min(mach_max, c.cruise_mach)
    if not 0.0 < m_lo < m_hi:
        raise PlannerError(f"empty Mach range [{m_lo:.3f}, {m_hi:.3f}]", loc=("mach_min",))
    machs = np.linspace(m_lo, m_hi, n_table)
    profiles = [descent_profile(c, float(m)) for m in machs]
    table = tuple((p.mach, p.time, p.distance) for p in profiles)
    window = (profiles[-1].time, profiles[0].time)
    v_cr = c.cruise_groundspeed
    arrival: tuple[float, float] | None = None

    if required_time is not None and distance_to_go is not None:

        def lhs(m: float) -> float:  # eq. 24, left side
            p = descent_profile(c, m)
            return p.time - p.distance / v_cr

        target = required_time - distance_to_go / v_cr
        arrival = tuple(  # type: ignore[assignment]
            sorted(
                p.time + (distance_to_go - p.distance) / v_cr for p in (profiles[0], profiles[-1])
            )
        )
        f_lo, f_hi = lhs(m_lo) - target, lhs(m_hi) - target
    elif required_time is not None:

        def lhs(m: float) -> float:
            return descent_profile(c, m).time

        target = required_time
        f_lo, f_hi = window[1] - target, window[0] - target
    else:
        m = float(np.clip(min(c.perf.envelope.descent_mach.default, c.cruise_mach), m_lo, m_hi))
        p = descent_profile(c, m)
        return DescentSolution(
            True, "no required time: WRAP default descent Mach", m, p.time, p.distance,
            p.fuel, m_lo, m_hi, window, None, table, v_cr, 0.0,
        )  # fmt: skip

    if f_lo * f_hi <= 0.0:
        m = float(brentq(lambda x: lhs(x) - target, m_lo, m_hi, xtol=1e-6))
        p = descent_profile(c, m)
        return DescentSolution(
            True, "M* meets the required time", m, p.time, p.distance, p.fuel, m_lo, m_hi,
            window, arrival, table, v_cr, 0.0,
        )  # fmt: skip
    # Outside the window: M* at the bound nearer the required time, the cruise speed corrects.
    slow = f_lo < 0.0  # even the slowest descent arrives too early: slow the cruise down
    m = m_lo if slow else m_hi
    p = descent_profile(c, m)
    if distance_to_go is None:
        return DescentSolution(
            False, "required time outside the descent window", m, p.time, p.distance, p.fuel,
            m_lo, m_hi, window, None, table, v_cr, 0.0,
        )  # fmt: skip
    assert required_time is not None
    cruise_time = required_time - p.time
    cruise_dist = distance_to_go - p.distance
    if cruise_time <= 0.0 or cruise_dist < 0.0:
        raise InfeasibleTimeError(
            "the required time cannot be met by any cruise speed",
            loc=("required_time_s",),
            extra={"window": {"min_s": window[0], "max_s": window[1]}},
        )
    v_new = cruise_dist / cruise_time
    return DescentSolution(
        False,
        "required time outside the window: cruise speed must "
        + ("decrease" if slow else "increase"),
        m, p.time, p.distance, p.fuel, m_lo, m_hi, window, arrival, table, v_new, v_new - v_cr,
    )  # fmt: skip
