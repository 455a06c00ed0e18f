"""Stored path libraries: save, load (parsed once per version), serialise, and the learning job.

Documents are stored in SI (``radar_analysis.library_io`` layout). A parsed library is cached
per process under ``path_library:<id>:<updated_at>`` in ``state.caches``, so repeated matches
and plans do not re-parse it; a PUT changes ``updated_at`` and so the key.
"""

from __future__ import annotations

import time
from datetime import date, datetime
from pathlib import Path
from typing import Any

from sqlalchemy import bindparam, select
from sqlalchemy.orm import Session

from app.deps import AppState
from app.errors import NotFound, Unprocessable
from app.jobs import JobContext, register_job_kind
from app.schemas.radar import PathLibraryOut, json_safe
from app.services.track_store import preset_for
from app.settings import get_settings
from app.store.blobs import get_blob
from app.store.models import PathLibraryRow, TrackSet, new_id, utcnow
from app.store.repo import get_or_404
from planner.paths import PathLibrary
from planner.units import NM
from radar_analysis.build import BuildParams, build_path_library
from radar_analysis.errors import RadarAnalysisError
from radar_analysis.io import TrackTable, read_tracks
from radar_analysis.landing import LandingCriteria
from radar_analysis.library_io import library_from_dict, library_to_dict
from radar_analysis.scale import ScaleParams
from radar_analysis.segment import airport_position
from radar_analysis.time_to_go import TimeToGoModel
from radar_analysis.track_store import TrackStore

JOB_KIND = "path_library"


# --------------------------------------------------------------------------------------------
# Storage and the per-process cache


def _cache_key(library_id: str, updated_at: datetime) -> str:
    return f"path_library:{library_id}:{updated_at.isoformat()}"


def forget_library(state: AppState, library_id: str) -> None:
    prefix = f"path_library:{library_id}:"
    for key in [k for k in state.caches if k.startswith(prefix)]:
        state.caches.pop(key, None)


def save_library(
    session: Session,
    library: PathLibrary,
    *,
    library_id: str | None = None,
    source_job_id: str | None = None,
    provenance: dict[str, Any] | None = None,
) -> tuple[PathLibraryRow, bool]:
    """Create or replace the row holding ``library`` (the caller commits).

    Returns the row and whether it was created. ``provenance`` is merged into the document's
    ``clustering`` (e.g. the track set it was learnt from).
    """
    document = library_to_dict(library)
    if provenance:
        document["clustering"] = {**document["clustering"], **provenance}
    document = json_safe(document)
    now = utcnow()
    row = session.get(PathLibraryRow, library_id) if library_id else None
    created = row is None
    if row is None:
        row = PathLibraryRow(id=library_id or new_id(), created_at=now)
        session.add(row)
    row.airport_icao = library.airport_icao
    row.runway = library.runway
    row.document = document
    row.source_job_id = source_job_id
    row.updated_at = now
    session.flush()
    return row, created


_LIBRARIES = PathLibraryRow.__table__
_VERSION = select(_LIBRARIES.c.updated_at).where(_LIBRARIES.c.id == bindparam("id"))


def load_library(session: Session, state: AppState, library_id: str) -> PathLibrary:
    """The stored library ``library_id``, parsed once per version (404 if there is none).

    Only the id and version are read on a cache hit, not the document.
    """
    # a prepared Core statement on the session's connection: a third of the ORM query's cost
    updated = session.connection().execute(_VERSION, {"id": library_id}).scalar()
    if updated is None:
        raise NotFound(f"no path library {library_id}", loc=("path", "library_id"))
    key = _cache_key(library_id, updated)
    lib = state.caches.get(key)
    if not isinstance(lib, PathLibrary):
        row = session.get(PathLibraryRow, library_id)
        if row is None:  # deleted in between
            raise NotFound(f"no path library {library_id}", loc=("path", "library_id"))
        lib = library_from_dict(row.document)
        forget_library(state, library_id)
        state.caches[_cache_key(library_id, row.updated_at)] = lib
    return lib


# How long a one-off plan reuses a library's version check [s] (load_library_recent). A
# library replaced through another worker process may still be planned on for that long; this
# process forgets it at once (forget_library drops every key of the library).
LIBRARY_TTL_S = 1.0


