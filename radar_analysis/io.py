"""Track ingestion: CSV, Parquet and JSON (records or lines), optionally gzipped.

The input columns are those of the HTTP contract (DESIGN.md §4, OpenSky state-vector style):
``icao24, callsign, timestamp, latitude, longitude, altitude`` [ft], ``groundspeed`` [kt],
``track`` [deg], optional ``vertical_rate`` [ft/min]; or a :class:`~radar_analysis.presets.Preset`
maps a real file's own layout onto them. The result is a :class:`TrackTable` in SI with the
canonical columns :data:`COLUMNS`, validated, sorted per flight, with the counts of what was
dropped.
"""

from __future__ import annotations

import gzip
import io
import json
import zlib
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from planner.units import FPM, FT, KT
from radar_analysis.errors import MissingColumnsError, TimestampParseError, TrackFormatError
from radar_analysis.presets import Preset

#: Columns every input must carry (after a preset's mapping). ``groundspeed`` and ``track`` are
#: derived from positions and time when absent (the ESGG file has neither).
REQUIRED_COLUMNS: tuple[str, ...] = (
    "icao24",
    "callsign",
    "timestamp",
    "latitude",
    "longitude",
    "altitude",
)
OPTIONAL_COLUMNS: tuple[str, ...] = ("groundspeed", "track", "vertical_rate")

#: Canonical SI columns of a :class:`TrackTable`: ``time`` [POSIX s UTC], ``lat``/``lon`` [deg],
#: ``altitude`` [m], ``groundspeed`` [m/s] (NaN where absent), ``track`` [deg], ``vertical_rate``
#: [m/s]; ``flight_id`` is ``icao24`` and ``callsign`` joined (the flight key).
COLUMNS: tuple[str, ...] = (
    "flight_id",
    "icao24",
    "callsign",
    "time",
    "lat",
    "lon",
    "altitude",
    "groundspeed",
    "track",
    "vertical_rate",
)

# Bounds of a physically possible arrival point; outside them a point is a decoding error.
_MAX_ALTITUDE_FT = 60_000.0
_MIN_ALTITUDE_FT = -1_500.0
_MAX_GROUNDSPEED_KT = 800.0


@dataclass(frozen=True)
class IngestReport:
    """What ingestion read and dropped (counts of rows/points)."""

    n_rows: int
    n_points: int
    n_flights: int
    n_duplicates_dropped: int
    n_impossible_dropped: int
    start: float
    end: float


@dataclass(frozen=True)
class TrackTable:
    """Validated tracks in SI, sorted by ``flight_id`` then ``time`` (columns :data:`COLUMNS`)."""

    frame: pd.DataFrame
    report: IngestReport
    # Where the data set declares its tracks end ("runway" | "final"; None: not declared), from
    # its preset or upload parameters (radar_analysis.landing).
    track_end: str | None = None


def _decompress(data: bytes) -> bytes:
    if data[:2] == b"\x1f\x8b":
        try:
            return gzip.decompress(data)
        except (OSError, EOFError, zlib.error) as exc:
            raise TrackFormatError(f"corrupt gzip stream: {exc}") from exc
    return data


MAX_HEADER_BYTES = 4096  # a CSV file's first line (its header, or a data line) at most


def check_first_line(data: bytes) -> None:
    """Refuse a CSV whose first line is longer than :data:`MAX_HEADER_BYTES`.

    The delimiter is sniffed on the first line (``csv.Sniffer``, as pandas' ``sep=None``),
    which costs ~70 microseconds per byte: one 3 MB line held a worker for minutes.
    """
    end = data.find(b"\n", 0, MAX_HEADER_BYTES + 1)
    if end < 0 and len(data) > MAX_HEADER_BYTES:
        raise TrackFormatError(
            f"the CSV's first line is longer than {MAX_HEADER_BYTES} bytes: not a track file"
        )


def _read_raw(data: bytes, preset: Preset | None) -> pd.DataFrame:
    """Parse bytes into a DataFrame, sniffing Parquet (magic ``PAR1``), JSON or CSV."""
    data = _decompress(data)
    head = data.lstrip()[:1]
    try:
        if data[:4] == b"PAR1":
            return pd.read_parquet(io.BytesIO(data))
        if head in (b"[", b"{"):
            if head == b"[":
                return pd.DataFrame.from_records(json.loads(data))
            return pd.read_json(io.BytesIO(data), lines=True, dtype=False)
        check_first_line(data)
        if preset is not None:
            return preset.read_csv(data)
        return pd.read_csv(io.BytesIO(data), sep=None, engine="python")
    except (ValueError, json.JSONDecodeError, pd.errors.ParserError, UnicodeDecodeError) as exc:
        raise TrackFormatError(f"cannot parse the track file: {exc}") from exc


def _parse_timestamps(col: pd.Series) -> np.ndarray:
    """POSIX seconds [s] from numbers (POSIX s) or ISO-8601 strings; first bad row raises."""
    numeric = pd.to_numeric(col, errors="coerce")
    if numeric.notna().all():
        return numeric.to_numpy(dtype=np.float64)
    parsed = pd.to_datetime(col, utc=True, errors="coerce", format="mixed")
    bad = np.flatnonzero(parsed.isna().to_numpy() & numeric.isna().to_numpy())
    if bad.size:
        row = int(bad[0])
        raise TimestampParseError(
            f"unparsable timestamp {col.iloc[row]!r} in row {row}",
            loc=("timestamp", row),
            extra={"row": row, "value": str(col.iloc[row])},
        )
    seconds = (parsed - pd.Timestamp(0, tz="UTC")).dt.total_seconds().to_numpy(np.float64)
    return np.where(numeric.notna().to_numpy(), numeric.to_numpy(np.float64), seconds)


