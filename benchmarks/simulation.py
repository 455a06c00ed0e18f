"""Closed-loop 4-D guidance in fast time (planner.simulation): the figures of issue 14.

Prints ``name: value unit`` lines:

1. E72 Fig. 9: the 360 deg circle (R = 1220 ft, 135 ft/s, 56.7 s) from two initial offsets;
   position error at 30 s and its maximum afterwards; with an unestimated 8.45 ft/s (5 kt)
   wind error from 8 directions, the final error (the paper: 180 ft). Draws
   ``benchmarks/output/fig9_circle.png`` (the two tracks and the wind-error track against
   the reference, marks every 10 s as in the paper).
2. E72 worked example (Table 1/2) closed loop: gate (WP6) and touchdown time errors in the
   known 25 ft/s wind; with a 10 kt wind-estimate error (4 directions) with and without time
   control, and with the wind estimator.
3. Ma's example: the Table 2 paths laid out near ESGG, STA 1410 s, planned in the ERA5 field
   of 2019-04-10 plus a random error (sigma 3 m/s per component, 150 km, seed 1), flown
   through the ERA5 field: time errors at gate and runway, with/without time control and
   estimator.
4. Statistics over 200 ESGG plans (real 5-path library, A320/B738/E190/A21N rotating, entries
   every ~7 min over 2019-04-10 06-20 UTC, STAs uniform in each window), each planned in ERA5
   plus its own random error (sigma 2 m/s per component, i.e. ~2.8 m/s vector RMS, 150 km,
   2 km, 3 h: short-range forecast errors of the lower troposphere) and flown through ERA5:
   sigma and P95 of |arrival-time error| at the gate and the threshold, open loop (speed
   schedule only) and closed loop (E72 time control), against the anchors: Descent Advisor
   field test sigma 14.3 s at the metering fix; FMS RTA +-10 s. The plans' references are
   flyable (airspeed rate <= 0.25 m/s^2, planner.simulation.reference): where a plan's speed
   drop at the gate cannot be flown on time the reference keeps the threshold time and passes
   the gate late; those plans are counted and their gate errors given three ways (against
   the plan, against the flyable reference, and over the plans flyable on time).
5. Speed: 100 aircraft x 30 min at 1 s steps (ERA5 truth + correlated-error forecast), wall
   and process time (best of 3, each with the load average), side by side with a bare numpy
   loop of the same length that only integrates positions (the floor any vectorised Python
   loop pays) and with the numpy loop the compiled kernel replaced (commit ``BASELINE_REF``,
   extracted with ``git archive`` and run in a subprocess on the same case, in this run),
   and the largest difference between their results.

Usage: ``.venv/bin/python -m benchmarks simulation`` (``--quick`` runs 40 plans in 4;
``--speed`` only the speed figures; ``--no-baseline`` without the baseline run).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time
from datetime import UTC, datetime, timedelta
from pathlib import Path

import numpy as np

if __package__ in (None, ""):
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import weather
from benchmarks._baseline import baseline_tree
from benchmarks.plans import table2_library
from planner.errors import PlannerError
from planner.plan import eta_windows, plan_flight
from planner.simulation import (
    CorrelatedWindError,
    InitialOffset,
    Reference,
    SimulationConfig,
    UniformWindError,
    WindErrorSpec,
    circle,
    from_synthesis,
    from_trajectory,
    from_types,
    simulate,
    stack,
    stol,
)
from planner.simulation.flyable import DEFAULT_ACCEL
from planner.synthesis import SynthesisParams, Waypoint, WaypointKind, synthesize
from planner.units import DEG, FT, KT, uv_from_wind
from planner.wind import CALM, SteadyWind
from radar_analysis.library_io import library_from_dict

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "tests" / "data"
OUT = Path(__file__).resolve().parent / "output"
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
FIG9_OFFSETS = InitialOffset(
    along=np.array([0.0, -200.0, 0.0]) * FT,
    cross=np.array([-250.0, 250.0, 0.0]) * FT,
    heading=np.array([10.0, -10.0, 0.0]) * DEG,
)
TYPES = ("A320", "B738", "E190", "A21N")


def _fig9() -> None:
    dt = 0.1
    ref1 = circle(1220 * FT, 135 * FT, dt=dt)
    cfg = SimulationConfig(dt=dt, duration=float(ref1.end_time[0]))
    res = simulate(stack([ref1] * 3), stol(3), CALM, CALM, cfg, FIG9_OFFSETS)
    err = res.position_error() / FT
    after = res.time >= 30.0
    i30 = int(np.argmax(after))
    for i, name in ((0, "outside"), (1, "behind_inside")):
        print(f"fig9_{name}_initial_error: {err[i, 0]:.0f} ft")
        print(f"fig9_{name}_error_at_30s: {err[i, i30]:.1f} ft")
        print(f"fig9_{name}_max_error_after_30s: {err[i, after].max():.1f} ft")
        print(f"fig9_{name}_bank_limited: {res.bank_limited[i]:.1f} s")
        print(f"fig9_{name}_max_bank: {math.degrees(res.max_bank[i]):.1f} deg")
    finals = []
    wind_res = None
    for d in range(0, 360, 45):
        u, v = uv_from_wind(8.45 * FT, float(d))
        r = simulate(ref1, stol(1), SteadyWind(u, v), CALM, cfg)
        finals.append(r.position_error()[0, -1] / FT)
        if d == 0:
            wind_res = r
    print(f"fig9_wind_error_5kt_final_error_min: {min(finals):.0f} ft")
    print(f"fig9_wind_error_5kt_final_error_max: {max(finals):.0f} ft")
    print(f"fig9_wind_error_5kt_final_error_mean: {np.mean(finals):.0f} ft (paper: 180 ft)")
    est = simulate(
        ref1,
        stol(1),
        SteadyWind(*uv_from_wind(8.45 * FT, 0.0)),
        CALM,
        SimulationConfig(dt=dt, duration=float(ref1.end_time[0]), wind_estimator=True),
    )
    print(f"fig9_wind_error_5kt_with_estimator_final: {est.position_error()[0, -1] / FT:.0f} ft")
    assert wind_res is not None
    _plot_fig9(ref1, res, wind_res, dt)


def _plot_fig9(ref: Reference, res, wind_res, dt: float) -> None:  # type: ignore[no-untyped-def]
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    lat0, lon0 = ref.table[0, 0, 0], ref.table[0, 0, 1]
    k_n = 111_320.0 / FT
    k_e = k_n * math.cos(math.radians(lat0))

    def xy(lat: np.ndarray, lon: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return (lon - lon0) * k_e, (lat - lat0) * k_n

    m = res.lat.shape[1]
    fig, ax = plt.subplots(figsize=(6.5, 6.5))
    e, n = xy(ref.table[0, :m, 0], ref.table[0, :m, 1])
    ax.plot(e, n, "k-", lw=1.2, label="reference (R 1220 ft, 135 ft/s)")
    every = round(10.0 / dt)
    ax.plot(e[::every], n[::every], "ko", ms=4)
    styles = (("C0", "initial offset 1"), ("C1", "initial offset 2"))
    for i, (c, label) in enumerate(styles):
        ea, na = xy(res.lat[i], res.lon[i])
        ax.plot(ea, na, color=c, lw=1.0, label=label)
        ax.plot(ea[::every], na[::every], "s", color=c, ms=4)
    ew, nw = xy(wind_res.lat[0], wind_res.lon[0])
    ax.plot(ew, nw, "C3--", lw=1.0, label="5 kt wind-estimate error (from 0 deg)")
    ax.plot(ew[::every], nw[::every], "^", color="C3", ms=4)
    ax.set_aspect("equal")
    ax.set_xlabel("east [ft]")
    ax.set_ylabel("north [ft]")
    ax.set_title("E72 Fig. 9 reproduced: marks every 10 s")
    ax.legend(loc="lower left", fontsize=8)
    ax.grid(alpha=0.3)
    OUT.mkdir(exist_ok=True)
    fig.savefig(OUT / "fig9_circle.png", dpi=110, bbox_inches="tight")
    plt.close(fig)
    print(f"fig9_png: {(OUT / 'fig9_circle.png').relative_to(ROOT)}")


def _e72() -> None:
    wps = [
        Waypoint(x * FT, y * FT, h * FT, k, a * FT, b * FT, r * FT, t)
        for k, x, y, h, r, a, b, t in TABLE1
    ]
    fc = SteadyWind(*uv_from_wind(25 * FT, 0.0))
    result = synthesize(
        wps,
        initial_heading=0.0,
        final_heading=0.0,
        initial_airspeed=135 * FT,
        params=SynthesisParams(accel=1.5 * FT),
        wind=fc,
    )
    ref = from_synthesis(result, dt=0.1)
    cfg = SimulationConfig(dt=0.1, time_control=(True, False))
    calm = simulate(stack([ref, ref]), stol(2), fc, fc, cfg)
    print(f"e72_known_wind_gate_time_error: {calm.gate_time_error[0]:+.2f} s")
    print(f"e72_known_wind_touchdown_time_error: {calm.end_time_error[0]:+.2f} s")
    print(f"e72_known_wind_touchdown_time_error_no_time_control: {calm.end_time_error[1]:+.2f} s")
    print(f"e72_known_wind_max_cross_track_error: {np.abs(calm.cross_error[0]).max() / FT:.0f} ft")
    cfg3 = SimulationConfig(
        dt=0.1, time_control=(True, False, True), wind_estimator=(False, False, True)
    )
    for d in (0, 90, 180, 270):
        truth = UniformWindError(fc, *uv_from_wind(10 * KT, float(d)))
        r = simulate(stack([ref] * 3), stol(3), truth, fc, cfg3)
        tc, ol, es = r.end_time_error
        print(
            f"e72_10kt_error_from_{d:03d}_touchdown_time_error: time control {tc:+.2f} s, "
            f"no time control {ol:+.2f} s, time control + estimator {es:+.2f} s"
        )


def _ma(era5: weather.WindField) -> None:
    entry = datetime(2019, 4, 10, 13, 0, tzinfo=UTC)
    fc = CorrelatedWindError(era5, WindErrorSpec(sigma=3.0, seed=1, lat0=58.5, lon0=11.5))
    plan = plan_flight(table2_library(), "A320", entry, fc, sta=entry + timedelta(seconds=1410))
    ref = from_trajectory(plan.trajectory, gate_index=plan.gate_index)
    cfg = SimulationConfig(
        time_control=(True, False, True, False), wind_estimator=(False, False, True, True)
    )
    r = simulate(stack([ref] * 4), from_types(["A320"] * 4), era5, fc, cfg)
    print(f"ma_path: {plan.path_id} (sap {plan.sap.sap:+.3f}, planned fuel {plan.fuel:.0f} kg)")
    print(
        f"ma_reference_gate_delay: {float(ref.reached_gate[0] - ref.gate_time[0]):.1f} s (the "
        "plan's CAS drop at the gate flown at the airspeed-rate limit; threshold kept: "
        f"{float(ref.reached_end[0] - ref.end_time[0]):.2f} s)"
    )
    for i, label in enumerate(("time_control", "open_loop", "time_control_estimator",
                               "open_loop_estimator")):  # fmt: skip
        print(
            f"ma_{label}: gate {r.gate_time_error[i]:+.2f} s, runway {r.end_time_error[i]:+.2f} s, "
            f"fuel {r.fuel[i]:.0f} kg, max cross-track {np.abs(r.cross_error[i]).max():.0f} m"
        )


def _esgg_plans(
    era5: weather.WindField, n: int
) -> tuple[list[Reference], list[object], list[str], list[float]]:
    """``n`` plans (references, forecasts, types) and each plan's CAS drop at its gate [m/s]."""
    with (DATA / "planner" / "esgg_path_library.json").open() as f:
        lib = library_from_dict(json.load(f))
    rng = np.random.default_rng(14)
    refs, forecasts, types, drops = [], [], [], []
    start = datetime(2019, 4, 10, 6, 0, tzinfo=UTC)
    i = 0
    while len(refs) < n and i < 3 * n:
        entry = start + timedelta(seconds=float(i) * 14 * 3600 / n)
        ac = TYPES[i % len(TYPES)]
        fc = CorrelatedWindError(
            era5, WindErrorSpec(sigma=2.0, seed=1000 + i, lat0=57.7, lon0=12.3)
        )
        i += 1
        try:
            windows = eta_windows(lib, ac, entry, fc)
            w = windows[int(rng.integers(len(windows)))]
            f = rng.uniform(0.0, 1.0)
            sta = w.runway_earliest + (w.runway_latest - w.runway_earliest) * f
            plan = plan_flight(lib, ac, entry, fc, sta=sta, path_id=w.path_id)
            refs.append(from_trajectory(plan.trajectory, gate_index=plan.gate_index))
        except PlannerError:
            continue
        g = plan.gate_index
        cas = plan.trajectory.cas
        drops.append(float(cas[max(g - 1, 0)] - cas[min(g + 1, cas.size - 1)]))
        forecasts.append(fc)
        types.append(ac)
    return refs, forecasts, types, drops


