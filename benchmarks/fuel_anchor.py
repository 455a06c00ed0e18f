"""Minimum fuel within a given time: planner.fuel against openap-top (issue 15, acceptance 2).

openap-top (TU Delft, CasADi + IPOPT direct collocation on openap's models) solves a whole
flight (100 ft to 100 ft) for an objective. It has no required-time constraint, so we give it
ours as a price: the objective ``fuel + lambda * t`` with a time price ``lambda`` [kg/s]
(lambda = 0: free time). Its optimum then is the minimum-fuel flight for the time it found
(Lagrangian duality), and we ask planner.fuel for that same required time, range, mass,
boundary speeds and wind, and compare the fuel. A uniform wind is given to openap-top as a
constant-field object with its ``calc_u``/``calc_v`` interface (its ``PolyWind`` fits a
regression whose intercept it then leaves out, so a uniform field would vanish).

Needs the ``bench`` extra (``pip install -e '.[bench]'``: openap-top, casadi). Prints
``name: value unit`` lines, one block per case, then the medians; ``--json PATH`` also writes
the cases.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
import warnings
from dataclasses import dataclass
from typing import Any

from pyproj import Geod

from planner.atmosphere import cas_to_tas
from planner.errors import InfeasibleTimeError
from planner.fuel.model import energy_model
from planner.fuel.optimum import MinFuelProblem, default_limits, solve
from planner.fuel.wind import RouteWind

_GEOD = Geod(ellps="WGS84")


@dataclass(frozen=True)
class Case:
    actype: str
    range_km: float
    lambda_t: float  # openap-top's time price [kg/s]
    wind_u: float  # uniform wind towards the east [m/s]; the route flies east
    mass_frac: float = 0.83  # of MTOW


CASES = [
    Case("A320", 500, 0.0, 0.0),
    Case("A320", 1000, 0.0, 0.0),
    Case("A320", 1000, 0.5, 0.0),
    Case("A320", 1000, -0.3, 0.0),
    Case("A320", 1500, 0.0, 0.0),
    Case("A320", 1000, 0.0, 20.0),
    Case("A320", 1000, 0.3, -20.0),
    Case("B738", 500, 0.5, 0.0),
    Case("B738", 1000, 0.0, 0.0),
    Case("B738", 1500, -0.3, 0.0),
    Case("B738", 1000, 0.0, 20.0),
    Case("B738", 1500, 0.5, -20.0),
]


class _ConstantWind:
    """openap-top's wind interface (``calc_u``/``calc_v`` of x, y, h, ts) for a uniform wind."""

    def __init__(self, u: float, v: float) -> None:
        self.u, self.v = u, v

    def calc_u(self, x: Any, y: Any, h: Any, ts: Any) -> Any:
        return self.u + 0.0 * h

    def calc_v(self, x: Any, y: Any, h: Any, ts: Any) -> Any:
        return self.v + 0.0 * h


