"""Streaming track reading: a track file as a sequence of bounded batches, never whole.

The formats are those of :func:`radar_analysis.io.read_tracks` (CSV, Parquet, JSON lines;
optionally gzipped). CSV goes through ``pyarrow.csv.open_csv`` (one block of ``block_bytes`` at a
time, only the columns the contract needs), Parquet through ``ParquetFile.iter_batches``, JSON
lines through pandas' ``chunksize`` reader. Each batch is converted by the same code as a whole
file (:func:`~radar_analysis.io.canonical_points`), so a streamed file yields the same points.
A JSON *array* cannot be parsed piecewise and is the one format read at once (it is refused
above ``max_array_bytes``).
"""

from __future__ import annotations

import csv
import gzip
import json
import zlib
from collections.abc import Iterator
from contextlib import ExitStack
from dataclasses import dataclass
from pathlib import Path
from typing import IO, cast

import pandas as pd
import pyarrow as pa
import pyarrow.csv as pacsv
import pyarrow.parquet as pq

from radar_analysis.errors import TimestampParseError, TrackFormatError
from radar_analysis.io import (
    OPTIONAL_COLUMNS,
    REQUIRED_COLUMNS,
    canonical_points,
    check_first_line,
)
from radar_analysis.presets import Preset

#: A track file: a path, or an open binary file (seekable for Parquet).
Source = str | Path | IO[bytes]

_NEEDED = (*REQUIRED_COLUMNS, *OPTIONAL_COLUMNS)
_TEXT_COLUMNS = ("icao24", "callsign", "timestamp")
_SNIFF_BYTES = 64 * 1024


@dataclass(frozen=True)
class PointBatch:
    """One batch of a file: ``frame`` holds every row in the canonical SI columns
    (:data:`~radar_analysis.io.COLUMNS`, unfiltered); ``first_row`` is its first row's 0-based
    index in the file."""

    frame: pd.DataFrame
    first_row: int


def _open(source: Source, stack: ExitStack) -> IO[bytes]:
    if isinstance(source, str | Path):
        return stack.enter_context(open(source, "rb"))
    return source


def _head(f: IO[bytes]) -> bytes:
    start = f.tell()
    head = f.read(_SNIFF_BYTES)
    f.seek(start)
    return head


def _source_names(preset: Preset | None, header: list[str]) -> tuple[list[str], dict[str, str]]:
    """The file's columns to read and each one's contract name (after the preset's rename)."""
    rename = dict(preset.rename) if preset is not None else {}
    wanted: list[str] = []
    to_contract: dict[str, str] = {}
    for name in header:
        contract = rename.get(name, name)
        if contract in _NEEDED and contract not in to_contract.values():
            wanted.append(name)
            to_contract[name] = contract
    return wanted, to_contract


def _csv_layout(text: str, preset: Preset | None) -> tuple[list[str], str, int]:
    """Column names, delimiter and header rows to skip of a CSV file from its first lines.

    A preset with fixed ``names`` is headerless; otherwise the header is the first line and the
    delimiter is sniffed as pandas' ``sep=None`` does (``csv.Sniffer``). A data line with one
    field more than the header means a leading unnamed index column (pandas reads it as the
    index; the ``osn`` cluster-4 file has one).
    """
    sep = preset.sep if preset is not None else None
    if preset is not None and preset.names is not None:
        delimiter = " " if sep == r"\s+" else (sep or ",")
        return list(preset.names), delimiter, 0
    check_first_line(text.encode("utf-8", errors="replace"))
    lines = text.splitlines()
    if len(lines) < 2:
        raise TrackFormatError("a CSV track file needs a header line and data")
    if sep is not None and len(sep) == 1:
        delimiter = sep
    else:
        try:
            delimiter = csv.Sniffer().sniff(lines[0], delimiters=",;\t| ").delimiter
        except csv.Error as exc:
            raise TrackFormatError(f"cannot tell the CSV delimiter: {exc}") from exc
    header = next(csv.reader([lines[0]], delimiter=delimiter))
    first = next(csv.reader([lines[1]], delimiter=delimiter))
    if delimiter == " ":
        header = [h for h in header if h]
        first = [v for v in first if v]
    if len(first) == len(header) + 1:
        header = ["_index", *header]
    return header, delimiter, 1