class _PerRow:
    """A WindProvider answering row i of every query from provider i (the 200 forecasts)."""

    def __init__(self, providers: list[object]) -> None:
        self.p = providers

    def _each(self, name: str, *args: np.ndarray) -> list[np.ndarray]:
        return [getattr(p, name)(*(a[i : i + 1] for a in args)) for i, p in enumerate(self.p)]

    def wind(self, lat, lon, alt, t):  # type: ignore[no-untyped-def]
        args = np.broadcast_arrays(*(np.asarray(a, float) for a in (lat, lon, alt, t)))
        # one field query for all rows, the per-row errors added on top
        base = self.p[0].base  # type: ignore[attr-defined]
        u, v = base.wind(*args)
        du = np.empty_like(u)
        dv = np.empty_like(v)
        for i, p in enumerate(self.p):
            e = p.error(*(a[i : i + 1] for a in args))  # type: ignore[attr-defined]
            du[i], dv[i] = e[0][0], e[1][0]
        return u + du, v + dv

    def temperature(self, lat, lon, alt, t):  # type: ignore[no-untyped-def]
        return self.p[0].base.temperature(lat, lon, alt, t)  # type: ignore[attr-defined]


def _line(name: str, errs: np.ndarray) -> None:
    ok = errs[np.isfinite(errs)]
    print(
        f"{name}: sigma {np.std(ok):.1f} s, P95 |err| {np.percentile(np.abs(ok), 95):.1f} s, "
        f"mean {np.mean(ok):+.1f} s, within 10 s {np.mean(np.abs(ok) <= 10.0) * 100:.0f} % "
        f"(n {ok.size} of {errs.size})"
    )


