"""The day-partitioned track store: streaming ingestion of daily files, per-day reports,
date-range reads, and all-or-nothing runs.

Data: the real EIDW week (tests/data/tracks/EIDW_PM_WEST_dataset_week2.csv.gz, 24 arrivals of
2022-07-08..14, PROVENANCE.md) cut into one file per UTC day as an OpenSky-style daily dump
would be. No real flight of that week crosses midnight UTC, so one copy has every time shifted
by -3 h 24 min, which puts the early-morning arrivals across midnight.
"""

from __future__ import annotations

import gzip
import shutil
from datetime import date
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from planner.units import NM
from radar_analysis.errors import TrackFormatError
from radar_analysis.io import read_tracks
from radar_analysis.landing import select_arrivals
from radar_analysis.presets import EIDW
from radar_analysis.segment import airport_position, segment_flights
from radar_analysis.store_ingest import IngestParams, ingest_paths
from radar_analysis.track_store import JOURNAL, STAGING, TrackStore, day_of, write_day_file

DATA = Path(__file__).parents[1] / "data" / "tracks"
EIDW_FILE = DATA / "EIDW_PM_WEST_dataset_week2.csv.gz"
SHIFT_S = -(3 * 3600 + 24 * 60)
SMALL = IngestParams(block_bytes=32 << 10, batch_rows=2_000)


