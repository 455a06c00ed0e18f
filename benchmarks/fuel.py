"""planner.fuel figures (issue 15): GD Table 1 shape, speed, and fuel-priced absorption.

1. GD Table 1 shape (acceptance 1): an A320 at 65 t over 1000 km, no wind. The energy-state
   optimum (EA) and GD §3's sub-optimal law (SO) flown on a point mass, first without a
   time constraint (lambda_t = 0 for both, GD Fig. 1), then for a required time 76/78.5 of
   the free one (GD's ratio: 76 min against 78.5); each with its own lambda_t.
2. Speed (acceptance 5): one min-fuel profile (median of 20); the fuel curves of one type
   (what a type first seen on the write path costs once), the start-up warm-up
   (app.services.fuel_advice, a background thread) and advisories for 50 flights with the
   curves ready and with every type unseen.
3. Fuel-priced absorption (acceptance 4): the ESGG demo schedule (the service, real demo
   bundle) and 200 random arrivals at one runway: advised vs the current rule vs all
   holding, per flight and in total, beside the published ESGG anchor (Smetanova et al.,
   OpenSky Symposium 2024: 90 arrivals, "Fuel = 8281.11"; benchmarks/fuel_day.py replays
   that day itself).

Prints ``name: value unit`` lines. The machine is shared by other jobs: times are wall-clock
medians, read them as orders of magnitude.
"""

from __future__ import annotations

import statistics
import tempfile
import time
from pathlib import Path

import numpy as np

from app.services.fuel_advice import COMMON_TYPES, warm_up
from benchmarks.fuel_day import anchor
from planner.fuel import absorption
from planner.fuel.absorption import ArrivalSetting, advise
from planner.fuel.model import energy_model
from planner.fuel.optimum import MinFuelProblem, default_limits, solve
from planner.fuel.suboptimal import calibrated_offset, fly, fly_to_time
from planner.scheduling.live import LiveFlight, default_window, reschedule
from planner.scheduling.separation import SeparationRules, wake_category
from planner.units import FT, KT, NM


def table1() -> None:
    m = energy_model("A320")
    p = MinFuelProblem(m, 65000.0, 1000e3, default_limits(m))
    ea = solve(p)
    off = calibrated_offset(p, 0.0)
    so = fly(p, 0.0, descent_offset=off)
    print(f"table1.free.ea.fuel: {ea.fuel:.1f} kg")
    print(f"table1.free.ea.time: {ea.time / 60:.2f} min")
    print(f"table1.free.so.fuel: {so.fuel:.1f} kg")
    print(f"table1.free.so.time: {so.time / 60:.2f} min")
    print(f"table1.free.so_vs_ea: {100 * (so.fuel / ea.fuel - 1):+.2f} %")
    t_req = ea.time * 76.0 / 78.5
    ea2 = solve(p, required_time=t_req)
    so2 = fly_to_time(p, t_req, ea2.lambda_t)
    print(f"table1.timed.required_time: {t_req / 60:.2f} min")
    print(f"table1.timed.ea.lambda_t: {ea2.lambda_t:.4f} kg/s")
    print(f"table1.timed.ea.fuel: {ea2.fuel:.1f} kg")
    print(f"table1.timed.ea.time: {ea2.time / 60:.2f} min")
    print(f"table1.timed.so.lambda_t: {so2.lambda_t:.4f} kg/s")
    print(f"table1.timed.so.fuel: {so2.fuel:.1f} kg")
    print(f"table1.timed.so.time: {so2.time / 60:.2f} min")
    print(f"table1.timed.delta_fuel: {so2.fuel - ea2.fuel:.1f} kg")
    print(f"table1.timed.so_vs_ea: {100 * (so2.fuel / ea2.fuel - 1):+.2f} %")
    # the Mach-altitude profiles (GD Fig. 1), sampled
    for name, alt, mach in (
        ("ea", ea2.altitude, ea2.mach),
        ("so", so2.altitude, so2.tas / _sound(so2.altitude)),
    ):
        idx = np.unique(np.linspace(0, alt.size - 1, 16).astype(int))
        pts = " ".join(f"M{mach[i]:.3f}@{alt[i] / FT:.0f}ft" for i in idx)
        print(f"table1.timed.{name}.mach_altitude: {pts}")


