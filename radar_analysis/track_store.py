"""A track store: months of tracks as Parquet files partitioned by UTC day, with per-day reports.

Layout under the store's ``root`` (one store per airport in the service)::

    root/day=2019-04-10/part-0.parquet   one file per day (hive partitioning, column ``day``)
    root/_staging/<run>/...              an ingest run's files until it commits
    root/_journal.json                   present only while a committed run moves its files
    root/.ingest.lock, .commit.lock      advisory locks (fcntl.flock)

A day's file holds the canonical SI columns of :data:`radar_analysis.io.COLUMNS`, sorted by
flight then time, and its :class:`DayReport` in the Parquet key-value metadata (key
``aman.day_report``), so the points and the report of a day are replaced together by one
rename: no second system has to agree with the files. A flight (a flight key split at time gaps
longer than ``max_gap``, as :func:`radar_analysis.segment.segment_flights` splits it) belongs
to the day of its last point, its landing for an arrival; one that lands after midnight keeps
its points of the evening before with it.

Writes are durable and all-or-nothing per ingest run: every new day file is written and
fsynced under ``_staging``, then a journal naming the moves is written, fsynced and renamed into
place (the commit point), then each file is renamed over its day and the directories fsynced.
A run that fails before the commit changes nothing; one interrupted after it is rolled forward
by the next ingest or read (:meth:`TrackStore.recover`). Readers hold the commit lock shared,
so they never see half of a run's days.
"""

from __future__ import annotations

import contextlib
import fcntl
import json
import os
import shutil
from collections.abc import Iterator
from dataclasses import asdict, dataclass, field
from datetime import UTC, date, datetime, timedelta
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.dataset as ds
import pyarrow.parquet as pq

from radar_analysis.errors import RadarAnalysisError
from radar_analysis.io import COLUMNS, IngestReport, TrackTable

DAY_FILE = "part-0.parquet"
REPORT_KEY = b"aman.day_report"
STAGING = "_staging"
JOURNAL = "_journal.json"
_EPOCH = date(1970, 1, 1)
_DAY_S = 86_400.0
_STRINGS = ("flight_id", "icao24", "callsign")
#: Arrow schema of a day file (the partition column ``day`` is the directory name).
SCHEMA = pa.schema([(c, pa.string()) if c in _STRINGS else (c, pa.float64()) for c in COLUMNS])
#: Rows per Parquet row group of a day file: readers stream a day group by group.
ROW_GROUP = 65_536


class TrackStoreError(RadarAnalysisError):
    """A track store that cannot be read or written as asked (a day range without data, ...)."""


@dataclass(frozen=True)
class DayReport:
    """What one UTC day of the store holds and what ingestion dropped for it.

    ``n_rows`` rows read with a time on that day; ``n_impossible_dropped`` of them outside the
    possible ranges, ``n_duplicates_dropped`` with a flight and time already stored;
    ``n_points`` points stored with the day's ``n_flights`` flights (segments; each on the day
    of its last point, so ``start`` [POSIX s] can be the evening before); ``sources`` the files
    read. With an airport, ``n_arrivals`` flights land on one of its runways and
    ``excluded_by_reason`` counts the others by :data:`radar_analysis.landing.REASONS` plus
    ``too_few_points`` (fewer than ``min_points``), so ``n_arrivals + sum(excluded) ==
    n_flights``; ``runways`` counts arrivals per runway. ``max_gap`` [s] split the flights.
    """

    day: date
    n_rows: int
    n_points: int
    n_flights: int
    n_duplicates_dropped: int
    n_impossible_dropped: int
    start: float
    end: float
    sources: tuple[str, ...]
    track_end: str | None = None
    airport_icao: str | None = None
    n_arrivals: int | None = None
    excluded_by_reason: dict[str, int] = field(default_factory=dict)
    runways: dict[str, int] = field(default_factory=dict)
    max_gap: float = 300.0
    ingested_at: float = 0.0

    def to_json(self) -> bytes:
        """The report as stored in the day file's metadata (UTF-8 JSON, ISO day)."""
        doc = asdict(self)
        doc["day"] = self.day.isoformat()
        doc["sources"] = list(self.sources)
        for key in ("start", "end"):
            doc[key] = None if not np.isfinite(doc[key]) else doc[key]
        return json.dumps(doc, sort_keys=True).encode()

    @classmethod
    def from_json(cls, data: bytes) -> DayReport:
        """Parse :meth:`to_json`'s output."""
        doc = json.loads(data)
        doc["day"] = date.fromisoformat(doc["day"])
        doc["sources"] = tuple(doc.get("sources") or ())
        for key in ("start", "end"):
            doc[key] = float("nan") if doc.get(key) is None else float(doc[key])
        return cls(**doc)


