"""Stored track sets: validate and read a track file, store it, find it, serialise its row.

A track file is stored content-addressed (sha256) with its ingestion report; the same bytes read
with the same preset are the same track set.
"""

from __future__ import annotations

import codecs
import gzip
import io
import zlib

from sqlalchemy import select
from sqlalchemy.orm import Session

from app.errors import Unprocessable, UnsupportedMediaType
from app.schemas.radar import TrackSetOut, track_meta
from app.store.blobs import put_blob, sha256_of
from app.store.models import TrackSet
from radar_analysis.errors import RadarAnalysisError
from radar_analysis.io import TrackTable, read_tracks
from radar_analysis.presets import PRESETS, Preset

_SNIFF_BYTES = 64 * 1024


def preset_for(name: str) -> Preset | None:
    """The column-mapping preset called ``name``; ``opensky`` (the contract's columns) is none."""
    return None if name == "opensky" else PRESETS[name]


def _head(data: bytes) -> bytes | None:
    """The first bytes of the content, inflated if gzipped (``None``: a corrupt gzip stream)."""
    if data[:2] != b"\x1f\x8b":
        return data[:_SNIFF_BYTES]
    try:
        with gzip.GzipFile(fileobj=io.BytesIO(data)) as f:
            return f.read(_SNIFF_BYTES)
    except (OSError, EOFError, zlib.error):
        return None


def check_media(data: bytes) -> None:
    """Refuse content that is none of the accepted formats (415), or empty (422)."""
    if not data:
        raise Unprocessable("the uploaded file is empty", loc=("body", "file"))
    head = _head(data)
    if head is None or head[:4] == b"PAR1":
        return  # a corrupt gzip stream is named by the reader (422)
    try:
        text = codecs.getincrementaldecoder("utf-8")().decode(head, final=False)
    except UnicodeDecodeError:
        text = None
    if text is None or "\x00" in text:
        raise UnsupportedMediaType(
            "binary content that is neither Parquet nor gzip: send CSV, JSON (records or "
            "lines) or Parquet, optionally gzipped",
            loc=("body", "file"),
        )


def in_file(exc: RadarAnalysisError) -> RadarAnalysisError:
    """The reader's error located in the uploaded file (``body.file...``)."""
    loc = tuple(exc.loc or ())
    if loc[:1] == ("file",):
        loc = loc[1:]
    exc.loc = ("body", "file", *loc)
    return exc


def ingest(data: bytes, preset: str) -> TrackTable:
    """Validate and read a track file; 415/422 naming the reason when it is refused."""
    check_media(data)
    try:
        table = read_tracks(data, preset_for(preset))
    except RadarAnalysisError as exc:
        raise in_file(exc) from exc
    r = table.report
    if r.n_points == 0:
        raise Unprocessable(
            f"no valid track point in the file ({r.n_rows} rows read, "
            f"{r.n_impossible_dropped} impossible points dropped)",
            loc=("body", "file"),
        )
    return table


def find_track_set(session: Session, digest: str, preset: str) -> TrackSet | None:
    return session.scalar(
        select(TrackSet).where(TrackSet.sha256 == digest, TrackSet.options_key == preset)
    )


def store_track_set(
    session: Session, data: bytes, filename: str, preset: str, track_set_id: str | None = None
) -> TrackSet:
    """Ingest and store ``data`` (the caller commits); the existing row for the same content."""
    digest = sha256_of(data)
    existing = find_track_set(session, digest, preset)
    if existing is not None:
        return existing
    table = ingest(data, preset)
    put_blob(session, data)
    row = TrackSet(
        sha256=digest,
        filename=filename[-255:] or "tracks",
        options_key=preset,
        meta=track_meta(preset, table.report),
    )
    if track_set_id is not None:
        row.id = track_set_id
    session.add(row)
    session.flush()
    return row


def track_set_out(row: TrackSet) -> TrackSetOut:
    """Serialise a track-set row."""
    return TrackSetOut.from_meta(
        id=row.id,
        sha256=row.sha256,
        filename=row.filename,
        meta=row.meta,
        created_at=row.created_at,
    )
