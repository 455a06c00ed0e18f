"""Surveillance throughput (issue 12 acceptance 5), through the app in process, on real tracks.

Positions: the 90 real ESGG arrivals of 2019-04-10 (tests/data/tracks, one point every 5 s,
OpenSky ADS-B) replayed as the feed of an airport ESGB configured like the demo's ESGG (runway
03, the demo library ``demo-esgg`` learnt from the same day, the ERA5 day) but without its
hand-made flights, so that only surveillance flights are scheduled. To have more flights
airborne at once than the day had (at most 9 in any half hour), flight ``k`` flies track
``k mod 90`` shifted in time so that every flight is well inside its track during the measured
window; positions repeat for k >= 90 (the tracks are real, the density is not).

Figures (``name: value unit``), SQLite file store (``synchronous=FULL``), TestClient in process:

- ``batch_200_flights_*``: POST .../surveillance with one report for each of 200 scheduled
  flights (every flight moved, ~1/6 of them matched again: predictions older than 30 s), the
  schedule version stored; median and p99 wall time per batch over 24 batches (2 min of feed),
  the CPU time of this process, and the ratio to the 200 ms target.
- ``batch_200_flights_first``: the batch that creates the 200 flights (none scheduled yet).
- ``replay_50_flights_*``: 50 flights in the schedule, one report per flight every 5 s for 10
  min of replay time (120 batches): p50 / p99 per batch.
- ``put_flight_200_flights``: for scale, one hand ``PUT /v1/flights/{cs}`` in the same
  200-flight schedule (one flight moved): a batch moves 200.
- library level: ``screen_reports`` + ``flight_state`` for the 200 reports (the pure part).

The machine is shared with other work: the ratios to the target and between figures of one
run are steadier than the absolute times.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from fastapi.testclient import TestClient

from app.main import create_app
from app.settings import Role, Settings
from planner.surveillance import Fix, Reports, Track, flight_states, screen_reports
from planner.units import FT
from radar_analysis.presets import ESGG

TRACKS = Path(__file__).resolve().parents[1] / "tests" / "data" / "tracks"
ESGG_FILE = TRACKS / "ESGG_190410_actual_trajectories_with_IDs.csv"
T0 = 1554883200.0  # 2019-04-10T08:00:00Z: the measured window starts here [POSIX s]
STEP_S = 5.0
PLANNER = {"Authorization": "Bearer planner-key"}
ADMIN = {"Authorization": "Bearer admin-key"}
URL = "/v1/airports/ESGB/surveillance"


def load_tracks() -> list[pd.DataFrame]:
    """The 90 ESGG tracks, each sorted by time (columns timestamp, lat, lon, baroAltitude)."""
    raw = ESGG.read_csv(ESGG_FILE.read_bytes())
    return [
        g.sort_values("timestamp")[["timestamp", "lat", "lon", "baroAltitude"]].reset_index(
            drop=True
        )
        for _, g in raw.groupby("flightID", sort=True)
    ]


class Feed:
    """``n`` flights replaying the real tracks, flight k at fraction ``f_k`` of its track at T0."""

    def __init__(self, tracks: list[pd.DataFrame], n: int, window_s: float) -> None:
        self.flights: list[tuple[str, pd.DataFrame, float]] = []
        rng = np.random.default_rng(12)
        for k in range(n):
            tr = tracks[k % len(tracks)]
            t = tr["timestamp"].to_numpy(dtype=float)
            span = t[-1] - t[0]
            # at T0 the flight has flown 20..50 % of its track and has window_s of it ahead
            lead = span * rng.uniform(0.2, 0.5)
            lead = min(lead, max(span - window_s - 30.0, 30.0))
            shift = T0 - (t[0] + lead)
            self.flights.append((f"B{k:03d}", tr, shift))

    def batch(self, t: float) -> list[dict[str, Any]]:
        """One report per flight: its track's point nearest before ``t`` (skipped outside it)."""
        out = []
        for cs, tr, shift in self.flights:
            ts = tr["timestamp"].to_numpy(dtype=float) + shift
            j = int(np.searchsorted(ts, t, side="right")) - 1
            if j < 0 or t - ts[j] > STEP_S:
                continue
            r = tr.iloc[j]
            out.append(
                {
                    "callsign": cs,
                    "time": pd.Timestamp(ts[j], unit="s", tz="UTC").isoformat(),
                    "lat_deg": float(r["lat"]),
                    "lon_deg": float(r["lon"]),
                    "altitude_ft": float(r["baroAltitude"]),
                    "aircraft_type": "A320",
                }
            )
        return out


def _app(tmp: Path) -> TestClient:
    settings = Settings(
        data_dir=tmp,
        api_keys={"planner-key": Role.planner, "admin-key": Role.admin},
        load_demo=True,
        job_workers=0,
    )
    return TestClient(create_app(settings))


def _airport(c: TestClient) -> None:
    """ESGB: the demo ESGG configuration, no flights."""
    config = c.get("/v1/airports/ESGG").json()
    config.pop("icao")
    r = c.put("/v1/airports/ESGB", json=config, headers=ADMIN)
    assert r.status_code == 200, r.text


def _post(c: TestClient, reports: list[dict[str, Any]]) -> tuple[float, float, dict[str, Any]]:
    w0, c0 = time.perf_counter(), time.process_time()
    r = c.post(URL, json={"reports": reports}, headers=PLANNER)
    wall, cpu = time.perf_counter() - w0, time.process_time() - c0
    if r.status_code != 200:
        raise SystemExit(f"surveillance batch failed: {r.status_code} {r.text[:500]}")
    return wall * 1e3, cpu * 1e3, r.json()


