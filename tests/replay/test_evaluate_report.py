"""replay.evaluate and replay.report on a recording made here (no service): three straight-in
arrivals whose answers are known, so every figure can be checked by hand."""

from __future__ import annotations

import json
import math

import numpy as np
from pyproj import Geod

from radar_analysis.segment import Track
from replay.evaluate import evaluate, time_distance_tracks
from replay.feed import replay_flights, scans
from replay.folds import Folds
from replay.recording import Recording
from replay.report import write_report
from replay.truth import Runway, threshold_crossing

GEOD = Geod(ellps="WGS84")
RW = Runway("03", 57.6495, 12.2677, 26.0)
GS = 80.0  # [m/s]


def _flight(fid: str, t0: float, start_nm: float = 45.0, stop_nm: float = 10.0) -> Track:
    n = int((start_nm - stop_nm) * 1852 / (GS * 5)) + 1
    d = start_nm * 1852 - GS * 5 * np.arange(n)
    lon, lat, _ = GEOD.fwd(np.full(n, RW.lon), np.full(n, RW.lat), np.full(n, 206.0), d)
    return Track(
        fid,
        t0 + 5.0 * np.arange(n),
        np.asarray(lat),
        np.asarray(lon),
        np.full(n, 3000.0),
        np.full(n, GS),
    )


def _recording(move_frozen: bool = False) -> Recording:
    flights = replay_flights([_flight(f"190410ABC{i}", 1e9 + 300.0 * i) for i in range(3)])
    landings = {f.id: threshold_crossing(f, RW) for f in flights}
    rec = Recording(
        flights=flights,
        landings=landings,
        runways={"03": RW},
        folds=Folds(cut=2e9, idle=True, fold=(0, 0, 0)),
        libraries={0: "lib"},
        library_paths={"lib": {"paths": []}},
        speed=60.0,
        period=5.0,
        airport="ESGG",
        source="synthetic",
    )
    rec.setup = {"aircraft_type": "A320", "tma_radius": 30 * 1852.0}
    start, end = 1e9, max(float(f.time[-1]) for f in flights)
    for k, s in enumerate(scans(flights, start, end, 5.0)):
        for fi, pi in zip(s.flight, s.point, strict=True):
            rec.reported.setdefault(flights[fi].id, []).append((s.t, int(pi)))
        for fi in s.flight:
            f = flights[fi]
            land = landings[f.id].time
            frozen = land - s.t < 600
            sta = land + 60.0 if land - s.t > 900 else land + 90.0  # one change, before freeze
            if move_frozen and frozen and land - s.t < 300:
                sta += 20.0
            rec.answers.append(
                {
                    "t": s.t,
                    "callsign": f.callsign,
                    "runway": "03",
                    "eta": land + 30.0,
                    "lo": land - 10.0,
                    "hi": land + 50.0,
                    "sta": sta,
                    "sta_gate": sta - 300.0,
                    "frozen": frozen,
                    "delay": 60.0 * (fi + 1),
                    "path_id": None,
                    "version": k,
                }
            )
        rec.batches.append(
            {
                "t": s.t,
                "n_reports": int(s.flight.size),
                "elapsed": 0.05,
                "read_s": 0.01,
                "lag": -0.01,
                "rss": 2**27,
                "response": {},
                "server": {  # the service's Server-Timing [ms] (app/timing.py)
                    "app": {"dur": 45.0, "cpu": 30.0},
                    "gc": {"dur": 0.0, "n": 0.0},
                    "commit": {"dur": 5.0, "cpu": 1.0, "rq": 0.0},
                    "update": {"dur": 40.0, "cpu": 29.0, "rq": 2.0},
                },
            }
        )
    for f in flights:
        for t, _ in rec.reported[f.id][::10]:
            rec.flow_median.append(
                {"flight_id": f.id, "t": t, "eta": landings[f.id].time - 40.0, "path_id": "P1"}
            )
    return rec


def test_figures_by_hand(tmp_path):
    rec = _recording()
    r = evaluate(rec, {"separation": "icao", "gate_spacing_nm": 5.0, "freeze_horizon_s": 600})
    at20 = r["eta"]["20 NM"]
    assert at20["aman"]["n"] == 3 and math.isclose(at20["aman"]["median_abs"], 30.0, abs_tol=1e-6)
    assert (
        math.isclose(at20["aman"]["bias"], 30.0, abs_tol=1e-6) and at20["aman"]["coverage"] == 1.0
    )
    assert r["eta"]["100 NM"]["n_seen"] == 0  # first seen at 45 NM: not scored at 100 / 60
    assert r["eta"]["40 NM"]["aman"]["n"] == 3
    # STAs: one change of +30 s per flight, before freeze; 300 s apart: no violation
    st = r["sta_stability"]
    assert st["n_changes"] == 3 and st["changes_after_freeze"] == 0
    assert r["separation"]["runway_violations"] == 0 and r["separation"]["gate_violations"] == 0
    assert r["sequence"]["tau"] == 1.0 and r["sequence"]["swaps"] == 0
    assert r["invariants"]["hold"]
    assert r["compute"]["batch"]["late"] == 0 and math.isclose(r["compute"]["budget_s"], 5 / 60)
    commit = r["compute"]["phases"]["commit"]
    assert commit["n"] == len(rec.batches) and commit["blocked_p99_ms"] == 4.0
    assert r["compute"]["late_causes"] == {}
    assert r["throughput"]["actual"]["03"] and sum(r["throughput"]["actual"]["03"].values()) == 3
    json_path = write_report(r, time_distance_tracks(rec, r), tmp_path / "replay-report.html")
    page = (tmp_path / "replay-report.html").read_text()
    assert page.count("data:image/png;base64,") == 3 and "ABC1" in page
    assert "Per batch on the service (Server-Timing)" in page
    data = json.loads(json_path.read_text())
    assert data["eta"]["20 NM"]["aman"]["median_abs"] == r["eta"]["20 NM"]["aman"]["median_abs"]


def test_a_moved_frozen_sta_fails_the_invariant():
    r = evaluate(_recording(move_frozen=True), {})
    assert r["sta_stability"]["changes_after_freeze"] == 3
    assert not r["invariants"]["hold"]
