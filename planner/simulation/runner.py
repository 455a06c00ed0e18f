"""Fast-time closed-loop simulation: many aircraft tracking their references at once.

Each step (``dt`` s, all aircraft as numpy arrays):

1. Winds: the truth (what the aircraft flies through) and the forecast (what the plan and,
   without an estimator, the guidance believe) at each aircraft, every ``wind_interval`` s.
   With the wind estimator on, the estimate is the forecast plus a first-order filtered
   measurement of truth minus forecast (time constant ``estimator_time_constant``; E72's
   navigation system "would observe this error to a degree" - the paper disables it).
2. Reference: the reference state at the aircraft's reference time. With time control it is
   the clock (E72: the target moves on schedule, so the along-track error ``x`` is the time
   error times ``V_r`` and eq. 50 nulls it). Without, the reference time is slid so that
   ``x = 0`` (3-D guidance: the point abeam the aircraft), and the speed command is the plan's
   airspeed there - an FMS flying its speed schedule with no time constraint.
3. Errors in the moving target frame (E72 eqs. 45-46) and the control law (eqs. 49-50) give the
   bank and airspeed commands, added to the reference controls (reference bank
   ``atan(V psi_dot_r / g)``, reference airspeed); the altitude channel commands a path angle
   ``gamma_c = asin((h_dot_r - k_h (h - h_r)) / V)``.
4. Autopilot/autothrottle (eqs. 47-48, exact per step) or ideal command following, then the
   hard limits: bank, roll rate, airspeed envelope, airspeed rate, and for openap types thrust
   between idle and maximum (Ma eq. 12: ``V' = (T - D)/m - g sin(gamma)``).
5. Point-mass kinematics on WGS-84 (Ma eqs. 9-14, heading chi measured from north clockwise so
   the north rate carries ``cos(chi)``): ``gamma' `` from the load factor (eq. 13), heading rate
   ``g n sin(phi) / (V cos(gamma))`` (eq. 14), latitude/longitude rates over ``R_M + h`` and
   ``cos(lat) (R_T + h)`` (eqs. 9-10) with the truth wind, ``h' = V sin(gamma)`` (eq. 11).

Arrival-time errors: the along-path distance flown is the reference distance at the
aircraft's reference time plus ``x``; the time it crosses the gate and the end distances minus
the reference's times there.

Steps 2-5 (and the refresh of step 1's slowly varying quantities) run compiled, per aircraft,
in :mod:`planner.simulation.kernel`; this module sets up the run, asks the wind providers
every ``wind_interval`` (any Python :class:`WindProvider`) and assembles the result.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from planner.errors import PlannerError
from planner.kinematics import radii_of_curvature
from planner.simulation import kernel
from planner.simulation.aircraft import (
    DECEL_DEVICES,
    THRUST_ALT,
    THRUST_TAS,
    AircraftModel,
    fuel_burnt,
)
from planner.simulation.autopilot import E72_AUTOPILOT, Autopilot
from planner.simulation.guidance import E72_GAINS, Gains
from planner.simulation.reference import (
    AE,
    ALT,
    AN,
    DIST,
    LAT,
    LON,
    VE,
    VN,
    VZ,
    Reference,
)
from planner.units import G0
from planner.wind import WindProvider

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]


@dataclass(frozen=True)
class SimulationConfig:
    """Settings of a run (SI).

    ``dt`` [s] step; ``time_control``/``wind_estimator`` per aircraft or for all;
    ``estimator_time_constant`` [s]; ``wind_interval`` [s] between wind look-ups (the winds
    vary over tens of km, an aircraft covers ~1 km in 5 s); ``altitude_gain`` [1/s] of the
    altitude channel; ``fpa_time_constant`` [s] of the path-angle response; ``response``
    "e72" (eqs. 47-48) or "ideal" (commands followed within the rate limits); ``duration``
    [s] (None: until every aircraft has crossed its end, at most the reference's span);
    ``record_every`` steps between stored samples.
    """

    dt: float = 1.0
    time_control: bool | tuple[bool, ...] = True
    wind_estimator: bool | tuple[bool, ...] = False
    estimator_time_constant: float = 20.0
    wind_interval: float = 5.0
    altitude_gain: float = 0.1
    fpa_time_constant: float = 2.0
    response: str = "e72"
    duration: float | None = None
    record_every: int = 1
    gains: Gains = E72_GAINS
    autopilot: Autopilot = E72_AUTOPILOT


@dataclass(frozen=True)
class InitialOffset:
    """Initial errors against the reference (each scalar or (n,)): ``along`` [m] ahead,
    ``cross`` [m] right, ``heading`` [rad] right, ``altitude`` [m] above, ``airspeed`` [m/s]."""

    along: ArrayLike = 0.0
    cross: ArrayLike = 0.0
    heading: ArrayLike = 0.0
    altitude: ArrayLike = 0.0
    airspeed: ArrayLike = 0.0


@dataclass(frozen=True, eq=False)
class SimulationResult:
    """What was flown. Histories (n, samples) at ``time`` [s from each aircraft's start]:
    ``lat``, ``lon`` [deg], ``altitude`` [m], ``tas``, ``groundspeed`` [m/s], ``bank`` [rad],
    ``thrust`` [N] (NaN-free; 0 without forces), ``throttle`` [0..1] (position between idle
    and max thrust), ``along_error`` [m] ahead of the *scheduled* reference, ``cross_error``
    [m] right of the path, ``altitude_error`` [m]. Per aircraft: ``gate_time_error``,
    ``end_time_error`` [s] against the plan's times (``Reference.gate_time``, ``end_time``:
    they include the reference's own ``gate_delay``/``end_delay``; late > 0; NaN when not
    reached in the run), ``fuel`` [kg],
    ``bank_limited`` [s] spent at the bank limit, ``speed_limited`` [s] with the airspeed rate
    at a limit (acceleration limit, maximum or idle thrust + speedbrakes: the reference asks
    for more than the aircraft has), ``max_bank`` [rad]."""

    time: FloatArray
    lat: FloatArray
    lon: FloatArray
    altitude: FloatArray
    tas: FloatArray
    groundspeed: FloatArray
    bank: FloatArray
    thrust: FloatArray
    throttle: FloatArray
    along_error: FloatArray
    cross_error: FloatArray
    altitude_error: FloatArray
    gate_time_error: FloatArray
    end_time_error: FloatArray
    fuel: FloatArray
    bank_limited: FloatArray
    speed_limited: FloatArray
    max_bank: FloatArray
    steps: int = 0
    extra: dict[str, FloatArray] = field(default_factory=dict)

    def position_error(self) -> FloatArray:
        """Horizontal distance [m] to the scheduled reference (n, samples)."""
        return np.hypot(self.along_error, self.cross_error)


def _per_aircraft(v: bool | tuple[bool, ...], n: int, name: str) -> BoolArray:
    a = np.asarray(v, dtype=bool)
    if a.ndim == 0:
        return np.full(n, bool(a))
    if a.shape != (n,):
        raise PlannerError(f"{name}: one value or one per aircraft ({n})", loc=(name,))
    return a


def _winds(
    truth: WindProvider,
    forecast: WindProvider,
    lat: FloatArray,
    lon: FloatArray,
    h: FloatArray,
    t: FloatArray,
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """Truth (u, v) and forecast (u, v) [m/s] at the aircraft. When one is the other plus an
    error (planner.simulation.winds), the field is asked once and the error added: a wind
    field look-up costs far more than the error's few cosines."""
    for a, b, swap in ((forecast, truth, False), (truth, forecast, True)):
        if getattr(a, "base", None) is b and hasattr(a, "error"):
            u, v = (np.asarray(x, float) for x in b.wind(lat, lon, h, t))
            du, dv = a.error(lat, lon, h, t)
            if swap:
                return u + du, v + dv, u, v
            return u, v, u + du, v + dv
    tu, tv = (np.asarray(x, float) for x in truth.wind(lat, lon, h, t))
    fu, fv = (np.asarray(x, float) for x in forecast.wind(lat, lon, h, t))
    return tu, tv, fu, fv


def simulate(
    ref: Reference,
    aircraft: AircraftModel,
    truth: WindProvider,
    forecast: WindProvider,
    config: SimulationConfig = SimulationConfig(),
    offset: InitialOffset = InitialOffset(),
) -> SimulationResult:
    """Fly ``aircraft`` (row i tracks reference row i) through the ``truth`` wind, the plan
    having been made in ``forecast`` (module docstring). Raises :class:`PlannerError` for
    mismatched sizes or settings."""
    n = ref.n
    if aircraft.n != n:
        raise PlannerError(f"{aircraft.n} aircraft for {n} references", loc=("aircraft",))
    dt = float(config.dt)
    if not (0.0 < dt <= 5.0) or config.response not in ("e72", "ideal"):
        raise PlannerError("dt must be in (0, 5] s and response 'e72' or 'ideal'", loc=("dt",))
    tc = _per_aircraft(config.time_control, n, "time_control")
    est = _per_aircraft(config.wind_estimator, n, "wind_estimator")
    gains = config.gains
    duration = config.duration
    if duration is None:
        duration = min(ref.duration, float(np.max(ref.reached_end)) + 0.5 * ref.duration)
    steps = max(1, math.ceil(duration / dt - 1e-9))
    wind_every = max(1, round(config.wind_interval / dt))
    alpha = 1.0 - math.exp(-dt / config.estimator_time_constant)
    roll_a, roll_b = config.autopilot.roll.transition(dt)
    spd_a, spd_b = config.autopilot.speed.transition(dt)
    ideal = config.response == "ideal"

    # --- initial state: the reference at t = 0 shifted by the offsets
    r = ref.table[:, 0, :]
    o = {k: np.broadcast_to(np.asarray(getattr(offset, k), float), (n,)) for k in
         ("along", "cross", "heading", "altitude", "airspeed")}  # fmt: skip
    gs0 = np.maximum(np.hypot(r[:, VN], r[:, VE]), 1e-3)
    cn, ce = r[:, VN] / gs0, r[:, VE] / gs0
    d_n = o["along"] * cn - o["cross"] * ce
    d_e = o["along"] * ce + o["cross"] * cn
    h = r[:, ALT] + o["altitude"]
    r_m, r_t = radii_of_curvature(r[:, LAT])
    lat = r[:, LAT] + np.degrees(d_n / (r_m + h))
    lon = r[:, LON] + np.degrees(d_e / ((r_t + h) * np.cos(np.radians(r[:, LAT]))))
    t_abs0 = ref.start_time
    wind = np.empty((kernel.N_WIND, n))
    wind[:] = _winds(truth, forecast, lat, lon, h, t_abs0)
    wf_u, wf_v = wind[kernel.W_FU], wind[kernel.W_FV]
    van, vae = r[:, VN] - wf_v, r[:, VE] - wf_u
    vh0 = np.maximum(np.hypot(van, vae), 1.0)
    gamma = np.arctan2(r[:, VZ], vh0)
    psidot0 = (van * r[:, AE] - vae * r[:, AN]) / (vh0 * vh0)
    phi = np.clip(np.arctan(vh0 * psidot0 / G0), -aircraft.bank_max, aircraft.bank_max)
    st = np.zeros((kernel.N_STATE, n))
    st[kernel.S_LAT], st[kernel.S_LON], st[kernel.S_H] = lat, lon, h
    st[kernel.S_CHI] = np.arctan2(vae, van) + o["heading"]
    st[kernel.S_PHI], st[kernel.S_GAMMA] = phi, gamma
    st[kernel.S_TAS] = vh0 / np.cos(gamma) + o["airspeed"]
    st[kernel.S_PREV] = r[:, DIST] + o["along"]
    st[kernel.S_GATE] = st[kernel.S_END] = np.nan
    st[kernel.S_MAX_BANK] = np.abs(phi)

    forces = aircraft.has_forces
    ac = np.empty((kernel.N_AIRCRAFT, n))
    for row, val in (
        (kernel.A_BANK, aircraft.bank_max), (kernel.A_ROLL, aircraft.roll_rate_max),
        (kernel.A_ACCEL, aircraft.accel_max), (kernel.A_FPA_MIN, aircraft.fpa_min),
        (kernel.A_FPA_MAX, aircraft.fpa_max), (kernel.A_LOAD, aircraft.load_factor_margin),
        (kernel.A_QC_LO, kernel.impact_pressure(aircraft.cas_min)),
        (kernel.A_QC_HI, kernel.impact_pressure(aircraft.cas_max)),
        (kernel.A_FLAP_CAS, aircraft.flap_cas), (kernel.A_MASS, aircraft.mass),
        (kernel.A_CD0, aircraft.cd0), (kernel.A_K, aircraft.k),
        (kernel.A_CD0_L, aircraft.cd0_landing), (kernel.A_K_L, aircraft.k_landing),
        (kernel.A_WING, aircraft.wing_area), (kernel.A_FORCES, forces),
        (kernel.A_TC, tc), (kernel.A_EST, est),
        (kernel.A_GATE_D, ref.gate_distance), (kernel.A_END_D, ref.end_distance),
    ):  # fmt: skip
        ac[row] = val
    if forces.any():
        idle = np.ascontiguousarray(aircraft.idle_thrust, dtype=np.float64)
        tmax = np.ascontiguousarray(aircraft.max_thrust, dtype=np.float64)
    else:
        idle = tmax = np.zeros((n, 2, 2))
    ap = config.autopilot
    # E72: "commands are applied slightly in advance ... to minimize errors due to the finite
    # rates": a second-order lag k/(tau s^2 + s + k) follows a ramp 1/k seconds late, so the
    # reference bank and airspeed are taken 1/k_phi and 1/k_v seconds ahead.
    lead_phi = 0.0 if ideal else 1.0 / ap.roll.k
    lead_v = 0.0 if ideal else 1.0 / ap.speed.k
    const = np.zeros(kernel.N_CONST)
    for row, v in (
        (kernel.C_DT, dt), (kernel.C_INV_DT_REF, 1.0 / ref.dt),
        (kernel.C_SHIFT_PHI, lead_phi / ref.dt), (kernel.C_SHIFT_V, lead_v / ref.dt),
        (kernel.C_ALPHA, alpha), (kernel.C_K_H, config.altitude_gain),
        (kernel.C_FPA_TC, config.fpa_time_constant), (kernel.C_IDEAL, float(ideal)),
        (kernel.C_KPY, gains.k_phi_y), (kernel.C_KPP, gains.k_phi_psi),
        (kernel.C_KPX, gains.k_phi_x), (kernel.C_KVX, gains.k_v_x), (kernel.C_KVY, gains.k_v_y),
        (kernel.C_RA00, roll_a[0, 0]), (kernel.C_RA01, roll_a[0, 1]),
        (kernel.C_RA10, roll_a[1, 0]), (kernel.C_RA11, roll_a[1, 1]),
        (kernel.C_RB0, roll_b[0]), (kernel.C_RB1, roll_b[1]),
        (kernel.C_SA00, spd_a[0, 0]), (kernel.C_SA01, spd_a[0, 1]),
        (kernel.C_SA10, spd_a[1, 0]), (kernel.C_SA11, spd_a[1, 1]),
        (kernel.C_SB0, spd_b[0]), (kernel.C_SB1, spd_b[1]), (kernel.C_DECEL, DECEL_DEVICES),
        (kernel.C_ALT0, THRUST_ALT[0]), (kernel.C_DALT, THRUST_ALT[1] - THRUST_ALT[0]),
        (kernel.C_TAS0, THRUST_TAS[0]), (kernel.C_DTAS, THRUST_TAS[1] - THRUST_TAS[0]),
    ):  # fmt: skip
        const[row] = v

    record_every = int(config.record_every)
    m_rec = steps // record_every + 1
    rec = np.zeros((kernel.N_RECORD, m_rec, n))
    thrust_all = np.zeros((steps, n))
    live_all = np.zeros((steps, n), dtype=bool)
    table = np.ascontiguousarray(ref.table, dtype=np.float64)
    check_done = config.duration is None
    k, j_rec = 0, 0
    while k < steps:
        if k:
            st_lat, st_lon, st_h = st[kernel.S_LAT], st[kernel.S_LON], st[kernel.S_H]
            wind[:] = _winds(truth, forecast, st_lat, st_lon, st_h, t_abs0 + k * dt)
        k, j_rec, stopped = kernel.advance(
            k, min(k + wind_every, steps), check_done, record_every, j_rec, table, idle, tmax,
            st, ac, wind, const, rec, thrust_all, live_all,
        )  # fmt: skip
        if stopped:
            break

    steps_done = k
    out = {key: np.ascontiguousarray(rec[i, :j_rec].T) for i, key in
           enumerate(kernel.RECORD_NAMES)}  # fmt: skip
    fuel = fuel_burnt(aircraft, thrust_all[:steps_done].T, dt, live_all[:steps_done].T)
    return SimulationResult(
        time=np.arange(j_rec, dtype=np.float64) * (dt * record_every),
        gate_time_error=st[kernel.S_GATE] - ref.gate_time,
        end_time_error=st[kernel.S_END] - ref.end_time,
        fuel=fuel,
        bank_limited=st[kernel.S_BANK_LIM].copy(),
        speed_limited=st[kernel.S_SPEED_LIM].copy(),
        max_bank=st[kernel.S_MAX_BANK].copy(),
        steps=steps_done,
        lat=out["lat"],
        lon=out["lon"],
        altitude=out["altitude"],
        tas=out["tas"],
        groundspeed=out["groundspeed"],
        bank=out["bank"],
        thrust=out["thrust"],
        throttle=out["throttle"],
        along_error=out["along_error"],
        cross_error=out["cross_error"],
        altitude_error=out["altitude_error"],
    )