def day_of(time: np.ndarray) -> np.ndarray:
    """UTC day number (days since 1970-01-01) of POSIX times [s]."""
    return np.floor(time / _DAY_S).astype(np.int64)


def day_date(number: int) -> date:
    """The date of a UTC day number."""
    return _EPOCH + timedelta(days=int(number))


def day_number(day: date) -> int:
    """The UTC day number of a date."""
    return (day - _EPOCH).days


def fsync_dir(path: Path) -> None:
    """Flush a directory's entries (a rename or a new file in it) to disk."""
    fd = os.open(path, os.O_RDONLY | os.O_DIRECTORY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def write_day_file(path: Path, frame: pd.DataFrame, report: DayReport) -> None:
    """Write one day's points (canonical columns) and report to ``path`` and fsync it."""
    table = pa.Table.from_pandas(frame[list(COLUMNS)], schema=SCHEMA, preserve_index=False)
    table = table.replace_schema_metadata({REPORT_KEY: report.to_json()})
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "wb") as f:
        pq.write_table(table, f, row_group_size=ROW_GROUP, compression="zstd")
        f.flush()
        os.fsync(f.fileno())


def read_report(path: Path) -> DayReport:
    """The report stored in a day file's metadata (its footer only is read)."""
    meta = pq.read_schema(path).metadata or {}
    if REPORT_KEY not in meta:
        raise TrackStoreError(f"{path} carries no day report")
    return DayReport.from_json(meta[REPORT_KEY])


@contextlib.contextmanager
def _flock(path: Path, mode: int) -> Iterator[None]:
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "a+b") as f:
        fcntl.flock(f.fileno(), mode)
        try:
            yield
        finally:
            fcntl.flock(f.fileno(), fcntl.LOCK_UN)


