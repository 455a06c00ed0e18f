"""Streaming ingestion into a :class:`~radar_analysis.track_store.TrackStore`.

Two passes, neither holding a whole file: (1) every source is read in batches
(:mod:`radar_analysis.stream`), validated as a whole file is (impossible points dropped and
counted), and its points are appended to staging files by the UTC day of their own time; (2) the
touched days are then taken in order, each with the stored day it replaces and the flights still
open at the previous day's midnight, de-duplicated, split into flights at time gaps, and every
flight is given to the day of its last point; each finished day is written with its report
(:class:`~radar_analysis.track_store.DayReport`). Memory holds one batch in pass 1 and about two
days in pass 2. The run commits all its days at once (``TrackStore.commit``).

A stored day that the run touches is merged with the new points (a point already stored is a
duplicate), and stored neighbours of touched days are re-read too, so a flight that crosses
midnight between two daily files ingested in separate runs is joined again.
"""

from __future__ import annotations

import uuid
from collections import defaultdict
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import cast

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from planner.units import NM
from radar_analysis.io import COLUMNS, IngestReport, TrackTable, possible_points
from radar_analysis.landing import LandingCriteria, TrackEnd, select_arrivals
from radar_analysis.presets import Preset
from radar_analysis.segment import Airport, segment_flights
from radar_analysis.stream import Source, iter_point_batches
from radar_analysis.track_store import (
    SCHEMA,
    STAGING,
    DayReport,
    TrackStore,
    day_date,
    day_number,
    day_of,
    now_posix,
    read_report,
    write_day_file,
)


@dataclass(frozen=True)
class IngestParams:
    """How to ingest: ``max_gap`` [s] splits a flight key into flights; with ``airport``, each
    day's flights are classified (arrivals within ``radius`` [m], ``min_points``) for its report;
    ``block_bytes`` [bytes] of CSV or ``batch_rows`` rows of Parquet/JSON lines per batch."""

    max_gap: float = 300.0
    min_points: int = 10
    airport: Airport | None = None
    radius: float = 60.0 * NM
    block_bytes: int = 4 << 20
    batch_rows: int = 200_000


@dataclass(frozen=True)
class IngestResult:
    """One run: the ``days`` it wrote (touched days and re-read neighbours), ``n_rows`` read,
    ``n_points`` staged (possible points), ``n_batches`` read, ``n_undated_dropped`` rows
    without a usable time (in no day's report)."""

    days: tuple[DayReport, ...]
    n_rows: int
    n_points: int
    n_batches: int
    n_undated_dropped: int
    sources: tuple[str, ...]


@dataclass
class _DayInput:
    n_rows: int = 0
    n_impossible: int = 0
    n_duplicates: int = 0
    sources: set[str] = field(default_factory=set)
    files: list[Path] = field(default_factory=list)


def expand_paths(paths: Iterable[str | Path]) -> list[Path]:
    """Files named by ``paths``: each file itself, each directory's files (recursively, sorted by
    name, hidden ones skipped)."""
    out: list[Path] = []
    for p in map(Path, paths):
        if p.is_dir():
            out.extend(
                f
                for f in sorted(p.rglob("*"))
                if f.is_file() and not any(part.startswith(".") for part in f.relative_to(p).parts)
            )
        else:
            out.append(p)
    return out


def _segments(ids: np.ndarray, time: np.ndarray, max_gap: float) -> tuple[np.ndarray, np.ndarray]:
    """Per point of a flight/time-sorted frame: its flight segment's index and last time [s]."""
    n = len(ids)
    if n == 0:
        return np.zeros(0, np.int64), np.zeros(0)
    new = np.concatenate(([True], (ids[1:] != ids[:-1]) | (np.diff(time) > max_gap)))
    seg = np.cumsum(new) - 1
    starts = np.flatnonzero(new)
    stops = np.append(starts[1:], n)
    return seg, time[stops - 1][seg]


def _sorted(frame: pd.DataFrame) -> pd.DataFrame:
    return frame.sort_values(["flight_id", "time"], kind="stable").reset_index(drop=True)


def _empty() -> pd.DataFrame:
    return cast(pd.DataFrame, SCHEMA.empty_table().to_pandas())


def _concat(frames: Sequence[pd.DataFrame]) -> pd.DataFrame:
    """Frames of the canonical columns joined (the non-empty ones: no dtype guessing)."""
    parts = [f for f in frames if len(f)]
    return pd.concat(parts, ignore_index=True) if parts else _empty()


