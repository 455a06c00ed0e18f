"""Erzberger 4-D synthesis timings: the paper's worked example (path, windows, speed-level
iteration, command table; the paper reports 0.5 s on an IBM 360) and a 20-waypoint route with
three time-controlled waypoints. Prints median wall times over many runs in this process."""

from __future__ import annotations

import dataclasses
import math
import statistics
import sys
import time
from collections.abc import Callable
from pathlib import Path

if __package__ in (None, ""):
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from planner.synthesis import SynthesisParams, SynthesisResult, Waypoint, WaypointKind, synthesize
from planner.units import DEG, FT, uv_from_wind
from planner.wind import SteadyWind

K = WaypointKind
TABLE1 = [
    (K.INITIAL, 1000, 0, 0, 4000, 135, 135, None),
    (K.ORDINARY, 5000, 0, 600, 4000, 203, 304, None),
    (K.FINAL_HEADING, 15000, 0, 2000, 4000, 203, 304, None),
    (K.ORDINARY, 3000, -3000, 1500, 4000, 135, 203, None),
    (K.ORDINARY, -1500, 4000, 1000, 3000, 110, 135, None),
    (K.FINAL_HEADING, -4500, 0, 590, 1500, 110, 135, 300.0),
    (K.FINAL_HEADING, 0, 0, 0, 1500, 110, 110, 350.0),
]


def example() -> Callable[[], SynthesisResult]:
    wps = [
        Waypoint(x * FT, y * FT, h * FT, k, a * FT, b * FT, r * FT, t)
        for k, x, y, h, r, a, b, t in TABLE1
    ]
    wind = SteadyWind(*uv_from_wind(25 * FT, 0.0))
    params = SynthesisParams(accel=1.5 * FT)
    return lambda: synthesize(
        wps,
        initial_heading=0.0,
        final_heading=0.0,
        initial_airspeed=135 * FT,
        params=params,
        wind=wind,
    )


def route20() -> Callable[[], SynthesisResult]:
    """A deterministic 20-waypoint arrival: legs of 6-9 km, turns of ±20-70°, descending
    from 3000 m, speeds narrowing towards the runway; times at waypoints 7, 13 and 19."""
    r = 2500.0
    x, y, heading = -120e3, 30e3, -10 * DEG
    wps = [Waypoint(x, y, 3000.0, K.INITIAL, 120.0, 120.0, r)]
    for i in range(1, 20):
        length = 6000.0 + 3000.0 * ((i * 7) % 5) / 4.0
        heading += (20.0 + 50.0 * ((i * 3) % 4) / 3.0) * DEG * (1 if i % 2 else -1)
        x, y = x + length * math.cos(heading), y + length * math.sin(heading)
        kind = K.FINAL_HEADING if i in (7, 13, 19) else K.ORDINARY
        vmax = 150.0 - 3.0 * i
        wps.append(Waypoint(x, y, 3000.0 - 150.0 * i, kind, vmax - 25.0, vmax, r))
    wind = SteadyWind(*uv_from_wind(12.0, 250.0))
    params = SynthesisParams(accel=0.7)

    def run(w: list[Waypoint]) -> SynthesisResult:
        return synthesize(
            w,
            initial_heading=-10 * DEG,
            final_heading=heading,
            initial_airspeed=120.0,
            params=params,
            wind=wind,
        )

    # Assign each time at 40 % of its window (probing the window with an impossible time).
    for idx in (7, 13, 19):
        wps[idx] = dataclasses.replace(wps[idx], time=1e7)
        win = next(t for t in run(wps).time_windows if t.waypoint_index == idx)
        lo, hi = win.t_min_given_previous, win.t_max_given_previous
        wps[idx] = dataclasses.replace(wps[idx], time=lo + 0.4 * (hi - lo))
    res = run(wps)
    if not res.feasible:
        raise RuntimeError(f"benchmark route not feasible: {res.diagnostics}")
    return lambda: run(wps)


def _median_ms(fn: Callable[[], object], n: int) -> float:
    fn()
    times = []
    for _ in range(n):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times) * 1e3


def main() -> None:
    ex = example()
    res = ex()
    print(f"synthesis_example_median: {_median_ms(ex, 500):.3f} ms")
    print(f"synthesis_example_commands: {len(res.commands)} rows")
    print(f"synthesis_example_wp6_time: {res.time_windows[0].t_achieved:.3f} s")
    r20 = route20()
    res20 = r20()
    print(f"synthesis_route20_median: {_median_ms(r20, 200):.3f} ms")
    print(f"synthesis_route20_commands: {len(res20.commands)} rows")


if __name__ == "__main__":
    main()
