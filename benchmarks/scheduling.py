"""Scheduling benchmark: OR-Library airland1-13 (FCFS / CPS / optimal vs. reference) and the
live-scheduler timings of issue 7 (FCFS+blocking 200 flights, CPS k=2 100 flights, reschedule
after one ETA update with 100 flights). Data from tests/data/airland/ (copied, see PROVENANCE).

Usage: python benchmarks/scheduling.py [--instances 1-13] [--runways 1,2] [--limit-large 60]
"""

from __future__ import annotations

import argparse
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from planner.scheduling.cps import cps, fcfs  # noqa: E402
from planner.scheduling.live import LiveFlight, default_window, reschedule  # noqa: E402
from planner.scheduling.orlib import read_airland  # noqa: E402
from planner.scheduling.problem import make_problem  # noqa: E402
from planner.scheduling.separation import ICAO_CATEGORIES, SeparationRules  # noqa: E402
from planner.scheduling.solve import solve  # noqa: E402
from planner.units import KT, NM  # noqa: E402

DATA = ROOT / "tests" / "data" / "airland"
# tests/data/airland/KNOWN_OPTIMA.md: proven optima (1-8, Beasley et al. 2000) and the
# MR_README m=1 / m=2 columns (9-13: not certified; m=1 is the upper bound, m=2 is a
# heuristic best-known value)
REFERENCE = {
    1: (700, 90),
    2: (1480, 210),
    3: (820, 60),
    4: (2520, 640),
    5: (3100, 650),
    6: (24442, 554),
    7: (1550, 0),
    8: (1950, 135),
    9: (5611.70, 444.10),
    10: (12821.12, 1143.70),
    11: (12654.18, 1330.91),
    12: (16629.10, 1695.62),
    13: (39516.34, 3943.85),
}


def best_of(fn, repeat=5):
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def traffic(n, seed=0, mean_gap=75.0):
    rng = np.random.default_rng(seed)
    t0 = 1.7e9
    feeder = t0 + np.cumsum(rng.exponential(mean_gap, n))
    out = []
    for i in range(n):
        up, fin = rng.uniform(500, 900), rng.uniform(150, 250)
        g_lo, g_hi, f_lo, f_hi = default_window(feeder[i], feeder[i] + up, feeder[i] + up + fin)
        out.append(
            LiveFlight(
                f"F{i:03d}",
                0,
                str(rng.choice(ICAO_CATEGORIES[1:])),
                float(feeder[i]),
                float(feeder[i] + up),
                float(feeder[i] + up + fin),
                g_lo,
                g_hi,
                f_lo,
                f_hi,
                float(rng.uniform(125, 145) * KT),
                float(200 * KT),
                40 * NM,
                10 * NM,
            )
        )
    return out


def orlib_table(instances, runways, limit_small, limit_large):
    """One row per instance and runway count; a markdown table at the end."""
    rows = []
    print(
        "instance runways fcfs cps(k=2) optimal proven gap reference within_ref wall_s cpu_s",
        flush=True,
    )
    for k in instances:
        inst = read_airland(DATA / f"airland{k}.txt")
        for r in runways:
            p = inst.with_runways(r)
            f, c = fcfs(p), cps(p, 2)
            w0, c0 = time.perf_counter(), time.process_time()
            o = solve(p, "optimal", time_limit=limit_small if k <= 8 else limit_large)
            wall, cpu = time.perf_counter() - w0, time.process_time() - c0
            ref = REFERENCE[k][r - 1] if r <= 2 else float("nan")
            ok = bool(o.feasible and o.cost <= ref + 1e-6)
            gap = "-" if o.gap is None else f"{o.gap:.3f}"
            print(
                f"airland{k} {r} {f.cost:.2f} {c.cost:.2f} {o.cost:.2f} {o.optimal} {gap} "
                f"{ref} {ok} {wall:.2f} {cpu:.2f}",
                flush=True,
            )
            print(f"airland{k}_r{r}_optimal_cost: {o.cost:.2f} cost")
            print(f"airland{k}_r{r}_optimal_time: {wall:.2f} s")
            print(f"airland{k}_r{r}_within_reference: {ok}")
            rows.append((k, r, f.cost, c.cost, o.cost, o.optimal, gap, ref, ok, wall, cpu))
    print()
    print(
        "| instance | R | FCFS | CPS k=2 | optimal / best | proven | gap | reference | <= ref "
        "| wall [s] | CPU [s] |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for k, r, fc, cc, oc, pr, gap, ref, ok, wall, cpu in rows:
        print(
            f"| airland{k} | {r} | {fc:.2f} | {cc:.2f} | {oc:.2f} | {'yes' if pr else 'no'} "
            f"| {gap} | {ref} | {'yes' if ok else 'NO'} | {wall:.2f} | {cpu:.2f} |"
        )


def live_timings():
    rules = SeparationRules()
    f200 = traffic(200)
    t = best_of(lambda: reschedule(f200, rules, now=0.0, freeze_horizon=0.0))
    print(f"fcfs_blocking_200_flights: {t * 1000:.2f} ms")
    # CPS k=2, 100 flights with wake separations from the same traffic
    f100 = traffic(100, seed=1)
    from planner.scheduling.live import to_arrivals

    a = to_arrivals(f100, rules)
    p = make_problem(a.runway_earliest, a.eta_runway, a.eta_runway + 3600.0, a.runway_separation)
    t = best_of(lambda: cps(p, 2))
    print(f"cps_k2_100_flights: {t * 1000:.2f} ms")
    t = best_of(lambda: cps(p, 2, retime=False))
    print(f"cps_k2_100_flights_without_lp_retiming: {t * 1000:.2f} ms")
    now = f100[0].eta_feeder + 600.0
    first = reschedule(f100, rules, now=now, freeze_horizon=1200.0)
    moved = list(f100)
    moved[60] = replace(
        moved[60],
        eta_feeder=moved[60].eta_feeder + 30.0,
        eta_gate=moved[60].eta_gate + 30.0,
        eta_runway=moved[60].eta_runway + 30.0,
        gate_earliest=moved[60].gate_earliest + 30.0,
        gate_latest=moved[60].gate_latest + 30.0,
    )
    t = best_of(lambda: reschedule(moved, rules, now=now, freeze_horizon=1200.0, previous=first))
    print(f"reschedule_after_eta_update_100_flights: {t * 1000:.2f} ms")


def parse_range(s):
    out = []
    for part in s.split(","):
        if "-" in part:
            a, b = part.split("-")
            out.extend(range(int(a), int(b) + 1))
        else:
            out.append(int(part))
    return out


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--instances", default="1-13")
    ap.add_argument("--runways", default="1,2")
    ap.add_argument("--limit-small", type=float, default=10.0)
    ap.add_argument("--limit-large", type=float, default=60.0)
    ap.add_argument("--skip-orlib", action="store_true")
    args = ap.parse_args(argv)
    live_timings()
    if not args.skip_orlib:
        orlib_table(
            parse_range(args.instances),
            parse_range(args.runways),
            args.limit_small,
            args.limit_large,
        )


if __name__ == "__main__":
    main()