@dataclass(frozen=True)
class TrackStore:
    """The store rooted at ``root`` (module doc). Reading and listing never modify it except to
    roll forward a committed, interrupted run; :mod:`radar_analysis.store_ingest` writes it."""

    root: Path

    # ---- locks, journal, layout

    def ingest_lock(self) -> contextlib.AbstractContextManager[None]:
        """Held (exclusive) for a whole ingest run: runs into one store are serialised."""
        return _flock(self.root / ".ingest.lock", fcntl.LOCK_EX)

    def commit_lock(self, shared: bool) -> contextlib.AbstractContextManager[None]:
        """Exclusive while a run renames its files; shared while a reader opens the files."""
        return _flock(self.root / ".commit.lock", fcntl.LOCK_SH if shared else fcntl.LOCK_EX)

    def day_path(self, day: date) -> Path:
        """The file of ``day``."""
        return self.root / f"day={day.isoformat()}" / DAY_FILE

    def commit(self, moves: list[tuple[Path, Path]]) -> None:
        """Atomically replace each move's target by its (fsynced) source: journal, then renames.

        The caller holds the ingest lock. After the journal's rename the run is committed: a
        crash later is rolled forward by :meth:`recover`.
        """
        journal = self.root / JOURNAL
        tmp = self.root / STAGING / f"{JOURNAL}.tmp"
        doc = [[str(a.relative_to(self.root)), str(b.relative_to(self.root))] for a, b in moves]
        with open(tmp, "w", encoding="utf-8") as f:
            json.dump(doc, f)
            f.flush()
            os.fsync(f.fileno())
        with self.commit_lock(shared=False):
            os.replace(tmp, journal)
            fsync_dir(self.root)
            self._apply_journal()

    def _apply_journal(self) -> None:
        journal = self.root / JOURNAL
        moves = json.loads(journal.read_text(encoding="utf-8"))
        new_dirs = False
        for _, dst in moves:
            target = self.root / dst
            if not target.parent.exists():
                target.parent.mkdir(parents=True)
                new_dirs = True
        if new_dirs:
            fsync_dir(self.root)
        for src, dst in moves:
            source, target = self.root / src, self.root / dst
            if source.exists():  # else moved before an interruption
                os.replace(source, target)
                fsync_dir(target.parent)
        journal.unlink()
        fsync_dir(self.root)

    def recover(self) -> None:
        """Roll a committed, interrupted run forward and remove abandoned staging files.

        Takes the ingest lock itself; call it with no run in progress in this process.
        """
        if not self.root.exists():
            return
        with self.ingest_lock():
            self._recover_locked()

    def _recover_locked(self) -> None:
        if (self.root / JOURNAL).exists():
            with self.commit_lock(shared=False):
                self._apply_journal()
        staging = self.root / STAGING
        if staging.exists():
            shutil.rmtree(staging)

    def _recover_if_idle(self) -> None:
        """Roll forward an interrupted commit when no ingest is running (readers call it)."""
        if not (self.root / JOURNAL).exists():
            return
        with open(self.root / ".ingest.lock", "a+b") as f:
            try:
                fcntl.flock(f.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                return  # a run is committing right now; the commit lock orders the reader
            try:
                self._recover_locked()
            finally:
                fcntl.flock(f.fileno(), fcntl.LOCK_UN)

    # ---- reading

    def _day_dirs(self, from_day: date | None, to_day: date | None) -> list[tuple[date, Path]]:
        out: list[tuple[date, Path]] = []
        if not self.root.exists():
            return out
        for d in self.root.glob("day=*"):
            try:
                day = date.fromisoformat(d.name.removeprefix("day="))
            except ValueError:
                continue
            in_range = (from_day is None or day >= from_day) and (to_day is None or day <= to_day)
            if in_range and (d / DAY_FILE).exists():
                out.append((day, d / DAY_FILE))
        return sorted(out)

    def days(self, from_day: date | None = None, to_day: date | None = None) -> list[DayReport]:
        """The reports of the stored days in ``[from_day, to_day]`` (inclusive), oldest first."""
        if not self.root.exists():
            return []  # (and no directory is created for a store nobody wrote)
        self._recover_if_idle()
        with self.commit_lock(shared=True):
            return [read_report(p) for _, p in self._day_dirs(from_day, to_day)]

    def read(self, from_day: date, to_day: date) -> TrackTable:
        """The tracks of the flights of the days ``[from_day, to_day]`` (inclusive) as one
        :class:`TrackTable` (sorted by flight then time), read with a partition filter on
        ``day`` so no other day's file is opened. Raises :class:`TrackStoreError` when the
        range holds no stored day. The table's ``track_end`` is the days' when they agree."""
        if self.root.exists():
            self._recover_if_idle()
        with contextlib.ExitStack() as stack:
            if self.root.exists():
                stack.enter_context(self.commit_lock(shared=True))
            reports = [read_report(p) for _, p in self._day_dirs(from_day, to_day)]
            if not reports:
                raise TrackStoreError(
                    f"no stored day between {from_day.isoformat()} and {to_day.isoformat()}",
                    loc=("from_day",),
                )
            dataset = ds.dataset(
                self.root,
                format="parquet",
                partitioning=ds.partitioning(pa.schema([("day", pa.string())]), flavor="hive"),
            )
            day = ds.field("day")
            table = dataset.to_table(
                columns=list(COLUMNS),
                filter=(day >= from_day.isoformat()) & (day <= to_day.isoformat()),
            )
        frame = table.to_pandas()
        for c in _STRINGS:
            frame[c] = frame[c].astype(object)
        frame = frame.sort_values(["flight_id", "time"], kind="stable").reset_index(drop=True)
        ends = {r.track_end for r in reports}
        report = IngestReport(
            n_rows=sum(r.n_rows for r in reports),
            n_points=len(frame),
            n_flights=int(frame["flight_id"].nunique()),
            n_duplicates_dropped=sum(r.n_duplicates_dropped for r in reports),
            n_impossible_dropped=sum(r.n_impossible_dropped for r in reports),
            start=float(frame["time"].min()) if len(frame) else float("nan"),
            end=float(frame["time"].max()) if len(frame) else float("nan"),
        )
        return TrackTable(
            frame=frame, report=report, track_end=ends.pop() if len(ends) == 1 else None
        )


def now_posix() -> float:
    """Now [POSIX s]."""
    return datetime.now(UTC).timestamp()


def report_dict(report: DayReport) -> dict[str, Any]:
    """The report as a plain dict (ISO day), e.g. for a JSON answer."""
    return dict(json.loads(report.to_json()))