def load_library_recent(session: Session, state: AppState, library_id: str) -> PathLibrary:
    """:func:`load_library`, its version check reused for :data:`LIBRARY_TTL_S` (``POST
    /v1/plans``: a burst of plans on one library reads its row once a second, not once a
    plan). The live schedule keeps :func:`load_library`'s check per update."""
    key = f"path_library:{library_id}:recent"
    hit = state.caches.get(key)
    now = time.monotonic()
    if isinstance(hit, tuple) and hit[1] > now:
        lib: PathLibrary = hit[0]
        return lib
    lib = load_library(session, state, library_id)
    state.caches[key] = (lib, now + LIBRARY_TTL_S)
    return lib


def library_row(session: Session, library_id: str) -> PathLibraryRow:
    row = get_or_404(
        session, PathLibraryRow, library_id, what="path library", loc=("path", "library_id")
    )
    return row


def library_out(row: PathLibraryRow, lib: PathLibrary) -> PathLibraryOut:
    """Serialise a stored library."""
    return PathLibraryOut.from_domain(
        lib,
        id=row.id,
        source_job_id=row.source_job_id,
        created_at=row.created_at,
        updated_at=row.updated_at,
    )


# --------------------------------------------------------------------------------------------
# The learning job


def run_path_library_job(ctx: JobContext) -> dict[str, Any]:
    """Job ``path_library``: read the stored tracks, learn the library, add its row.

    Progress is the fraction of DTW pairs done. A build that fails (no arrival into the
    airport, too few tracks for the clusters asked) fails the job and writes nothing.
    """
    p = ctx.params
    table, provenance = _job_tracks(ctx.session, p)
    params = BuildParams(
        radius=float(p["radius_nm"]) * NM,
        n_clusters=p.get("n_clusters"),
        min_cluster_size=int(p["min_cluster_size"]),
        dtw_window_fraction=p.get("dtw_window_fraction"),
        resample_points=int(p["resample_points"]),
        landing=LandingCriteria(track_end=p.get("track_end")),
        include_go_arounds=bool(p.get("include_go_arounds", False)),
        learn_eta_model=bool(p.get("learn_eta_model", True)),
        scale=ScaleParams(scheduler=get_settings().dask_scheduler),
    )
    res = build_path_library(
        table, p["airport_icao"], params, runway=p.get("runway"), progress=ctx.progress
    )
    row, _ = save_library(
        ctx.session,
        res.library,
        source_job_id=ctx.job_id,
        provenance=provenance,
    )
    return {"path_library_id": row.id}


def _job_tracks(session: Session, p: dict[str, Any]) -> tuple[TrackTable, dict[str, Any]]:
    """The tracks a build job learns from: its track set, or its day range of the airport's
    track store (``params["track_store"]``: the store's root and the ISO days), with the
    provenance the library records."""
    rng = p.get("track_store")
    if rng:
        table = TrackStore(Path(rng["root"])).read(
            date.fromisoformat(rng["from_day"]), date.fromisoformat(rng["to_day"])
        )
        days = {k: rng[k] for k in ("from_day", "to_day")}
        return table, {"track_store": {"airport_icao": p["airport_icao"], **days}}
    ts = session.get(TrackSet, p["track_set_id"])
    if ts is None:
        raise RadarAnalysisError(f"track set {p['track_set_id']} no longer exists")
    data = get_blob(session, ts.sha256)
    if data is None:
        raise RadarAnalysisError(f"the content of track set {ts.id} is missing")
    return read_tracks(data, preset_for(ts.options_key or "opensky")), {"track_set_id": ts.id}


register_job_kind(JOB_KIND, run_path_library_job)


def time_model(lib: PathLibrary) -> TimeToGoModel:
    """The library's stored time model (``clustering["time_model"]``), else the default one
    (a hand-made library without it; a PUT validates a given one)."""
    stored = lib.clustering.get("time_model")
    if not isinstance(stored, dict):
        return TimeToGoModel()
    try:
        return TimeToGoModel.from_dict(stored)
    except (TypeError, ValueError) as exc:  # a document stored before PUT validated it
        raise Unprocessable(
            f"the library's time model is malformed: {exc}", loc=("path", "library_id")
        ) from exc


def library_center(lib: PathLibrary) -> tuple[float, float]:
    """The point the library's local plane is centred on (the airport)."""
    c = lib.clustering
    if c.get("airport_lat") is not None and c.get("airport_lon") is not None:
        return float(c["airport_lat"]), float(c["airport_lon"])
    ap = airport_position(lib.airport_icao)
    return ap.lat, ap.lon