def _sound(h: np.ndarray) -> np.ndarray:
    from planner.atmosphere import tas_to_mach

    return 1.0 / tas_to_mach(1.0, h)


def speed() -> None:
    m = energy_model("A320")
    p = MinFuelProblem(m, 65000.0, 1000e3, default_limits(m))
    t_req = solve(p).time * 0.97
    times = []
    for _ in range(20):
        t0 = time.perf_counter()
        solve(p, required_time=t_req)
        times.append(time.perf_counter() - t0)
    print(f"speed.min_fuel_profile.median: {statistics.median(times) * 1e3:.1f} ms")
    print(f"speed.min_fuel_profile.max: {max(times) * 1e3:.1f} ms")
    flights = _random_arrivals(50, seed=50)
    types = sorted({f["type"] for f in flights})
    # the write path after start-up: app.services.fuel_advice.start_warm_up built the curves
    absorption._core.cache_clear()
    absorption.mechanisms.cache_clear()
    t0 = time.perf_counter()
    warm_up(list(COMMON_TYPES))
    print(f"speed.warm_up_{len(COMMON_TYPES)}_types: {time.perf_counter() - t0:.2f} s (background)")
    per_type = []
    for t in types:
        absorption._core.cache_clear()
        t1 = time.perf_counter()
        absorption.prepare(t)
        per_type.append(time.perf_counter() - t1)
    print(f"speed.curves_one_type.median: {statistics.median(per_type) * 1e3:.0f} ms")
    print(f"speed.curves_one_type.max: {max(per_type) * 1e3:.0f} ms")
    warm_up(types)
    t0 = time.perf_counter()
    for f in flights:
        advise(f["type"], f["delay"], f["split"], SETTING)
    el = time.perf_counter() - t0
    print(f"speed.advisories_50.curves_ready: {el:.3f} s ({len(types)} types)")
    # the worst write: every type first seen on it (openap's data already read)
    absorption._core.cache_clear()
    absorption.mechanisms.cache_clear()
    t0 = time.perf_counter()
    for f in flights:
        advise(f["type"], f["delay"], f["split"], SETTING)
    el = time.perf_counter() - t0
    print(f"speed.advisories_50.all_types_unseen: {el:.3f} s ({len(types)} types built)")


SETTING = ArrivalSetting()
TYPES = ["A320", "A320", "A321", "B738", "B738", "A319", "E190", "A333", "B77W", "AT72"]


def _random_arrivals(n: int, seed: int) -> list[dict]:
    """``n`` arrivals at one runway over ``n / 40`` hours through the live scheduler."""
    rng = np.random.default_rng(seed)
    rules = SeparationRules("icao")
    t0 = 1.8e9
    span = n / 40.0 * 3600.0
    feeders = np.sort(rng.uniform(t0, t0 + span, n))
    flights, types = [], []
    for i, tf in enumerate(feeders):
        typ = str(rng.choice(TYPES))
        types.append(typ)
        up = 25.0 * NM / (250.0 * KT)
        fin = 10.0 * NM / (160.0 * KT)
        eg, er = tf + up, tf + up + fin
        ge, gl, fmin, fmax = default_window(tf, eg, er)
        lf = LiveFlight(
            f"R{i:03d}", 0, wake_category(typ, "icao"), tf, eg, er, ge, gl, fmin, fmax,
            140.0 * KT, 200.0 * KT, 35.0 * NM, 10.0 * NM,
        )  # fmt: skip
        flights.append(lf)
    r = reschedule(flights, rules, now=t0 - 7200.0).result
    return [
        {
            "callsign": flights[i].callsign,
            "type": types[i],
            "delay": float(r.delay[i]),
            "split": (float(r.speed[i]), float(r.path_stretch[i]), float(r.holding[i])),
        }
        for i in range(n)
    ]


