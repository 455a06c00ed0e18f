"""Fuel-priced delay absorption: what each way of absorbing D seconds costs, and the cheapest mix.

For an arrival that must lose ``D`` seconds before its feeder fix we price four mechanisms,
each as the extra fuel [kg] as a function of the seconds it absorbs, within its window:

- ``cruise_speed``: GD's minimum-fuel flight (:mod:`optimum`) from the AMAN horizon (in
  cruise at the type's WRAP cruise altitude and Mach) to the feeder fix, with the required
  time raised by the seconds absorbed. The curve is GD's Pareto front fuel(T), traced by
  the time price ``lambda_t`` from the optimum's value at the nominal time (the flight at its
  WRAP cruise Mach) down to maximum endurance (the window's end). It may save fuel: airliners
  cruise faster than their minimum-fuel speed, and slowing early is what the price says.
- ``descent_mach``: the CAS - M* - CAS idle descent of :mod:`planner.descent` (GD §4), M* from
  the WRAP default down to the law's lowest, cruise at the WRAP Mach up to the top of descent.
- ``path_stretch``: the extra seconds flown level at the feeder fix's altitude and the WRAP
  descent CAS (fuel flow of openap at that state); window: the airport's path-stretch limit.
- ``holding``: a racetrack at the feeder fix at the holding speed (the minimum-drag CAS,
  at most 230 kt, ICAO's limit below FL140) with half the time in 25 deg banked turns (the
  drag at their load factor); no window.

The cheapest mix minimises the sum of the curves under "the parts add up to D, each within
its window". Each curve is convex (a Pareto front, a speed law, two straight lines), so the
greedy fill by the lowest marginal fuel per 10 s step is optimal; the two speed mechanisms
both slow the same flight, so a mix uses one of them (both mixes are tried). The current
rule's split (speed, path stretch, holding: :mod:`planner.scheduling.blocking`) is priced with
the same curves: its speed part as the descent-Mach curve (TMA speed control is a speed law
below cruise; beyond that curve's window the rest is priced as holding).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, replace
from functools import lru_cache

import numpy as np
import openap
from numpy.typing import NDArray
from scipy.optimize import brentq

from planner.atmosphere import cas_to_tas, tas_to_mach
from planner.descent import DescentConditions, descent_profile, min_drag_cas
from planner.errors import PlannerError
from planner.fuel.model import EnergyModel, drag_polar, energy_model, fuel_table
from planner.fuel.optimum import LAMBDA_FAST, MinFuelProblem, _solver, default_limits
from planner.fuel.programmes import Limits, cruise_optimum
from planner.fuel.wind import RouteWind
from planner.performance import _drag, _fuel, _thrust, performance
from planner.units import DEG, FT, KT, NM

FloatArray = NDArray[np.float64]
STEP = 10.0  # s, the pieces the mix is made of
KINDS = ("cruise_speed", "descent_mach", "path_stretch", "holding")


@dataclass(frozen=True)
class Curve:
    """Extra fuel [kg] ``fuel`` at absorbed seconds ``time`` (from 0 to the window), with the
    mechanism's speeds at each point: Mach [-] and altitude [m] (cruise / descent) or CAS."""

    kind: str
    time: FloatArray
    fuel: FloatArray
    mach: FloatArray

    @property
    def window(self) -> float:
        """The most seconds the mechanism can absorb (inf for holding)."""
        return float(self.time[-1])

    def at(self, t: float) -> float:
        """Extra fuel [kg] absorbing ``t`` seconds (linear between the samples)."""
        if self.kind in ("holding", "path_stretch"):
            return float(self.fuel[1] / self.time[1] * t)
        return float(np.interp(t, self.time, self.fuel))

    def at_many(self, t: FloatArray) -> FloatArray:
        """:meth:`at` for an array of absorbed seconds (one numpy call, not one per value)."""
        if self.kind in ("holding", "path_stretch"):
            return np.asarray(self.fuel[1] / self.time[1] * t, dtype=float)
        return np.asarray(np.interp(t, self.time, self.fuel), dtype=float)

    def mach_at(self, t: float) -> float:
        """The mechanism's Mach for ``t`` absorbed seconds."""
        return float(np.interp(t, self.time, self.mach))


@dataclass(frozen=True)
class ArrivalSetting:
    """Where the advice applies: ``horizon`` [m] distance from the advice to the feeder fix,
    feeder-fix ``fix_altitude`` [m] and ``fix_cas`` [m/s], the flight's ``mass`` [kg] (None:
    the type's typical landing mass), ``path_stretch_window`` [s], along-track ``wind`` [m/s]."""

    horizon: float = 200.0 * NM
    fix_altitude: float = 10000.0 * FT
    fix_cas: float | None = None
    mass: float | None = None
    path_stretch_window: float = 180.0
    wind: float = 0.0


