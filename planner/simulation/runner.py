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
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from planner.atmosphere import R_AIR
from planner.errors import PlannerError
from planner.kinematics import radii_of_curvature
from planner.simulation.aircraft import DECEL_DEVICES, AircraftModel, fuel_burnt
from planner.simulation.autopilot import E72_AUTOPILOT, Autopilot
from planner.simulation.guidance import E72_GAINS, Gains, control_law
from planner.simulation.reference import (
    AE,
    ALT,
    AN,
    DIST,
    LAT,
    LON,
    TAS,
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
    ``end_time_error`` [s] (late > 0; NaN when not reached in the run), ``fuel`` [kg],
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


def _wrap(a: FloatArray) -> FloatArray:
    return (a + math.pi) % (2.0 * math.pi) - math.pi


# Columns of the lookup table beyond the reference's own: the reference controls taken ahead
# of time by the autopilot lags (see simulate).
PN, PE, PAN, PAE = 10, 11, 12, 13  # ground velocity and acceleration at t + 1/k_phi
QN, QE, QZ, QT = 14, 15, 16, 17  # ground velocity, vertical speed and TAS at t + 1/k_v
CN, CE, GS = 18, 19, 20  # unit ground-track vector (north, east) and ground speed


class _Lookup:
    """Linear interpolation of the reference table at per-aircraft times (one gather)."""

    def __init__(self, ref: Reference, lead_phi: float, lead_v: float) -> None:
        tab = ref.table
        ahead_phi = _shifted(tab[:, :, [VN, VE, AN, AE]], lead_phi / ref.dt)
        ahead_v = _shifted(tab[:, :, [VN, VE, VZ, TAS]], lead_v / ref.dt)
        gs = np.maximum(np.hypot(tab[:, :, VN], tab[:, :, VE]), 1e-3)
        track = np.stack((tab[:, :, VN] / gs, tab[:, :, VE] / gs, gs), axis=-1)
        full = np.concatenate((tab, ahead_phi, ahead_v, track), axis=2)
        self.m = full.shape[1]
        self.flat = np.ascontiguousarray(full.reshape(-1, full.shape[2]))
        self.base = np.arange(ref.n) * self.m
        self.hi = self.m - 1 - 1e-9
        self.inv_dt = 1.0 / ref.dt

    def at(self, tau: FloatArray) -> FloatArray:
        f = np.minimum(np.maximum(tau * self.inv_dt, 0.0), self.hi)
        i = f.astype(np.intp)
        w = (f - i)[:, None]
        idx = self.base + i
        a = self.flat[idx]
        return np.asarray(a + w * (self.flat[idx + 1] - a))

    def column_at(self, c: int, tau: FloatArray) -> FloatArray:
        f = np.minimum(np.maximum(tau * self.inv_dt, 0.0), self.hi)
        i = f.astype(np.intp)
        idx = self.base + i
        a = self.flat[idx, c]
        return np.asarray(a + (f - i) * (self.flat[idx + 1, c] - a))


def _shifted(cols: FloatArray, shift: float) -> FloatArray:
    """``cols`` (n, m, k) sampled ``shift`` samples later (the last sample held)."""
    m = cols.shape[1]
    f = np.minimum(np.arange(m) + shift, m - 1)
    i = np.minimum(f.astype(np.intp), m - 2)
    w = (f - i)[None, :, None]
    return np.asarray(cols[:, i] + w * (cols[:, i + 1] - cols[:, i]))


def _errors(
    lat: FloatArray, lon: FloatArray, r: FloatArray, r_mh: FloatArray, r_th: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """Along (x, ahead) and cross (y, right) errors [m] of the aircraft against reference
    rows ``r`` in the moving target frame; ``r_mh``, ``r_th`` the metric (R_M + h,
    (R_T + h) cos(lat)) of Ma eqs. 9-10 at the aircraft."""
    d_n = (lat - r[:, LAT]) * r_mh
    d_e = (lon - r[:, LON]) * r_th
    cn, ce = r[:, CN], r[:, CE]
    return d_n * cn + d_e * ce, d_e * cn - d_n * ce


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


def _density(h: FloatArray) -> FloatArray:
    """ISA density [kg/m^3] at pressure altitude ``h`` [m] (troposphere and the isothermal
    layer above; drag's dependence on the forecast temperature is second order)."""
    t = np.maximum(288.15 - 0.0065 * h, 216.65)
    p = np.where(
        h <= 11000.0,
        101325.0 * (t / 288.15) ** 5.255876,
        22632.06 * np.exp(-(h - 11000.0) * G0 / (R_AIR * 216.65)),
    )
    return np.asarray(p / (R_AIR * t))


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
        duration = min(ref.duration, float(np.max(ref.end_time)) + 0.5 * ref.duration)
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
    wt_u, wt_v, wf_u, wf_v = _winds(truth, forecast, lat, lon, h, t_abs0)
    van, vae = r[:, VN] - wf_v, r[:, VE] - wf_u
    vh0 = np.maximum(np.hypot(van, vae), 1.0)
    gamma = np.arctan2(r[:, VZ], vh0)
    tas = vh0 / np.cos(gamma) + o["airspeed"]
    chi = np.arctan2(vae, van) + o["heading"]
    psidot0 = (van * r[:, AE] - vae * r[:, AN]) / (vh0 * vh0)
    phi = np.clip(np.arctan(vh0 * psidot0 / G0), -aircraft.bank_max, aircraft.bank_max)
    p = np.zeros(n)
    vdot = np.zeros(n)
    bias_u, bias_v = np.zeros(n), np.zeros(n)
    tau = np.zeros(n)
    s_prev = r[:, DIST] + o["along"]

    m_rec = steps // config.record_every + 1
    rec = {k: np.zeros((m_rec, n)) for k in (
        "lat", "lon", "altitude", "tas", "groundspeed", "bank", "thrust", "throttle",
        "along_error", "cross_error", "altitude_error")}  # fmt: skip
    thrust_all = np.zeros((steps, n))
    live_all = np.zeros((steps, n), dtype=bool)
    gate_cross = np.full(n, np.nan)
    end_cross = np.full(n, np.nan)
    bank_limited = np.zeros(n)
    speed_limited = np.zeros(n)
    max_bank = np.abs(phi)
    forces = aircraft.has_forces
    any_forces = bool(forces.any())
    all_forces = bool(forces.all())
    all_tc, no_tc = bool(tc.all()), bool(not tc.any())
    any_est = bool(est.any())
    k_h = config.altitude_gain
    bank_max, roll_max = aircraft.bank_max, aircraft.roll_rate_max
    # E72: "commands are applied slightly in advance ... to minimize errors due to the finite
    # rates": a second-order lag k/(tau s^2 + s + k) follows a ramp 1/k seconds late, so the
    # reference bank and airspeed are taken 1/k_phi and 1/k_v seconds ahead.
    lead_phi = 0.0 if ideal else 1.0 / config.autopilot.roll.k
    lead_v = 0.0 if ideal else 1.0 / config.autopilot.speed.k
    look = _Lookup(ref, lead_phi, lead_v)
    mass = aircraft.mass
    t_idle = t_max = np.zeros(n)
    zeros = np.zeros(n)
    j_rec = 0
    k = 0
    for k in range(steps):
        t = k * dt
        if k % wind_every == 0:
            t_abs = t_abs0 + t
            if k:
                wt_u, wt_v, wf_u, wf_v = _winds(truth, forecast, lat, lon, h, t_abs)
            # quantities that change over kilometres, refreshed with the winds
            r_m, r_t = radii_of_curvature(lat)
            r_mh, r_th = r_m + h, (r_t + h) * np.cos(np.radians(lat))
            r_mh_deg, r_th_deg = r_mh * (math.pi / 180.0), r_th * (math.pi / 180.0)
            rho = _density(h)
            tas_lo, tas_hi = aircraft.tas_limits(h)
            if any_forces:
                t_idle, t_max = aircraft.thrust_limits(tas, h)
                # configuration (flaps/gear below flap_cas) and the polar it selects
                landing = tas * np.sqrt(rho / 1.225) < aircraft.flap_cas
                cd0 = np.where(landing, aircraft.cd0_landing, aircraft.cd0)
                k_ind = np.where(landing, aircraft.k_landing, aircraft.k)
                half_rho_s = 0.5 * rho * aircraft.wing_area
                weight = mass * G0
        if any_est:
            # wind estimate: forecast + filtered (truth - forecast) where the estimator is on
            bias_u = np.where(est, bias_u + alpha * (wt_u - wf_u - bias_u), 0.0)
            bias_v = np.where(est, bias_v + alpha * (wt_v - wf_v - bias_v), 0.0)
            we_u, we_v = wf_u + bias_u, wf_v + bias_v
        else:
            we_u, we_v = wf_u, wf_v

        # reference time: the clock (time control) or the point abeam (x = 0)
        tau = np.full(n, t) if all_tc else np.where(tc, t, tau + dt)
        r = look.at(tau)
        x, y = _errors(lat, lon, r, r_mh_deg, r_th_deg)
        if not all_tc:
            tau = np.where(tc, tau, np.maximum(tau + x / np.maximum(r[:, GS], 1.0), 0.0))
            r = look.at(tau)
            x, y = _errors(lat, lon, r, r_mh_deg, r_th_deg)
        s_now = r[:, DIST] + x
        # along-track error against the clock's reference, for the record
        x_sched = x if all_tc else np.where(tc, x, s_now - look.column_at(DIST, np.full(n, t)))

        # reference airspeed, air heading and heading rate from the estimated wind (E72)
        van, vae = r[:, VN] - we_v, r[:, VE] - we_u
        vh = np.maximum(np.hypot(van, vae), 1.0)
        psi_r = np.arctan2(vae, van)
        psidot_r = (van * r[:, AE] - vae * r[:, AN]) / (vh * vh)
        v_r = np.hypot(vh, r[:, VZ])  # along the path: V_h / cos(gamma_r)
        # reference controls, taken ahead by the lags
        pn, pe = r[:, PN] - we_v, r[:, PE] - we_u
        ph = np.maximum(np.hypot(pn, pe), 1.0)
        phi_r = np.arctan((pn * r[:, PAE] - pe * r[:, PAN]) / (ph * G0))
        qn, qe = r[:, QN] - we_v, r[:, QE] - we_u
        qh = np.maximum(np.hypot(qn, qe), 1.0)
        v_ff_clock = np.hypot(qh, r[:, QZ])
        v_ff = v_ff_clock if all_tc else np.where(tc, v_ff_clock, r[:, QT])

        psi = _wrap(chi - psi_r)
        x_ctl = x if all_tc else (zeros if no_tc else np.where(tc, x, 0.0))
        phi_p, v_p = control_law(gains, x_ctl, y, psi, v_r, psidot_r)
        phi_cmd = np.minimum(np.maximum(phi_r + phi_p, -bank_max), bank_max)
        v_cmd = np.minimum(np.maximum(v_ff + v_p, tas_lo), tas_hi)

        # altitude channel
        sin_gc = (r[:, VZ] - k_h * (h - r[:, ALT])) / tas
        gamma_c = np.arcsin(np.minimum(np.maximum(sin_gc, -0.5), 0.5))
        gamma_c = np.minimum(np.maximum(gamma_c, aircraft.fpa_min), aircraft.fpa_max)
        gdot_lim = aircraft.load_factor_margin * G0 / tas
        gdot = np.minimum(np.maximum((gamma_c - gamma) / config.fpa_time_constant, -gdot_lim),
                          gdot_lim)  # fmt: skip

        # roll channel (eq. 47) with bank and roll-rate limits
        step_lim = roll_max * dt
        if ideal:
            phi_new = phi + np.minimum(np.maximum(phi_cmd - phi, -step_lim), step_lim)
            p = (phi_new - phi) / dt
        else:
            phi_new = roll_a[0, 0] * phi + roll_a[0, 1] * p + roll_b[0] * phi_cmd
            p = roll_a[1, 0] * phi + roll_a[1, 1] * p + roll_b[1] * phi_cmd
            phi_new = phi + np.minimum(np.maximum(phi_new - phi, -step_lim), step_lim)
            p = np.minimum(np.maximum(p, -roll_max), roll_max)
        at_limit = np.abs(phi_new) >= bank_max - 1e-9
        phi_new = np.minimum(np.maximum(phi_new, -bank_max), bank_max)
        p = np.where(at_limit, 0.0, p)

        # speed channel (eq. 48), airspeed-rate and thrust limits (Ma eq. 12)
        if ideal:
            v_free, vd_free = v_cmd, (v_cmd - tas) / dt
        else:
            v_free = spd_a[0, 0] * tas + spd_a[0, 1] * vdot + spd_b[0] * v_cmd
            vd_free = spd_a[1, 0] * tas + spd_a[1, 1] * vdot + spd_b[1] * v_cmd
        cos_g = np.cos(gamma)
        load = (cos_g + tas * gdot / G0) / np.cos(phi)
        sin_g = np.sin(gamma)
        a_hi = aircraft.accel_max
        a_lo = -a_hi
        if any_forces:
            # drag of the polar (planner.simulation.aircraft.drag, inlined for speed)
            q_s = half_rho_s * tas * tas
            cl = load * weight / q_s
            d = q_s * (cd0 + k_ind * cl * cl)
            g_sin = G0 * sin_g
            a_max = np.minimum(a_hi, (t_max - d) / mass - g_sin)
            a_idle = np.maximum(a_lo, np.minimum((t_idle - d) / mass - g_sin, -DECEL_DEVICES))
            if all_forces:
                a_hi, a_lo = a_max, np.minimum(a_idle, a_max)
            else:
                d = np.where(forces, d, 0.0)
                a_hi = np.where(forces, a_max, a_hi)
                a_lo = np.minimum(np.where(forces, a_idle, a_lo), a_hi)
        a_free = (v_free - tas) / dt
        a = np.minimum(np.maximum(a_free, a_lo), a_hi)
        tas_new = tas + a * dt
        vdot = np.minimum(np.maximum(vd_free, a_lo), a_hi)
        if any_forces:
            thrust = d + mass * (a + g_sin)
            span = np.maximum(t_max - t_idle, 1.0)
            throttle = np.minimum(np.maximum((thrust - t_idle) / span, 0.0), 1.0)
            if not all_forces:
                thrust = np.where(forces, thrust, 0.0)
                throttle = np.where(forces, throttle, 0.0)
        else:
            thrust = throttle = zeros

        # kinematics (Ma eqs. 9-14), midpoint values over the step
        gamma_new = np.minimum(np.maximum(gamma + gdot * dt, aircraft.fpa_min), aircraft.fpa_max)
        phi_m = 0.5 * (phi + phi_new)
        v_m = 0.5 * (tas + tas_new)
        g_m = 0.5 * (gamma + gamma_new)
        chidot = G0 * load * np.sin(phi_m) / (v_m * np.cos(g_m))
        chi_m = chi + 0.5 * chidot * dt
        vh_m = v_m * np.cos(g_m)
        vn_g = vh_m * np.cos(chi_m) + wt_v
        ve_g = vh_m * np.sin(chi_m) + wt_u

        # crossings of the gate and the end (between the previous and this step's distance)
        if k:
            for target, out in ((ref.gate_distance, gate_cross), (ref.end_distance, end_cross)):
                hit = (s_prev < target) & (s_now >= target) & np.isnan(out)
                if hit.any():
                    frac = (target - s_prev) / np.maximum(s_now - s_prev, 1e-9)
                    out[hit] = (t - dt + frac * dt)[hit]
        s_prev = s_now
        live = np.isnan(end_cross)
        live_all[k] = live

        if k % config.record_every == 0:
            for name, val in (
                ("lat", lat), ("lon", lon), ("altitude", h), ("tas", tas),
                ("groundspeed", np.hypot(vn_g, ve_g)), ("bank", phi), ("thrust", thrust),
                ("throttle", throttle), ("along_error", x_sched), ("cross_error", y),
                ("altitude_error", h - r[:, ALT]),
            ):  # fmt: skip
                rec[name][j_rec] = val
            j_rec += 1
        thrust_all[k] = thrust
        bank_limited += at_limit * live * dt
        speed_limited += (a != a_free) * live * dt
        max_bank = np.maximum(max_bank, np.abs(phi_new) * live)

        lat = lat + np.degrees(vn_g * dt / r_mh)
        lon = lon + np.degrees(ve_g * dt / r_th)
        h = h + v_m * np.sin(g_m) * dt
        chi, phi, tas, gamma = chi + chidot * dt, phi_new, tas_new, gamma_new
        if config.duration is None and k % 20 == 0 and not live.any():
            break

    steps_done = k + 1
    n_rec = j_rec
    rec = {key: np.ascontiguousarray(val[:n_rec].T) for key, val in rec.items()}
    fuel = fuel_burnt(aircraft, thrust_all[:steps_done].T, dt, live_all[:steps_done].T)
    return SimulationResult(
        time=np.arange(n_rec, dtype=np.float64) * (dt * config.record_every),
        gate_time_error=gate_cross - ref.gate_time,
        end_time_error=end_cross - ref.end_time,
        fuel=fuel,
        bank_limited=bank_limited,
        speed_limited=speed_limited,
        max_bank=max_bank,
        steps=steps_done,
        lat=rec["lat"],
        lon=rec["lon"],
        altitude=rec["altitude"],
        tas=rec["tas"],
        groundspeed=rec["groundspeed"],
        bank=rec["bank"],
        thrust=rec["thrust"],
        throttle=rec["throttle"],
        along_error=rec["along_error"],
        cross_error=rec["cross_error"],
        altitude_error=rec["altitude_error"],
    )