def _read_file(path: Path) -> pd.DataFrame:
    # ParquetFile, not pq.read_table: that would add the hive ``day`` column of the path
    return cast(pd.DataFrame, pq.ParquetFile(path).read(columns=list(COLUMNS)).to_pandas())


class _Run:
    """One ingest run's state (module doc); ``commit`` publishes what it wrote."""

    def __init__(self, store: TrackStore, preset: Preset | None, params: IngestParams) -> None:
        self.store = store
        self.preset = preset
        self.params = params
        self.dir = store.root / STAGING / uuid.uuid4().hex
        self.inputs: dict[int, _DayInput] = defaultdict(_DayInput)
        self.n_rows = self.n_points = self.n_batches = self.n_undated = 0
        self.written: list[tuple[Path, Path]] = []
        self.reports: list[DayReport] = []

    # pass 1
    def stage(self, name: str, source: Source) -> None:
        p = self.params
        for batch in iter_point_batches(
            source, self.preset, block_bytes=p.block_bytes, batch_rows=p.batch_rows
        ):
            self.n_batches += 1
            frame = batch.frame
            time = frame["time"].to_numpy()
            dated = np.isfinite(time)
            ok = possible_points(frame)
            self.n_rows += len(frame)
            self.n_undated += int((~dated).sum())
            self.n_points += int(ok.sum())
            days = np.where(dated, day_of(np.where(dated, time, 0.0)), -(1 << 40))
            for d in np.unique(days[dated]):
                on_day = days == d
                inp = self.inputs[int(d)]
                inp.n_rows += int(on_day.sum())
                inp.n_impossible += int((on_day & ~ok).sum())
                inp.sources.add(name)
                keep = frame[on_day & ok]
                if len(keep):
                    path = self.dir / "in" / f"{int(d)}" / f"b{self.n_batches:07d}.parquet"
                    path.parent.mkdir(parents=True, exist_ok=True)
                    pq.write_table(
                        pa.Table.from_pandas(keep, schema=SCHEMA, preserve_index=False), path
                    )
                    inp.files.append(path)

    # pass 2
    def _read_day(self, d: int) -> tuple[pd.DataFrame, DayReport | None]:
        """The stored day (first: its points win duplicates) and the staged points of day d."""
        parts = []
        stored = self.store.day_path(day_date(d))
        old = read_report(stored) if stored.exists() else None
        if old is not None:
            parts.append(_read_file(stored))
        parts.extend(_read_file(f) for f in self.inputs[d].files)
        return _concat(parts), old

    def build_days(self, on_day: Callable[[DayReport], None] | None) -> None:
        touched = set(self.inputs)
        days = set(touched)
        for d in touched:  # stored neighbours: a flight may cross their midnight
            for n in (d - 1, d + 1):
                if self.store.day_path(day_date(n)).exists():
                    days.add(n)
        order = sorted(days)
        max_gap = self.params.max_gap
        carry = _empty()
        pending: tuple[int, pd.DataFrame] | None = None
        for i, d in enumerate(order):
            staged, old = self._read_day(d)
            if old is not None:
                inp = self.inputs[d]
                inp.n_rows += old.n_rows
                inp.n_impossible += old.n_impossible_dropped
                inp.n_duplicates += old.n_duplicates_dropped
                inp.sources.update(old.sources)
            frame = _sorted(_concat([carry, staged]))
            dup = frame.duplicated(["flight_id", "time"], keep="first").to_numpy()
            self.inputs[d].n_duplicates += int(dup.sum())
            frame = frame[~dup].reset_index(drop=True)
            time = frame["time"].to_numpy(np.float64)
            _, last = _segments(frame["flight_id"].to_numpy(), time, max_gap)
            last_day = day_of(last)
            returned = frame[last_day < d]  # carried flights that did not go on past midnight
            if pending is not None:
                self._finish(pending[0], _concat([pending[1], returned]), on_day)
            next_is_adjacent = i + 1 < len(order) and order[i + 1] == d + 1
            open_ = (last_day == d) & (last >= (d + 1) * 86_400.0 - max_gap) & next_is_adjacent
            carry = frame[open_]
            pending = (d, frame[(last_day == d) & ~open_])
        if pending is not None:
            self._finish(pending[0], _concat([pending[1], carry]), on_day)

    def _finish(
        self, d: int, frame: pd.DataFrame, on_day: Callable[[DayReport], None] | None
    ) -> None:
        p = self.params
        frame = _sorted(frame)
        for c in ("flight_id", "icao24", "callsign"):
            frame[c] = frame[c].astype(object)
        time = frame["time"].to_numpy(np.float64)
        seg, _ = _segments(frame["flight_id"].to_numpy(), time, p.max_gap)
        n_flights = int(seg[-1] + 1) if len(seg) else 0
        inp = self.inputs[d]
        report = DayReport(
            day=day_date(d),
            n_rows=inp.n_rows,
            n_points=len(frame),
            n_flights=n_flights,
            n_duplicates_dropped=inp.n_duplicates,
            n_impossible_dropped=inp.n_impossible,
            start=float(time.min()) if len(time) else float("nan"),
            end=float(time.max()) if len(time) else float("nan"),
            sources=tuple(sorted(inp.sources)),
            track_end=self.preset.track_end if self.preset is not None else None,
            max_gap=p.max_gap,
            ingested_at=now_posix(),
            **self._classify(frame, n_flights),  # type: ignore[arg-type]
        )
        out = self.dir / "out" / f"{d}.parquet"
        write_day_file(out, frame, report)
        self.written.append((out, self.store.day_path(report.day)))
        self.reports.append(report)
        if on_day is not None:
            on_day(report)

    def _classify(self, frame: pd.DataFrame, n_flights: int) -> dict[str, object]:
        """The day's arrivals and exclusions by reason (``select_arrivals``), with an airport."""
        p = self.params
        if p.airport is None:
            return {}
        end = cast(TrackEnd, self.preset.track_end if self.preset is not None else "runway")
        table = TrackTable(frame=frame, report=_NO_REPORT, track_end=end)
        segments = segment_flights(table, p.max_gap, p.min_points)
        sel = select_arrivals(
            segments,
            p.airport,
            p.radius,
            LandingCriteria(track_end=end),
            p.min_points,
        )
        excluded = dict(sel.counts)
        excluded["too_few_points"] = n_flights - len(segments)
        return {
            "airport_icao": p.airport.icao,
            "n_arrivals": len(sel.arrivals),
            "excluded_by_reason": excluded,
            "runways": sel.runway_counts,
        }


