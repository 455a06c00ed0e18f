"""Live schedule with plans (issue 7 acceptance 4: rescheduling after one ETA update with 100
flights <= 50 ms), through the app in process and at library level.

Setup: the app on a fresh SQLite file (the default store, ``synchronous=FULL``) with the demo
bundle (library ``demo-esgg``, ERA5 day ``demo-esgg-era5``); an airport ESGB configured like
the demo's ESGG; 100 arrivals entering the five library paths from 06:00Z, one every 100 s
(about 36 an hour: a saturated single runway, so delays propagate), A320/B738/E190/A321/A333
in turn. The clock is set to 05:50Z, so no STA lies inside the 20 min freeze horizon.

Figures (``name: value unit``):

- ``put_eta_update_100_flights_*``: PUT /v1/flights/{cs} moving one flight's entry time,
  median wall time per request through FastAPI's TestClient, with the number of STAs (and
  plans) the update moved: a flight near the end of the sequence, one in the middle, and the
  first one (which moves the most).
- ``put_unchanged_100_flights``: the same PUT with unchanged data (windows and plans reused).
- ``first_version_100_flights``: PUT /v1/airports re-configuring the airport with its 100
  flights (every window and plan computed; the cold case after a forecast upload or a
  library change).
- library level: ``reschedule`` on the 100 planner windows (freeze + blocking), one
  ``planned_window`` (still air + forecast, as a cache miss costs) and one ``plan_to_meet``.

``*_cpu`` figures are the median CPU time of this process for the same requests (the app runs
in a thread of it): steadier than wall time when other work shares the machine.
"""

from __future__ import annotations

import json
import statistics
import tempfile
import time
from collections.abc import Callable
from dataclasses import replace
from datetime import UTC, datetime, timedelta
from pathlib import Path
from typing import Any

from fastapi.testclient import TestClient

import weather
from app.demo import DEMO_DIR
from app.main import create_app
from app.services import flight_plans, flight_windows, live_schedule
from app.settings import Role, Settings
from planner.plan import field_elevation
from planner.scheduling.live import (
    PlannedWindow,
    plan_to_meet,
    planned_flight,
    planned_window,
    reschedule,
)
from planner.scheduling.separation import SeparationRules
from planner.units import NM, from_posix
from planner.wind import CALM
from radar_analysis.library_io import library_from_dict

N = 100
T0 = datetime(2019, 4, 10, 6, 0, tzinfo=UTC)
NOW = datetime(2019, 4, 10, 5, 50, tzinfo=UTC)
SPACING_S = 100.0
FIXES = ["ENTRY-SW", "ENTRY-NE", "ENTRY-S", "ENTRY-N", "ENTRY-W"]
TYPES = ["A320", "B738", "E190", "A321", "A333"]
REPEATS = 21
PLANNER = {"Authorization": "Bearer planner-key"}
ADMIN = {"Authorization": "Bearer admin-key"}


def _flight(i: int, shift_s: float = 0.0) -> dict[str, Any]:
    t = T0 + timedelta(seconds=i * SPACING_S + shift_s)
    return {
        "airport_icao": "ESGB",
        "aircraft_type": TYPES[i % len(TYPES)],
        "feeder_fix": FIXES[i % len(FIXES)],
        "eta_feeder": t.isoformat().replace("+00:00", "Z"),
    }


CPU: dict[str, float] = {}  # the last _median_ms's median CPU time of this process [ms]


def _median_ms(fn: Callable[[int], None], repeats: int = REPEATS) -> float:
    """Median wall time [ms]; the median CPU time (all threads: TestClient runs the app in one
    of ours) goes to ``CPU["last"]``: on a loaded machine it is the steadier figure."""
    times, cpu = [], []
    for k in range(repeats):
        t, c = time.perf_counter(), time.process_time()
        fn(k)
        times.append(time.perf_counter() - t)
        cpu.append(time.process_time() - c)
    CPU["last"] = statistics.median(cpu) * 1e3
    return statistics.median(times) * 1e3


