"""Minimum fuel within a given time: planner.fuel against openap-top (issue 15, acceptance 2).

openap-top (TU Delft, CasADi + IPOPT direct collocation on openap's models) solves a whole
flight (100 ft to 100 ft) for an objective. Each case here is the same minimum-fuel problem
for both: type, mass (openap-top's 0.83 MTOW), range, a required flight time and a uniform
wind. The required time is a factor of our own free-time optimum's (our window runs from the
fastest flight, ~0.87 of it, to maximum endurance); openap-top gets it as its final time,
pinned by its final-state bounds (:class:`_TimedFlight`), and minimises fuel. A uniform wind is
given to openap-top as a constant-field object with its ``calc_u``/``calc_v`` interface (its
``PolyWind`` fits a regression whose intercept it then leaves out, so a uniform field would
vanish).

Three differences of the reference are measured, not tuned away:

- openap-top's aircraft flies Mach as a control: its fuel flow is openap's
  ``FuelFlow.enroute(..., acc=0)`` and its thrust bound ``(T_max - D) V >= m g h'``, so its
  kinetic energy is free (an energy-state model pays it: GD eq. 2 counts it in E). Re-costed
  per interval with the thrust ``T = D + m g dE/dt / V``, E = h + V^2/2g from its node states,
  its climb needs up to 1.3 T_max (``intervals_over_max_thrust``, ``peak_thrust_ratio``).
- Its thrust has no lower bound: in the descent it goes below idle (to zero and below, the
  fuel law floored at 3 % of the maximum), i.e. free drag devices; ours descends at idle or
  more (GD §3; openap's ``descent_idle``).
- Its collocation grid: 20 intervals at 500 km (one per 50 km, at least 20). ``--convergence``
  solves the 500 km cases again on twice as many.

Each case is therefore solved twice by openap-top: as published, and energy-consistent
(:func:`_energy_consistent`: its own NLP with the acceleration paid and the thrust held above
idle), the second being the same physics as ours. openap-top chooses its first and last Mach
(0.1-0.3 at 100 ft; its controls are constant over an interval, so pinning them would hold a
whole 140 s interval at that speed); we are then solved again from its start speed to its
end speed (no slower than our CAS floor), at the same required time. Fuel is openap-top's
objective at its solution (its collocation quadrature of the fuel flow, plus the
acceleration's fuel when paid).

Needs the ``bench`` extra (``pip install -e '.[bench]'``: openap-top, casadi). Prints
``name: value unit`` lines, one block per case, then the medians; ``--json PATH`` also writes
the cases.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import statistics
import time
import warnings
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

import numpy as np
import openap
from pyproj import Geod

from planner.atmosphere import cas_to_tas
from planner.fuel.model import energy_model
from planner.fuel.optimum import MinFuelProblem, default_limits, solve
from planner.fuel.wind import RouteWind
from planner.units import FT, G0, KT

_GEOD = Geod(ellps="WGS84")
MASS_FRACTION = 0.83  # of MTOW, openap-top's m0
END_ALTITUDE = 100.0 * FT  # openap-top's h_min, where it starts and ends


@dataclass(frozen=True)
class Case:
    actype: str
    range_km: float
    time_factor: float  # required time / our free-time optimum's
    wind_u: float  # uniform wind towards the east [m/s]; the route flies east


CASES = [
    Case("A320", 500, 0.95, 0.0),
    Case("A320", 500, 1.0, 0.0),
    Case("A320", 500, 1.08, 0.0),
    Case("A320", 1000, 0.95, 0.0),
    Case("A320", 1000, 1.0, 20.0),
    Case("A320", 1500, 1.05, -20.0),
    Case("B738", 500, 1.0, 0.0),
    Case("B738", 500, 1.08, -20.0),
    Case("B738", 1000, 0.95, 0.0),
    Case("B738", 1000, 1.05, 20.0),
    Case("B738", 1500, 1.0, 0.0),
    Case("B738", 1500, 0.95, 0.0),
]


class _ConstantWind:
    """openap-top's wind interface (``calc_u``/``calc_v`` of x, y, h, ts) for a uniform wind."""

    def __init__(self, u: float, v: float) -> None:
        self.u, self.v = u, v

    def calc_u(self, x: Any, y: Any, h: Any, ts: Any) -> Any:
        return self.u + 0.0 * h

    def calc_v(self, x: Any, y: Any, h: Any, ts: Any) -> Any:
        return self.v + 0.0 * h


def _timed_flight_class() -> Any:
    from openap import top  # the bench extra

    class _TimedFlight(top.CompleteFlight):  # type: ignore[misc]
        """openap-top's complete flight with its final time pinned to ``required_time`` and its
        first and last Mach to ``end_mach``."""

        required_time: float = 0.0

        def init_conditions(self, **kwargs: Any) -> None:
            super().init_conditions(**kwargs)
            self.x_f_lb[4] = self.x_f_ub[4] = self.required_time

    return _TimedFlight