_NO_REPORT = IngestReport(0, 0, 0, 0, 0, float("nan"), float("nan"))


def ingest(
    store: TrackStore,
    sources: Sequence[tuple[str, Source]],
    preset: Preset | None = None,
    params: IngestParams | None = None,
    on_day: Callable[[DayReport], None] | None = None,
) -> IngestResult:
    """Ingest ``sources`` (``(name, path or binary file)`` pairs) into ``store`` (module doc).

    Runs into one store are serialised (its ingest lock). Any error (an unreadable file, a
    failing ``on_day`` callback, a full disk) leaves every stored day as it was; the days are
    durable on disk when this returns. ``on_day`` is called with each day's report once its file
    is written to staging, before the commit.
    """
    p = params or IngestParams()
    store.root.mkdir(parents=True, exist_ok=True)
    with store.ingest_lock():
        store._recover_locked()
        run = _Run(store, preset, p)
        try:
            for name, source in sources:
                run.stage(name, source)
            run.build_days(on_day)
            store.commit(run.written)
        finally:
            store._recover_locked()  # removes this run's staging files (moved or abandoned)
    return IngestResult(
        days=tuple(sorted(run.reports, key=lambda r: r.day)),
        n_rows=run.n_rows,
        n_points=run.n_points,
        n_batches=run.n_batches,
        n_undated_dropped=run.n_undated,
        sources=tuple(name for name, _ in sources),
    )


def ingest_paths(
    store: TrackStore,
    paths: Iterable[str | Path],
    preset: Preset | None = None,
    params: IngestParams | None = None,
    on_day: Callable[[DayReport], None] | None = None,
) -> IngestResult:
    """:func:`ingest` of files and directories of files (:func:`expand_paths`), each named by
    its path."""
    files = expand_paths(paths)
    return ingest(store, [(str(f), f) for f in files], preset, params, on_day)


__all__ = ["IngestParams", "IngestResult", "day_number", "expand_paths", "ingest", "ingest_paths"]
