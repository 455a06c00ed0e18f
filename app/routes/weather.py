"""Weather: ``POST/GET/DELETE /v1/weather/grib`` (forecast files) and ``POST /v1/weather/wind``.

Files are stored content-addressed (sha256): a re-upload of the same bytes answers the existing
row (201, same id). A refused file (not GRIB/NetCDF: 415; empty, truncated, no wind, u without
v: 422) stores nothing. Decoded fields are cached per process in an LRU bounded by their size
(``AMAN_WEATHER_CACHE_MB``), keyed by content hash, so repeated queries do not decode again
(storage and cache: ``app.services.weather_store``).
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

from fastapi import APIRouter, File, Request, UploadFile
from fastapi.responses import Response
from sqlalchemy import select
from sqlalchemy.orm import Session
from starlette.concurrency import run_in_threadpool

import weather
from app.auth import PlannerDep, ReaderDep, ViewerDep
from app.deps import AppState, SessionDep, StateDep, app_state
from app.errors import responses
from app.express import Express
from app.routing import AmanRoute
from app.schemas.weather import GribList, GribOut, WindOut, WindQuery, read_plain_query
from app.services.weather_store import (
    StoredForecast,
    cached_ref,
    field_cache,
    find_grib,
    forget_ref,
    fresh_ref,
    in_body,
    latest_covering,
    row_out,
    store_grib,
    wind_field,
)
from app.settings import Role
from app.store.blobs import delete_blob_if_unused, sha256_of
from app.store.models import GribFile
from app.store.repo import commit_or_existing, get_or_404

router = APIRouter(prefix="/v1/weather", tags=["weather"], route_class=AmanRoute)

DEMO_GRIB_ID = "demo-esgg-era5"
DEMO_FILE = "weather/esgg_weather_190410.nc"


@router.post(
    "/grib",
    status_code=201,
    summary="Upload a forecast (GRIB1, GRIB2 or NetCDF)",
    responses=responses(401, 403, 413, 415, 422),
)
def upload_grib(
    file: Annotated[UploadFile, File(description="The forecast file")],
    session: SessionDep,
    state: StateDep,
    _: PlannerDep,
) -> GribOut:
    """Decode u, v (required), t and z/gh (optional) on isobaric levels and store the file
    content-addressed. The same bytes answer the existing file (201, same id). Not GRIB or
    NetCDF: 415; empty, truncated, without u and v, or u without v: 422 naming the reason."""
    data = file.file.read()
    name = Path(file.filename or "forecast").name
    row = store_grib(session, state, data, name)
    row = commit_or_existing(session, row, lambda: find_grib(session, sha256_of(data)))
    return row_out(row)


@router.get("/grib", summary="List forecast files", responses=responses(401))
def list_grib(session: SessionDep, _: ReaderDep) -> GribList:
    """Every stored forecast file, newest first."""
    rows = session.scalars(select(GribFile).order_by(GribFile.created_at.desc())).all()
    return GribList(items=[row_out(r) for r in rows])


@router.get("/grib/{grib_id}", summary="A forecast file", responses=responses(401, 404))
def get_grib(grib_id: str, session: SessionDep, _: ReaderDep) -> GribOut:
    """What a stored file holds: variables, levels, valid times, grid, bounding box, notes."""
    row = get_or_404(session, GribFile, grib_id, what="GRIB file", loc=("path", "grib_id"))
    return row_out(row)


@router.delete(
    "/grib/{grib_id}",
    status_code=204,
    summary="Delete a forecast file",
    responses=responses(401, 403, 404),
)
def delete_grib(grib_id: str, session: SessionDep, state: StateDep, _: PlannerDep) -> Response:
    """Delete the file's row, its bytes when no other row uses them, and its cached field."""
    row = get_or_404(session, GribFile, grib_id, what="GRIB file", loc=("path", "grib_id"))
    digest = row.sha256
    session.delete(row)
    session.flush()
    delete_blob_if_unused(session, digest)
    session.commit()
    field_cache(state).discard(digest)
    forget_ref(state, grib_id)
    return Response(status_code=204)


