"""Fuel-priced absorption on the replayed ESGG day (issue 15, acceptance 4).

The ESGG day of 2019-04-10 (90 arrivals, ERA5 winds) is replayed through the running service
as ``benchmarks/replay.py`` does (its own server on 127.0.0.1, two-fold cross-fitted path
libraries, freeze horizon 10 min); every schedule read is kept, and each flight's last entry
(frozen: what was flown) gives its delay, the scheduler's split (speed, path stretch,
holding) and the entry's advisory: the advised absorption's fuel, the current rule's and
all-holding's, per flight and for the day [kg]. The tracks carry no aircraft type: the
replay registers every flight as ``--aircraft-type`` (A320).

Beside it, the published anchor for the same day (Smetanova et al., OpenSky Symposium 2024,
tests/data/scheduling/esgg_opt_2024.*, see tests/data/PROVENANCE.md): an optimised schedule
of the same 90 arrivals choosing one of 988 candidate TMA profiles each, objective
"Fuel = 8281.11" kg (BADA-based). Its delay fuel is the chosen profiles' fuel less each
arrival's cheapest (which is also its fastest), its absorbed delay their time (TT) less the
fastest's. What differs between the two models is printed with the figures.

Prints ``name: value unit`` lines. Needs ~10 min of wall time at ``--speed 600`` on the
shared machine (the replay's own compute).
"""

from __future__ import annotations

import argparse
import re
import statistics
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
if not __package__:  # run as a script: this file's folder would shadow the replay package
    sys.path[0] = str(ROOT)

from planner.units import NM  # noqa: E402
from replay.driver import Replay, ReplayOptions  # noqa: E402
from replay.recording import Recording  # noqa: E402

DATA = ROOT / "tests" / "data"
ANCHOR_DAT = DATA / "scheduling" / "esgg_opt_2024.dat"
ANCHOR_OUT = DATA / "scheduling" / "esgg_opt_2024.out"


class _FuelReplay(Replay):
    """The replay keeping each flight's last schedule entry (advisory included)."""

    def __init__(self, opts: ReplayOptions, log: Any) -> None:
        super().__init__(opts, log)
        self.last: dict[str, dict[str, Any]] = {}

    def _read_schedule(self, rec: Recording, t: float) -> dict[str, Any]:
        doc = super()._read_schedule(rec, t)
        for e in doc.get("sequence", []):
            self.last[e["callsign"]] = e
        return doc


def replay_day(speed: float, aircraft_type: str, out: Path) -> dict[str, dict[str, Any]]:
    """Each flight's last entry of the replayed ESGG day."""
    opts = ReplayOptions(
        tracks=DATA / "tracks" / "ESGG_190410_actual_trajectories_with_IDs.csv",
        airport="ESGG",
        speed=speed,
        weather=(DATA / "weather" / "esgg_weather_190410.nc",),
        tma_radius=30 * NM,
        data_dir=out,
        freeze_horizon=600.0,
        aircraft_type=aircraft_type,
    )
    r = _FuelReplay(opts, lambda m: print(f"# {m}", file=sys.stderr))
    try:
        rec = r.setup()
        r.stream(rec)  # the flow-median pass of run_replay is not needed here
    finally:
        r.close()
    return r.last