def _p(xs: list[float], q: float) -> float:
    return float(np.percentile(np.array(xs), q))


def scenario(
    tracks: list[pd.DataFrame], n: int, warmup_s: float, window_s: float, label: str
) -> dict[str, Any]:
    """Feed ``n`` flights from T0 - warmup_s; measure the batches from T0 to T0 + window_s."""
    feed = Feed(tracks, n, window_s)
    with tempfile.TemporaryDirectory() as tmp, _app(Path(tmp)) as c:
        _airport(c)
        t = T0 - warmup_s
        first = None
        while t < T0:
            wall, _, body = _post(c, feed.batch(t))
            if first is None and len(body["created"]) > 0:
                first = wall
            t += STEP_S
        walls, cpus, moved, matched = [], [], [], []
        while t < T0 + window_s:
            wall, cpu, body = _post(c, feed.batch(t))
            walls.append(wall)
            cpus.append(cpu)
            moved.append(len(body["updated"]))
            matched.append(body["matched"])
            t += STEP_S
        scheduled = len(c.get("/v1/airports/ESGB/schedule").json()["sequence"])
        put = _put_one(c, feed) if n >= 200 else None
    print(f"{label}_scheduled: {scheduled} flights")
    print(f"{label}_batches: {len(walls)}")
    print(f"{label}_updated_per_batch_median: {statistics.median(moved):.0f} flights")
    print(f"{label}_matched_per_batch_median: {statistics.median(matched):.0f} flights")
    print(f"{label}_p50: {_p(walls, 50):.1f} ms")
    print(f"{label}_p99: {_p(walls, 99):.1f} ms")
    print(f"{label}_cpu_p50: {_p(cpus, 50):.1f} ms")
    if first is not None:
        print(f"{label}_first: {first:.1f} ms")
    if put is not None:
        print(f"put_flight_{n}_flights: {put:.1f} ms")
    return {"p50": _p(walls, 50), "put": put}


def _put_one(c: TestClient, feed: Feed) -> float:
    """Median wall time of a hand PUT of one (new) flight into the running schedule [ms]."""
    times = []
    for i in range(5):
        body = {
            "airport_icao": "ESGB",
            "aircraft_type": "A320",
            "feeder_fix": "ENTRY-SW",
            "eta_feeder": pd.Timestamp(T0 + 1800 + 60 * i, unit="s", tz="UTC").isoformat(),
        }
        w0 = time.perf_counter()
        r = c.put(f"/v1/flights/HAND{i}", json=body, headers=PLANNER)
        times.append((time.perf_counter() - w0) * 1e3)
        assert r.status_code == 200, r.text
    return statistics.median(times)


def library_level(tracks: list[pd.DataFrame]) -> None:
    """screen_reports + flight_state on a 200-report batch (the pure part) [ms]."""
    feed = Feed(tracks, 200, 120.0)
    b0, b1 = feed.batch(T0 - STEP_S), feed.batch(T0)

    def arrays(b: list[dict[str, Any]]) -> Reports:
        return Reports(
            callsign=np.array([r["callsign"] for r in b], dtype=np.str_),
            time=np.array([pd.Timestamp(r["time"]).timestamp() for r in b]),
            lat=np.array([r["lat_deg"] for r in b]),
            lon=np.array([r["lon_deg"] for r in b]),
            altitude=np.array([r["altitude_ft"] for r in b]) * FT,
            groundspeed=np.full(len(b), np.nan),
            track=np.full(len(b), np.nan),
        )

    r0, r1 = arrays(b0), arrays(b1)
    last = {
        str(r0.callsign[i]): Fix(
            float(r0.time[i]), float(r0.lat[i]), float(r0.lon[i]), float(r0.altitude[i])
        )
        for i in range(len(r0))
    }
    center = (57.6628, 12.2798)
    thr = np.array([[57.6366, 12.2538, 150.0]])
    tracks2 = [
        Track(
            np.array([r0.time[i], r1.time[i]]),
            np.array([r0.lat[i], r1.lat[i]]),
            np.array([r0.lon[i], r1.lon[i]]),
            np.array([r0.altitude[i], r1.altitude[i]]),
            np.full(2, np.nan),
            np.full(2, np.nan),
        )
        for i in range(min(len(r0), len(r1)))
    ]
    times = []
    for _ in range(11):
        t0 = time.perf_counter()
        screen_reports(r1, last, center, 100 * 1852.0, received=T0 + 60)
        flight_states(tracks2, [True] * len(tracks2), center=center, thresholds=thr)
        times.append((time.perf_counter() - t0) * 1e3)
    print(f"library_screen_and_state_200_reports: {statistics.median(times):.1f} ms")


def main() -> None:
    """Print the figures (module doc)."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--window-200-s", type=float, default=120.0, help="measured feed time [s]")
    ap.add_argument("--replay-s", type=float, default=600.0, help="50-flight replay [s]")
    args = ap.parse_args()
    tracks = load_tracks()
    library_level(tracks)
    big = scenario(tracks, 200, 120.0, args.window_200_s, "batch_200_flights")
    print(f"batch_200_flights_p50_over_target: {big['p50'] / 200.0:.2f} (target <= 1)")
    scenario(tracks, 50, 60.0, args.replay_s, "replay_50_flights")


if __name__ == "__main__":
    main()