def _daily_files(directory: Path, shift: float = 0.0) -> Path:
    """The EIDW week as one headerless space-separated file per UTC day of each point."""
    directory.mkdir(parents=True, exist_ok=True)
    by_day: dict[int, list[str]] = {}
    with gzip.open(EIDW_FILE, "rt", encoding="utf-8") as src:
        for line in src:
            f = line.split(" ")
            t = int(f[2]) + int(shift)
            f[2] = str(t)
            by_day.setdefault(t // 86_400, []).append(" ".join(f))
    for d, lines in by_day.items():
        day = date.fromordinal(date(1970, 1, 1).toordinal() + d)
        (directory / f"EIDW_{day.isoformat()}.csv").write_text("".join(lines), encoding="utf-8")
    return directory


def _flights(frame: pd.DataFrame, max_gap: float = 300.0) -> set[tuple[str, float, float, int]]:
    """Each flight segment as (key, first time, last time, points): comparable across reads."""
    segs = segment_flights(
        read_tracks(b"x", None) if frame is None else _table(frame), max_gap, min_points=1
    )
    return {(s.id.split("#")[0], float(s.time[0]), float(s.time[-1]), len(s)) for s in segs}


def _table(frame: pd.DataFrame):  # type: ignore[no-untyped-def]
    from radar_analysis.io import IngestReport, TrackTable

    frame = frame.sort_values(["flight_id", "time"], kind="stable").reset_index(drop=True)
    return TrackTable(frame, IngestReport(0, 0, 0, 0, 0, 0.0, 0.0))


def _shifted_whole(tmp_path: Path) -> pd.DataFrame:
    """The whole shifted week read at once by the ordinary reader (the reference)."""
    frames = [
        read_tracks(p, EIDW).frame
        for p in sorted(_daily_files(tmp_path / "ref", SHIFT_S).iterdir())
    ]
    return pd.concat(frames, ignore_index=True)


def test_directory_of_daily_files_is_stored_by_day_with_reports(tmp_path: Path) -> None:
    days_dir = _daily_files(tmp_path / "in")
    store = TrackStore(tmp_path / "store")
    params = IngestParams(airport=airport_position("EIDW"), block_bytes=32 << 10)
    res = ingest_paths(store, [days_dir], EIDW, params)

    whole = read_tracks(EIDW_FILE, EIDW)
    # one partition per day of the week, named as hive partitions
    names = sorted(p.name for p in store.root.iterdir() if p.name.startswith("day="))
    assert names == [f"day=2022-07-{d:02d}" for d in range(8, 15)]
    assert all((store.root / n / "part-0.parquet").is_file() for n in names)
    assert not (store.root / STAGING).exists()
    # several batches per file were read, and every row is in one day's report
    assert res.n_batches > len(names)
    assert sum(r.n_rows for r in res.days) == whole.report.n_rows == res.n_rows
    assert sum(r.n_points for r in res.days) == whole.report.n_points
    reports = store.days()
    assert [r.day for r in reports] == [date(2022, 7, d) for d in range(8, 15)]
    for r in reports:
        assert r.airport_icao == "EIDW"
        assert r.n_arrivals is not None
        assert r.n_arrivals + sum(r.excluded_by_reason.values()) == r.n_flights
        assert r.sources == (str(days_dir / f"EIDW_{r.day.isoformat()}.csv"),)
    # the days' classifications add up to the whole file's (select_arrivals on all of it)
    sel = select_arrivals(segment_flights(whole), airport_position("EIDW"), 60.0 * NM)
    assert sum(r.n_arrivals or 0 for r in reports) == len(sel.arrivals) == 22
    for reason, n in sel.counts.items():
        assert sum(r.excluded_by_reason[reason] for r in reports) == n, reason
    assert sum(r.runways.get("28L", 0) for r in reports) == 22
    # the store holds exactly the points of the file
    stored = store.read(date(2022, 7, 1), date(2022, 7, 31))
    assert _flights(stored.frame) == _flights(whole.frame)
    assert stored.track_end == "runway"


def test_flights_crossing_midnight_are_whole_on_the_day_they_land(tmp_path: Path) -> None:
    days_dir = _daily_files(tmp_path / "in", SHIFT_S)
    reference = _shifted_whole(tmp_path)
    flights = _flights(reference)
    crossing = [f for f in flights if day_of(np.array([f[1]]))[0] != day_of(np.array([f[2]]))[0]]
    assert len(crossing) >= 3  # the shift makes the early arrivals cross midnight
    store = TrackStore(tmp_path / "store")
    ingest_paths(store, [days_dir], EIDW, SMALL)
    for r in store.days():
        got = _flights(store.read(r.day, r.day).frame)
        # exactly the flights whose last point is on that day, with all their points
        want = {
            f for f in flights if day_of(np.array([f[2]]))[0] == (r.day - date(1970, 1, 1)).days
        }
        assert got == want, r.day
        assert r.n_flights == len(want)


def test_date_range_returns_exactly_the_flights_of_those_days(tmp_path: Path) -> None:
    store = TrackStore(tmp_path / "store")
    ingest_paths(store, [_daily_files(tmp_path / "in", SHIFT_S)], EIDW, SMALL)
    flights = _flights(_shifted_whole(tmp_path))
    lo, hi = date(2022, 7, 9), date(2022, 7, 11)
    got = _flights(store.read(lo, hi).frame)
    epoch = date(1970, 1, 1)
    want = {
        f for f in flights if (lo - epoch).days <= day_of(np.array([f[2]]))[0] <= (hi - epoch).days
    }
    assert got == want
    assert 0 < len(want) < len(flights)


def test_daily_files_ingested_in_separate_runs_join_flights_across_midnight(
    tmp_path: Path,
) -> None:
    days_dir = _daily_files(tmp_path / "in", SHIFT_S)
    one = TrackStore(tmp_path / "one")
    ingest_paths(one, [days_dir], EIDW, SMALL)
    apart = TrackStore(tmp_path / "apart")
    for f in sorted(days_dir.iterdir(), reverse=True):  # one run per file, newest first
        ingest_paths(apart, [f], EIDW, SMALL)
    whole = (date(2022, 7, 1), date(2022, 7, 31))
    assert _flights(apart.read(*whole).frame) == _flights(one.read(*whole).frame)
    assert [(r.day, r.n_points, r.n_flights, r.n_rows) for r in apart.days()] == [
        (r.day, r.n_points, r.n_flights, r.n_rows) for r in one.days()
    ]


def test_reingesting_a_day_stores_nothing_twice(tmp_path: Path) -> None:
    days_dir = _daily_files(tmp_path / "in")
    store = TrackStore(tmp_path / "store")
    ingest_paths(store, [days_dir], EIDW, SMALL)
    before = {r.day: r for r in store.days()}
    day = days_dir / "EIDW_2022-07-11.csv"
    ingest_paths(store, [day], EIDW, SMALL)
    after = {r.day: r for r in store.days()}
    r0, r1 = before[date(2022, 7, 11)], after[date(2022, 7, 11)]
    assert r1.n_points == r0.n_points
    assert r1.n_duplicates_dropped == r0.n_duplicates_dropped + r0.n_rows
    assert r1.n_rows == 2 * r0.n_rows


def _snapshot(store: TrackStore) -> dict[str, bytes]:
    return {
        str(p.relative_to(store.root)): p.read_bytes()
        for p in sorted(store.root.rglob("*.parquet"))
    }


def test_a_failure_mid_ingest_leaves_every_day_as_it_was(tmp_path: Path) -> None:
    days_dir = _daily_files(tmp_path / "in")
    store = TrackStore(tmp_path / "store")
    first = sorted(days_dir.iterdir())[:3]
    ingest_paths(store, first, EIDW, SMALL)
    before = _snapshot(store)
    assert len(before) == 3

    seen = []

    def fail_after_two(report: object) -> None:
        seen.append(report)
        if len(seen) == 2:
            raise OSError("disk full (simulated by the callback)")

    with pytest.raises(OSError, match="disk full"):
        ingest_paths(store, [days_dir], EIDW, SMALL, on_day=fail_after_two)
    assert _snapshot(store) == before  # two new day files were written, none was published
    assert not (store.root / STAGING).exists()
    assert not (store.root / JOURNAL).exists()

    # an unreadable file among good ones: nothing is stored either
    bad = tmp_path / "bad"
    shutil.copytree(days_dir, bad)
    (bad / "EIDW_2022-07-12.csv").write_bytes(b"\x1f\x8b\x08\x00garbage")
    with pytest.raises(TrackFormatError):
        ingest_paths(store, [bad], EIDW, SMALL)
    assert _snapshot(store) == before


def test_an_interrupted_commit_is_rolled_forward(tmp_path: Path) -> None:
    """A run that crashed after its journal was committed: the next read finishes its moves."""
    store = TrackStore(tmp_path / "store")
    ingest_paths(store, [_daily_files(tmp_path / "in")], EIDW, SMALL)
    old = store.days()[0]
    frame = store.read(old.day, old.day).frame
    staged = store.root / STAGING / "run" / "out.parquet"
    newer = type(old)(**{**old.__dict__, "sources": ("replayed",)})
    write_day_file(staged, frame, newer)
    target = store.day_path(old.day)
    (store.root / JOURNAL).write_text(
        f'[["{staged.relative_to(store.root)}", "{target.relative_to(store.root)}"]]'
    )
    assert store.days()[0].sources == ("replayed",)
    assert not (store.root / JOURNAL).exists()
    assert not (store.root / STAGING).exists()


def test_reading_an_empty_range_names_the_field(tmp_path: Path) -> None:
    store = TrackStore(tmp_path / "store")
    ingest_paths(store, [_daily_files(tmp_path / "in")], EIDW, SMALL)
    from radar_analysis.track_store import TrackStoreError

    with pytest.raises(TrackStoreError) as err:
        store.read(date(2023, 1, 1), date(2023, 1, 31))
    assert err.value.loc == ("from_day",)