def _stas(c: TestClient) -> dict[str, str]:
    return {e["callsign"]: e["sta_runway"] for e in _sequence(c)}


def _sequence(c: TestClient) -> list[dict[str, Any]]:
    r = c.get("/v1/airports/ESGB/schedule")
    r.raise_for_status()
    seq: list[dict[str, Any]] = r.json()["sequence"]
    return seq


class _Counted:
    """Counts and times the calls of one of the live schedule's planner functions."""

    def __init__(self, module: Any, name: str) -> None:
        self.name, self.real = name, getattr(module, name)
        self.calls, self.seconds = 0, 0.0
        setattr(module, name, self)

    def __call__(self, *args: Any, **kw: Any) -> Any:
        t = time.perf_counter()
        try:
            return self.real(*args, **kw)
        finally:
            self.calls += 1
            self.seconds += time.perf_counter() - t

    def reset(self) -> None:
        self.calls, self.seconds = 0, 0.0


PLANS = _Counted(flight_plans, "plan_to_meet")
WINDOWS = _Counted(flight_windows, "planned_window")


def _eta_update(c: TestClient, i: int, name: str) -> None:
    callsign = f"B{i:03d}"
    before = _stas(c)
    PLANS.reset()
    WINDOWS.reset()

    def put(k: int) -> None:
        # alternate +20 s / back, so every request really moves the flight
        r = c.put(f"/v1/flights/{callsign}", json=_flight(i, 20.0 * (k % 2 == 0)), headers=PLANNER)
        r.raise_for_status()

    ms = _median_ms(put)
    cpu_ms = CPU["last"]
    plans, plan_ms = PLANS.calls / REPEATS, PLANS.seconds / REPEATS * 1e3
    windows, window_ms = WINDOWS.calls / REPEATS, WINDOWS.seconds / REPEATS * 1e3
    put(0)
    after = _stas(c)
    moved = sum(after[k] != before[k] for k in before)
    put(1)  # back to the original
    print(f"put_eta_update_100_flights_{name}: {ms:.1f} ms")
    print(f"put_eta_update_100_flights_{name}_cpu: {cpu_ms:.1f} ms")
    print(f"put_eta_update_100_flights_{name}_stas_moved: {moved} flights")
    print(f"put_eta_update_100_flights_{name}_plans: {plans:.1f} per request ({plan_ms:.1f} ms)")
    print(
        f"put_eta_update_100_flights_{name}_windows: {windows:.1f} per request ({window_ms:.1f} ms)"
    )


def app_figures() -> list[dict[str, Any]]:
    tmp = Path(tempfile.mkdtemp(prefix="aman-bench-live-"))
    settings = Settings(
        data_dir=tmp,
        api_keys={"planner-key": Role.planner, "admin-key": Role.admin},
        load_demo=True,
        job_workers=0,
        log_level="warning",
    )
    real_now = live_schedule.clock
    live_schedule.clock = lambda: NOW.timestamp()  # replay the demo day
    try:
        return _app_figures(settings, tmp)
    finally:
        live_schedule.clock = real_now