def anchor() -> dict[str, float]:
    """The published schedule's figures (our reading of its AMPL data and solution)."""
    dat, sol = ANCHOR_DAT.read_text(), ANCHOR_OUT.read_text()

    def param(name: str) -> dict[int, float]:
        m = re.search(rf"param {name} :=(.*?);", dat, re.S)
        assert m is not None
        return {int(a): float(b) for a, b in re.findall(r"(\d+)\s+([-\d.eE]+)", m.group(1))}

    fuel, tt = param("FUEL"), param("TT")
    profiles = {
        int(a): [int(x) for x in b.split()]
        for a, b in re.findall(r"set AP\[(\d+)\] :=([^;]*);", dat)
    }
    m = re.search(r"x :=(.*?);", sol, re.S)
    assert m is not None
    rows = re.findall(r"(\d+)\s+(\d+)\s+(\d+)", m.group(1))
    chosen = {int(a): int(p) for a, p, v in rows if v == "1"}
    objective = re.search(r"Fuel = ([\d.]+)", sol)
    cheapest = {a: min(fuel[p] for p in ps) for a, ps in profiles.items()}
    fastest = {a: min(tt[p] for p in ps) for a, ps in profiles.items()}
    return {
        "arrivals": float(len(chosen)),
        "objective": float(objective.group(1)) if objective else float("nan"),
        "fuel": sum(fuel[p] for p in chosen.values()),
        "cheapest": sum(cheapest.values()),
        "delay_fuel": sum(fuel[p] - cheapest[a] for a, p in chosen.items()),
        "delay_s": sum(tt[p] - fastest[a] for a, p in chosen.items()),
        "tt_mean": statistics.mean(tt[p] for p in chosen.values()),
        "cheapest_is_fastest": float(
            all(
                min(ps, key=lambda p: fuel[p]) == min(ps, key=lambda p: tt[p])
                for ps in profiles.values()
            )
        ),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--speed", type=float, default=600.0)
    ap.add_argument("--aircraft-type", default="A320")
    ap.add_argument("--out-dir", type=Path, default=None)
    args = ap.parse_args()
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        entries = replay_day(args.speed, args.aircraft_type, args.out_dir or Path(tmp))
    print(f"day.wall: {time.perf_counter() - t0:.0f} s (speed {args.speed:.0f}x)")
    adv = rule = hold = delay = 0.0
    rows = []
    for cs, e in sorted(entries.items(), key=lambda kv: kv[1].get("sta_runway") or ""):
        a = e.get("advisory")
        if a is None:
            continue
        sp = e.get("absorption") or {}
        adv += a["fuel_kg"]
        rule += a["rule_fuel_kg"]
        hold += a["all_holding_fuel_kg"]
        delay += a["delay_s"]
        acts = "+".join(f"{p['action']}:{p['time_s']:.0f}s" for p in a["actions"]) or "none"
        rows.append(
            f"day.flight.{cs}: delay {a['delay_s']:.0f} s; rule {sp.get('speed_s', 0):.0f}/"
            f"{sp.get('path_stretch_s', 0):.0f}/{sp.get('holding_s', 0):.0f} s -> "
            f"{a['rule_fuel_kg']:.1f} kg; advised {acts} -> {a['fuel_kg']:.1f} kg; all holding "
            f"{a['all_holding_fuel_kg']:.1f} kg"
        )
    print(f"day.flights: {len(rows)} of {len(entries)} entries priced")
    for r in rows:
        print(r)
    print(f"day.delay_total: {delay:.0f} s")
    print(f"day.fuel.advised: {adv:.1f} kg")
    print(f"day.fuel.current_rule: {rule:.1f} kg")
    print(f"day.fuel.all_holding: {hold:.1f} kg")
    print(f"day.saving_vs_rule: {rule - adv:.1f} kg")
    print(f"day.saving_vs_holding: {hold - adv:.1f} kg")
    if delay > 0:
        print(f"day.fuel_per_delay_second.advised: {adv / delay:.3f} kg/s")
        print(f"day.fuel_per_delay_second.current_rule: {rule / delay:.3f} kg/s")
    an = anchor()
    print(f"anchor.esgg_opt_2024.arrivals: {an['arrivals']:.0f}")
    print(f"anchor.esgg_opt_2024.objective: {an['objective']:.2f} kg (sum {an['fuel']:.2f} kg)")
    print(f"anchor.esgg_opt_2024.cheapest_profiles: {an['cheapest']:.2f} kg")
    print(f"anchor.esgg_opt_2024.delay_fuel: {an['delay_fuel']:.2f} kg")
    print(f"anchor.esgg_opt_2024.delay_absorbed: {an['delay_s']:.0f} s")
    if an["delay_s"] > 0:
        per_s = an["delay_fuel"] / an["delay_s"]
        print(f"anchor.esgg_opt_2024.fuel_per_delay_second: {per_s:.3f} kg/s")
    print(f"anchor.esgg_opt_2024.cheapest_is_fastest: {bool(an['cheapest_is_fastest'])}")
    for i, d in enumerate(DIFFERENCES):
        print(f"differs.{i}: {d}")


# What differs between the anchor's model and ours (printed with the figures).
DIFFERENCES = (
    "fuel model: BADA (anchor) vs openap (ours)",
    "scope: the anchor's 8281 kg is every arrival's TMA fuel from its candidate profile's start "
    "to landing; ours is the extra fuel of absorbing the delay, against the flight as planned "
    "(WRAP cruise and descent Mach), from 200 NM before the feeder fix: compare with the "
    "anchor's delay fuel (chosen profiles less each arrival's cheapest)",
    "delay: the anchor's by choosing among 988 precomputed TMA profiles (longer paths, dearer: "
    "its cheapest profile is also its fastest) in one optimisation of the day's 90 arrivals "
    "and 95 departures; ours is the live scheduler's over the replay (arrivals only, one "
    "runway, 10 min freeze horizon), absorbed by speed, path stretch or holding",
    "speed: ours prices slowing down, which saves fuel against the WRAP descent Mach (the "
    "descent-Mach and cruise-speed curves start below zero); the anchor's profiles cannot",
    "types: the tracks carry none, every replayed flight is an A320 at its typical landing "
    "mass; the anchor has each flight's BADA type and mass",
)


if __name__ == "__main__":
    main()