@dataclass(frozen=True)
class Part:
    """One action of an advice: ``kind``, seconds absorbed, extra fuel [kg], and the speed:
    ``mach`` (cruise / descent), ``cas`` [m/s] (path stretch, holding), ``altitude`` [m]."""

    kind: str
    time: float
    fuel: float
    mach: float | None
    cas: float | None
    altitude: float
    distance: float | None  # path stretch: the extra distance [m]


@dataclass(frozen=True)
class Advice:
    """The cheapest absorption of ``delay`` [s]: its ``parts``, ``fuel`` [kg]; the same delay
    priced by the current rule's split (``rule_fuel``) and all as holding (``holding_fuel``);
    the windows [s] of each mechanism."""

    delay: float
    parts: tuple[Part, ...]
    fuel: float
    rule_fuel: float
    holding_fuel: float
    windows: dict[str, float]
    mass: float
    horizon: float


@dataclass(frozen=True)
class _Mechanisms:
    curves: dict[str, Curve]
    hold_cas: float
    stretch_cas: float
    fix_altitude: float
    cruise_altitude: float
    mass: float


@lru_cache(maxsize=256)
def mechanisms(aircraft_type: str, setting: ArrivalSetting) -> _Mechanisms:
    """The four fuel curves of ``aircraft_type`` in ``setting`` (cached: per type and setting).

    The costly part (GD's front and the descent law) does not depend on the path-stretch
    window, which differs per airport: it is :func:`prepare`'s, cached per type and the rest
    of the setting.
    """
    core = _core(aircraft_type, replace(setting, path_stretch_window=0.0))
    curves = dict(core.curves)
    w = setting.path_stretch_window
    curves["path_stretch"] = Curve(
        "path_stretch", np.array([0.0, w]), np.array([0.0, core.stretch_flow * w]), np.zeros(2)
    )
    big = 86400.0
    curves["holding"] = Curve(
        "holding", np.array([0.0, big]), np.array([0.0, core.hold_flow * big]), np.zeros(2)
    )
    return _Mechanisms(
        curves, core.hold_cas, core.stretch_cas, core.fix_altitude, core.cruise_altitude, core.mass
    )


def prepare(aircraft_type: str, setting: ArrivalSetting | None = None) -> None:
    """Build and cache the costly curves of ``aircraft_type`` (any path-stretch window).

    A fraction of a second per type (GD's front and the CAS - M* - CAS law); what a service
    does at start-up, off its write path. Raises like :func:`advise` for an unknown type.
    """
    _core(aircraft_type, replace(setting or ArrivalSetting(), path_stretch_window=0.0))


def load(aircraft_type: str) -> None:
    """Read the type's openap data (its files), computing nothing.

    openap's constructors run inside ``warnings.catch_warnings`` (planner.performance and
    here: openap warns when it substitutes a synonym), which swaps the process-wide warning
    filters and is not thread-safe: a service calls this on its main thread, then
    :func:`prepare` may run in a background thread, every constructor then a cache hit.
    Raises :class:`~planner.errors.UnknownAircraftError` for a type openap does not know.
    """
    performance(aircraft_type)
    m = energy_model(aircraft_type)
    _wrap_cruise(m.model)
    drag_polar(m.model)
    fuel_table(m.model)
    _drag(m.model)
    _drag(m.model, wave_drag=True)
    _thrust(m.model)
    _fuel(m.model)


@dataclass(frozen=True)
class _Core:
    curves: dict[str, Curve]  # cruise_speed, descent_mach
    hold_cas: float
    stretch_cas: float
    hold_flow: float  # kg/s
    stretch_flow: float  # kg/s
    fix_altitude: float
    cruise_altitude: float
    mass: float