def _csv_batches(
    stream: IO[bytes], preset: Preset | None, block_bytes: int, text: str
) -> Iterator[pd.DataFrame]:
    names, delimiter, skip = _csv_layout(text, preset)
    names = [n or f"_unnamed{i}" for i, n in enumerate(names)]
    wanted, to_contract = _source_names(preset, names)
    types = {w: pa.string() if to_contract[w] in _TEXT_COLUMNS else pa.float64() for w in wanted}
    try:
        reader = pacsv.open_csv(
            pa.PythonFile(stream, mode="r"),
            read_options=pacsv.ReadOptions(
                column_names=names, skip_rows=skip, block_size=block_bytes
            ),
            parse_options=pacsv.ParseOptions(delimiter=delimiter),
            convert_options=pacsv.ConvertOptions(
                include_columns=wanted, column_types=types, strings_can_be_null=False
            ),
        )
        for batch in reader:
            frame = batch.to_pandas()
            yield frame.rename(columns=to_contract)
    except pa.ArrowInvalid as exc:
        raise TrackFormatError(f"cannot parse the track file: {exc}") from exc


def _parquet_batches(stream: IO[bytes], preset: Preset | None, rows: int) -> Iterator[pd.DataFrame]:
    try:
        pf = pq.ParquetFile(stream)
        wanted, to_contract = _source_names(preset, pf.schema_arrow.names)
        for batch in pf.iter_batches(batch_size=rows, columns=wanted):
            yield batch.to_pandas().rename(columns=to_contract)
    except (pa.ArrowInvalid, OSError) as exc:
        raise TrackFormatError(f"cannot parse the Parquet track file: {exc}") from exc


def _json_batches(stream: IO[bytes], rows: int, max_array_bytes: int) -> Iterator[pd.DataFrame]:
    head = _head(stream).lstrip()[:1]
    try:
        if head == b"[":
            data = stream.read(max_array_bytes + 1)
            if len(data) > max_array_bytes:
                raise TrackFormatError(
                    f"a JSON array track file is read at once and is limited to "
                    f"{max_array_bytes} bytes; send JSON lines, CSV or Parquet to stream it"
                )
            yield pd.DataFrame.from_records(json.loads(data))
            return
        with pd.read_json(stream, lines=True, dtype=False, chunksize=rows) as reader:
            yield from reader
    except (ValueError, UnicodeDecodeError) as exc:  # JSONDecodeError is a ValueError
        raise TrackFormatError(f"cannot parse the JSON track file: {exc}") from exc


def iter_raw_batches(
    source: Source,
    preset: Preset | None = None,
    *,
    block_bytes: int = 4 << 20,
    batch_rows: int = 200_000,
    max_array_bytes: int = 256 << 20,
) -> Iterator[pd.DataFrame]:
    """The file's rows in batches, with the contract's column names (a preset's renaming done,
    its unit scaling not yet): ``block_bytes`` [bytes] of CSV text or ``batch_rows`` rows of
    Parquet / JSON lines at a time."""
    with ExitStack() as stack:
        f = _open(source, stack)
        head = _head(f)
        if not head:
            raise TrackFormatError("empty track file")
        if head[:2] == b"\x1f\x8b":
            gz = gzip.GzipFile(fileobj=f, mode="rb")
            stack.callback(gz.close)
            f = cast(IO[bytes], gz)
            try:
                head = f.read(_SNIFF_BYTES)
                f.seek(0)  # a gzip stream rewinds by decompressing again: 64 KiB here
            except (OSError, EOFError, zlib.error) as exc:
                raise TrackFormatError(f"corrupt gzip stream: {exc}") from exc
        if head[:4] == b"PAR1":
            yield from _parquet_batches(f, preset, batch_rows)
            return
        if head.lstrip()[:1] in (b"[", b"{"):
            yield from _json_batches(f, batch_rows, max_array_bytes)
            return
        try:
            text = head.decode("utf-8", errors="strict")
        except UnicodeDecodeError:
            text = head[: len(head) - 4].decode("utf-8", errors="replace")
        yield from _csv_batches(f, preset, block_bytes, text)


def iter_point_batches(
    source: Source,
    preset: Preset | None = None,
    *,
    block_bytes: int = 4 << 20,
    batch_rows: int = 200_000,
) -> Iterator[PointBatch]:
    """The file's rows as canonical SI point batches (:func:`~radar_analysis.io.canonical_points`
    per batch; nothing dropped yet). An unparsable timestamp names its row in the file."""
    offset = 0
    for raw in iter_raw_batches(source, preset, block_bytes=block_bytes, batch_rows=batch_rows):
        if preset is not None:
            raw = preset.apply(raw)
        try:
            frame = canonical_points(raw, preset)
        except TimestampParseError as exc:
            row = int(exc.extra.get("row", 0)) + offset
            raise TimestampParseError(
                f"unparsable timestamp {exc.extra.get('value')!r} in row {row}",
                loc=("timestamp", row),
                extra={"row": row, "value": exc.extra.get("value")},
            ) from exc
        yield PointBatch(frame=frame, first_row=offset)
        offset += len(raw)
