"""The track store: ``POST /v1/track-store/{airport_icao}`` (stream a file into the airport's
days), ``GET /v1/track-store/{airport_icao}/days`` (the stored days and their reports).

A library is learnt from a day range with ``POST /v1/path-libraries`` and ``track_store:
{from_day, to_day}``. Directories of daily files go in with ``aman tracks ingest``.
"""

from __future__ import annotations

from datetime import date
from pathlib import Path
from typing import Annotated

from fastapi import APIRouter, File, Form, Query, UploadFile

from app.auth import PlannerDep, ReaderDep
from app.deps import StateDep
from app.errors import Unprocessable, responses
from app.routing import AmanRoute
from app.schemas.ids import IcaoPath
from app.schemas.radar import PresetName
from app.schemas.track_store import DayReportOut, TrackDayList, TrackStoreIngestOut
from app.services.track_days import ingest_upload, known_airport, store_for

router = APIRouter(prefix="/v1/track-store", tags=["radar analysis"], route_class=AmanRoute)


@router.post(
    "/{airport_icao}",
    status_code=201,
    summary="Stream a track file into the airport's track store (stored by UTC day)",
    responses=responses(401, 403, 413, 415, 422),
)
def ingest_track_file(
    airport_icao: IcaoPath,
    file: Annotated[UploadFile, File(description="The track file (any day or days)")],
    state: StateDep,
    _: PlannerDep,
    preset: Annotated[
        PresetName,
        Form(description="Column layout, as for POST /v1/tracks"),
    ] = "opensky",
) -> TrackStoreIngestOut:
    """The file is read in batches (never whole), its points are split by UTC day, each flight
    is given to the day of its last point (its landing) and every day it touches is merged with
    the stored one (points already stored are duplicates). Each day's report counts the rows
    read, the points dropped by reason and the flights, with the arrivals into the airport and
    the others by reason. All the run's days are written and fsynced before the answer, and a
    refused file changes no day. Missing columns, an unparsable timestamp (its 0-based row) or a
    corrupt file are a 422 naming the file, binary content that is not Parquet or gzip a 415."""
    known_airport(airport_icao, ("path", "airport_icao"))
    name = Path(file.filename or "tracks").name
    res = ingest_upload(state.settings, airport_icao, file.file, name, preset)
    return TrackStoreIngestOut.from_domain(airport_icao.upper(), res)


@router.get(
    "/{airport_icao}/days",
    summary="The stored days of the airport's track store, with their reports",
    responses=responses(401, 422),
)
def list_track_days(
    airport_icao: IcaoPath,
    state: StateDep,
    _: ReaderDep,
    from_day: Annotated[date | None, Query(description="First UTC day (ISO date)")] = None,
    to_day: Annotated[date | None, Query(description="Last UTC day, inclusive")] = None,
) -> TrackDayList:
    """Every stored day in the range (all when omitted), oldest first; an airport without a
    store has none."""
    if from_day is not None and to_day is not None and to_day < from_day:
        raise Unprocessable("to_day is before from_day", loc=("query", "to_day"))
    days = store_for(state.settings, airport_icao).days(from_day, to_day)
    return TrackDayList(items=[DayReportOut.from_domain(r) for r in days])