@lru_cache(maxsize=256)
def _core(aircraft_type: str, setting: ArrivalSetting) -> _Core:
    perf = performance(aircraft_type)
    m = energy_model(aircraft_type)
    mass = setting.mass if setting.mass is not None else perf.masses.typical_landing
    mass = perf.check_mass(mass, loc=("mass_kg",))
    env = perf.envelope
    fix_cas = setting.fix_cas if setting.fix_cas is not None else env.descent_cas.default
    h_cr = _wrap_cruise_altitude(m.model)
    m_cr = min(_wrap_cruise_mach(m.model), m.mmo)
    v_cr = float(m_cr / tas_to_mach(1.0, h_cr))
    curves = {
        "cruise_speed": _cruise_curve(m, mass, setting, h_cr, v_cr, fix_cas),
        "descent_mach": _descent_curve(perf, m, mass, setting, h_cr, m_cr, fix_cas),
    }
    h_fix = setting.fix_altitude
    hold_cas = min(230.0 * KT, min_drag_cas(_dc(perf, mass, h_cr, m_cr, h_fix, fix_cas)))
    n_turn = 1.0 / np.cos(25.0 * DEG)
    f_hold = 0.5 * (
        _level_fuel_flow(m, mass, h_fix, hold_cas, 1.0)
        + _level_fuel_flow(m, mass, h_fix, hold_cas, n_turn)
    )
    return _Core(
        curves=curves,
        hold_cas=hold_cas,
        stretch_cas=fix_cas,
        hold_flow=f_hold,
        stretch_flow=_level_fuel_flow(m, mass, h_fix, fix_cas, 1.0),
        fix_altitude=h_fix,
        cruise_altitude=h_cr,
        mass=mass,
    )


@lru_cache(maxsize=64)
def _wrap_cruise(model: str) -> tuple[float, float]:
    """WRAP's default cruise altitude [m] and Mach [-] (openap reads files: once per type)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        w = openap.WRAP(model, use_synonym=True)
        return float(w.cruise_alt()["default"]) * 1000.0, float(w.cruise_mach()["default"])


def _wrap_cruise_altitude(model: str) -> float:
    return _wrap_cruise(model)[0]


def _wrap_cruise_mach(model: str) -> float:
    return _wrap_cruise(model)[1]


def _dc(
    perf: object, mass: float, h_cr: float, m_cr: float, h_fix: float, fix_cas: float
) -> DescentConditions:
    return DescentConditions(perf, h_cr, m_cr, h_fix, fix_cas, mass)  # type: ignore[arg-type]


def _level_fuel_flow(m: object, mass: float, h: float, cas: float, n: float) -> float:
    """Fuel flow [kg/s] in level flight at ``cas`` [m/s], ``h`` [m], load factor ``n``."""
    v = float(cas_to_tas(cas, h))
    d = float(m.drag(mass * n, v, h))  # type: ignore[attr-defined]
    return float(m.fuel_flow(d))  # type: ignore[attr-defined]


def _cruise_curve(
    em: EnergyModel, mass: float, s: ArrivalSetting, h_cr: float, v_cr: float, fix_cas: float
) -> Curve:
    """GD's fuel(T) front from the horizon to the fix, from the nominal time to the window."""
    lim = default_limits(em)
    # the flight keeps its cruise level or goes lower (GD's "given flight level"): an arrival
    # 200 NM out is not advised to climb
    lim = Limits(lim.mach_min, lim.mach_max, max(lim.altitude_min, s.fix_altitude), h_cr)
    p = MinFuelProblem(
        em,
        mass,
        s.horizon,
        lim,
        RouteWind.uniform(along=s.wind),
        initial_altitude=h_cr,
        initial_tas=v_cr,
        final_altitude=s.fix_altitude,
        final_tas=float(cas_to_tas(fix_cas, s.fix_altitude)),
    )
    first = _solver(p, None)
    sv = _solver(p, first.evaluate(0.0))
    # nominal: the time price whose cruise Mach (eq. 10) is the WRAP one, the flight as
    # planned (eq. 10 alone is cheap: no programme to run); the front from there down to
    # maximum endurance
    m_nom = float(v_cr * tas_to_mach(1.0, h_cr))

    def mach_gap(lam: float) -> float:
        return cruise_optimum(sv.g, lam).mach - m_nom

    lo, hi = sv.lambda_slow, LAMBDA_FAST
    if mach_gap(lo) >= 0.0:
        lam_nom = lo
    elif mach_gap(hi) <= 0.0:
        lam_nom = hi
    else:
        lam_nom = float(brentq(mach_gap, lo, hi, xtol=1e-4))
    nom = sv.evaluate(lam_nom)
    cands = [sv.evaluate(float(x)) for x in np.linspace(lo, lam_nom, 11)[:-1]]
    t_nom, f_nom = nom.time, nom.climb_fuel + nom.cruise_fuel + nom.descent_fuel
    t = np.array([c.time for c in cands])
    f = np.array([c.climb_fuel + c.cruise_fuel + c.descent_fuel for c in cands])
    mach = np.array([c.cruise.mach for c in cands])
    order = np.argsort(t)
    t, f, mach = t[order], f[order], mach[order]
    sel = np.concatenate((np.diff(t) > 1e-6, [True])) & (t > t_nom + 1e-6)
    tt = np.concatenate(([0.0], t[sel] - t_nom))
    ff = np.concatenate(([0.0], f[sel] - f_nom))
    mm = np.concatenate(([nom.cruise.mach], mach[sel]))
    return Curve("cruise_speed", tt, _convex(tt, ff), mm)