def run_openap_top(c: Case) -> dict[str, Any]:
    """openap-top's optimum of ``fuel + lambda t`` for the case."""
    from openap import top  # the bench extra

    lat0, lon0 = 50.0, 5.0
    lon1, lat1, _ = _GEOD.fwd(lon0, lat0, 90.0, c.range_km * 1000.0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        opt = top.CompleteFlight(c.actype, (lat0, lon0), (lat1, lon1), m0=c.mass_frac)
        if c.wind_u:
            opt.wind = _ConstantWind(c.wind_u, 0.0)

        def objective(x: Any, u: Any, dt: Any, **kw: Any) -> Any:
            return opt.obj_fuel(x, u, dt, **kw) + c.lambda_t * dt

        t0 = time.perf_counter()
        df = opt.trajectory(objective=objective, return_failed=True)
        elapsed = time.perf_counter() - t0
    ok = bool(opt.solver.stats()["success"])
    return {
        "elapsed_s": elapsed,
        "success": ok,
        "fuel_kg": float(df.mass.iloc[0] - df.mass.iloc[-1]),
        "time_s": float(df.ts.iloc[-1]),
        "range_m": float(opt.range),
        "mass_kg": float(df.mass.iloc[0]),
        "tas0": float(df.tas.iloc[0]) * 1852 / 3600,
        "tasf": float(df.tas.iloc[-1]) * 1852 / 3600,
        "h0": float(df.h.iloc[0]),
        "hf": float(df.h.iloc[-1]),
        "max_alt_ft": float(df.altitude.max()),
        "cruise_mach": float(df.mach.iloc[len(df) // 2]),
    }


def run_ours(c: Case, ref: dict[str, Any], repeat: int = 5) -> dict[str, Any]:
    """planner.fuel for openap-top's time, range, mass, boundary states and wind."""
    m = energy_model(c.actype)
    # our programmes fly no slower than the CAS floor (openap-top starts and ends at Mach
    # 0.1-0.3 at 100 ft): the end speeds are raised to it, a few kg of kinetic energy
    floor0 = float(cas_to_tas(m.cas_min, ref["h0"]))
    floorf = float(cas_to_tas(m.cas_min, ref["hf"]))
    p = MinFuelProblem(
        m,
        ref["mass_kg"],
        ref["range_m"],
        default_limits(m),
        RouteWind.uniform(along=c.wind_u),
        initial_altitude=ref["h0"],
        initial_tas=max(ref["tas0"], floor0),
        final_altitude=ref["hf"],
        final_tas=max(ref["tasf"], floorf),
    )
    t_req = ref["time_s"]
    try:
        r = solve(p, required_time=t_req)
    except InfeasibleTimeError as e:
        # openap-top flew faster (or slower) than our window: compare at its nearer end
        w = e.extra["window"]
        t_req = min(max(t_req, w["earliest_s"]), w["latest_s"])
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
        "cruise_alt_ft": r.cruise_altitude / 0.3048,
        "cruise_mach": r.cruise_mach,
        "window_s": r.window,
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--json", default=None, help="write the cases to this file")
    ap.add_argument("--cases", type=int, default=len(CASES), help="run the first N cases")
    ap.add_argument("--skip", type=int, default=0, help="skip the first N cases")
    args = ap.parse_args()
    rows = []
    for i, c in enumerate(CASES[: args.cases]):
        if i < args.skip:
            continue
        ref = run_openap_top(c)
        ours = run_ours(c, ref)
        d = 100.0 * (ours["fuel_kg"] / ref["fuel_kg"] - 1.0)
        rows.append({"case": c.__dict__, "openap_top": ref, "ours": ours, "fuel_diff_pct": d})
        tag = f"case{i:02d}.{c.actype}.{c.range_km:.0f}km.lam{c.lambda_t:+.1f}.wind{c.wind_u:+.0f}"
        print(f"{tag}.openap_top.fuel: {ref['fuel_kg']:.1f} kg (success {ref['success']})")
        print(f"{tag}.openap_top.time: {ref['time_s']:.0f} s")
        print(f"{tag}.openap_top.max_alt: {ref['max_alt_ft']:.0f} ft")
        print(f"{tag}.ours.fuel: {ours['fuel_kg']:.1f} kg (lambda_t {ours['lambda_t']:.4f} kg/s)")
        print(f"{tag}.ours.time: {ours['time_s']:.0f} s (window {ours['window_s'][0]:.0f}.."
              f"{ours['window_s'][1]:.0f} s)")  # fmt: skip
        print(f"{tag}.ours.cruise: {ours['cruise_alt_ft']:.0f} ft M{ours['cruise_mach']:.3f}")
        print(f"{tag}.fuel_diff: {d:+.2f} %")
        print(f"{tag}.elapsed: openap-top {ref['elapsed_s']:.2f} s, ours "
              f"{ours['elapsed_s'] * 1e3:.1f} ms")  # fmt: skip
    diffs = [abs(r["fuel_diff_pct"]) for r in rows]
    t_ref = statistics.median(r["openap_top"]["elapsed_s"] for r in rows)
    t_ours = statistics.median(r["ours"]["elapsed_s"] for r in rows)
    print(f"fuel_anchor.cases: {len(rows)}")
    print(f"fuel_anchor.max_abs_fuel_diff: {max(diffs):.2f} %")
    print(f"fuel_anchor.median_abs_fuel_diff: {statistics.median(diffs):.2f} %")
    print(f"fuel_anchor.within_2pct: {sum(d <= 2.0 for d in diffs)}/{len(rows)}")
    print(f"fuel_anchor.median_elapsed.openap_top: {t_ref:.2f} s")
    print(f"fuel_anchor.median_elapsed.ours: {t_ours * 1e3:.1f} ms")
    print(f"fuel_anchor.speedup_median: {t_ref / t_ours:.0f} x")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(rows, fh, indent=1, default=lambda o: list(o) if isinstance(o, tuple) else o)


if __name__ == "__main__":
    main()