def _stats(era5: weather.WindField, n: int) -> list[Reference]:
    t0 = time.perf_counter()
    refs, forecasts, types, drops = _esgg_plans(era5, n)
    print(f"stats_plans: {len(refs)} ESGG plans ({time.perf_counter() - t0:.1f} s to plan)")
    ref = stack(refs + refs)
    fc = _PerRow(forecasts + forecasts)
    k = len(refs)
    cfg = SimulationConfig(time_control=tuple([False] * k + [True] * k), wind_interval=10.0)
    t0 = time.perf_counter()
    r = simulate(ref, from_types(list(types) * 2), era5, fc, cfg)  # type: ignore[arg-type]
    print(f"stats_simulation_wall: {time.perf_counter() - t0:.1f} s for {2 * k} aircraft")
    # The plans' own speeds first: the kinematic planner's final starts at the approach
    # speed, so the CAS drops at the gate; the reference flies it at <= 0.25 m/s^2, keeping
    # the threshold time and passing the gate late where the first section cannot absorb it.
    gate_delay, end_delay = ref.gate_delay[:k], ref.end_delay[:k]
    assert gate_delay is not None and end_delay is not None
    late = gate_delay > 1.0
    print(
        f"stats_plan_gate_cas_drop: median {np.median(drops):.0f} m/s, max {np.max(drops):.0f} "
        f"m/s (the planner's step from the path's gate speed to the approach speed)"
    )
    print(
        f"stats_plans_gate_not_flyable_on_time: {int(late.sum())} of {k} (flown at "
        f"{DEFAULT_ACCEL:g} m/s^2 the reference passes the gate later than planned: median "
        f"{np.median(gate_delay[late]) if late.any() else 0.0:.1f} s, max "
        f"{np.max(gate_delay):.1f} s; the threshold time is kept)"
    )
    print(
        f"stats_plans_threshold_not_flyable_on_time: {int((end_delay > 1.0).sum())} of {k} "
        f"(max reference delay {np.max(end_delay):.2f} s)"
    )
    for label, rows in (("open_loop", slice(0, k)), ("closed_loop", slice(k, 2 * k))):
        _line(f"stats_{label}_gate_vs_plan", r.gate_time_error[rows])
        _line(f"stats_{label}_gate_vs_flyable_reference", r.gate_time_error[rows] - gate_delay)
        _line(f"stats_{label}_gate_plans_flyable_on_time", r.gate_time_error[rows][~late])
        _line(f"stats_{label}_threshold_vs_plan", r.end_time_error[rows])
    print("stats_anchor_descent_advisor_field_test: sigma 14.3 s at the metering fix")
    print("stats_anchor_fms_rta: +-10 s")
    print(f"stats_closed_loop_max_cross_track: {np.abs(r.cross_error[k:]).max():.0f} m")
    sl = r.speed_limited[k:]
    print(
        f"stats_closed_loop_speed_limited: median {np.median(sl):.0f} s, P95 "
        f"{np.percentile(sl, 95):.0f} s per flight (airspeed rate at a limit)"
    )
    return refs