def _descent_curve(
    perf: object,
    m_e: EnergyModel,
    mass: float,
    s: ArrivalSetting,
    h_cr: float,
    m_cr: float,
    fix_cas: float,
) -> Curve:
    """Horizon-to-fix fuel of the CAS - M* - CAS descent as M* falls from the WRAP default."""
    c = DescentConditions(
        perf,  # type: ignore[arg-type]
        h_cr,
        m_cr,
        s.fix_altitude,
        fix_cas,
        mass,
        wind_along=s.wind,
    )
    env = perf.envelope  # type: ignore[attr-defined]
    lo = float(tas_to_mach(cas_to_tas(fix_cas, s.fix_altitude), s.fix_altitude))
    m_nom = min(env.descent_mach.default, m_cr)
    machs = np.linspace(m_nom, max(lo, 0.3), 12)
    v_cr = c.cruise_tas
    f_cr = float(m_e.fuel_flow(m_e.drag(mass, v_cr, h_cr)))
    gs = c.cruise_groundspeed
    times, fuels = [], []
    for mk in machs:
        d = descent_profile(c, float(mk), n=60)
        cruise = max(s.horizon - d.distance, 0.0) / gs
        times.append(d.time + cruise)
        fuels.append(d.fuel + f_cr * cruise)
    t = np.asarray(times) - times[0]
    f = np.asarray(fuels) - fuels[0]
    keep = np.concatenate(([True], np.diff(t) > 1e-6))
    return Curve("descent_mach", t[keep], _convex(t[keep], f[keep]), machs[keep])


def _convex(t: FloatArray, f: FloatArray) -> FloatArray:
    """The lower convex hull of (t, f) evaluated at t (a grid's noise must not break greed)."""
    pts: list[int] = []
    for i in range(t.size):
        while len(pts) >= 2:
            a, b = pts[-2], pts[-1]
            if (f[b] - f[a]) * (t[i] - t[a]) >= (f[i] - f[a]) * (t[b] - t[a]):
                pts.pop()
            else:
                break
        pts.append(i)
    return np.asarray(np.interp(t, t[pts], f[pts]))


@dataclass(frozen=True)
class _Pieces:
    """Every curve cut into pieces, cheapest first: ``length`` [s] of each piece, its curve's
    index ``owner``, and ``before`` [s], the total length of the cheaper pieces."""

    kinds: tuple[str, ...]
    length: FloatArray
    owner: NDArray[np.intp]
    before: FloatArray


def _pieces(curves: list[Curve]) -> _Pieces:
    """The pieces of :func:`_mix`: a curve sampled at STEP seconds up to its window, or one
    piece up to the window (infinite for holding) where the curve is linear (path stretch,
    holding: every piece has the same price)."""
    lengths, rates, owners = [], [], []
    for k, c in enumerate(curves):
        if c.kind in ("holding", "path_stretch"):
            x = np.array([0.0, c.window])
            dx = np.array([c.window])
            rate = np.array([c.fuel[1] / c.time[1]])
        else:
            x = np.arange(0.0, c.window, STEP)
            x = np.append(x, c.window) if x.size == 0 or x[-1] < c.window else x
            if x.size < 2:
                continue
            dx = np.diff(x)
            rate = np.diff(c.at_many(x)) / dx
        lengths.append(dx)
        rates.append(rate)
        owners.append(np.full(dx.size, k))
    order = np.argsort(np.concatenate(rates), kind="stable")
    length = np.concatenate(lengths)[order]
    before = np.concatenate(([0.0], np.cumsum(length)[:-1]))
    return _Pieces(tuple(c.kind for c in curves), length, np.concatenate(owners)[order], before)


@lru_cache(maxsize=512)
def _pieces_for(aircraft_type: str, setting: ArrivalSetting, speed: str) -> _Pieces:
    """:func:`_pieces` of the type's ``speed`` curve, path stretch and holding (cached: a live
    schedule prices every entry on every update, and the pieces depend on neither delay)."""
    cv = mechanisms(aircraft_type, setting).curves
    return _pieces([cv[speed], cv["path_stretch"], cv["holding"]])


