"""End to end: ``aman replay`` of a slice of the ESGG day against a server the replay starts
(real HTTP, real SQLite / PostgreSQL), with the ERA5 forecast and a cross-fitted library.

The full day (and the EIDW week) runs in ``benchmarks/replay.py``; here one hour (SQLite,
with the server SIGKILLed half way and restarted on the same database) and half an hour
(PostgreSQL) at high speed. 06:50-07:20 holds 7 whole tracks (10 flights in sight).
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from app.cli import main
from app.commands.replay import _instant

DATA = Path(__file__).resolve().parents[1] / "data"
TRACKS = DATA / "tracks" / "ESGG_190410_actual_trajectories_with_IDs.csv"
WEATHER = DATA / "weather" / "esgg_weather_190410.nc"


def _replay(tmp_path: Path, *extra: str) -> tuple[int, dict]:
    out = tmp_path / "replay-report.html"
    argv = ["replay", str(TRACKS), "--airport", "ESGG", "--speed", "600", "--weather"]
    argv += [str(WEATHER), "--data-dir", str(tmp_path / "srv"), "--out", str(out), *extra]
    code = main(argv)
    results = json.loads(out.with_suffix(".json").read_text())
    page = out.read_text()
    assert page.count("data:image/png;base64,") == 3  # the three figures, embedded
    assert "http://" not in page and "https://" not in page  # self-contained
    return code, results


def _common(results: dict) -> None:
    inv = results["invariants"]
    assert inv["changes_after_freeze"] == 0
    assert inv["separation_violations"] == 0
    assert results["separation"]["versions_checked"] > 10
    assert results["n_flights"] >= 4
    # every replayed flight was scheduled and its STA at freeze compared with its landing
    assert results["sequence"]["n"] == results["n_flights"]
    assert -1.0 <= results["sequence"]["tau"] <= 1.0
    at20 = results["eta"]["20 NM"]
    assert at20["aman"]["n"] >= 3 and at20["flow_median"]["n"] >= 3
    assert at20["aman"]["median_abs"] < 600  # a sane ETA, not a unit or epoch mistake
    assert results["compute"]["batch"]["n"] == results["n_batches"] > 100
    assert results["compute"]["batch"]["p99"] is not None
    # the disk was timed beside the server this replay started (replay/disk_probe.py)
    probe = results["compute"]["disk_probe"]
    assert probe["n"] > 10 and 0 < probe["p50_ms"] <= probe["max_ms"]
    assert 0 <= results["compute"]["late_with_disk_stall"] <= results["compute"]["batch"]["late"]
    assert results["cross_fitting"]["libraries"]  # learnt here, without the replayed fold


@pytest.mark.slow
def test_replay_sqlite_survives_a_sigkill(tmp_path):
    code, results = _replay(
        tmp_path,
        "--from",
        "2019-04-10T06:50:00Z",
        "--to",
        "2019-04-10T07:20:00Z",
        "--kill-server-at",
        "2019-04-10T07:05:00Z",
        "--freeze-horizon-s",
        "600",
    )
    assert code == 0
    _common(results)
    [resume] = results["resume"]
    assert resume["flights_before"] >= 1
    assert resume["lost"] == [] and resume["frozen_moved"] == []
    assert resume["version_after"] == resume["version_before"]
    assert results["compute"]["rss_mb_max"] > 50  # measured on the server process
    assert _instant("2019-04-10T06:50:00Z") == results["setup"]["start"]


@pytest.mark.slow
def test_replay_postgresql(tmp_path, postgres_url):
    code, results = _replay(
        tmp_path,
        "--database-url",
        postgres_url,
        "--from",
        "2019-04-10T06:55:00Z",
        "--to",
        "2019-04-10T07:20:00Z",
    )
    assert code == 0
    _common(results)
    assert results["setup"]["database"] == "postgresql+psycopg"
