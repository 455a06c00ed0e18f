"""Track sets: ``POST /v1/tracks`` (upload), ``GET /v1/tracks[/{id}]``, ``DELETE``.

A track file is stored content-addressed (sha256) with its ingestion report; the same bytes read
with the same preset are the same track set, so a re-upload answers the existing one (201, same
id). A refused file stores nothing.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

from fastapi import APIRouter, File, Form, UploadFile
from fastapi.responses import Response
from sqlalchemy import select
from sqlalchemy.orm import Session

from app.auth import PlannerDep, ReaderDep
from app.deps import SessionDep
from app.errors import responses
from app.routing import AmanRoute
from app.schemas.ids import IdPath
from app.schemas.radar import PresetName, TrackSetList, TrackSetOut
from app.services.track_store import find_track_set, store_track_set, track_set_out
from app.store.blobs import delete_blob_if_unused, sha256_of
from app.store.models import TrackSet
from app.store.repo import commit_or_existing, get_or_404

router = APIRouter(prefix="/v1/tracks", tags=["radar analysis"], route_class=AmanRoute)

DEMO_TRACK_SET_ID = "demo-esgg-tracks"
DEMO_TRACK_FILE = "radar/ESGG_190410_actual_trajectories_with_IDs.csv.gz"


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
    row = commit_or_existing(session, row, lambda: find_track_set(session, sha256_of(data), preset))
    return track_set_out(row)


@router.get("", summary="List track sets", responses=responses(401))
def list_tracks(session: SessionDep, _: ReaderDep) -> TrackSetList:
    """Every stored track set, newest first."""
    rows = session.scalars(select(TrackSet).order_by(TrackSet.created_at.desc())).all()
    return TrackSetList(items=[track_set_out(r) for r in rows])


@router.get("/{track_set_id}", summary="A track set", responses=responses(401, 404))
def get_tracks(track_set_id: IdPath, session: SessionDep, _: ReaderDep) -> TrackSetOut:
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
def delete_tracks(track_set_id: IdPath, session: SessionDep, _: PlannerDep) -> Response:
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
