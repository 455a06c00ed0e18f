"""Path libraries: learn (job), read, put, delete, GeoJSON, and match a live flight.

Documents are stored in SI and served in aviation units (``app.schemas.radar``); storage, the
per-process parse cache and the learning job are in ``app.services.path_library_store``.
"""

from __future__ import annotations

import json
from pathlib import Path

from fastapi import APIRouter, Response
from fastapi.responses import JSONResponse
from sqlalchemy import select
from sqlalchemy.orm import Session

from app.auth import PlannerDep, ReaderDep, ViewerDep
from app.deps import SessionDep, StateDep
from app.errors import Conflict, NotFound, Unprocessable, responses
from app.routing import AmanRoute
from app.schemas.ids import IcaoQuery, IdPath
from app.schemas.radar import (
    JobAccepted,
    MatchIn,
    MatchOut,
    PathFeatureCollection,
    PathLibraryBuildIn,
    PathLibraryIn,
    PathLibraryList,
    PathLibraryOut,
    PathLibrarySummary,
)
from app.services.path_library_store import (
    JOB_KIND,
    forget_library,
    library_out,
    library_row,
    load_library,
    save_library,
    time_model,
)
from app.services.track_days import range_params
from app.store.models import Airport, PathLibraryRow, TrackSet
from planner.aerodromes import UnknownRunwayError
from radar_analysis.errors import EmptyLibraryError, RadarAnalysisError, UnknownAirportError
from radar_analysis.library_io import library_from_dict
from radar_analysis.predict import NoPathForRunwayError, TrackPoints, predict
from radar_analysis.segment import airport_position

router = APIRouter(prefix="/v1/path-libraries", tags=["radar analysis"], route_class=AmanRoute)

DEMO_LIBRARY_ID = "demo-esgg"
DEMO_LIBRARY_FILE = "radar/esgg_path_library.json"
GEOJSON = "application/geo+json"


class GeoJSONResponse(JSONResponse):
    """JSON with the GeoJSON media type (RFC 7946)."""

    media_type = GEOJSON


@router.post(
    "",
    status_code=202,
    summary="Learn a path library from a track set (a job)",
    responses=responses(401, 403, 404, 422),
)
def create_path_library(
    body: PathLibraryBuildIn, session: SessionDep, state: StateDep, _: PlannerDep
) -> JobAccepted:
    """Queue a job that selects the arrivals into the airport, clusters them (DTW + Ward) and
    extracts one path per flow. Poll `GET /v1/jobs/{job_id}`: its progress is the fraction of
    DTW pairs done, its result `{"path_library_id": ...}`. A track set without an arrival
    into the airport fails the job with that message and stores nothing. With `track_store`
    the job reads the airport's stored days `from_day`..`to_day` (UTC, inclusive) instead of
    a track set; a range without a stored day is a 422 naming `track_store.from_day`."""
    if (body.track_set_id is None) == (body.track_store is None):
        raise Unprocessable(
            "give exactly one of track_set_id and track_store", loc=("body", "track_set_id")
        )
    try:
        airport_position(body.airport_icao)
    except UnknownAirportError as exc:
        raise Unprocessable(exc.message, loc=("body", "airport_icao")) from exc
    params = body.model_dump(mode="json")
    if body.track_store is not None:
        r = body.track_store
        params["track_store"] = range_params(
            state.settings, body.airport_icao, r.from_day, r.to_day
        )
    elif session.get(TrackSet, body.track_set_id) is None:
        raise NotFound(f"no track set {body.track_set_id}", loc=("body", "track_set_id"))
    job_id = state.jobs.submit(JOB_KIND, params)
    return JobAccepted(job_id=job_id)


@router.get("", summary="List path libraries", responses=responses(401))
def list_path_libraries(
    session: SessionDep, _: ReaderDep, airport_icao: IcaoQuery = None
) -> PathLibraryList:
    """Stored libraries (optionally of one airport), newest first, without their geometry."""
    q = select(PathLibraryRow).order_by(PathLibraryRow.created_at.desc())
    if airport_icao:
        q = q.where(PathLibraryRow.airport_icao == airport_icao.upper())
    items = []
    for row in session.scalars(q):
        doc = row.document
        paths = doc.get("paths") or []
        items.append(
            PathLibrarySummary(
                id=row.id,
                airport_icao=row.airport_icao,
                runway=row.runway,
                method=(doc.get("clustering") or {}).get("method"),
                n_paths=len(paths),
                path_ids=[str(p.get("id")) for p in paths],
                runways=sorted({str(p["runway"]) for p in paths if p.get("runway")}),
                n_tracks=sum(int(p.get("n_tracks") or 0) for p in paths),
                source_job_id=row.source_job_id,
                created_at=row.created_at,
                updated_at=row.updated_at,
            )
        )
    return PathLibraryList(items=items)


@router.get("/{library_id}", summary="A path library", responses=responses(401, 404))
def get_path_library(
    library_id: IdPath, session: SessionDep, state: StateDep, _: ReaderDep
) -> PathLibraryOut:
    """The library in aviation units: per path its waypoints with altitude [ft] and ground
    speed [kt] ranges, distance [NM], nominal time [s] and nominal speed profile."""
    lib = load_library(session, state, library_id)
    return library_out(library_row(session, library_id), lib)


