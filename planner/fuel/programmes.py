"""The climb, cruise and descent programmes of GD eqs. 8-10 on precomputed energy grids.

With ``lambda_m = -1`` (GD §2: any negative value; fuel then costs 1 kg per kg) the three
minimisations of the decomposed problem read, for the time price ``lambda_t`` [kg/s] and the
range price ``lambda_x`` [kg/m]:

- cruise, GD eq. 10: ``-lambda_x = min_{h,V} (f + lambda_t) / V_g`` at ``n_xa = 0`` (thrust =
  drag). ``K = -lambda_x`` is the fuel-and-time cost of one metre of cruise.
- climb, GD eq. 8: ``-lambda_E = min_{h,P} (f + lambda_x V_g + lambda_t) / (n_xa V)`` at
  constant ``E`` where ``n_xa > 0``: the cost of one metre of energy gained, net of the
  cruise distance it flies on the way.
- descent, GD eq. 9: the same ratio maximised where ``n_xa < 0`` (at idle thrust, GD §3
  "the thrust in descent segment is accepted idle regime").

GD write eq. 10's numerator as ``-lambda_m f + lambda_t`` and eq. 22's as
``f + lambda_x V_g + lambda_t``; both agree with ``lambda_m = -1``, which we take (the OCR of
§3's "lambda_m = 1" has lost the sign). GD's bounded control ``h_bar = (h - h_min(E)) /
(h_max(E) - h_min(E))`` (eq. 6) is our altitude grid: at each energy we lay ``n_h`` altitudes
from 0 to min(E, ceiling) and mask those whose speed ``V = sqrt(2g(E - h))`` breaks the CAS
bounds (GD's q_com equations), the MMO, or the thrust; this is the same feasible set without
solving GD's q_com equations for h_min2/h_max2.

The grids depend on the mass, not on ``lambda_t``: they are computed once per mass estimate
(:class:`Grids`), and each ``lambda_t`` only needs array minimisations (microseconds), which is
what makes the solve fast enough for an AMAN.
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from planner.fuel.model import EnergyModel, drag_polar, fuel_table, speed_at, tas_to_mach_inv
from planner.fuel.wind import RouteWind
from planner.units import G0

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]

# Climb thrust as fractions of the maximum (GD's P control of eq. 8 on a grid); the optimum is
# nearly always the largest, the others catch short flights with a high time price.
CLIMB_THRUST = np.array([0.6, 0.8, 1.0])
# Descent thrust between idle and the drag (GD's P control of eq. 9): idle + share of the
# (drag - idle) gap. GD's §2 optimises eq. 9 over h_bar and P; only the sub-optimal law of §3
# descends at idle. With a time price the optimum may hold some thrust to descend shallower.
DESCENT_THRUST = np.array([0.0, 0.25, 0.5, 0.75])
# openap-top's margin: the maximum thrust must exceed the drag by 5 % where the aircraft flies.
THRUST_MARGIN = 0.95


@dataclass(frozen=True)
class Limits:
    """Cruise limits: Mach [-] and altitude [m] ranges (GD eq. 6 h_min1/h_max1 for the cruise)."""

    mach_min: float
    mach_max: float
    altitude_min: float
    altitude_max: float


@dataclass(frozen=True)
class Grids:
    """The mass-dependent quantities of the three programmes.

    ``energy`` [m] the cell edges of the common energy grid (``e_mid`` the midpoints);
    climb/descent arrays have shape (n_E, n_h[, n_P]): altitude ``h`` [m], TAS ``v`` [m/s],
    ground speed ``vg``, energy rate ``nv = n_xa V`` [m/s] and fuel flow ``f`` [kg/s], NaN
    where infeasible. Cruise arrays have shape (n_hc, n_M).
    """

    energy: FloatArray
    e_mid: FloatArray
    cl_h: FloatArray
    cl_v: FloatArray
    cl_vg: FloatArray
    cl_nv: FloatArray
    cl_f: FloatArray
    de_h: FloatArray
    de_v: FloatArray
    de_vg: FloatArray
    de_nv: FloatArray
    de_f: FloatArray
    cr_h: FloatArray
    cr_v: FloatArray
    cr_mach: FloatArray
    cr_vg: FloatArray
    cr_f: FloatArray
    # derived once so that each lambda_t costs only multiply-adds and an argmin: the inverse
    # energy rate (0 where infeasible) and a penalty (+inf where infeasible, else 0)
    cl_inv: FloatArray = field(init=False)
    cl_pen: FloatArray = field(init=False)
    cl_vg0: FloatArray = field(init=False)
    de_inv: FloatArray = field(init=False)
    de_pen: FloatArray = field(init=False)
    de_vg0: FloatArray = field(init=False)

    def __post_init__(self) -> None:
        for ph in ("cl", "de"):
            nv = getattr(self, f"{ph}_nv")
            ok = np.isfinite(nv)
            ok = ok & np.isfinite(getattr(self, f"{ph}_vg"))[:, :, None]
            object.__setattr__(self, f"{ph}_inv", np.where(ok, 1.0 / np.where(ok, nv, 1.0), 0.0))
            object.__setattr__(self, f"{ph}_pen", np.where(ok, 0.0, np.inf))
            object.__setattr__(self, f"{ph}_vg0", np.nan_to_num(getattr(self, f"{ph}_vg")))


@dataclass(frozen=True)
class _Base:
    """The mass-independent part of the grids (per type, wind, limits and energy grid)."""

    e_mid: FloatArray
    h: FloatArray
    v: FloatArray
    ok: NDArray[np.bool_]
    qs: FloatArray
    mach: FloatArray
    pmax: FloatArray
    idle: FloatArray
    thrust_cl: FloatArray
    f_cl: FloatArray
    cl_vg: FloatArray
    de_vg: FloatArray
    cr_h: FloatArray
    cr_v: FloatArray
    cr_mach: FloatArray
    cr_ok: NDArray[np.bool_]
    cr_qs: FloatArray
    cr_pmax: FloatArray
    cr_vg: FloatArray


_BASES: OrderedDict[tuple[object, ...], _Base] = OrderedDict()
_BASES_LOCK = threading.Lock()
_BASES_MAX = 64


def _base(
    m: EnergyModel,
    wind: RouteWind,
    limits: Limits,
    energy: FloatArray,
    n_h: int,
    n_hc: int,
    n_m: int,
    h_floor: float,
) -> _Base:
    """The cached :class:`_Base`: openap's thrusts, speeds and wind on the (E, h) and cruise
    grids do not depend on the mass, so a solve's mass passes and every later solve of the
    same type, wind, limits and energy grid share them."""
    key = (
        m.model,
        wind.altitudes.tobytes(),
        wind.along.tobytes(),
        wind.cross.tobytes(),
        limits,
        energy.tobytes(),
        n_h,
        n_hc,
        n_m,
        h_floor,
    )
    with _BASES_LOCK:
        b = _BASES.get(key)
        if b is not None:
            _BASES.move_to_end(key)
            return b
    b = _make_base(m, wind, limits, energy, n_h, n_hc, n_m, h_floor)
    with _BASES_LOCK:
        _BASES[key] = b
        while len(_BASES) > _BASES_MAX:
            _BASES.popitem(last=False)
    return b


def _make_base(
    m: EnergyModel,
    wind: RouteWind,
    limits: Limits,
    energy: FloatArray,
    n_h: int,
    n_hc: int,
    n_m: int,
    h_floor: float,
) -> _Base:
    e_mid = 0.5 * (energy[1:] + energy[:-1])
    frac = np.linspace(0.0, 1.0, n_h)
    # GD eq. 6's h_min1..h_max1: from the altitude floor up to the ceiling or the highest
    # altitude the limits allow (GD's "given flight level"), and E (V >= 0)
    top = np.minimum(e_mid, min(m.ceiling, limits.altitude_max))
    h = h_floor + np.maximum(top - h_floor, 0.0)[:, None] * frac[None, :]
    v = speed_at(e_mid[:, None], h)
    lo, hi = m.speed_limits(h)
    ok = (v >= lo) & (v <= hi * 1.0001)
    vv = np.where(ok, v, np.nan)
    v_safe = np.nan_to_num(vv, nan=100.0)
    pmax = m.max_thrust(v_safe, h)
    thrust_cl = pmax[:, :, None] * CLIMB_THRUST[None, None, :]
    hc = np.linspace(limits.altitude_min, min(limits.altitude_max, m.ceiling), n_hc)
    mach = np.linspace(limits.mach_min, limits.mach_max, n_m)
    vc = tas_to_mach_inv(hc)[:, None] * mach[None, :]
    hcc = np.broadcast_to(hc[:, None], vc.shape)
    lo_c, hi_c = m.speed_limits(hcc)
    return _Base(
        e_mid=e_mid,
        h=h,
        v=vv,
        ok=ok,
        qs=m.dynamic_pressure_area(v_safe, h),
        mach=v_safe / tas_to_mach_inv(h),
        pmax=pmax,
        idle=m.idle_thrust(v_safe, h),
        thrust_cl=thrust_cl,
        f_cl=fuel_table(m.model)(thrust_cl),
        cl_vg=wind.groundspeed(0, vv, h),
        de_vg=wind.groundspeed(2, vv, h),
        cr_h=hcc,
        cr_v=vc,
        cr_mach=np.broadcast_to(mach[None, :], vc.shape),
        cr_ok=(vc >= lo_c) & (vc <= hi_c * 1.0001),
        cr_qs=m.dynamic_pressure_area(vc, hcc),
        cr_pmax=m.max_thrust(vc, hcc),
        cr_vg=wind.groundspeed(1, vc, hcc),
    )


def build_grids(
    m: EnergyModel,
    wind: RouteWind,
    limits: Limits,
    energy: FloatArray,
    climb_mass: FloatArray,
    cruise_mass: float,
    descent_mass: FloatArray,
    *,
    n_h: int = 40,
    n_hc: int = 27,
    n_mach: int = 41,
    h_floor: float = 0.0,
) -> Grids:
    """The grids of GD eqs. 8-10 at the given masses [kg] (per energy cell for climb/descent),
    the climb and descent no lower than ``h_floor`` [m] (GD's h_min1 of eq. 6)."""
    b = _base(m, wind, limits, energy, n_h, n_hc, n_mach, h_floor)
    polar, fuel = drag_polar(m.model), fuel_table(m.model)
    w_cl = climb_mass * G0
    w_de = descent_mass * G0
    drag_cl = polar.drag(climb_mass[:, None], b.qs, b.mach)
    drag_de = polar.drag(descent_mass[:, None], b.qs, b.mach)
    ok_cl = b.ok & (THRUST_MARGIN * b.pmax > drag_cl)
    nv_cl = (b.thrust_cl - drag_cl[:, :, None]) * (b.v / w_cl[:, None])[:, :, None]
    nv_cl = np.where(ok_cl[:, :, None] & (nv_cl > 1e-3), nv_cl, np.nan)
    gap = np.maximum(drag_de - b.idle, 0.0)
    thrust_de = b.idle[:, :, None] + gap[:, :, None] * DESCENT_THRUST[None, None, :]
    nv_de = (thrust_de - drag_de[:, :, None]) * (b.v / w_de[:, None])[:, :, None]
    nv_de = np.where(b.ok[:, :, None] & (nv_de < -1e-3), nv_de, np.nan)
    d_cr = polar.drag(cruise_mass, b.cr_qs, b.cr_mach)
    ok_cr = b.cr_ok & (THRUST_MARGIN * b.cr_pmax > d_cr)
    return Grids(
        energy=energy,
        e_mid=b.e_mid,
        cl_h=b.h,
        cl_v=b.v,
        cl_vg=b.cl_vg,
        cl_nv=nv_cl,
        cl_f=b.f_cl,
        de_h=b.h,
        de_v=b.v,
        de_vg=b.de_vg,
        de_nv=nv_de,
        de_f=fuel(thrust_de),
        cr_h=b.cr_h,
        cr_v=b.cr_v,
        cr_mach=b.cr_mach,
        cr_vg=b.cr_vg,
        cr_f=np.where(ok_cr, fuel(d_cr), np.nan),
    )


@dataclass(frozen=True)
class Cruise:
    """The cruise optimum of GD eq. 10: altitude [m], TAS [m/s], Mach, ground speed, fuel flow.

    ``k`` = ``-lambda_x`` [kg/m] and ``index`` the (altitude, Mach) grid cell.
    """

    k: float
    altitude: float
    tas: float
    mach: float
    groundspeed: float
    fuel_flow: float
    index: tuple[int, int]


def cruise_optimum(g: Grids, lambda_t: float) -> Cruise:
    """GD eq. 10: ``-lambda_x = min (f + lambda_t) / V_g`` over the cruise grid.

    The minimum along Mach is refined by a parabola through the grid minimum and its
    neighbours, so the cruise speed moves continuously with ``lambda_t`` (a grid step in Mach
    would make the flight time jump).
    """
    cost = (g.cr_f + lambda_t) / g.cr_vg
    if not np.any(np.isfinite(cost)):
        raise ValueError("no feasible cruise point within the cruise limits")
    i, j = np.unravel_index(int(np.nanargmin(cost)), cost.shape)
    row = cost[i]
    t = 0.0
    if 0 < j < row.size - 1 and np.all(np.isfinite(row[j - 1 : j + 2])):
        c0, c1, c2 = row[j - 1], row[j], row[j + 1]
        den = c0 - 2.0 * c1 + c2
        if den > 0.0:
            t = float(np.clip(0.5 * (c0 - c2) / den, -0.5, 0.5))
    w = abs(t)
    jj = j + (1 if t > 0 else -1) if w > 0.0 else j

    def at(a: FloatArray) -> float:
        return float((1.0 - w) * a[i, j] + w * a[i, jj])

    f, vg = at(g.cr_f), at(g.cr_vg)
    return Cruise(
        k=(f + lambda_t) / vg,
        altitude=float(g.cr_h[i, j]),
        tas=at(g.cr_v),
        mach=at(g.cr_mach),
        groundspeed=vg,
        fuel_flow=f,
        index=(int(i), int(j)),
    )


@dataclass(frozen=True)
class Programme:
    """A climb or descent programme on the energy cells: chosen altitude [m], TAS [m/s], and
    per cell the time [s], distance [m] and fuel [kg] it takes to cross it; ``ok`` False where
    no altitude of the cell is feasible (its time, distance and fuel are then 0)."""

    ok: NDArray[np.bool_]
    altitude: FloatArray
    tas: FloatArray
    dt: FloatArray
    dx: FloatArray
    df: FloatArray


def climb_programme(g: Grids, lambda_t: float, k: float) -> Programme:
    """GD eq. 8: at each energy the (h, P) minimising ``(f + lambda_x V_g + lambda_t)/(n_xa V)``."""
    ratio = (g.cl_f + (lambda_t - k * g.cl_vg0)[:, :, None]) * g.cl_inv + g.cl_pen
    flat = ratio.reshape(ratio.shape[0], -1)
    best = np.argmin(flat, axis=1)
    r0 = np.arange(flat.shape[0])
    ok = np.isfinite(flat[r0, best])
    jh, jp = np.unravel_index(best, ratio.shape[1:])
    r = r0
    de = np.diff(g.energy)
    nv = np.where(ok, g.cl_nv[r, jh, jp], np.inf)
    dt = de / nv
    return Programme(
        ok=ok,
        altitude=g.cl_h[r, jh],
        tas=g.cl_v[r, jh],
        dt=dt,
        dx=np.where(ok, g.cl_vg[r, jh] * dt, 0.0),
        df=np.where(ok, g.cl_f[r, jh, jp] * dt, 0.0),
    )


def descent_programme(g: Grids, lambda_t: float, k: float) -> Programme:
    """GD eq. 9: at each energy the (h, P) maximising the eq. 8 ratio where ``n_xa < 0``."""
    # maximum of the ratio = minimum of its negative
    neg = -(g.de_f + (lambda_t - k * g.de_vg0)[:, :, None]) * g.de_inv + g.de_pen
    flat = neg.reshape(neg.shape[0], -1)
    best = np.argmin(flat, axis=1)
    r = np.arange(flat.shape[0])
    ok = np.isfinite(flat[r, best])
    jh, jp = np.unravel_index(best, neg.shape[1:])
    de = np.diff(g.energy)
    nv = np.where(ok, g.de_nv[r, jh, jp], np.inf)
    dt = de / np.abs(nv)
    return Programme(
        ok=ok,
        altitude=g.de_h[r, jh],
        tas=g.de_v[r, jh],
        dt=dt,
        dx=np.where(ok, g.de_vg[r, jh] * dt, 0.0),
        df=np.where(ok, g.de_f[r, jh, jp] * dt, 0.0),
    )
