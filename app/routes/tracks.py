"""Track sets: ``POST /v1/tracks`` (upload), ``GET /v1/tracks[/{id}]``, ``DELETE``.

A track file is stored content-addressed (sha256) with its ingestion report; the same bytes read
with the same preset are the same track set, so a re-upload answers the existing one (201, same
id). A refused file stores nothing.
"""

from __future__ import annotations

import codecs
import gzip
import io
import zlib
from pathlib import Path
from typing import Annotated

from fastapi import APIRouter, File, Form, UploadFile
from fastapi.responses import Response
from sqlalchemy import select
from sqlalchemy.orm import Session

from app.auth import PlannerDep, ReaderDep
from app.deps import SessionDep
from app.errors import Unprocessable, UnsupportedMediaType, responses
from app.schemas.radar import PresetName, TrackSetList, TrackSetOut, track_meta
from app.store.blobs import delete_blob_if_unused, put_blob, sha256_of
from app.store.models import TrackSet
from app.store.repo import commit_or_existing, get_or_404
from radar_analysis.errors import RadarAnalysisError
from radar_analysis.io import TrackTable, read_tracks
from radar_analysis.presets import PRESETS, Preset

router = APIRouter(prefix="/v1/tracks", tags=["radar analysis"])

DEMO_TRACK_SET_ID = "demo-esgg-tracks"
DEMO_TRACK_FILE = "radar/ESGG_190410_actual_trajectories_with_IDs.csv.gz"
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


def _in_file(exc: RadarAnalysisError) -> RadarAnalysisError:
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
        raise _in_file(exc) from exc
    r = table.report
    if r.n_points == 0:
        raise Unprocessable(
            f"no valid track point in the file ({r.n_rows} rows read, "
            f"{r.n_impossible_dropped} impossible points dropped)",
            loc=("body", "file"),
        )
    return table


def _find(session: Session, digest: str, preset: str) -> TrackSet | None:
    return session.scalar(
        select(TrackSet).where(TrackSet.sha256 == digest, TrackSet.options_key == preset)
    )


def store_track_set(
    session: Session, data: bytes, filename: str, preset: str, track_set_id: str | None = None
) -> TrackSet:
    """Ingest and store ``data`` (the caller commits); the existing row for the same content."""
    digest = sha256_of(data)
    existing = _find(session, digest, preset)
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


@router.post(
    "",
    status_code=201,
    summary="Upload a track file (CSV, Parquet, JSON records/lines; optionally gzipped)",
    responses=responses(401, 403, 413, 415, 422),
)
def upload_tracks(
    file: Annotated[UploadFile, File(description="The track file")],
    session: SessionDep,
    _: PlannerDep,
    preset: Annotated[
        PresetName,
        Form(
            description="Column layout: `opensky` (the contract's columns: icao24, callsign, "
            "timestamp, latitude, longitude, altitude [ft], groundspeed [kt], track [deg], "
            "vertical_rate [ft/min]), or `esgg` / `eidw` for those real files"
        ),
    ] = "opensky",
) -> TrackSetOut:
    """Validate the tracks (required columns, timestamps, per-flight order; duplicates and
    impossible points dropped and counted) and store the file content-addressed. The same
    bytes with the same preset answer the existing track set (201, same id). Missing columns
    are a 422 listing them (`missing_columns`), an unparsable timestamp a 422 naming the first
    bad 0-based data row (`row`), binary content that is not Parquet or gzip a 415."""
    data = file.file.read()
    name = Path(file.filename or "tracks").name
    row = store_track_set(session, data, name, preset)
    row = commit_or_existing(session, row, lambda: _find(session, sha256_of(data), preset))
    return track_set_out(row)


@router.get("", summary="List track sets", responses=responses(401))
def list_tracks(session: SessionDep, _: ReaderDep) -> TrackSetList:
    """Every stored track set, newest first."""
    rows = session.scalars(select(TrackSet).order_by(TrackSet.created_at.desc())).all()
    return TrackSetList(items=[track_set_out(r) for r in rows])


@router.get("/{track_set_id}", summary="A track set", responses=responses(401, 404))
def get_tracks(track_set_id: str, session: SessionDep, _: ReaderDep) -> TrackSetOut:
    """A track set's contents summary and ingestion report."""
    row = get_or_404(
        session, TrackSet, track_set_id, what="track set", loc=("path", "track_set_id")
    )
    return track_set_out(row)


@router.delete(
    "/{track_set_id}",
    status_code=204,
    summary="Delete a track set",
    responses=responses(401, 403, 404),
)
def delete_tracks(track_set_id: str, session: SessionDep, _: PlannerDep) -> Response:
    """Delete the track set (and its bytes when no other track set uses them). Path libraries
    learnt from it are kept."""
    row = get_or_404(
        session, TrackSet, track_set_id, what="track set", loc=("path", "track_set_id")
    )
    digest = row.sha256
    session.delete(row)
    session.flush()
    delete_blob_if_unused(session, digest)
    session.commit()
    return Response(status_code=204)


def load_demo(session: Session, demo_dir: Path) -> None:
    """The ESGG tracks of 2019-04-10 as track set ``demo-esgg-tracks`` (preset ``esgg``)."""
    path = demo_dir / DEMO_TRACK_FILE
    store_track_set(session, path.read_bytes(), path.name, "esgg", DEMO_TRACK_SET_ID)