@router.put(
    "/{library_id}",
    summary="Create or replace a path library (hand-made or imported)",
    responses={
        201: {"model": PathLibraryOut, "description": "Created"},
        **responses(401, 403, 422),
    },
)
def put_path_library(
    library_id: IdPath,
    body: PathLibraryIn,
    response: Response,
    session: SessionDep,
    state: StateDep,
    _: PlannerDep,
) -> PathLibraryOut:
    """The same shape `GET` returns (its derived fields optional: `distance_to_go_nm`,
    `distance_nm`, `nominal_time_s`). Waypoint ranges must be ordered (min ≤ median ≤ max),
    each path needs ≥ 2 waypoints, path ids are unique, the airport must be known. 201 when
    the id is new, 200 when it replaced a library."""
    if body.id is not None and body.id != library_id:
        raise Unprocessable(
            f"body id {body.id!r} differs from the path's {library_id!r}", loc=("body", "id")
        )
    try:
        airport_position(body.airport_icao)
    except UnknownAirportError as exc:
        raise Unprocessable(exc.message, loc=("body", "airport_icao")) from exc
    try:
        lib = body.to_domain()
    except ValueError as exc:
        raise Unprocessable(str(exc), loc=("body", "paths")) from exc
    row, created = save_library(session, lib, library_id=library_id)
    session.commit()
    forget_library(state, library_id)
    response.status_code = 201 if created else 200
    return library_out(row, library_from_dict(row.document))


@router.delete(
    "/{library_id}",
    status_code=204,
    summary="Delete a path library",
    responses=responses(401, 403, 404, 409),
)
def delete_path_library(
    library_id: IdPath, session: SessionDep, state: StateDep, _: PlannerDep
) -> Response:
    """Delete the library; 409 while an airport's configuration names it."""
    row = library_row(session, library_id)
    users = [
        a.icao
        for a in session.scalars(select(Airport))
        if isinstance(a.config, dict) and a.config.get("path_library_id") == library_id
    ]
    if users:
        raise Conflict(
            f"path library {library_id} is used by airport {', '.join(sorted(users))}",
            extra={"airports": sorted(users)},
        )
    session.delete(row)
    session.commit()
    forget_library(state, library_id)
    return Response(status_code=204)


@router.get(
    "/{library_id}/paths.geojson",
    response_class=GeoJSONResponse,
    summary="The library's paths as GeoJSON LineStrings",
    responses=responses(401, 404),
)
def get_path_library_geojson(
    library_id: IdPath, session: SessionDep, state: StateDep, _: ReaderDep
) -> PathFeatureCollection:
    """A FeatureCollection with one LineString per path (`[lon, lat]` through its waypoints);
    the properties carry distance [NM], nominal time [s], the waypoint names and the median
    altitudes [ft] and ground speeds [kt]."""
    return PathFeatureCollection.from_domain(load_library(session, state, library_id), library_id)


@router.post(
    "/{library_id}/match",
    summary="Which flow a live flight is on, and its time to go",
    responses=responses(401, 403, 404, 422),
)
def match_path(
    library_id: IdPath, body: MatchIn, session: SessionDep, state: StateDep, _: ViewerDep
) -> MatchOut:
    """Only the paths of `runways_in_use` are candidates (all when omitted; an unknown runway
    is a 422 naming it). Open-end DTW of the track so far against the beginning of each
    candidate path gives its distance to go (the last point projected on it), the nominal time
    to go on its speed profile (the members' median time from there) and the time to go
    conditioned on the flight's own speed and altitude by the library's time model
    (`clustering.time_model`); each candidate's `probability` is its share of the library's
    arrivals times a Gaussian likelihood of its DTW distance. `time_to_go_p10_s` / `_p50_s` /
    `_p90_s` (to the runway threshold) come from the library's learnt quantile model
    (`clustering.eta_model`, `method` "learnt-quantiles") or, without one, from the conditioned
    nominal and its build-time residual quantiles. The most probable candidate gives the
    top-level fields. Compute-only: nothing is stored."""
    lib = load_library(session, state, library_id)
    model = time_model(lib)
    lat, lon, alt = body.arrays()
    t = body.times()
    track = TrackPoints(time=t, lat=lat, lon=lon, altitude=alt, groundspeed=body.groundspeeds())
    try:
        pred = predict(lib, track, body.runways_in_use, time_model=model)
    except (UnknownRunwayError, NoPathForRunwayError) as exc:
        raise Unprocessable(exc.message, loc=("body", "runways_in_use"), extra=exc.extra) from exc
    except EmptyLibraryError as exc:
        exc.loc = ("path", "library_id")
        raise
    except RadarAnalysisError as exc:
        exc.loc = ("body", *(exc.loc or ()))
        raise
    except ValueError as exc:  # a stored learnt model that does not parse
        raise Unprocessable(
            f"the library's learnt time model is malformed: {exc}", loc=("path", "library_id")
        ) from exc
    return MatchOut.from_domain(pred, body.points[-1].time)


def load_demo(session: Session, demo_dir: Path) -> None:
    """The ESGG library learnt from the demo tracks, as ``demo-esgg``."""
    doc = json.loads((demo_dir / DEMO_LIBRARY_FILE).read_text(encoding="utf-8"))
    lib = library_from_dict(doc)
    # Learnt from the demo track set (app/demo/PROVENANCE.md), which app.routes.tracks loads.
    save_library(
        session, lib, library_id=DEMO_LIBRARY_ID, provenance={"track_set_id": "demo-esgg-tracks"}
    )