def _problem(c: Case, tas0: float = 0.0, tasf: float = 0.0) -> MinFuelProblem:
    """The case for planner.fuel, starting at ``tas0`` and ending at ``tasf`` [m/s] at 100 ft,
    no slower than our CAS floor (the programmes fly no slower)."""
    m = energy_model(c.actype)
    mtow = float(openap.prop.aircraft(c.actype)["mtow"])
    floor = float(cas_to_tas(m.cas_min, END_ALTITUDE))
    return MinFuelProblem(
        m,
        MASS_FRACTION * mtow,
        c.range_km * 1000.0,
        default_limits(m),
        RouteWind.uniform(along=c.wind_u),
        initial_altitude=END_ALTITUDE,
        initial_tas=max(tas0, floor),
        final_altitude=END_ALTITUDE,
        final_tas=max(tasf, floor),
    )


def required_time(c: Case) -> tuple[float, float, tuple[float, float]]:
    """The case's required time [s]: its factor of our free-time optimum's (from the CAS floor
    to the CAS floor), with that optimum's time and our window."""
    free = solve(_problem(c))
    return c.time_factor * free.time, free.time, free.window


def run_ours(c: Case, t_req: float, ref: dict[str, Any], repeat: int = 5) -> dict[str, Any]:
    """planner.fuel at ``t_req`` from openap-top's (``ref``) start speed to its end speed."""
    p = _problem(c, ref["tas0"], ref["tasf"])
    r = solve(p, required_time=t_req)
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        solve(p, required_time=t_req)
        times.append(time.perf_counter() - t0)
    return {
        "elapsed_s": statistics.median(times),
        "fuel_kg": r.fuel,
        "time_s": r.time,
        "lambda_t": r.lambda_t,
        "max_alt_ft": float(np.max(r.altitude)) / FT,
        "tas0": p.initial_tas,
        "tasf": p.final_tas,
    }


@contextlib.contextmanager
def _energy_consistent(opt: Any) -> Iterator[None]:
    """Within the block, openap-top's NLP pays its kinetic energy and keeps thrust >= idle.

    openap-top builds its NLP and calls ``casadi.nlpsol`` inside one method; we intercept that
    call, find its node states ``X_k`` and interval controls ``U_k`` by name, and add per
    interval ``k`` (speed ``V_k`` = its Mach at node ``k``, ``a_k = (V_{k+1} - V_k) / dt`` with
    the next interval's Mach at node ``k+1``): the thrust bound
    ``(T_max - D) V_k - m g vs_k - m V_k a_k >= 0``, the idle bound
    ``D + m g sin(gamma_k) + m a_k >= T_idle`` (openap's ``descent_idle``, ours: openap-top's
    thrust otherwise goes to zero in the descent, its fuel law floored at 3 %) and, to the
    objective, ``[enroute(acc=a_k) - enroute(acc=0)] dt``. The mass state keeps openap-top's
    own fuel flow (a few tens of kg: a second-order change of the drag).
    """
    import casadi as ca
    import openap.casadi as oc
    from openap.aero import fpm, ft, kts

    real = ca.nlpsol

    def nlpsol(name: str, plugin: str, nlp: dict[str, Any], opts: dict[str, Any]) -> Any:
        syms = {x.name(): x for x in ca.symvar(nlp["x"])}
        n = int(opt.nodes)
        xs = [syms["X0"]] + [syms[f"X_{k}"] for k in range(1, n + 1)]
        us = [syms[f"U_{k}"] for k in range(n)]
        dt = syms["ts_final"] / n
        g, extra = [], 0
        for k in range(n):
            h, m, mach, vs = xs[k][2], xs[k][3], us[k][0], us[k][1]
            v = oc.aero.mach2tas(mach, h)
            v1 = oc.aero.mach2tas(us[k + 1][0] if k + 1 < n else mach, xs[k + 1][2])
            acc = (v1 - v) / dt
            tmax = opt.thrust.cruise(v / kts, h / ft)
            drag = opt.drag.clean(m, v / kts, h / ft)
            g.append((tmax - drag) * v - m * oc.aero.g0 * vs - m * v * acc)
            # and no lower than idle: descending steeper takes drag devices, not less thrust
            gamma = ca.arctan2(vs, v)
            thrust = drag + m * oc.aero.g0 * ca.sin(gamma) + m * acc
            g.append(thrust - opt.thrust.descent_idle(v / kts, h / ft))
            ff = opt.fuelflow.enroute
            extra = (
                extra
                + (ff(m, v / kts, h / ft, vs / fpm, acc=acc) - ff(m, v / kts, h / ft, vs / fpm))
                * dt
            )
        solver = real(name, plugin, dict(nlp, f=nlp["f"] + extra, g=ca.vertcat(nlp["g"], *g)), opts)

        class _Solver:
            def __call__(self, **kw: Any) -> Any:
                kw["lbg"] = np.concatenate([kw["lbg"], np.zeros(2 * n)])
                kw["ubg"] = np.concatenate([kw["ubg"], np.full(2 * n, np.inf)])
                return solver(**kw)

            def stats(self) -> Any:
                return solver.stats()

        return _Solver()

    ca.nlpsol = nlpsol
    try:
        yield
    finally:
        ca.nlpsol = real