# The numpy loop before the compiled kernel (issue 14, speed): flown side by side on one case.
BASELINE_REF = "2fca4e7"
_BASELINE_SCRIPT = """
import json, sys, time
import numpy as np
import weather
from planner.simulation import (CorrelatedWindError, Reference, SimulationConfig,
                                WindErrorSpec, from_types, simulate)
case = np.load(sys.argv[1])
ref = Reference(float(case["dt"]), case["start_time"], case["table"], case["gate_time"],
                case["gate_distance"], case["end_time"], case["end_distance"])
era5 = weather.load(sys.argv[2])
fc = CorrelatedWindError(era5, WindErrorSpec(sigma=2.0, seed=5, lat0=57.7, lon0=12.3))
ac = from_types([str(t) for t in case["types"]])
cfg = SimulationConfig(dt=1.0, duration=float(case["steps"]), wind_interval=10.0)
simulate(ref, ac, era5, fc, SimulationConfig(dt=1.0, duration=5.0))
t0, c0 = time.perf_counter(), time.process_time()
r = simulate(ref, ac, era5, fc, cfg)
wall, cpu = time.perf_counter() - t0, time.process_time() - c0
np.savez(sys.argv[3], gate=r.gate_time_error, end=r.end_time_error, lat=r.lat, fuel=r.fuel)
print(json.dumps({"wall": wall, "cpu": cpu}))
"""