def _app_figures(settings: Settings, tmp: Path) -> list[dict[str, Any]]:
    with TestClient(create_app(settings)) as c:
        airport = c.get("/v1/airports/ESGG").json()
        del airport["icao"]
        c.put("/v1/airports/ESGB", json=airport, headers=ADMIN).raise_for_status()
        for i in range(N):
            c.put(f"/v1/flights/B{i:03d}", json=_flight(i), headers=PLANNER).raise_for_status()
        seq = _sequence(c)
        planned = sum(e["plan"] is not None for e in seq)
        delayed = sum(e["delay_s"] > 1.0 for e in seq)
        print(f"flights_with_a_plan: {planned} of {len(seq)}")
        print(f"flights_delayed: {delayed} of {len(seq)}")
        order = [e["callsign"] for e in seq]
        last = int(order[-3][1:])
        middle = int(order[len(order) // 2][1:])
        _eta_update(c, last, "near_the_end")
        _eta_update(c, middle, "middle")
        _eta_update(c, 0, "first")

        def same(k: int) -> None:
            c.put("/v1/flights/B050", json=_flight(50), headers=PLANNER).raise_for_status()

        print(f"put_unchanged_100_flights: {_median_ms(same):.1f} ms")
        print(f"put_unchanged_100_flights_cpu: {CPU['last']:.1f} ms")

        def cold(k: int) -> None:
            body = {**airport, "plan_tolerance_s": 1.0 + 0.01 * (k + 1)}  # new plan keys
            c.put("/v1/airports/ESGB", json=body, headers=ADMIN).raise_for_status()

        print(f"reconfigure_airport_replans_100_flights: {_median_ms(cold, 3):.0f} ms")
        return _sequence(c)


def library_figures(seq: list[dict[str, Any]]) -> None:
    rules = SeparationRules("icao", gate_spacing=5.0 * NM)
    flights = []
    for e in seq:
        w = e["eta_window"]
        if w["source"] != "planner":
            continue
        pw = PlannedWindow(
            path_id=w["path_id"],
            eta_feeder=datetime.fromisoformat(e["plan"]["entry_time"]).timestamp()
            - e["absorption"]["path_stretch_s"]
            - e["absorption"]["holding_s"],
            eta_gate=datetime.fromisoformat(w["gate_nominal"]).timestamp(),
            eta_runway=datetime.fromisoformat(w["runway_nominal"]).timestamp(),
            gate_earliest=datetime.fromisoformat(w["gate_earliest"]).timestamp(),
            gate_latest=datetime.fromisoformat(w["gate_latest"]).timestamp(),
            runway_earliest=datetime.fromisoformat(w["runway_earliest"]).timestamp(),
            runway_latest=datetime.fromisoformat(w["runway_latest"]).timestamp(),
            feeder_distance=60e3,
            gate_distance=18e3,
            gate_groundspeed=120.0,
        )
        flights.append(
            planned_flight(e["callsign"], pw, runway=0, wake_category="M", final_groundspeed=70.0)
        )
    now = NOW.timestamp()
    first = reschedule(flights, rules, now=now, freeze_horizon=1200.0)
    k = len(flights) // 2
    moved = list(flights)
    moved[k] = replace(
        moved[k],
        eta_feeder=moved[k].eta_feeder + 20.0,
        eta_gate=moved[k].eta_gate + 20.0,
        eta_runway=moved[k].eta_runway + 20.0,
        gate_earliest=moved[k].gate_earliest + 20.0,
        gate_latest=moved[k].gate_latest + 20.0,
    )

    def again(_: int) -> None:
        reschedule(moved, rules, now=now, freeze_horizon=1200.0, previous=first)

    ms = _median_ms(again)
    print(f"library_reschedule_after_eta_update_{len(flights)}_flights: {ms:.2f} ms")
    print(f"library_reschedule_after_eta_update_{len(flights)}_flights_cpu: {CPU['last']:.2f} ms")

    lib_doc = (DEMO_DIR / "radar" / "esgg_path_library.json").read_text()
    library = library_from_dict(json.loads(lib_doc))
    field = weather.load(DEMO_DIR / "weather" / "esgg_weather_190410.nc")
    elev = field_elevation("ESGG")
    path = library.paths[0]

    def window(i: int) -> None:
        entry = T0 + timedelta(seconds=i)
        planned_window(path, "A320", entry, CALM, elevation=elev)
        planned_window(path, "A320", entry, field, elevation=elev)

    print(f"library_window_cache_miss: {_median_ms(window):.2f} ms")
    w = planned_window(path, "A320", T0, field, elevation=elev)

    def plan(i: int) -> None:
        sta = from_posix(w.eta_runway + 10.0 + 3.0 * i)
        plan_to_meet(library, path.id, "A320", T0, field, sta_runway=sta, elevation=elev)

    print(f"library_plan_to_meet_one_flight: {_median_ms(plan):.2f} ms")
    print(f"library_plan_to_meet_one_flight_cpu: {CPU['last']:.2f} ms")


def main() -> None:
    seq = app_figures()
    library_figures(seq)


if __name__ == "__main__":
    main()
