"""Minimum-fuel flight of given range within a given time (GD §2, eq. 4), decomposed.

The flight is split into climb, cruise and descent (GD §2, singular perturbation): the cruise
optimum of eq. 10 gives ``lambda_x`` and the top-of-climb energy, the climb (eq. 8) and descent
(eq. 9) programmes run from the initial energy up to it and from it down to the final energy,
and the cruise fills the rest of the range. ``lambda_m = -1`` and is held constant (GD: "this
assumption influences on optimum trajectory insignificantly"); the mass enters through the
grids, which are evaluated twice: once at the initial mass, once at the masses the first pass
found along the flight.

``lambda_t`` and the top of descent are then found so that the two terminal conditions of
eq. 4 hold: ``x(T) = L`` by the cruise length (the top of descent lies where the descent
programme needs the remaining range), and the required time ``T`` by a root of the flight
time in ``lambda_t`` (time decreases as the price of time rises). The grids make the time a
step function of ``lambda_t``: the required time is met by the mix of the two programmes on
either side of the step (see :func:`_meet`); at the ends of the window the last seconds are
closed by the cruise speed on the optimum's cruise altitude (GD §4's cruise-speed
correction). When the climb and descent alone need more than the range, the top-of-climb
energy is lowered until they fit (no cruise). The reachable window is the flight time at a
very high and a very low time price (the fastest and slowest programmes within the cruise
limits).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from planner.errors import InfeasibleTimeError, PlannerError
from planner.fuel.model import EnergyModel, specific_energy, tas_to_mach_inv
from planner.fuel.programmes import (
    Cruise,
    Grids,
    Limits,
    Programme,
    build_grids,
    climb_programme,
    cruise_optimum,
    descent_programme,
)
from planner.fuel.wind import RouteWind
from planner.units import G0

FloatArray = NDArray[np.float64]

# lambda_t [kg/s] at which the programmes are the fastest within the limits: far beyond any
# fuel flow of an airliner (~0.5-3 kg/s), so time dominates the cost. The slowest is
# ``_Solver.lambda_slow`` (maximum endurance).
LAMBDA_FAST = 20.0


@dataclass(frozen=True)
class MinFuelProblem:
    """One flight: ``model`` (energy model of the type), ``mass`` [kg] at the start,
    ``range`` [m], start/end altitude [m] and TAS [m/s] (GD's E_0, E_f by eq. 2), cruise
    ``limits``, ``wind`` along the route.
    """

    model: EnergyModel
    mass: float
    range: float
    limits: Limits
    wind: RouteWind = field(default_factory=RouteWind.uniform)
    initial_altitude: float = 457.2
    initial_tas: float = 90.0
    final_altitude: float = 457.2
    final_tas: float = 90.0

    def __post_init__(self) -> None:
        self.model.perf.check_mass(self.mass, loc=("mass_kg",))
        if not self.range > 0.0:
            raise PlannerError("the range must be positive", loc=("range_nm",))
        lim = self.limits
        if not 0.0 < lim.mach_min < lim.mach_max:
            raise PlannerError("empty cruise Mach range", loc=("cruise", "mach_min"))
        if not lim.altitude_min < min(lim.altitude_max, self.model.ceiling):
            raise PlannerError("empty cruise altitude range", loc=("cruise", "altitude_min_ft"))

    @property
    def e0(self) -> float:
        """Initial specific energy [m] (GD eq. 2)."""
        return float(specific_energy(self.initial_altitude, self.initial_tas))

    @property
    def ef(self) -> float:
        """Final specific energy [m] (GD eq. 4)."""
        return float(specific_energy(self.final_altitude, self.final_tas))


def default_limits(m: EnergyModel) -> Limits:
    """Cruise limits by default: Mach 0.5..MMO, FL200..ceiling (openap-top allows more)."""
    return Limits(mach_min=0.5, mach_max=m.mmo, altitude_min=6096.0, altitude_max=m.ceiling)


@dataclass(frozen=True)
class MinFuelProfile:
    """The optimum (or the programme at a given ``lambda_t``).

    ``lambda_t`` [kg/s], ``lambda_x`` [kg/m]; ``fuel`` [kg], ``time`` [s] and their climb /
    cruise / descent parts; ``top_of_climb`` and ``top_of_descent`` [m from the start];
    cruise altitude [m], TAS [m/s], Mach; ``window`` (earliest, latest) flight time [s];
    ``time_error`` [s] what the time closure could not meet (0 unless no cruise); the profile
    arrays from start to end: ``distance`` [m], ``t`` [s], ``altitude`` [m], ``tas`` [m/s],
    ``mach``, ``mass`` [kg], ``phase`` (0 climb, 1 cruise, 2 descent).
    """

    lambda_t: float
    lambda_x: float
    fuel: float
    time: float
    climb_fuel: float
    cruise_fuel: float
    descent_fuel: float
    climb_time: float
    cruise_time: float
    descent_time: float
    top_of_climb: float
    top_of_descent: float
    cruise_altitude: float
    cruise_tas: float
    cruise_mach: float
    window: tuple[float, float]
    time_error: float
    distance: FloatArray
    t: FloatArray
    altitude: FloatArray
    tas: FloatArray
    mach: FloatArray
    mass: FloatArray
    phase: FloatArray


@dataclass(frozen=True)
class _Candidate:
    lambda_t: float
    cruise: Cruise
    climb: Programme
    descent: Programme
    w_climb: FloatArray
    w_descent: FloatArray
    cruise_distance: float
    climb_time: float
    climb_fuel: float
    descent_time: float
    descent_fuel: float
    lambda_x: float

    @property
    def cost(self) -> float:
        """Fuel + lambda_t T [kg] (the criterion J with the time priced)."""
        return self.climb_fuel + self.cruise_fuel + self.descent_fuel + self.lambda_t * self.time

    @property
    def cruise_groundspeed(self) -> float:
        return self.cruise.groundspeed

    @property
    def cruise_fuel_flow(self) -> float:
        return self.cruise.fuel_flow

    @property
    def cruise_time(self) -> float:
        return self.cruise_distance / self.cruise.groundspeed

    @property
    def time(self) -> float:
        return self.climb_time + self.cruise_time + self.descent_time

    @property
    def cruise_fuel(self) -> float:
        return self.cruise.fuel_flow * self.cruise_time


class _Solver:
    """The decomposed problem at one set of mass estimates."""

    def __init__(self, p: MinFuelProblem, grids: Grids) -> None:
        self.p, self.g = p, grids
        self._memo: dict[float, _Candidate] = {}
        # the slowest time price: minus the lowest cruise fuel flow (maximum endurance). Below
        # it each second of flight costs more fuel than it saves, and the programmes turn to
        # climbing for hours at the CAS floor: a later arrival is holding's business
        self.lambda_slow = -float(np.nanmin(grids.cr_f))
        # what every join needs of the energy grid and the end states, once
        edges = grids.energy
        self._de = np.diff(edges)
        self._lo_c = np.maximum(edges[:-1], p.e0)
        self._lo_d = np.maximum(edges[:-1], p.ef)
        self._wc0 = np.clip((edges[1:] - self._lo_c) / self._de, 0.0, 1.0)
        self._wd0 = np.clip((edges[1:] - self._lo_d) / self._de, 0.0, 1.0)
        self._above_c = edges[1:] > p.e0
        self._above_d = edges[1:] > p.ef
        self._used = np.zeros(edges.size)

    def evaluate(self, lambda_t: float) -> _Candidate:
        """The programmes at ``lambda_t``, joined at the top energy and closed on the range."""
        c = self._memo.get(lambda_t)
        if c is None:
            c = self._memo[lambda_t] = self._evaluate(lambda_t)
        return c

    def _evaluate(self, lambda_t: float) -> _Candidate:
        cr = cruise_optimum(self.g, lambda_t)
        c = self._join(lambda_t, cr, cr.k)
        if c is not None and c.cruise_distance > 0.0:
            return c

        # No cruise: the range ends the climb before the cruise energy, and lambda_x is no
        # longer fixed by eq. 10 but by the range (GD eq. 4 with two free constants). Each
        # lambda_x (a multiple of the cruise one) gives a flight whose climb and descent fill
        # the range; we take the one minimising fuel + lambda_t T, searching from eq. 10's
        # value in the direction that improves it (the optimum is mostly 1.0-1.1 of it).
        def cost(f: float) -> tuple[float, _Candidate | None]:
            ck = self._join(lambda_t, cr, cr.k * f if cr.k > 0 else cr.k / f)
            return (np.inf if ck is None else ck.cost), ck

        best = c
        best_cost = np.inf if c is None else c.cost
        for ladder in (_K_UP, _K_DOWN):
            improved = False
            for f in ladder:
                cf, ck = cost(f)
                if cf >= best_cost:
                    break
                best, best_cost, improved = ck, cf, True
            if improved:
                break
        if best is None:
            raise PlannerError(
                "the range is too short for the climb and descent between the given states",
                loc=("range_nm",),
            )
        return best

    def _join(self, lambda_t: float, cr: Cruise, k: float) -> _Candidate | None:
        """Climb and descent at ``lambda_x = -k`` joined at the top energy, closed on range."""
        p, g = self.p, self.g
        cl = climb_programme(g, lambda_t, k)
        de = descent_programme(g, lambda_t, k)
        e0, ef, edges = p.e0, p.ef, g.energy
        e_top = cr.altitude + cr.tas * cr.tas / (2.0 * G0)
        e_top = max(
            min(
                e_top,
                _reach(edges, cl.ok, self._above_c, e0),
                _reach(edges, de.ok, self._above_d, ef),
            ),
            e0,
            ef,
        )
        # distance flown by climb + descent as a function of the top energy: piecewise linear
        # between cell edges (each cell is covered linearly), so a root is an interpolation
        used_edges = self._used.copy()
        np.cumsum(self._wc0 * cl.dx + self._wd0 * de.dx, out=used_edges[1:])
        used = float(np.interp(e_top, edges, used_edges))
        if used > p.range:
            if used_edges[0] >= p.range:
                return None
            n_ok = int(np.searchsorted(edges, e_top, side="right"))
            if n_ok == 0:
                return None
            e_top = float(np.interp(p.range, used_edges[:n_ok], edges[:n_ok]))
            used = p.range
        top = np.minimum(edges[1:], e_top)
        wc = np.clip((top - self._lo_c) / self._de, 0.0, 1.0)
        wd = np.clip((top - self._lo_d) / self._de, 0.0, 1.0)
        return _Candidate(
            lambda_t=lambda_t,
            cruise=cr,
            climb=cl,
            descent=de,
            w_climb=wc,
            w_descent=wd,
            cruise_distance=max(p.range - used, 0.0),
            climb_time=float(wc @ cl.dt),
            climb_fuel=float(wc @ cl.df),
            descent_time=float(wd @ de.dt),
            descent_fuel=float(wd @ de.df),
            lambda_x=-k,
        )


# lambda_x candidates of a flight without cruise, as multiples of the cruise value: up from
# it, else down
_K_UP = (1.1, 1.2, 1.35, 1.5)
_K_DOWN = (0.92, 0.85, 0.75)


def _reach(
    edges: FloatArray, ok: NDArray[np.bool_], above: NDArray[np.bool_], start: float
) -> float:
    """Highest energy [m] a programme (feasible cells ``ok``) reaches from ``start`` (``above``:
    the cells above it) without an infeasible cell."""
    ok_above = ok & above
    if not ok_above.any():
        return start
    # cells below the first feasible one (an end state slower than the CAS floor: take-off
    # and landing are not modelled) are skipped, not a wall
    first = int(np.argmax(ok_above))
    bad = ~ok[first:] & above[first:]
    if not bad.any():
        return float(edges[-1])
    return float(max(edges[first + int(np.argmax(bad))], start))


def _energy_grid(p: MinFuelProblem, n: int = 80) -> FloatArray:
    m = p.model
    v_top = m.mmo / float(tas_to_mach_inv(m.ceiling) ** -1)
    hi = m.ceiling + v_top * v_top / (2.0 * G0)
    lo = min(p.e0, p.ef)
    return np.linspace(lo, hi, n + 1)


def _masses(
    p: MinFuelProblem, c: _Candidate | None, edges: FloatArray
) -> tuple[FloatArray, float, FloatArray]:
    """Mass estimates per climb cell, for the cruise and per descent cell [kg]."""
    n = edges.size - 1
    if c is None:
        m_cr = p.mass * 0.98
        return np.full(n, p.mass), float(m_cr), np.full(n, m_cr * 0.99)
    burn_cl = np.cumsum(c.w_climb * c.climb.df)
    m_cl = p.mass - np.concatenate(([0.0], burn_cl[:-1]))
    m_toc = p.mass - c.climb_fuel
    m_cr = m_toc - 0.5 * c.cruise_fuel
    m_tod = m_toc - c.cruise_fuel
    burn_de = np.cumsum((c.w_descent * c.descent.df)[::-1])[::-1]
    m_de = m_tod - (burn_de - c.w_descent * c.descent.df)
    # a wild first-pass candidate must not push the grids outside the type's masses
    lo = p.model.perf.masses.oew
    return np.maximum(m_cl, lo), float(max(m_cr, lo)), np.maximum(np.asarray(m_de), lo)


def _solver(p: MinFuelProblem, c: _Candidate | None) -> _Solver:
    edges = _energy_grid(p)
    m_cl, m_cr, m_de = _masses(p, c, edges)
    # the climb and descent stay above the lower end state (GD's h_min1, eq. 6): neither
    # dips below where it starts or ends
    floor = min(p.initial_altitude, p.final_altitude)
    grids = build_grids(p.model, p.wind, p.limits, edges, m_cl, float(m_cr), m_de, h_floor=floor)
    return _Solver(p, grids)


def solve(
    p: MinFuelProblem,
    *,
    required_time: float | None = None,
    lambda_t: float | None = None,
) -> MinFuelProfile:
    """The minimum-fuel flight for ``required_time`` [s] or time price ``lambda_t`` [kg/s].

    With neither, ``lambda_t = 0`` (no time constraint, GD Table 1's first comparison). A
    required time outside the reachable window raises :class:`InfeasibleTimeError` with
    ``extra["window"] = {"earliest_s", "latest_s"}`` (``loc=("required_time_s",)``).
    """
    if required_time is not None and lambda_t is not None:
        raise PlannerError("give a required time or lambda_t, not both", loc=("lambda_t",))
    s = _solver(p, None)
    if required_time is None:
        s = _solver(p, s.evaluate(0.0 if lambda_t is None else lambda_t))
        c = s.evaluate(0.0 if lambda_t is None else lambda_t)
        return _profile(p, s.g, c, _window(s), None)
    # first pass: only the masses are wanted, a loose time will do
    c = _meet(s, required_time, t_tol=60.0) or s.evaluate(0.0)
    guesses = (c.lambda_t,) if c.time == required_time else (c.lambda_t - 0.005, c.lambda_t + 0.005)
    s = _solver(p, c)
    c2 = _meet(s, required_time, guesses=guesses)
    window = _window(s)
    if c2 is None:
        # the window at these mass estimates differs from the self-consistent one by the
        # change of fuel burnt (tens of seconds): decide on the latter
        full = reachable_window(p)
        if full[0] - 1.0 <= required_time <= full[1] + 1.0:
            # one more mass pass, from the end of the window the time lies beyond (the
            # masses reachable_window uses for that end)
            lam = s.lambda_slow if required_time > window[1] else LAMBDA_FAST
            s3 = _solver(p, s.evaluate(lam))
            c3 = _meet(s3, required_time)
            if c3 is not None:
                return _profile(p, s3.g, c3, full, required_time)
            lam = s3.lambda_slow if required_time > window[1] else LAMBDA_FAST
            return _profile(p, s3.g, s3.evaluate(lam), full, required_time)
        window = full
        raise InfeasibleTimeError(
            f"required time {required_time:.0f} s outside the reachable window "
            f"{window[0]:.0f}..{window[1]:.0f} s",
            loc=("required_time_s",),
            extra={"window": {"earliest_s": window[0], "latest_s": window[1]}},
        )
    return _profile(p, s.g, c2, window, required_time)


def reachable_window(p: MinFuelProblem) -> tuple[float, float]:
    """(earliest, latest) flight time [s] from the initial state within the cruise limits.

    Each end is the programme at the extreme time price with the masses it burns itself.
    """
    first = _solver(p, None)
    fast = _solver(p, first.evaluate(LAMBDA_FAST)).evaluate(LAMBDA_FAST)
    second = _solver(p, first.evaluate(first.lambda_slow))
    return fast.time, second.evaluate(second.lambda_slow).time


def _window(s: _Solver) -> tuple[float, float]:
    return s.evaluate(LAMBDA_FAST).time, s.evaluate(s.lambda_slow).time


def _meet(
    s: _Solver,
    t_req: float,
    *,
    guesses: tuple[float, ...] = (0.0,),
    t_tol: float = 30.0,
) -> _Candidate | None:
    """The flight whose time is ``t_req`` (None outside the window of ``s``).

    The flight time falls with ``lambda_t`` but, on grids, in steps: each programme's
    choice jumps from one grid point to the next. We bracket ``t_req`` between a slower
    candidate ``a`` (lower ``lambda_t``) and a faster one ``b``, from the ``guesses`` outward
    in growing steps, then narrow it by regula falsi with the Illinois modification (scipy's
    brentq assumes a continuous function) until the two are ``t_tol`` [s] apart or adjacent
    in ``lambda_t``. The flight is then the convex combination of the two meeting the time
    exactly (GD's energy-state problem admits it: each energy cell is crossed partly with
    either programme; fuel, time and distance mix linearly, so the range still holds). Both
    lie on the convex fuel(T) front a few seconds apart, so the mix is within a chord's sag
    of it (about 0.1 kg at 30 s on an airliner's front: fuel''(T) ~ 1e-3 kg/s^2).
    """
    tol = 1.0
    lo_end, hi_end = s.lambda_slow, LAMBDA_FAST
    a: _Candidate | None = None  # slower than required (time >= t_req), highest lambda_t
    b: _Candidate | None = None  # faster, lowest lambda_t

    def take(c: _Candidate) -> None:
        nonlocal a, b
        if c.time >= t_req:
            if a is None or c.lambda_t > a.lambda_t:
                a = c
        elif b is None or c.lambda_t < b.lambda_t:
            b = c

    for g in guesses:
        take(s.evaluate(min(max(float(g), lo_end), hi_end)))
    step = 0.01
    while a is None or b is None:
        if a is None:
            assert b is not None
            if b.lambda_t <= lo_end:
                return b if b.time >= t_req - tol else None
            take(s.evaluate(max(b.lambda_t - step, lo_end)))
        else:
            if a.lambda_t >= hi_end:
                return a if a.time <= t_req + tol else None
            take(s.evaluate(min(a.lambda_t + step, hi_end)))
        step *= 4.0
    assert a is not None and b is not None
    fa, fb = a.time - t_req, b.time - t_req
    last = repeats = 0
    for _ in range(60):
        if a.time - b.time <= t_tol or b.lambda_t - a.lambda_t < 1e-5:
            break
        span = b.lambda_t - a.lambda_t
        lam = (a.lambda_t * fb - b.lambda_t * fa) / (fb - fa)
        lam = min(max(lam, a.lambda_t + 1e-3 * span), b.lambda_t - 1e-3 * span)
        if repeats >= 2:
            # a plateau of the staircase on one side: bisect
            lam, repeats = a.lambda_t + 0.5 * span, 0
        c = s.evaluate(float(lam))
        fc = c.time - t_req
        if fc == 0.0:
            return c
        side = 1 if fc > 0.0 else -1
        repeats = repeats + 1 if side == last else 0
        if side == 1:
            a, fa = c, fc
            if last == 1:
                fb *= 0.5  # Illinois: the same end twice, halve the other's weight
        else:
            b, fb = c, fc
            if last == -1:
                fa *= 0.5
        last = side
    return _blend(a, b, t_req)


def _blend(a: _Candidate, b: _Candidate, t_req: float) -> _Candidate:
    """The mix of ``a`` (slower) and ``b`` (faster) flying ``t_req`` [s] (see :func:`_meet`):
    per energy cell the time, distance and fuel mix linearly; altitudes and speeds are the
    time-weighted means (what a profile can show of a mix)."""
    if a.time - b.time <= 1e-9:
        return a
    w = float(np.clip((t_req - b.time) / (a.time - b.time), 0.0, 1.0))

    def prog(pa: Programme, wa: FloatArray, pb: Programme, wb: FloatArray) -> Programme:
        ta, tb = w * wa * pa.dt, (1.0 - w) * wb * pb.dt
        dt = ta + tb
        with np.errstate(invalid="ignore", divide="ignore"):
            alt = np.where(dt > 0, (ta * pa.altitude + tb * pb.altitude) / dt, pa.altitude)
            tas = np.where(dt > 0, (ta * pa.tas + tb * pb.tas) / dt, pa.tas)
        return Programme(
            ok=pa.ok | pb.ok,
            altitude=np.nan_to_num(alt),
            tas=np.nan_to_num(tas),
            dt=dt,
            dx=w * wa * pa.dx + (1.0 - w) * wb * pb.dx,
            df=w * wa * pa.df + (1.0 - w) * wb * pb.df,
        )

    cl = prog(a.climb, a.w_climb, b.climb, b.w_climb)
    de = prog(a.descent, a.w_descent, b.descent, b.w_descent)
    t_cr_a, t_cr_b = w * a.cruise_time, (1.0 - w) * b.cruise_time
    t_cr = t_cr_a + t_cr_b
    dist = w * a.cruise_distance + (1.0 - w) * b.cruise_distance
    fuel = w * a.cruise_fuel + (1.0 - w) * b.cruise_fuel
    ca, cb = a.cruise, b.cruise
    if t_cr > 0.0:

        def mix(x: float, y: float) -> float:
            return (t_cr_a * x + t_cr_b * y) / t_cr

        cruise = Cruise(
            k=w * ca.k + (1.0 - w) * cb.k,
            altitude=mix(ca.altitude, cb.altitude),
            tas=mix(ca.tas, cb.tas),
            mach=mix(ca.mach, cb.mach),
            groundspeed=dist / t_cr,
            fuel_flow=fuel / t_cr,
            index=ca.index if t_cr_a >= t_cr_b else cb.index,
        )
    else:
        cruise = ca if w >= 0.5 else cb
    return _Candidate(
        lambda_t=w * a.lambda_t + (1.0 - w) * b.lambda_t,
        cruise=cruise,
        climb=cl,
        descent=de,
        w_climb=(cl.dt > 0).astype(np.float64),
        w_descent=(de.dt > 0).astype(np.float64),
        cruise_distance=dist,
        climb_time=float(np.sum(cl.dt)),
        climb_fuel=float(np.sum(cl.df)),
        descent_time=float(np.sum(de.dt)),
        descent_fuel=float(np.sum(de.df)),
        lambda_x=w * a.lambda_x + (1.0 - w) * b.lambda_x,
    )


def _row_at(g: Grids, i: int, vg: float) -> tuple[float, float] | None:
    """(TAS [m/s], fuel flow [kg/s]) on cruise altitude row ``i`` at ground speed ``vg``."""
    ok = np.isfinite(g.cr_f[i]) & np.isfinite(g.cr_vg[i])
    if np.count_nonzero(ok) < 2:
        return None
    x, v, f = g.cr_vg[i][ok], g.cr_v[i][ok], g.cr_f[i][ok]
    if not x[0] <= vg <= x[-1]:
        return None
    return float(np.interp(vg, x, v)), float(np.interp(vg, x, f))


def _profile(
    p: MinFuelProblem,
    g: Grids,
    c: _Candidate,
    window: tuple[float, float],
    t_req: float | None,
) -> MinFuelProfile:
    cl, de = c.climb, c.descent
    ic = np.nonzero(c.w_climb > 0)[0]
    idd = np.nonzero(c.w_descent > 0)[0][::-1]
    dt_c = c.w_climb[ic] * cl.dt[ic]
    dx_c = c.w_climb[ic] * cl.dx[ic]
    df_c = c.w_climb[ic] * cl.df[ic]
    dt_d = c.w_descent[idd] * de.dt[idd]
    dx_d = c.w_descent[idd] * de.dx[idd]
    df_d = c.w_descent[idd] * de.df[idd]
    tas_cr, ff_cr = c.cruise.tas, c.cruise_fuel_flow
    time_error = 0.0
    t_cr = c.cruise_time
    if t_req is not None and abs(c.time - t_req) > 1e-3:
        # an end of the window: the last seconds by the cruise speed on its altitude
        t_cr_need = t_req - c.climb_time - c.descent_time
        at = None
        if c.cruise_distance > 0.0 and t_cr_need > 0.0:
            gs_need = c.cruise_distance / t_cr_need
            at = _row_at(g, c.cruise.index[0], gs_need)
        if at is not None:
            tas_cr, ff_cr = at
            t_cr = t_cr_need
        else:
            time_error = c.time - t_req
    f_cr = ff_cr * t_cr
    dist = np.concatenate(([0.0], np.cumsum(dx_c)))
    tt = np.concatenate(([0.0], np.cumsum(dt_c)))
    burnt = np.concatenate(([0.0], np.cumsum(df_c)))
    alt = np.concatenate(([p.initial_altitude], cl.altitude[ic]))
    tas = np.concatenate(([p.initial_tas], cl.tas[ic]))
    phase = np.zeros(alt.size)
    # cruise: two points; without cruise (climb and descent fill the range) they sit at the
    # top of climb, where the flight turns, not at eq. 10's optimum it never reached
    h_cr = c.cruise.altitude
    if c.cruise_distance <= 0.0 and t_cr <= 0.0:
        h_cr, tas_cr = float(alt[-1]), float(tas[-1])
    x_toc, t_toc, b_toc = dist[-1], tt[-1], burnt[-1]
    x_tod, t_tod, b_tod = x_toc + c.cruise_distance, t_toc + t_cr, b_toc + f_cr
    dist = np.concatenate((dist, [x_toc, x_tod], x_tod + np.cumsum(dx_d)))
    tt = np.concatenate((tt, [t_toc, t_tod], t_tod + np.cumsum(dt_d)))
    burnt = np.concatenate((burnt, [b_toc, b_tod], b_tod + np.cumsum(df_d)))
    alt = np.concatenate((alt, [h_cr] * 2, de.altitude[idd]))
    tas = np.concatenate((tas, [tas_cr] * 2, de.tas[idd]))
    phase = np.concatenate((phase, [1.0, 1.0], np.full(idd.size, 2.0)))
    dist[-1], alt[-1], tas[-1] = p.range, p.final_altitude, p.final_tas
    fuel = float(c.climb_fuel + f_cr + c.descent_fuel)
    return MinFuelProfile(
        lambda_t=c.lambda_t,
        lambda_x=c.lambda_x,
        fuel=fuel,
        time=float(tt[-1]),
        climb_fuel=c.climb_fuel,
        cruise_fuel=f_cr,
        descent_fuel=c.descent_fuel,
        climb_time=c.climb_time,
        cruise_time=t_cr,
        descent_time=c.descent_time,
        top_of_climb=float(x_toc),
        top_of_descent=float(x_tod),
        cruise_altitude=h_cr,
        cruise_tas=float(tas_cr),
        cruise_mach=float(tas_cr * tas_to_mach_inv(h_cr) ** -1),
        window=window,
        time_error=time_error,
        distance=dist,
        t=tt,
        altitude=alt,
        tas=tas,
        mach=tas / tas_to_mach_inv(alt),
        mass=p.mass - burnt,
        phase=phase,
    )