def _loadavg() -> str:
    return " ".join(f"{x:.2f}" for x in os.getloadavg())


def _speed(era5: weather.WindField, refs: list[Reference], baseline: str | None) -> None:
    n, steps = 100, 1800
    rows = [refs[i % len(refs)] for i in range(n)]
    ref = stack(rows)
    types = [TYPES[i % len(TYPES)] for i in range(n)]
    fc = CorrelatedWindError(era5, WindErrorSpec(sigma=2.0, seed=5, lat0=57.7, lon0=12.3))
    ac = from_types(types)
    cfg = SimulationConfig(dt=1.0, duration=float(steps), wind_interval=10.0)
    t0 = time.perf_counter()
    simulate(ref, ac, era5, fc, SimulationConfig(dt=1.0, duration=5.0))
    first = time.perf_counter() - t0
    print(f"speed_first_call_wall: {first:.2f} s (compiled kernel loaded from numba's cache, "
          "or compiled when the source changed)")  # fmt: skip
    runs = []
    for _ in range(3):
        t0, c0 = time.perf_counter(), time.process_time()
        r = simulate(ref, ac, era5, fc, cfg)
        runs.append((time.perf_counter() - t0, time.process_time() - c0, _loadavg()))
    t0, c0 = time.perf_counter(), time.process_time()
    _bare(n, steps)
    bwall, bcpu = time.perf_counter() - t0, time.process_time() - c0
    print(f"speed_steps: {r.steps} x {n} aircraft at 1 s")
    for k, (wall, cpu, load) in enumerate(runs):
        print(f"speed_run{k + 1}: wall {wall:.3f} s, cpu {cpu:.3f} s (load average {load})")
    wall, cpu = min(x[0] for x in runs), min(x[1] for x in runs)
    print(f"speed_wall: {wall:.3f} s (best of 3; target <= 1 s; shared 2-core machine)")
    print(f"speed_cpu: {cpu:.3f} s")
    print(f"speed_bare_numpy_loop_cpu: {bcpu:.3f} s (wall {bwall:.3f} s)")
    print(f"speed_ratio_to_bare_loop: {cpu / max(bcpu, 1e-9):.1f} x")
    print(f"speed_per_aircraft_step: {cpu / (n * steps) * 1e6:.2f} us")
    if baseline is None:
        return
    with tempfile.TemporaryDirectory() as tmp:
        tree = baseline_tree(baseline, Path(tmp) / "src")
        if tree is None:
            print(f"speed_baseline: commit {baseline} not available (no git or no such commit)")
            return
        case = Path(tmp) / "case.npz"
        np.savez(
            case, dt=ref.dt, start_time=ref.start_time, table=ref.table,
            gate_time=ref.gate_time, gate_distance=ref.gate_distance, end_time=ref.end_time,
            end_distance=ref.end_distance, types=np.array(types), steps=steps,
        )  # fmt: skip
        script = Path(tmp) / "baseline_speed.py"
        script.write_text(_BASELINE_SCRIPT)
        out = Path(tmp) / "baseline_out.npz"
        env = {**os.environ, "PYTHONPATH": str(tree)}
        proc = subprocess.run(
            [sys.executable, str(script), str(case), str(DATA / "weather" /
             "esgg_weather_190410.nc"), str(out)], cwd=tree, env=env, capture_output=True,
            text=True, check=True,
        )  # fmt: skip
        load = _loadavg()
        base = json.loads(proc.stdout.strip().splitlines()[-1])
        b = np.load(out)
        d_end = float(np.nanmax(np.abs(b["end"] - r.end_time_error)))
        d_gate = float(np.nanmax(np.abs(b["gate"] - r.gate_time_error)))
        d_lat = float(np.max(np.abs(b["lat"] - r.lat)))
        same_nan = bool(np.array_equal(np.isnan(b["end"]), np.isnan(r.end_time_error)))
    print(f"speed_baseline_numpy_loop: commit {baseline}, same case, this run "
          f"(load average {load})")  # fmt: skip
    print(f"speed_baseline_wall: {base['wall']:.3f} s")
    print(f"speed_baseline_cpu: {base['cpu']:.3f} s")
    print(f"speed_ratio_baseline_to_kernel_cpu: {base['cpu'] / max(cpu, 1e-9):.1f} x")
    print(f"speed_ratio_baseline_to_kernel_wall: {base['wall'] / max(wall, 1e-9):.1f} x")
    print(f"speed_results_vs_baseline: max |diff| end {d_end:.2e} s, gate {d_gate:.2e} s, "
          f"lat {d_lat:.2e} deg, same unreached {same_nan}")  # fmt: skip


