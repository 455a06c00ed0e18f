"""The compiled inner loop of planner.simulation.runner: steps between two wind look-ups.

The runner's physics (module docstring of :mod:`planner.simulation.runner`) evaluated per
aircraft and per step in scalar code compiled by numba. As numpy expressions over the aircraft
the step cost ~400 array operations of ~2 us each whatever the number of aircraft (100
aircraft x 1800 steps: 0.9 s of call overhead for 0.02 s of arithmetic); compiled, the step
costs what its arithmetic costs. The winds stay outside (any :class:`WindProvider`, Python):
the runner asks them once per ``wind_interval`` and calls :func:`advance` for the steps in
between, the first of which refreshes the quantities that change over kilometres (metric,
density, airspeed envelope, thrust limits, configuration).

Written by hand because no library integrates this model; the expressions keep the order of
operations of the numpy formulation they replaced (tests/planner/simulation/test_kernel.py
pins its results), so both agree to rounding.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any, TypeVar, cast

import numba
import numpy as np
from numpy.typing import NDArray

from planner.atmosphere import P0, R_AIR, RHO0
from planner.kinematics import WGS84_A, WGS84_E2
from planner.simulation.reference import AE, ALT, AN, DIST, LAT, LON, TAS, VE, VN, VZ
from planner.units import G0

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]
IntArray = NDArray[np.int64]
F = TypeVar("F", bound=Callable[..., Any])


def _jit(f: F) -> F:
    # cache=True: compiled once per source version (~10 s) into __pycache__, loaded after
    return cast(F, numba.njit(cache=True, nogil=True)(f))


# Rows of the state array S (n columns): what persists from one step to the next.
(S_LAT, S_LON, S_H, S_CHI, S_PHI, S_P, S_TAS, S_VDOT, S_GAMMA, S_BIAS_U, S_BIAS_V, S_TAU,
 S_PREV, S_GATE, S_END, S_BANK_LIM, S_SPEED_LIM, S_MAX_BANK) = range(18)  # fmt: skip
N_STATE = 18
# Rows of the aircraft array A: per-aircraft constants (booleans as 0/1).
(A_BANK, A_ROLL, A_ACCEL, A_FPA_MIN, A_FPA_MAX, A_LOAD, A_QC_LO, A_QC_HI, A_FLAP_CAS,
 A_MASS, A_CD0, A_K, A_CD0_L, A_K_L, A_WING, A_FORCES, A_TC, A_EST, A_GATE_D,
 A_END_D) = range(20)  # fmt: skip
N_AIRCRAFT = 20
# Rows of the winds array W: truth and forecast (east u, north v) [m/s].
W_TU, W_TV, W_FU, W_FV = range(4)
N_WIND = 4
# Rows of the record array R (quantities, samples, n).
(R_LAT, R_LON, R_ALT, R_TAS, R_GS, R_BANK, R_THRUST, R_THROTTLE, R_ALONG, R_CROSS,
 R_ALT_ERR) = range(11)  # fmt: skip
N_RECORD = 11
RECORD_NAMES = (
    "lat", "lon", "altitude", "tas", "groundspeed", "bank", "thrust", "throttle",
    "along_error", "cross_error", "altitude_error",
)  # fmt: skip
# Rows of the per-run scalars C.
(C_DT, C_INV_DT_REF, C_SHIFT_PHI, C_SHIFT_V, C_ALPHA, C_K_H, C_FPA_TC, C_IDEAL, C_KPY, C_KPP,
 C_KPX, C_KVX, C_KVY, C_RA00, C_RA01, C_RA10, C_RA11, C_RB0, C_RB1, C_SA00, C_SA01, C_SA10,
 C_SA11, C_SB0, C_SB1, C_DECEL, C_ALT0, C_DALT, C_TAS0, C_DTAS) = range(30)  # fmt: skip
N_CONST = 30

# columns the bank lead (ground velocity, acceleration) and the speed lead (ground velocity,
# vertical speed, TAS) read ahead
_COLS_PHI = np.array([VN, VE, AN, AE], dtype=np.int64)
_COLS_V = np.array([VN, VE, VZ, TAS], dtype=np.int64)
DEG2RAD = math.pi / 180.0  # numpy's radians/degrees use these constants
RAD2DEG = 180.0 / math.pi
# openap.aero's ISA (planner.atmosphere.cas_to_tas goes through it)
_T0, _BETA, _T_STRAT = 288.15, -0.0065, 216.65
_EXP_RHO = 4.256848030018761
_H_STRAT = 6341.552161


@_jit
def _row(tab: FloatArray, i: int, j: int, w: float, out: FloatArray) -> None:
    """Row ``i`` of the table interpolated at sample ``j + w`` into ``out`` (all columns)."""
    for c in range(out.size):
        v = tab[i, j, c]
        out[c] = v + w * (tab[i, j + 1, c] - v)


@_jit
def _row_ahead(
    tab: FloatArray, i: int, j: int, w: float, shift: float, cols: IntArray, out: FloatArray
) -> None:
    """As :func:`_row` for columns ``cols`` of the table shifted ``shift`` samples later (the
    last sample held): each sample is first taken linearly between the two around it plus
    ``shift``."""
    m = tab.shape[1]
    f0, f1 = min(j + shift, m - 1.0), min(j + 1 + shift, m - 1.0)
    k0, k1 = min(int(f0), m - 2), min(int(f1), m - 2)
    w0, w1 = f0 - k0, f1 - k1
    for c in cols:
        v0 = tab[i, k0, c]
        a = v0 + w0 * (tab[i, k0 + 1, c] - v0)
        v1 = tab[i, k1, c]
        b = v1 + w1 * (tab[i, k1 + 1, c] - v1)
        out[c] = a + w * (b - a)


@_jit
def _index(tau: float, inv_dt: float, m: int) -> tuple[int, float]:
    f = min(max(tau * inv_dt, 0.0), m - 1 - 1e-9)
    j = int(f)
    return j, f - j


@_jit
def _track(tab: FloatArray, i: int, j: int) -> tuple[float, float, float]:
    """Unit ground-track vector (north, east) and ground speed at sample ``j``."""
    vn, ve = tab[i, j, VN], tab[i, j, VE]
    gs = max(math.hypot(vn, ve), 1e-3)
    return vn / gs, ve / gs, gs


@_jit
def _errors(
    tab: FloatArray,
    i: int,
    j: int,
    w: float,
    r: FloatArray,
    lat: float,
    lon: float,
    r_mh: float,
    r_th: float,
) -> tuple[float, float, float]:
    """Along (x) and cross (y) errors [m] against row ``i`` at ``j + w`` (interpolated row
    ``r``) and the reference ground speed there (E72 eqs. 45-46's frame)."""
    cn0, ce0, g0 = _track(tab, i, j)
    cn1, ce1, g1 = _track(tab, i, j + 1)
    cn, ce, gs = cn0 + w * (cn1 - cn0), ce0 + w * (ce1 - ce0), g0 + w * (g1 - g0)
    lat_r, lon_r = r[LAT], r[LON]
    d_n = (lat - lat_r) * r_mh
    d_e = (lon - lon_r) * r_th
    return d_n * cn + d_e * ce, d_e * cn - d_n * ce, gs


@_jit
def _tas_from_cas(qc: float, h: float) -> float:
    """planner.atmosphere.cas_to_tas for the impact pressure ``qc`` [Pa] of a CAS, ISA."""
    t = max(_T0 + _BETA * h, _T_STRAT + 0.0)
    rho = RHO0 * (t / _T0) ** _EXP_RHO * math.exp(-max(0.0, h - 11000.0) / _H_STRAT)
    p = rho * R_AIR * t
    rho2 = p / (R_AIR * t)
    return math.sqrt(7.0 * p / rho2 * ((1.0 + qc / p) ** (2.0 / 7.0) - 1.0))


def impact_pressure(cas: FloatArray) -> FloatArray:
    """Impact pressure [Pa] of ``cas`` [m/s] (the CAS half of planner.atmosphere.cas_to_tas)."""
    return np.asarray(P0 * ((1.0 + RHO0 * cas * cas / (7.0 * P0)) ** 3.5 - 1.0))


@_jit
def _bilinear(tab: FloatArray, i: int, ia: int, iv: int, wa: float, wv: float) -> float:
    t00, t01 = tab[i, ia, iv], tab[i, ia, iv + 1]
    t10, t11 = tab[i, ia + 1, iv], tab[i, ia + 1, iv + 1]
    return float((1 - wa) * ((1 - wv) * t00 + wv * t01) + wa * ((1 - wv) * t10 + wv * t11))


@_jit
def advance(
    k0: int,
    k1: int,
    check_done: bool,
    record_every: int,
    j_rec: int,
    tab: FloatArray,
    idle: FloatArray,
    tmax: FloatArray,
    s: FloatArray,
    a: FloatArray,
    wnd: FloatArray,
    c: FloatArray,
    rec: FloatArray,
    thrust_all: FloatArray,
    live_all: BoolArray,
) -> tuple[int, int, bool]:
    """Steps ``k0``..``k1 - 1`` of all aircraft (state ``s`` updated in place, records and
    histories written); the winds ``wnd`` hold over them. Returns the next step, the next
    record index and whether every aircraft had crossed its end at a 20-step check
    (``check_done``; the run then stops)."""
    n = s.shape[1]
    m = tab.shape[1]
    dt = c[C_DT]
    inv_dt = c[C_INV_DT_REF]
    sh_phi, sh_v = c[C_SHIFT_PHI], c[C_SHIFT_V]
    ideal = c[C_IDEAL] != 0.0
    na, nv = idle.shape[1], idle.shape[2]
    # quantities that change over kilometres, refreshed with the winds (step k0)
    r_mh = np.empty(n)
    r_th = np.empty(n)
    r_mh_deg = np.empty(n)
    r_th_deg = np.empty(n)
    tas_lo = np.empty(n)
    tas_hi = np.empty(n)
    t_idle = np.zeros(n)
    t_max = np.zeros(n)
    cd0 = np.empty(n)
    k_ind = np.empty(n)
    half_rho_s = np.empty(n)
    r = np.empty(tab.shape[2])  # the reference row at the aircraft's reference time
    rp = np.empty(tab.shape[2])  # ... 1/k_phi later (bank lead)
    rq = np.empty(tab.shape[2])  # ... 1/k_v later (airspeed lead)
    for i in range(n):
        lat, h, tas = s[S_LAT, i], s[S_H, i], s[S_TAS, i]
        sl = math.sin(lat * DEG2RAD)
        ww = 1.0 - WGS84_E2 * (sl * sl)
        r_t = WGS84_A / math.sqrt(ww)
        r_m = WGS84_A * (1.0 - WGS84_E2) / ww**1.5
        r_mh[i] = r_m + h
        r_th[i] = (r_t + h) * math.cos(lat * DEG2RAD)
        r_mh_deg[i] = r_mh[i] * DEG2RAD
        r_th_deg[i] = r_th[i] * DEG2RAD
        # ISA density (runner._density)
        t_isa = max(288.15 - 0.0065 * h, 216.65)
        if h <= 11000.0:
            p_isa = 101325.0 * (t_isa / 288.15) ** 5.255876
        else:
            p_isa = 22632.06 * math.exp(-(h - 11000.0) * G0 / (R_AIR * 216.65))
        rho = p_isa / (R_AIR * t_isa)
        tas_lo[i] = _tas_from_cas(a[A_QC_LO, i], h)
        tas_hi[i] = _tas_from_cas(a[A_QC_HI, i], h)
        if a[A_FORCES, i] != 0.0:
            fa = min(max((h - c[C_ALT0]) / c[C_DALT], 0.0), na - 1.000001)
            fv = min(max((tas - c[C_TAS0]) / c[C_DTAS], 0.0), nv - 1.000001)
            ia, iv = int(fa), int(fv)
            wa, wv = fa - ia, fv - iv
            t_idle[i] = _bilinear(idle, i, ia, iv, wa, wv)
            t_max[i] = _bilinear(tmax, i, ia, iv, wa, wv)
            landing = tas * math.sqrt(rho / 1.225) < a[A_FLAP_CAS, i]
            cd0[i] = a[A_CD0_L, i] if landing else a[A_CD0, i]
            k_ind[i] = a[A_K_L, i] if landing else a[A_K, i]
            half_rho_s[i] = 0.5 * rho * a[A_WING, i]

    k = k0
    stopped = False
    while k < k1:
        t = k * dt
        record = k % record_every == 0
        any_live = False
        for i in range(n):
            lat, lon, h = s[S_LAT, i], s[S_LON, i], s[S_H, i]
            chi, phi, p = s[S_CHI, i], s[S_PHI, i], s[S_P, i]
            tas, vdot, gamma = s[S_TAS, i], s[S_VDOT, i], s[S_GAMMA, i]
            wt_u, wt_v = wnd[W_TU, i], wnd[W_TV, i]
            we_u, we_v = wnd[W_FU, i], wnd[W_FV, i]
            if a[A_EST, i] != 0.0:
                # wind estimate: forecast + filtered (truth - forecast)
                bu = s[S_BIAS_U, i] + c[C_ALPHA] * (wt_u - we_u - s[S_BIAS_U, i])
                bv = s[S_BIAS_V, i] + c[C_ALPHA] * (wt_v - we_v - s[S_BIAS_V, i])
                s[S_BIAS_U, i], s[S_BIAS_V, i] = bu, bv
                we_u, we_v = we_u + bu, we_v + bv
            tc = a[A_TC, i] != 0.0

            # reference time: the clock (time control) or the point abeam (x = 0)
            tau = t if tc else s[S_TAU, i] + dt
            j, w = _index(tau, inv_dt, m)
            _row(tab, i, j, w, r)
            x, y, gs = _errors(tab, i, j, w, r, lat, lon, r_mh_deg[i], r_th_deg[i])
            if not tc:
                tau = max(tau + x / max(gs, 1.0), 0.0)
                j, w = _index(tau, inv_dt, m)
                _row(tab, i, j, w, r)
                x, y, gs = _errors(tab, i, j, w, r, lat, lon, r_mh_deg[i], r_th_deg[i])
            s[S_TAU, i] = tau
            s_now = r[DIST] + x
            x_sched = x
            if not tc:
                jc, wc = _index(t, inv_dt, m)
                dist_c = tab[i, jc, DIST]
                x_sched = s_now - (dist_c + wc * (tab[i, jc + 1, DIST] - dist_c))
            _row_ahead(tab, i, j, w, sh_phi, _COLS_PHI, rp)
            _row_ahead(tab, i, j, w, sh_v, _COLS_V, rq)

            # reference airspeed, air heading and heading rate from the estimated wind (E72)
            van = r[VN] - we_v
            vae = r[VE] - we_u
            vh = max(math.hypot(van, vae), 1.0)
            psi_r = math.atan2(vae, van)
            an_r, ae_r = r[AN], r[AE]
            psidot_r = (van * ae_r - vae * an_r) / (vh * vh)
            vz_r = r[VZ]
            v_r = math.hypot(vh, vz_r)
            # reference controls, taken ahead by the lags
            pn = rp[VN] - we_v
            pe = rp[VE] - we_u
            ph = max(math.hypot(pn, pe), 1.0)
            pan, pae = rp[AN], rp[AE]
            phi_r = math.atan((pn * pae - pe * pan) / (ph * G0))
            if tc:
                qn = rq[VN] - we_v
                qe = rq[VE] - we_u
                qh = max(math.hypot(qn, qe), 1.0)
                v_ff = math.hypot(qh, rq[VZ])
                x_ctl = x
            else:
                v_ff = rq[TAS]
                x_ctl = 0.0

            # control law, E72 eqs. 49-50 (planner.simulation.guidance.control_law)
            psi = (chi - psi_r + math.pi) % (2.0 * math.pi) - math.pi
            phi_p = -c[C_KPY] * y - c[C_KPP] * v_r * psi + c[C_KPX] * psidot_r * x_ctl
            v_p = -c[C_KVX] * x_ctl - c[C_KVY] * psidot_r * y
            bank_max = a[A_BANK, i]
            phi_cmd = min(max(phi_r + phi_p, -bank_max), bank_max)
            v_cmd = min(max(v_ff + v_p, tas_lo[i]), tas_hi[i])

            # altitude channel
            sin_gc = (vz_r - c[C_K_H] * (h - r[ALT])) / tas
            gamma_c = math.asin(min(max(sin_gc, -0.5), 0.5))
            gamma_c = min(max(gamma_c, a[A_FPA_MIN, i]), a[A_FPA_MAX, i])
            gdot_lim = a[A_LOAD, i] * G0 / tas
            gdot = min(max((gamma_c - gamma) / c[C_FPA_TC], -gdot_lim), gdot_lim)

            # roll channel (eq. 47) with bank and roll-rate limits
            roll_max = a[A_ROLL, i]
            step_lim = roll_max * dt
            if ideal:
                phi_new = phi + min(max(phi_cmd - phi, -step_lim), step_lim)
                p = (phi_new - phi) / dt
            else:
                phi_new = c[C_RA00] * phi + c[C_RA01] * p + c[C_RB0] * phi_cmd
                p = c[C_RA10] * phi + c[C_RA11] * p + c[C_RB1] * phi_cmd
                phi_new = phi + min(max(phi_new - phi, -step_lim), step_lim)
                p = min(max(p, -roll_max), roll_max)
            at_limit = abs(phi_new) >= bank_max - 1e-9
            phi_new = min(max(phi_new, -bank_max), bank_max)
            if at_limit:
                p = 0.0

            # speed channel (eq. 48), airspeed-rate and thrust limits (Ma eq. 12)
            if ideal:
                v_free, vd_free = v_cmd, (v_cmd - tas) / dt
            else:
                v_free = c[C_SA00] * tas + c[C_SA01] * vdot + c[C_SB0] * v_cmd
                vd_free = c[C_SA10] * tas + c[C_SA11] * vdot + c[C_SB1] * v_cmd
            load = (math.cos(gamma) + tas * gdot / G0) / math.cos(phi)
            sin_g = math.sin(gamma)
            a_hi = a[A_ACCEL, i]
            a_lo = -a_hi
            forces = a[A_FORCES, i] != 0.0
            d = 0.0
            g_sin = 0.0
            mass = a[A_MASS, i]
            if forces:
                # drag of the polar (planner.simulation.aircraft.drag)
                q_s = half_rho_s[i] * tas * tas
                cl = load * (mass * G0) / q_s
                d = q_s * (cd0[i] + k_ind[i] * cl * cl)
                g_sin = G0 * sin_g
                a_max = min(a_hi, (t_max[i] - d) / mass - g_sin)
                a_idle = max(a_lo, min((t_idle[i] - d) / mass - g_sin, -c[C_DECEL]))
                a_hi, a_lo = a_max, min(a_idle, a_max)
            a_free = (v_free - tas) / dt
            acc = min(max(a_free, a_lo), a_hi)
            tas_new = tas + acc * dt
            vdot = min(max(vd_free, a_lo), a_hi)
            thrust = 0.0
            throttle = 0.0
            if forces:
                thrust = d + mass * (acc + g_sin)
                span = max(t_max[i] - t_idle[i], 1.0)
                throttle = min(max((thrust - t_idle[i]) / span, 0.0), 1.0)

            # kinematics (Ma eqs. 9-14), midpoint values over the step
            gamma_new = min(max(gamma + gdot * dt, a[A_FPA_MIN, i]), a[A_FPA_MAX, i])
            phi_m = 0.5 * (phi + phi_new)
            v_m = 0.5 * (tas + tas_new)
            g_m = 0.5 * (gamma + gamma_new)
            chidot = G0 * load * math.sin(phi_m) / (v_m * math.cos(g_m))
            chi_m = chi + 0.5 * chidot * dt
            vh_m = v_m * math.cos(g_m)
            vn_g = vh_m * math.cos(chi_m) + wt_v
            ve_g = vh_m * math.sin(chi_m) + wt_u

            # crossings of the gate and the end (between the previous and this step)
            s_prev = s[S_PREV, i]
            if k:
                for col, target in ((S_GATE, a[A_GATE_D, i]), (S_END, a[A_END_D, i])):
                    if s_prev < target and s_now >= target and math.isnan(s[col, i]):
                        frac = (target - s_prev) / max(s_now - s_prev, 1e-9)
                        s[col, i] = t - dt + frac * dt
            s[S_PREV, i] = s_now
            live = math.isnan(s[S_END, i])
            any_live = any_live or live
            live_all[k, i] = live

            if record:
                rec[R_LAT, j_rec, i] = lat
                rec[R_LON, j_rec, i] = lon
                rec[R_ALT, j_rec, i] = h
                rec[R_TAS, j_rec, i] = tas
                rec[R_GS, j_rec, i] = math.hypot(vn_g, ve_g)
                rec[R_BANK, j_rec, i] = phi
                rec[R_THRUST, j_rec, i] = thrust
                rec[R_THROTTLE, j_rec, i] = throttle
                rec[R_ALONG, j_rec, i] = x_sched
                rec[R_CROSS, j_rec, i] = y
                rec[R_ALT_ERR, j_rec, i] = h - r[ALT]
            thrust_all[k, i] = thrust
            if live:
                if at_limit:
                    s[S_BANK_LIM, i] += dt
                if acc != a_free:
                    s[S_SPEED_LIM, i] += dt
                s[S_MAX_BANK, i] = max(s[S_MAX_BANK, i], abs(phi_new))

            s[S_LAT, i] = lat + vn_g * dt / r_mh[i] * RAD2DEG
            s[S_LON, i] = lon + ve_g * dt / r_th[i] * RAD2DEG
            s[S_H, i] = h + v_m * math.sin(g_m) * dt
            s[S_CHI, i] = chi + chidot * dt
            s[S_PHI, i], s[S_P, i], s[S_TAS, i], s[S_GAMMA, i] = phi_new, p, tas_new, gamma_new
            s[S_VDOT, i] = vdot
        if record:
            j_rec += 1
        k += 1
        if check_done and (k - 1) % 20 == 0 and not any_live:
            stopped = True
            break
    return k, j_rec, stopped