def run_openap_top(
    c: Case, required_time: float, nodes: int | None = None, consistent: bool = False
) -> dict[str, Any]:
    """openap-top's minimum fuel for the case at ``required_time`` [s]."""
    lat0, lon0 = 50.0, 5.0
    lon1, lat1, _ = _GEOD.fwd(lon0, lat0, 90.0, c.range_km * 1000.0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        opt = _timed_flight_class()(c.actype, (lat0, lon0), (lat1, lon1), m0=MASS_FRACTION)
        opt.required_time = float(required_time)
        if nodes is not None:
            opt.setup(nodes=nodes, max_nodes=max(nodes, 120))
        if c.wind_u:
            opt.wind = _ConstantWind(c.wind_u, 0.0)
        hook = _energy_consistent(opt) if consistent else contextlib.nullcontext()
        t0 = time.perf_counter()
        with hook:
            df = opt.trajectory(objective="fuel", return_failed=True)
        elapsed = time.perf_counter() - t0
    stats = opt.solver.stats()
    _, over, peak = _acceleration_cost(c.actype, df)
    return {
        "elapsed_s": elapsed,
        "success": bool(stats["success"]),
        "status": str(stats.get("return_status")),
        "nodes": int(opt.nodes),
        "fuel_kg": float(opt.solution["f"]),
        "mass_fuel_kg": float(df.mass.iloc[0] - df.mass.iloc[-1]),
        "intervals_over_max_thrust": over,
        "intervals": len(df) - 1,
        "peak_thrust_ratio": peak,
        "time_s": float(df.ts.iloc[-1]),
        "range_m": float(opt.range),
        "max_alt_ft": float(df.altitude.max()),
        "mass_kg": float(df.mass.iloc[0]),
        "tas0": float(df.tas.iloc[0]) * KT,
        "tasf": float(df.tas.iloc[-1]) * KT,
    }


def _acceleration_cost(actype: str, df: Any) -> tuple[float, int, float]:
    """Fuel [kg] openap-top's solution would add by paying its kinetic energy, the number of
    its intervals whose thrust would then exceed the maximum, and the peak T/T_max.

    Per interval between nodes (its controls are constant on each): the drag at the mean
    state, the thrust with and without the kinetic-energy rate, openap's fuel law on both.
    """
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        drag = openap.Drag(actype, wave_drag=True, use_synonym=True)
        thrust = openap.Thrust(actype, use_synonym=True)
        ff = openap.FuelFlow(actype, use_synonym=True)
    t = df.ts.to_numpy()
    h = df.h.to_numpy()
    v = df.tas.to_numpy() * KT
    m = df.mass.to_numpy()
    dt = np.diff(t)
    vm = 0.5 * (v[1:] + v[:-1])
    hm = 0.5 * (h[1:] + h[:-1])
    d = drag.clean(m[:-1], vm / KT, hm / FT)
    dh = np.diff(h)
    dke = np.diff(v * v) / (2.0 * G0)
    t_no = d + m[:-1] * G0 * dh / (dt * vm)
    t_ke = t_no + m[:-1] * G0 * dke / (dt * vm)
    extra = float(np.sum((ff.at_thrust(t_ke) - ff.at_thrust(t_no)) * dt))
    ratio = t_ke / thrust.cruise(vm / KT, hm / FT)
    return extra, int(np.sum(ratio > 1.0)), float(np.max(ratio))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--json", default=None, help="write the cases to this file")
    ap.add_argument("--cases", type=int, default=len(CASES), help="run the first N cases")
    ap.add_argument("--skip", type=int, default=0, help="skip the first N cases")
    ap.add_argument(
        "--convergence", action="store_true", help="500 km cases again on twice the nodes"
    )
    args = ap.parse_args()
    rows = []
    for i, c in enumerate(CASES[: args.cases]):
        if i < args.skip:
            continue
        t_req, t_free, window = required_time(c)
        ref = run_openap_top(c, t_req)
        cons = run_openap_top(c, t_req, consistent=True)
        ours = run_ours(c, t_req, ref)
        ours_c = run_ours(c, t_req, cons, repeat=1)
        d = 100.0 * (ours["fuel_kg"] / ref["fuel_kg"] - 1.0)
        d_c = 100.0 * (ours_c["fuel_kg"] / cons["fuel_kg"] - 1.0)
        row = {
            "case": c.__dict__,
            "required_time_s": t_req,
            "openap_top": ref,
            "openap_top_energy_consistent": cons,
            "ours": ours,
            "ours_energy_consistent": ours_c,
            "fuel_diff_pct": d,
            "fuel_diff_energy_consistent_pct": d_c,
        }
        tag = f"case{i:02d}.{c.actype}.{c.range_km:.0f}km.t{c.time_factor:.2f}.wind{c.wind_u:+.0f}"
        print(f"{tag}.required_time: {t_req:.0f} s (our free optimum {t_free:.0f} s, window "
              f"{window[0]:.0f}..{window[1]:.0f} s)")  # fmt: skip
        for name, r, o in (("", ref, ours), ("energy_consistent.", cons, ours_c)):
            print(f"{tag}.{name}openap_top.fuel: {r['fuel_kg']:.1f} kg ({r['status']}, "
                  f"{r['nodes']} nodes, time {r['time_s']:.0f} s, max {r['max_alt_ft']:.0f} ft, "
                  f"Mach {r['tas0'] / 340.3:.2f}..{r['tasf'] / 340.3:.2f} at the ends; "
                  f"{r['intervals_over_max_thrust']}/{r['intervals']} intervals over the "
                  f"maximum thrust with the acceleration paid, peak "
                  f"{r['peak_thrust_ratio']:.2f})")  # fmt: skip
            print(f"{tag}.{name}ours.fuel: {o['fuel_kg']:.1f} kg (lambda_t {o['lambda_t']:.4f} "
                  f"kg/s, time {o['time_s']:.0f} s, max {o['max_alt_ft']:.0f} ft)")  # fmt: skip
        print(f"{tag}.fuel_diff: {d:+.2f} %")
        print(f"{tag}.fuel_diff_energy_consistent: {d_c:+.2f} %")
        print(f"{tag}.elapsed: openap-top {ref['elapsed_s']:.2f} s, ours "
              f"{ours['elapsed_s'] * 1e3:.1f} ms")  # fmt: skip
        if args.convergence and c.range_km <= 500:
            for cons_ in (False, True):
                fine = run_openap_top(c, t_req, nodes=2 * ref["nodes"], consistent=cons_)
                o = run_ours(c, t_req, fine, repeat=1)
                name = "energy_consistent." if cons_ else ""
                row[f"openap_top_{'energy_consistent_' if cons_ else ''}fine"] = fine
                dd = 100 * (o["fuel_kg"] / fine["fuel_kg"] - 1)
                print(f"{tag}.{name}openap_top_{fine['nodes']}_nodes.fuel: "
                      f"{fine['fuel_kg']:.1f} kg ({fine['status']}; ours from its end speeds "
                      f"{o['fuel_kg']:.1f} kg, {dd:+.2f} %)")  # fmt: skip
        rows.append(row)
    diffs = [abs(r["fuel_diff_pct"]) for r in rows]
    paid = [abs(r["fuel_diff_energy_consistent_pct"]) for r in rows]
    t_ref = statistics.median(r["openap_top"]["elapsed_s"] for r in rows)
    t_ours = statistics.median(r["ours"]["elapsed_s"] for r in rows)
    print(f"fuel_anchor.cases: {len(rows)}")
    print(f"fuel_anchor.max_abs_fuel_diff: {max(diffs):.2f} %")
    print(f"fuel_anchor.median_abs_fuel_diff: {statistics.median(diffs):.2f} %")
    print(f"fuel_anchor.within_2pct: {sum(d <= 2.0 for d in diffs)}/{len(rows)}")
    print(f"fuel_anchor.max_abs_fuel_diff_energy_consistent: {max(paid):.2f} %")
    print(f"fuel_anchor.median_abs_fuel_diff_energy_consistent: {statistics.median(paid):.2f} %")
    print(f"fuel_anchor.within_2pct_energy_consistent: {sum(d <= 2.0 for d in paid)}/{len(rows)}")
    print(f"fuel_anchor.median_elapsed.openap_top: {t_ref:.2f} s")
    print(f"fuel_anchor.median_elapsed.ours: {t_ours * 1e3:.1f} ms")
    print(f"fuel_anchor.speedup_median: {t_ref / t_ours:.0f} x")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(rows, fh, indent=1, default=lambda o: list(o) if isinstance(o, tuple) else o)


if __name__ == "__main__":
    main()