def _bare(n: int, steps: int) -> None:
    """Positions only: 1800 steps of ~12 numpy operations on 100 aircraft."""
    lat, lon = np.full(n, 57.7), np.full(n, 12.3)
    chi, v = np.zeros(n), np.full(n, 120.0)
    for _ in range(steps):
        chi = chi + 0.001
        lat = lat + np.degrees(v * np.cos(chi) / 6.37e6)
        lon = lon + np.degrees(v * np.sin(chi) / (6.37e6 * np.cos(np.radians(lat))))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="40 plans instead of 200")
    ap.add_argument("--speed", action="store_true", help="only the speed figures (20 plans)")
    ap.add_argument("--baseline-ref", default=BASELINE_REF, help="numpy loop to compare with")
    ap.add_argument("--no-baseline", action="store_true", help="no side-by-side baseline run")
    args = ap.parse_args()
    era5 = weather.load(DATA / "weather" / "esgg_weather_190410.nc")
    baseline = None if args.no_baseline else args.baseline_ref
    if args.speed:
        refs = _esgg_plans(era5, 20)[0]
        _speed(era5, refs, baseline)
        return
    _fig9()
    _e72()
    _ma(era5)
    refs = _stats(era5, 40 if args.quick else 200)
    _speed(era5, refs, baseline)


if __name__ == "__main__":
    main()