def _report(label: str, rows: list[dict]) -> tuple[float, float, float]:
    adv = rule = hold = 0.0
    for f in rows:
        a = advise(f["type"], f["delay"], f["split"], SETTING)
        adv, rule, hold = adv + a.fuel, rule + a.rule_fuel, hold + a.holding_fuel
        f["advice"] = a
    print(f"{label}.flights: {len(rows)}")
    print(f"{label}.delay_total: {sum(f['delay'] for f in rows):.0f} s")
    print(f"{label}.fuel.advised: {adv:.1f} kg")
    print(f"{label}.fuel.current_rule: {rule:.1f} kg")
    print(f"{label}.fuel.all_holding: {hold:.1f} kg")
    print(f"{label}.saving_vs_rule: {rule - adv:.1f} kg")
    print(f"{label}.saving_vs_holding: {hold - adv:.1f} kg")
    return adv, rule, hold


def _per_flight(label: str, rows: list[dict], limit: int | None = None) -> None:
    for f in rows[:limit]:
        a = f["advice"]
        acts = "+".join(f"{p.kind}:{p.time:.0f}s" for p in a.parts) or "none"
        s, ps, h = f["split"]
        print(
            f"{label}.{f['callsign']}: {f['type']} delay {f['delay']:.0f} s; rule "
            f"{s:.0f}/{ps:.0f}/{h:.0f} s -> {a.rule_fuel:.1f} kg; advised {acts} -> "
            f"{a.fuel:.1f} kg; all holding {a.holding_fuel:.1f} kg"
        )


def demo_schedule() -> list[dict]:
    """The ESGG demo schedule as the service computes it (SQLite, the demo bundle)."""
    from fastapi.testclient import TestClient

    from app.main import create_app
    from app.settings import Settings

    with tempfile.TemporaryDirectory() as d:
        s = Settings(data_dir=Path(d), load_demo=True, job_workers=0)  # type: ignore[call-arg]
        with TestClient(create_app(s)) as c:
            doc = c.get("/v1/airports/ESGG/schedule").json()
            flights = {f["callsign"]: f for f in c.get("/v1/flights").json()["items"]}
    rows = []
    for e in doc["sequence"]:
        a = e["absorption"]
        rows.append(
            {
                "callsign": e["callsign"],
                "type": flights[e["callsign"]]["aircraft_type"],
                "delay": e["delay_s"],
                "split": (a["speed_s"], a["path_stretch_s"], a["holding_s"]),
                "entry": e,
            }
        )
    return rows


def main() -> None:
    table1()
    speed()
    demo = demo_schedule()
    d_adv, d_rule, d_hold = _report("demo", demo)
    _per_flight("demo.flight", demo)
    plan_fuel = [e["entry"]["plan"]["fuel_kg"] for e in demo if e["entry"].get("plan")]
    rnd = _random_arrivals(200, seed=15)
    r_adv, r_rule, r_hold = _report("random200", rnd)
    _per_flight("random200.flight", rnd, limit=10)
    an = anchor()
    print(f"anchor.esgg_opt_2024.fuel: {an['objective']:.2f} kg ({an['arrivals']:.0f} arrivals)")
    print(f"anchor.esgg_opt_2024.min_fuel: {an['cheapest']:.2f} kg (each arrival's cheapest)")
    print(f"anchor.esgg_opt_2024.delay_fuel: {an['delay_fuel']:.2f} kg")
    print(f"anchor.esgg_opt_2024.per_arrival: {an['fuel'] / an['arrivals']:.1f} kg")
    if plan_fuel:
        print(f"demo.plan_fuel.per_arrival: {statistics.mean(plan_fuel):.1f} kg (planner.plan)")
    print(f"random200.delay_fuel.per_arrival.advised: {r_adv / len(rnd):.2f} kg")
    print(f"random200.delay_fuel.per_arrival.current_rule: {r_rule / len(rnd):.2f} kg")
    print(f"demo.delay_fuel.per_arrival.advised: {d_adv / max(len(demo), 1):.2f} kg")
    print(f"demo.delay_fuel.per_arrival.current_rule: {d_rule / max(len(demo), 1):.2f} kg")
    del d_hold, r_hold


if __name__ == "__main__":
    main()