def _float(df: pd.DataFrame, name: str) -> np.ndarray:
    if name not in df.columns:
        return np.full(len(df), np.nan)
    return pd.to_numeric(df[name], errors="coerce").to_numpy(dtype=np.float64)


def _key(df: pd.DataFrame, name: str) -> np.ndarray:
    return df[name].fillna("").astype(str).str.strip().to_numpy(dtype=object)


def check_columns(raw: pd.DataFrame) -> None:
    """Raise :class:`MissingColumnsError` listing the required columns ``raw`` lacks."""
    missing = [c for c in REQUIRED_COLUMNS if c not in raw.columns]
    if missing:
        raise MissingColumnsError(
            f"missing required columns: {', '.join(missing)}",
            loc=("file",),
            extra={"missing_columns": missing},
        )


def canonical_points(raw: pd.DataFrame, preset: Preset | None = None) -> pd.DataFrame:
    """Every row of ``raw`` (the contract's columns, aviation units, after a preset's
    :meth:`~Preset.apply`) as the canonical SI columns :data:`COLUMNS`, unfiltered.

    Raises :class:`MissingColumnsError` and :class:`TimestampParseError` (0-based row of
    ``raw``). Used per file by :func:`tracks_from_frame` and per batch by the streaming reader.
    """
    check_columns(raw)
    raw = raw.reset_index(drop=True)
    time = _parse_timestamps(raw["timestamp"])
    icao24 = _key(raw, "icao24")
    callsign = _key(raw, "callsign")
    frame = pd.DataFrame(
        {
            "flight_id": np.char.add(
                np.char.add(icao24.astype(str), "-"), callsign.astype(str)
            ).astype(object),
            "icao24": icao24,
            "callsign": callsign,
            "time": time,
            "lat": _float(raw, "latitude"),
            "lon": _float(raw, "longitude"),
            "altitude": _float(raw, "altitude") * FT,
            "groundspeed": _float(raw, "groundspeed") * KT,
            "track": _float(raw, "track"),
            "vertical_rate": _float(raw, "vertical_rate") * FPM,
        }
    )
    if preset is not None and preset.flight_key_is_callsign:
        frame["flight_id"] = frame["callsign"]
    return frame


def possible_points(frame: pd.DataFrame) -> np.ndarray:
    """Boolean mask of the canonical points inside the possible ranges (lat ±90°, lon ±180°,
    altitude -1,500..60,000 ft, ground speed 0..800 kt or absent, finite time)."""
    gs = frame["groundspeed"].to_numpy()
    lat, lon = frame["lat"].to_numpy(), frame["lon"].to_numpy()
    alt, t = frame["altitude"].to_numpy(), frame["time"].to_numpy()
    with np.errstate(invalid="ignore"):
        mask = (
            (lat >= -90.0)
            & (lat <= 90.0)
            & (lon >= -180.0)
            & (lon <= 180.0)
            & (alt >= _MIN_ALTITUDE_FT * FT)
            & (alt <= _MAX_ALTITUDE_FT * FT)
            & (np.isnan(gs) | ((gs >= 0.0) & (gs <= _MAX_GROUNDSPEED_KT * KT)))
            & np.isfinite(t)
        )
    return np.asarray(mask, dtype=bool)


def tracks_from_frame(raw: pd.DataFrame, preset: Preset | None = None) -> TrackTable:
    """Validate a DataFrame with the contract's columns (aviation units) into a :class:`TrackTable`.

    Raises :class:`MissingColumnsError` listing absent required columns and
    :class:`TimestampParseError` naming the first unparsable row. Rows with the same flight and
    timestamp are duplicates (the first is kept); points outside the possible ranges (lat ±90°,
    lon ±180°, altitude -1,500..60,000 ft, ground speed 0..800 kt, NaN positions) are dropped.
    """
    if preset is not None:
        raw = preset.apply(raw)
    n_rows = len(raw)
    frame = canonical_points(raw, preset)
    possible = possible_points(frame)
    n_impossible = int((~possible).sum())
    frame = frame[possible]
    before = len(frame)
    frame = frame.drop_duplicates(subset=["flight_id", "time"], keep="first")
    n_dup = before - len(frame)
    frame = frame.sort_values(["flight_id", "time"], kind="stable").reset_index(drop=True)
    report = IngestReport(
        n_rows=n_rows,
        n_points=len(frame),
        n_flights=int(frame["flight_id"].nunique()),
        n_duplicates_dropped=n_dup,
        n_impossible_dropped=n_impossible,
        start=float(frame["time"].min()) if len(frame) else float("nan"),
        end=float(frame["time"].max()) if len(frame) else float("nan"),
    )
    return TrackTable(
        frame=frame, report=report, track_end=preset.track_end if preset is not None else None
    )


def read_tracks(source: bytes | str | Path, preset: Preset | None = None) -> TrackTable:
    """Read a track file (CSV, Parquet, JSON records/lines; gzipped or not) into a TrackTable.

    ``source`` is the file's bytes or its path. ``preset`` maps a known real layout (e.g. the
    ESGG and EIDW files) onto the contract's columns; without it the file must carry them.
    """
    data = Path(source).read_bytes() if isinstance(source, str | Path) else source
    if not data:
        raise TrackFormatError("empty track file")
    return tracks_from_frame(_read_raw(data, preset), preset)