@router.post(
    "/wind",
    summary="Wind and temperature at 4-D points",
    response_model=WindOut,
    responses=responses(401, 403, 404, 422),
)
async def query_wind(body: WindQuery, request: Request, _: ViewerDep) -> Response:
    """Interpolate u, v and T at each point: bilinear in the horizontal, linear in time, and in
    the vertical on geopotential height (files with z/gh) or ISA pressure altitude
    (`vertical_coordinate`). Without `grib_id` the newest file covering every point answers. A
    point outside the grid, above the top level or outside the time range is a 422 naming its
    index (`errors[0].loc` = `["body", "points", i, field]`)."""
    state = app_state(request)
    if body.grib_id is not None and len(body.points) <= INLINE_WIND_POINTS:
        # a small query on a forecast at hand (no I/O): answered on the loop, a fraction of
        # a millisecond, less than the hop to the thread pool and back
        at_hand = _at_hand(state, body.grib_id)
        if at_hand is not None:
            return _wind_answer(body, *at_hand)
    return await run_in_threadpool(_query_wind, body, state)


def _at_hand(state: AppState, grib_id: str) -> tuple[StoredForecast, weather.WindField] | None:
    """Forecast ``grib_id`` and its decoded field when both are in this process's caches (no
    I/O), else None."""
    ref = fresh_ref(state, grib_id)
    field = field_cache(state).get(ref.sha256) if ref is not None else None
    return (ref, field) if ref is not None and field is not None else None


# Queries of up to this many points on a cached forecast are answered on the event loop.
INLINE_WIND_POINTS = 256


def _query_wind(body: WindQuery, state: AppState) -> Response:
    with state.sessions() as session:
        row: StoredForecast
        if body.grib_id is not None:
            row = cached_ref(session, state, body.grib_id, ("body", "grib_id"))
        else:
            lat, lon, _, t = body.to_domain()
            row = latest_covering(session, lat, lon, t)
        field = wind_field(session, state, row)
    return _wind_answer(body, row, field)


def _wind_answer(body: WindQuery, row: StoredForecast, field: weather.WindField) -> Response:
    lat, lon, alt, t = body.to_domain()
    try:
        sample = field.sample(lat, lon, alt, t)
    except weather.OutsideGridError as exc:
        raise in_body(exc) from exc
    return Response(
        WindOut.json_bytes(row.id, field.vertical, sample), media_type="application/json"
    )


def express_wind(state: AppState, body: bytes) -> bytes | None:
    """The 200 answer of :func:`query_wind` to a query of the plain form naming a forecast at
    hand, or None (:mod:`app.express`): what the route answers on the loop, without the
    framework's request handling."""
    plain = read_plain_query(body)
    if plain is None:
        return None
    grib_id, table, _ = plain
    if grib_id is None or table.shape[1] > INLINE_WIND_POINTS:
        return None
    at_hand = _at_hand(state, grib_id)
    if at_hand is None:
        return None
    ref, field = at_hand
    try:  # the columns WindQuery.to_domain gives for this body
        sample = field.sample(table[0], table[1], table[3], table[4])
    except weather.OutsideGridError:
        return None  # the route names the point and field
    return WindOut.json_bytes(ref.id, field.vertical, sample)


# Bodies the express lane reads and scans on the event loop [bytes]: a query of up to
# INLINE_WIND_POINTS points written plainly (~100 bytes a point), a fraction of a millisecond
# to scan; a larger body goes the general path, decoded in the thread pool.
EXPRESS_WIND_BODY_BYTES = 32 * 1024
EXPRESS = [Express("POST", "/v1/weather/wind", Role.viewer, EXPRESS_WIND_BODY_BYTES, express_wind)]


def load_demo(session: Session, demo_dir: Path) -> None:
    """The ERA5 forecast of ESGG's day (2019-04-10) as ``demo-esgg-era5``."""
    data = (demo_dir / DEMO_FILE).read_bytes()
    store_grib(session, None, data, Path(DEMO_FILE).name, grib_id=DEMO_GRIB_ID)
