"""The track store of the service: one :class:`~radar_analysis.track_store.TrackStore` per
airport under ``AMAN_TRACK_STORE_DIR`` (``<root>/<ICAO>/day=YYYY-MM-DD/part-0.parquet``),
ingestion of an uploaded file, and the day range a path-library job reads.

The days and their reports live in the Parquet files (the report in each day file's metadata),
not in the database: a day's points and report are replaced by one rename, and the database
stays small however many months are stored. Replicas share the directory.
"""

from __future__ import annotations

from datetime import date
from pathlib import Path
from typing import IO, Any

from app.errors import Unprocessable
from app.services.track_store import check_media, in_file, preset_for
from app.settings import Settings
from radar_analysis.errors import RadarAnalysisError, UnknownAirportError
from radar_analysis.segment import airport_position
from radar_analysis.store_ingest import IngestParams, IngestResult, ingest
from radar_analysis.track_store import TrackStore

_SNIFF_BYTES = 64 * 1024


def airport_store(root: Path, icao: str) -> TrackStore:
    """The store of ``icao`` under the store root ``root``."""
    return TrackStore(Path(root) / icao.upper())


def store_for(settings: Settings, icao: str) -> TrackStore:
    """The store of ``icao`` under the configured root."""
    return airport_store(settings.effective_track_store_dir, icao)


def known_airport(icao: str, loc: tuple[str | int, ...]) -> None:
    """422 naming ``loc`` when openap does not know the airport."""
    try:
        airport_position(icao)
    except UnknownAirportError as exc:
        raise Unprocessable(exc.message, loc=loc) from exc


def ingest_upload(
    settings: Settings, icao: str, file: IO[bytes], filename: str, preset: str
) -> IngestResult:
    """Stream an uploaded file (a spooled file, never read whole) into the airport's store,
    with its days classified for the airport; 415/422 naming the file when it is refused (then
    no day changes)."""
    head = file.read(_SNIFF_BYTES)
    file.seek(0)
    check_media(head)
    store = store_for(settings, icao)
    params = IngestParams(airport=airport_position(icao))
    try:
        return ingest(store, [(filename, file)], preset_for(preset), params)
    except RadarAnalysisError as exc:
        raise in_file(exc) from exc


def range_params(settings: Settings, icao: str, from_day: date, to_day: date) -> dict[str, Any]:
    """The job parameters naming a day range of the airport's store (422 naming
    ``track_store.from_day`` when no day of the range is stored). The store's directory is
    resolved here, so a job reads the same store on any replica that mounts it alike."""
    store = store_for(settings, icao)
    days = store.days(from_day, to_day)
    if not days:
        raise Unprocessable(
            f"the track store of {icao.upper()} holds no day between {from_day.isoformat()} "
            f"and {to_day.isoformat()}",
            loc=("body", "track_store", "from_day"),
        )
    return {
        "root": str(store.root),
        "from_day": from_day.isoformat(),
        "to_day": to_day.isoformat(),
        "n_days": len(days),
    }
