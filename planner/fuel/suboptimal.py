"""GD §3: the sub-optimal control law, flown on a point-mass model.

The law turns the programmes of eqs. 8-10 into load factors a guidance loop can follow:

- ``lambda_m = -1`` (the OCR's "lambda_m = 1" lost its sign, see :mod:`programmes`), and
  ``lambda_x`` from eq. 10 for the predicted start-of-cruise mass ``m_cr0 = m_0 - dm_cl^pr``.
  GD fit ``dm_cl^pr`` as a function of the initial mass and altitude; we take the energy-state
  climb programme's fuel at ``m_0`` (the quantity such a fit approximates).
- Needed flight-path angle, climb (eq. 11): ``sin g_n = n_xa dh_opt/dE + k_h (h_opt - h)/V``
  with the derivative by a 200 m energy step (eq. 12), its predicted value at ``E + dE``
  (eq. 13) replacing it when the signs of the two differences of eq. 14 agree (eq. 15); in the
  descent the same with ``E - dE`` and the prediction used when the signs differ. Bounded
  below by the CAS limit through the "equivalent linear method", eq. 20
  ``sin g_min = (n_xa - k_V dV/g) / (1 + dV_max/dh V/g)``, and in the descent by the altitude
  floor ``k_h1 (h_min1 - h)/V``.
- Cruise capture (eq. 21): ``sin g_crn = k_h1 (h_cr - h)/V`` replaces ``sin g_n`` once it is
  smaller, until the descent.
- Thrust: in the climb the thrust of eq. 22 minimising ``(f + lambda_x V_g + lambda_t)/(n_xa V)``
  among the programme's thrust levels; near and in the cruise
  ``n_xa,crn = k_V (V_cr,opt - V) + sin g`` when smaller (GD write ``k_V`` without units: ours
  is in s/m, so the speed error closes in ``1/(g k_V)`` seconds); idle in the descent.
- Lift (eq. 23): ``n_za = k_g V (sin g_n - sin g)/g + cos g``.
- The top of descent is where the distance to go equals the descent programme's predicted
  range from the current energy (GD: "R_des ... approximated by polynomial function"; we read
  it off the programme).

Simplifications, each said: the thrust follows its command at once (GD's integral thrust law
``P^{i+1} = P^i + k_P m (n_xa - n_x) dt`` has ``k_P`` unpublished), and the lift coefficient
is ``m g n_za / (q S)`` (GD's ``C_L^alpha`` term of the thrust's lift is left out). The point
mass flies V, gamma, h, m, x with explicit Euler steps of ``dt`` seconds; a flight that reaches
the final energy before the range flies the rest level at the final state (its fuel is added).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from numpy.typing import NDArray

from planner.atmosphere import R_AIR, cas_to_tas, isa_pressure, isa_temperature, tas_to_mach
from planner.fuel.model import energy_model, specific_energy, speed_at
from planner.fuel.optimum import MinFuelProblem, _Candidate, _solver
from planner.fuel.programmes import CLIMB_THRUST, DESCENT_THRUST
from planner.units import G0

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class LawGains:
    """The law's parameters: ``k_h``, ``k_h1`` [1/s], ``k_v`` [s/m], ``k_gamma`` [1/s],
    ``de`` [m] the energy increment of eq. 12 (GD: 200 m), ``dt`` [s] the step."""

    k_h: float = 0.04
    k_h1: float = 0.03
    k_v: float = 1.0 / (30.0 * G0)
    k_gamma: float = 0.5
    de: float = 50.0
    dt: float = 1.0


@dataclass(frozen=True)
class SuboptimalFlight:
    """The flown trajectory: ``lambda_t`` [kg/s], ``fuel`` [kg], ``time`` [s], and samples of
    time [s], distance [m], altitude [m], TAS [m/s], mass [kg] and phase (0/1/2)."""

    lambda_t: float
    fuel: float
    time: float
    level_distance: float
    t: FloatArray
    distance: FloatArray
    altitude: FloatArray
    tas: FloatArray
    mass: FloatArray
    phase: FloatArray


def _smooth(y: FloatArray, n: int = 1) -> FloatArray:
    """Centred moving average of ``n`` samples, the ends padded with the end values."""
    pad = np.concatenate((np.full(n // 2, y[0]), y, np.full(n // 2, y[-1])))
    return np.asarray(np.convolve(pad, np.ones(n) / n, mode="valid"))


class _Tables:
    """h_opt(E) of the climb and descent programmes and the predicted descent range R_des(E)."""

    def __init__(self, p: MinFuelProblem, lambda_t: float) -> None:
        s = _solver(p, _solver(p, None).evaluate(lambda_t))
        c: _Candidate = s.evaluate(lambda_t)
        g = s.g
        self.e = g.e_mid
        ok_c, ok_d = c.climb.ok, c.descent.ok
        # the programmes' altitudes are argmins on a grid (steps of ~1/40 of E): smoothed over
        # five cells so that the derivative of eq. 12 sees the programme, not the grid
        self.h_cl = _smooth(np.interp(self.e, self.e[ok_c], c.climb.altitude[ok_c]))
        self.h_de = _smooth(np.interp(self.e, self.e[ok_d], c.descent.altitude[ok_d]))
        # descent range from each cell edge down to E_f
        wd = np.clip((g.energy[1:] - np.maximum(g.energy[:-1], p.ef)) / np.diff(g.energy), 0, 1)
        self.r_edges = g.energy
        self.r_des = np.concatenate(([0.0], np.cumsum(wd * c.descent.dx)))
        self.cruise = c.cruise
        # lambda_x for the predicted start-of-cruise mass (GD §3)
        s_cr = _solver(p, c)
        self.k = s_cr.evaluate(lambda_t).cruise.k
        self.climb_fuel = c.climb_fuel

    def h_climb(self, e: float) -> float:
        return float(np.interp(e, self.e, self.h_cl))

    def h_descent(self, e: float) -> float:
        return float(np.interp(e, self.e, self.h_de))

    def descent_range(self, e: float) -> float:
        return float(np.interp(e, self.r_edges, self.r_des))


class Physics:
    """openap's thrust, fuel flow and drag coefficient tabulated once per type, for the scalar
    steps of the simulation (an openap call costs ~0.1-1 ms, a table lookup a few us).

    Thrusts on (h, V) every 100 m and 2 m/s, the drag coefficient (with openap's wave drag) on
    (Mach, C_L) every 0.005 and 0.01, the fuel flow on the thrust every 1/400 of the maximum;
    bilinear in between.
    """

    def __init__(self, model: str) -> None:
        m = energy_model(model)
        self.h = np.arange(0.0, 13600.0, 100.0)
        self.v = np.arange(40.0, 320.0, 2.0)
        hh, vv = np.meshgrid(self.h, self.v, indexing="ij")
        self.tmax = m.max_thrust(vv, hh)
        self.tidle = m.idle_thrust(vv, hh)
        self.mach = np.arange(0.1, 0.96, 0.005)
        self.cl = np.arange(0.0, 1.6, 0.01)
        h_ref = 10000.0
        a_ref = float(1.0 / tas_to_mach(1.0, h_ref))
        mm, cc = np.meshgrid(self.mach, self.cl, indexing="ij")
        rho_ref = float(isa_pressure(h_ref) / (R_AIR * isa_temperature(h_ref)))
        q_s = 0.5 * rho_ref * (mm * a_ref) ** 2 * m.perf.wing_area
        self.cd = m.drag(cc * q_s / G0, mm * a_ref, np.full(mm.shape, h_ref)) / q_s
        t_top = float(np.max(self.tmax)) * 1.3
        self.thr = np.linspace(0.0, t_top, 401)
        self.ff = m.fuel_flow(self.thr)
        self.s = m.perf.wing_area
        self.rho = isa_pressure(self.h) / (R_AIR * isa_temperature(self.h))
        self.sound = 1.0 / tas_to_mach(1.0, self.h)
        self.vmo_tas = cas_to_tas(m.vmo, self.h)
        self.dvmo = np.gradient(self.vmo_tas, self.h)

    @staticmethod
    def _bilinear(tab: FloatArray, xs: FloatArray, ys: FloatArray, x: float, y: float) -> float:
        i = min(max(int((x - xs[0]) / (xs[1] - xs[0])), 0), xs.size - 2)
        j = min(max(int((y - ys[0]) / (ys[1] - ys[0])), 0), ys.size - 2)
        tx = min(max((x - xs[i]) / (xs[1] - xs[0]), 0.0), 1.0)
        ty = min(max((y - ys[j]) / (ys[1] - ys[0]), 0.0), 1.0)
        return float(
            (1 - tx) * ((1 - ty) * tab[i, j] + ty * tab[i, j + 1])
            + tx * ((1 - ty) * tab[i + 1, j] + ty * tab[i + 1, j + 1])
        )

    def max_thrust(self, v: float, h: float) -> float:
        """Maximum thrust [N] (openap ``Thrust.cruise``)."""
        return self._bilinear(self.tmax, self.h, self.v, h, v)

    def idle_thrust(self, v: float, h: float) -> float:
        """Idle thrust [N] (openap ``Thrust.descent_idle``)."""
        return self._bilinear(self.tidle, self.h, self.v, h, v)

    def drag(self, lift_mass: float, v: float, h: float) -> float:
        """Drag [N] at a lift of ``lift_mass`` g (openap's polar with its wave drag)."""
        q_s = 0.5 * float(np.interp(h, self.h, self.rho)) * v * v * self.s
        mach = v / float(np.interp(h, self.h, self.sound))
        return q_s * self._bilinear(self.cd, self.mach, self.cl, mach, lift_mass * G0 / q_s)

    def fuel_flow(self, thrust: float) -> float:
        """Fuel flow [kg/s] at ``thrust`` [N] (openap ``FuelFlow.at_thrust``)."""
        return float(np.interp(thrust, self.thr, self.ff))

    def vmax(self, h: float) -> tuple[float, float]:
        """TAS [m/s] of the CAS limit at ``h`` (GD eq. 16) and its altitude derivative [1/s]."""
        return float(np.interp(h, self.h, self.vmo_tas)), float(np.interp(h, self.h, self.dvmo))


@lru_cache(maxsize=16)
def physics_tables(model: str) -> Physics:
    """The :class:`Physics` tables of openap type ``model`` (built once)."""
    return Physics(model)


def fly(
    p: MinFuelProblem,
    lambda_t: float,
    gains: LawGains | None = None,
    *,
    descent_offset: float = 0.0,
    samples: int = 200,
) -> SuboptimalFlight:
    """Fly GD's sub-optimal law at time price ``lambda_t`` [kg/s] from E_0 to E_f over the range.

    The descent starts when the distance to go is the programme's R_des(E) plus
    ``descent_offset`` [m] (the calibration of GD's R_des fit to the law, see
    :func:`calibrated_offset`).
    """
    k = gains or LawGains()
    tab = _Tables(p, lambda_t)
    m_ = p.model
    ph = physics_tables(m_.model)
    lam_x = -tab.k
    h_cr, v_cr = tab.cruise.altitude, tab.cruise.tas
    h, v, gam, mass, x, t = p.initial_altitude, p.initial_tas, 0.0, p.mass, 0.0, 0.0
    ef = p.ef
    h_floor = min(p.initial_altitude, p.final_altitude)
    phase, captured = 0, False
    log: list[tuple[float, float, float, float, float, float]] = []
    n_max = int(6 * 3600 / k.dt)
    for _ in range(n_max):
        e = float(specific_energy(h, v))
        w_along, w_cross = p.wind.components(min(phase, 2), h)
        vg = float(np.sqrt(max(v * v - float(w_cross) ** 2, 1.0)) + float(w_along))
        drag = ph.drag(mass, v, h)
        pmax = ph.max_thrust(v, h)
        if phase < 2 and p.range - x <= tab.descent_range(e) + descent_offset:
            phase = 2
        if phase == 2 and (e <= ef or x >= p.range):
            break
        if phase < 2:
            # eq. 22: the thrust level minimising the climb criterion at the current state
            thrusts = CLIMB_THRUST * pmax
            nx_levels = (thrusts - drag) / (mass * G0)
            f_levels = np.array([ph.fuel_flow(float(x)) for x in thrusts])
            crit = np.where(
                nx_levels > 1e-4, (f_levels + lam_x * vg + lambda_t) / (nx_levels * v), np.inf
            )
            nx_n = float(nx_levels[int(np.argmin(crit))]) if np.isfinite(crit).any() else 0.0
            if captured:
                nx_n = min(nx_n, k.k_v * (v_cr - v) + float(np.sin(gam)))
            sin_n = _sin_needed(tab.h_climb, e, h, v, nx_n, k, +1)
            sin_n = max(sin_n, _sin_cas_limit(ph, h, v, nx_n, k))
            sin_cr = k.k_h1 * (h_cr - h) / v
            if captured or sin_n > sin_cr:
                captured, phase, sin_n = True, 1, sin_cr
            thrust = float(np.clip(mass * G0 * nx_n + drag, ph.idle_thrust(v, h), pmax))
        else:
            # eq. 9's thrust at the current state, as eq. 22 for the climb: the level between
            # idle and the drag maximising (f + lambda_x V_g + lambda_t)/(n_xa V), n_xa < 0
            idle = ph.idle_thrust(v, h)
            thrusts = idle + max(drag - idle, 0.0) * DESCENT_THRUST
            nx_levels = (thrusts - drag) / (mass * G0)
            f_levels = np.array([ph.fuel_flow(float(x)) for x in thrusts])
            crit = np.where(
                nx_levels < -1e-4, (f_levels + lam_x * vg + lambda_t) / (nx_levels * v), -np.inf
            )
            best = int(np.argmax(crit)) if np.isfinite(crit).any() else 0
            thrust = float(thrusts[best])
            nx_n = (thrust - drag) / (mass * G0)
            sin_n = _sin_needed(tab.h_descent, e, h, v, nx_n, k, -1)
            sin_n = max(sin_n, _sin_cas_limit(ph, h, v, nx_n, k), k.k_h1 * (h_floor - h) / v)
        sin_n = float(np.clip(sin_n, -0.2, 0.2))
        # eq. 23, then the point-mass equations with the drag at that lift
        nza = k.k_gamma * v * (sin_n - np.sin(gam)) / G0 + np.cos(gam)
        d_act = ph.drag(mass * nza, v, h)
        ff = ph.fuel_flow(thrust)
        nx = (thrust - d_act) / (mass * G0)
        log.append((t, x, h, v, mass, float(phase)))
        v += G0 * (nx - np.sin(gam)) * k.dt
        gam += G0 * (nza - np.cos(gam)) / v * k.dt
        h += v * np.sin(gam) * k.dt
        x += (vg * np.cos(gam)) * k.dt
        mass -= ff * k.dt
        t += k.dt
    log.append((t, x, h, v, mass, 2.0))
    fuel = p.mass - mass
    level = max(p.range - x, 0.0)
    if x < p.range:
        # reached the final energy early: the rest level at the final state
        vf = float(speed_at(ef, h)) if ef > h else v
        ff = ph.fuel_flow(ph.drag(mass, vf, h))
        w_along, w_cross = p.wind.components(2, h)
        vg = float(np.sqrt(max(vf * vf - float(w_cross) ** 2, 1.0)) + float(w_along))
        dt_rest = (p.range - x) / vg
        fuel += ff * dt_rest
        t += dt_rest
        log.append((t, p.range, h, vf, p.mass - fuel, 2.0))
    arr = np.asarray(log)
    pick = np.unique(np.linspace(0, len(arr) - 1, min(samples, len(arr))).astype(int))
    a = arr[pick]
    return SuboptimalFlight(lambda_t, float(fuel), float(t), level, *(a[:, i] for i in range(6)))


def _sin_needed(
    h_opt: object, e: float, h: float, v: float, nx: float, k: LawGains, sign: int
) -> float:
    """GD eqs. 11-15: the needed sin(gamma) from the programme h_opt(E) and its prediction."""
    f = h_opt  # a callable E -> h_opt
    assert callable(f)
    step = k.de * sign
    h0, h1, h2 = f(e), f(e + step), f(e + 2 * step)
    d0 = (h1 - h0) / step
    d1 = (h2 - h1) / step
    s0 = nx * d0 + k.k_h * (h0 - h) / v
    s1 = nx * d1 + k.k_h * (h1 - h) / v
    same = np.sign(d1 - d0) == np.sign(s1 - s0)
    use_pred = same if sign > 0 else not same
    return float(s1 if use_pred else s0)


def _sin_cas_limit(ph: Physics, h: float, v: float, nx: float, k: LawGains) -> float:
    """GD eq. 20: the lowest sin(gamma) that keeps the CAS below its maximum."""
    vmax, dv_dh = ph.vmax(h)
    dv = vmax - v
    # GD's k_V [1/s] is our g k_v
    return float((nx - k.k_v * dv) / (1.0 + dv_dh * v / G0))


def calibrated_offset(
    p: MinFuelProblem, lambda_t: float, gains: LawGains | None = None, rounds: int = 2
) -> float:
    """The descent-start offset [m] with which the law's descent ends at the range.

    GD fit their R_des polynomial to flights of the law; we calibrate the programme's R_des
    the same way: fly, measure how far before the end the final energy was reached, and
    start the descent that much later.
    """
    off = 0.0
    for _ in range(rounds):
        off -= fly(p, lambda_t, gains, descent_offset=off, samples=2).level_distance
    return off


def fly_to_time(
    p: MinFuelProblem,
    required_time: float,
    lambda_guess: float,
    gains: LawGains | None = None,
    tol: float = 2.0,
) -> SuboptimalFlight:
    """The sub-optimal flight whose own ``lambda_t`` meets ``required_time`` [s] (GD Table 1:
    the law needs a different lambda_t than the optimum for the same time); within ``tol``
    [s], from ``lambda_guess`` (the optimum's)."""
    memo: dict[float, SuboptimalFlight] = {}
    off = calibrated_offset(p, lambda_guess, gains)

    def gap(lam: float) -> float:
        if lam not in memo:
            memo[lam] = fly(p, lam, gains, descent_offset=off)
        return memo[lam].time - required_time

    # secant on lambda_t from the optimum's value: the law's time moves smoothly with it, and
    # a second is the resolution of the simulation
    x0, x1 = lambda_guess, lambda_guess + 0.05
    g0, g1 = gap(x0), gap(x1)
    for _ in range(10):
        if abs(g1) <= tol or g1 == g0:
            break
        x0, x1, g0 = x1, x1 - g1 * (x1 - x0) / (g1 - g0), g1
        g1 = gap(x1)
    best = min(memo, key=lambda lam: abs(memo[lam].time - required_time))
    return memo[best]