def _mix(delay: float, pieces: _Pieces) -> dict[str, float]:
    """Seconds per mechanism of the cheapest mix absorbing ``delay``.

    Each curve is cut into pieces of STEP seconds priced at their fuel per second
    (:func:`_pieces`); the pieces are taken cheapest first (each curve's in order: they are
    convex), the last one partly. Exact for the piecewise-linear curves at that step.
    """
    if delay <= 0.0:
        return dict.fromkeys(pieces.kinds, 0.0)
    # the greedy walk over the sorted pieces as one clip: each piece gives what is still left
    # after the cheaper ones, at most its length
    take = np.clip(delay - pieces.before, 0.0, pieces.length)
    per_curve = np.bincount(pieces.owner, weights=take, minlength=len(pieces.kinds))
    return {k: float(per_curve[i]) for i, k in enumerate(pieces.kinds)}


def advise(
    aircraft_type: str,
    delay: float,
    rule: tuple[float, float, float] = (0.0, 0.0, 0.0),
    setting: ArrivalSetting | None = None,
) -> Advice:
    """The cheapest way to absorb ``delay`` [s] and its fuel, beside the current rule's split.

    ``rule`` is the scheduler's (speed, path stretch, holding) split [s]. Raises
    :class:`~planner.errors.UnknownAircraftError` for a type openap does not know.
    """
    if not delay >= 0.0 or not np.isfinite(delay):
        raise PlannerError("the delay must be finite and >= 0", loc=("delay_s",))
    s = setting or ArrivalSetting()
    mech = mechanisms(aircraft_type, s)
    cv = mech.curves
    best: tuple[float, dict[str, float]] | None = None
    for speed in ("cruise_speed", "descent_mach"):
        use = [cv[speed], cv["path_stretch"], cv["holding"]]
        split = _mix(delay, _pieces_for(aircraft_type, s, speed))
        fuel = sum(c.at(split[c.kind]) for c in use)
        if best is None or fuel < best[0] - 1e-9:
            best = (fuel, split)
    assert best is not None
    fuel, split = best
    parts = tuple(_part(mech, k, t) for k, t in split.items() if t > 0.0)
    return Advice(
        delay=float(delay),
        parts=parts,
        fuel=float(fuel),
        rule_fuel=_rule_fuel(mech, rule),
        holding_fuel=cv["holding"].at(delay),
        windows={k: cv[k].window for k in KINDS},
        mass=mech.mass,
        horizon=s.horizon,
    )


def rule_fuel(
    aircraft_type: str, rule: tuple[float, float, float], setting: ArrivalSetting | None = None
) -> float:
    """Extra fuel [kg] of the scheduler's (speed, path stretch, holding) split ``rule`` [s]:
    :attr:`Advice.rule_fuel` of :func:`advise`, which is the only part of an advice that
    depends on the split (the rest depends on the delay alone)."""
    return _rule_fuel(mechanisms(aircraft_type, setting or ArrivalSetting()), rule)


def _rule_fuel(mech: _Mechanisms, rule: tuple[float, float, float]) -> float:
    """The split's fuel: speed beyond the descent's Mach window and path stretch beyond its
    window are held."""
    cv = mech.curves
    r_speed, r_stretch, r_hold = rule
    d_win = cv["descent_mach"].window
    fuel = (
        cv["descent_mach"].at(min(r_speed, d_win))
        + cv["holding"].at(max(r_speed - d_win, 0.0) + r_hold)
        + cv["path_stretch"].at(min(r_stretch, cv["path_stretch"].window))
        + cv["holding"].at(max(r_stretch - cv["path_stretch"].window, 0.0))
    )
    return float(fuel)


def _part(mech: _Mechanisms, kind: str, t: float) -> Part:
    c = mech.curves[kind]
    if kind == "cruise_speed":
        return Part(kind, t, c.at(t), c.mach_at(t), None, mech.cruise_altitude, None)
    if kind == "descent_mach":
        return Part(kind, t, c.at(t), c.mach_at(t), None, mech.cruise_altitude, None)
    cas = mech.stretch_cas if kind == "path_stretch" else mech.hold_cas
    dist = t * float(cas_to_tas(cas, mech.fix_altitude)) if kind == "path_stretch" else None
    return Part(kind, t, c.at(t), None, cas, mech.fix_altitude, dist)


__all__ = [
    "KINDS",
    "Advice",
    "ArrivalSetting",
    "Curve",
    "Part",
    "advise",
    "load",
    "mechanisms",
    "prepare",
    "rule_fuel",
]
