"""Stored forecasts: decode, store, find and the per-process cache of decoded wind fields.

Files are stored content-addressed (sha256). Decoded fields are cached per process in an LRU
bounded by their size (``AMAN_WEATHER_CACHE_MB``), keyed by content hash, under
``state.caches["weather.fields"]``, so repeated queries and plans do not decode again.
"""

from __future__ import annotations

import tempfile
import threading
import time
from collections import OrderedDict
from dataclasses import dataclass
from pathlib import Path
from typing import Protocol

import numpy as np
from numpy.typing import NDArray
from sqlalchemy import bindparam, select
from sqlalchemy.orm import Session

import weather
from app.deps import AppState
from app.errors import NotFound, Unprocessable, UnsupportedMediaType
from app.schemas.weather import GribOut, grib_out, meta_to_json
from app.store.blobs import get_blob, put_blob, sha256_of
from app.store.models import GribFile
from planner.units import from_posix, m_to_ft

_CACHE_KEY = "weather.fields"
_HTTP_FIELD = {"lat": "lat_deg", "lon": "lon_deg", "altitude": "altitude_ft", "time": "time"}


class FieldCache:
    """Decoded wind fields by content hash, least recently used evicted beyond ``max_bytes``."""

    def __init__(self, max_bytes: int) -> None:
        self.max_bytes = max_bytes
        self._items: OrderedDict[str, weather.WindField] = OrderedDict()
        self._lock = threading.Lock()  # handlers run in FastAPI's thread pool

    def get(self, key: str) -> weather.WindField | None:
        with self._lock:
            field = self._items.get(key)
            if field is not None:
                self._items.move_to_end(key)
            return field

    def put(self, key: str, field: weather.WindField) -> None:
        with self._lock:
            self._items[key] = field
            self._items.move_to_end(key)
            # keep at least the newest field even if it alone exceeds the budget
            while len(self._items) > 1 and self.nbytes > self.max_bytes:
                self._items.popitem(last=False)

    def discard(self, key: str) -> None:
        with self._lock:
            self._items.pop(key, None)

    @property
    def nbytes(self) -> int:
        return sum(f.nbytes for f in self._items.values())


def field_cache(state: AppState) -> FieldCache:
    """The process's decoded-field cache (created on first use)."""
    cache = state.caches.get(_CACHE_KEY)
    if cache is None:
        cache = state.caches.setdefault(
            _CACHE_KEY, FieldCache(int(state.settings.weather_cache_mb * 1e6))
        )
    assert isinstance(cache, FieldCache)
    return cache


def decode(data: bytes) -> weather.WindField:
    """Decode uploaded bytes; 415 for content that is not GRIB/NetCDF, 422 for the rest."""
    if not data:
        raise Unprocessable("the uploaded file is empty", loc=("body", "file"))
    # cfgrib and h5netcdf read paths: decode from a private temporary copy
    with tempfile.TemporaryDirectory(prefix="aman-weather-") as tmp:
        path = Path(tmp) / "forecast"
        path.write_bytes(data)
        try:
            return weather.load(path)
        except weather.GribDecodeError as exc:
            if exc.extra.get("reason") == "not_grib":
                raise UnsupportedMediaType(
                    f"{exc.message}: send GRIB1, GRIB2 or NetCDF",
                    loc=("body", "file"),
                    extra=exc.extra,
                ) from exc
            exc.loc = ("body", "file")
            raise
        except weather.WeatherError as exc:
            exc.loc = ("body", "file")
            raise


_DECODING: dict[str, threading.Lock] = {}
_DECODING_LOCK = threading.Lock()


class StoredForecast(Protocol):
    """What :func:`wind_field` needs of a stored file: its id and content hash."""

    @property
    def id(self) -> str: ...

    @property
    def sha256(self) -> str: ...


_GRIBS = GribFile.__table__
_REF = select(_GRIBS.c.id, _GRIBS.c.sha256).where(_GRIBS.c.id == bindparam("id"))


def forecast_ref(session: Session, grib_id: str, loc: tuple[str | int, ...]) -> StoredForecast:
    """The id and content hash of file ``grib_id`` (a 404 naming ``loc`` if unknown).

    Two columns by a prepared Core statement, not the ORM row: a query answers from the
    cache of decoded fields and needs no more (the row's metadata document, through the ORM,
    cost as much to load as the interpolation).
    """
    ref = session.connection().execute(_REF, {"id": grib_id}).first()
    if ref is None:
        raise NotFound(f"no GRIB file {grib_id}", loc=loc)
    return ref


# How long a file's id -> content hash lookup is reused without asking the database [s]. A file
# deleted by another worker process may still answer queries for that long (this process
# forgets it at once); content never changes under an id while it exists.
REF_TTL_S = 1.0
_REFS_KEY = "weather.refs"


def _refs(state: AppState) -> dict[str, tuple[StoredForecast, float]]:
    refs: dict[str, tuple[StoredForecast, float]] = state.caches.setdefault(_REFS_KEY, {})
    return refs


def fresh_ref(state: AppState, grib_id: str) -> StoredForecast | None:
    """File ``grib_id``'s id and content hash if looked up less than :data:`REF_TTL_S` ago
    (no I/O), else None."""
    hit = _refs(state).get(grib_id)
    return hit[0] if hit is not None and hit[1] > time.monotonic() else None


def cached_ref(
    session: Session, state: AppState, grib_id: str, loc: tuple[str | int, ...]
) -> StoredForecast:
    """:func:`forecast_ref`, reused for :data:`REF_TTL_S` (a burst of queries or plans on one
    forecast reads its row once a second, not once a request)."""
    ref = fresh_ref(state, grib_id)
    if ref is None:
        row = forecast_ref(session, grib_id, loc)
        ref = _Ref(row.id, row.sha256)
        _refs(state)[grib_id] = (ref, time.monotonic() + REF_TTL_S)
    return ref


def forget_ref(state: AppState, grib_id: str) -> None:
    """Drop a deleted file's cached lookup."""
    _refs(state).pop(grib_id, None)


@dataclass(frozen=True)
class _Ref:
    id: str
    sha256: str


def wind_field(session: Session, state: AppState, row: StoredForecast) -> weather.WindField:
    """The decoded field of a stored file, from the cache or decoded once.

    Once: the first request for a file not in the cache decodes it while the others asking
    for the same file wait for it (a burst of 32 queries at start decoded it 32 times).
    """
    cache = field_cache(state)
    field = cache.get(row.sha256)
    if field is not None:
        return field
    with _DECODING_LOCK:
        lock = _DECODING.setdefault(row.sha256, threading.Lock())
    with lock:
        field = cache.get(row.sha256)  # decoded by another request meanwhile
        if field is None:
            data = get_blob(session, row.sha256)
            if data is None:
                raise NotFound(f"the content of GRIB file {row.id} is missing")
            field = decode(data)
            cache.put(row.sha256, field)
    with _DECODING_LOCK:
        _DECODING.pop(row.sha256, None)
    return field


def load_wind(session: Session, state: AppState, grib_id: str) -> weather.WindField:
    """The decoded field of file ``grib_id`` (404 naming ``body.grib_id`` if unknown)."""
    return wind_field(session, state, cached_ref(session, state, grib_id, ("body", "grib_id")))


def find_grib(session: Session, digest: str) -> GribFile | None:
    return session.scalar(select(GribFile).where(GribFile.sha256 == digest))


def store_grib(
    session: Session,
    state: AppState | None,
    data: bytes,
    filename: str,
    grib_id: str | None = None,
) -> GribFile:
    """Decode and store ``data`` (the caller commits); the existing row for the same bytes."""
    digest = sha256_of(data)
    existing = find_grib(session, digest)
    if existing is not None:
        return existing
    field = decode(data)
    put_blob(session, data)
    lo, hi = field.metadata.time_range
    row = GribFile(
        sha256=digest,
        filename=filename[-255:] or "forecast",
        meta=meta_to_json(field.metadata),
        time_start=from_posix(lo),
        time_end=from_posix(hi),
    )
    if grib_id is not None:
        row.id = grib_id
    session.add(row)
    session.flush()
    if state is not None:
        field_cache(state).put(digest, field)
    return row


def row_out(row: GribFile) -> GribOut:
    """Serialise a stored file's row."""
    return grib_out(
        id=row.id,
        sha256=row.sha256,
        filename=row.filename,
        meta=row.meta,
        created_at=row.created_at,
    )


def _covers(meta: dict[str, object], lat: NDArray[np.float64], lon: NDArray[np.float64]) -> bool:
    box = meta["bbox"]
    assert isinstance(box, dict)
    if not (np.all(lat >= box["lat_min_deg"]) and np.all(lat <= box["lat_max_deg"])):
        return False
    west, east = float(box["lon_min_deg"]), float(box["lon_max_deg"])
    if east - west >= 360.0:
        return True
    span = (east - west) % 360.0
    return bool(np.all((lon - west) % 360.0 <= span + 1e-9))


def latest_covering(
    session: Session, lat: NDArray[np.float64], lon: NDArray[np.float64], t: NDArray[np.float64]
) -> GribFile:
    """The newest stored file whose time range and bounding box cover every point."""
    t0, t1 = from_posix(float(np.min(t))), from_posix(float(np.max(t)))
    rows = session.scalars(
        select(GribFile)
        .where(GribFile.time_start <= t0, GribFile.time_end >= t1)
        .order_by(GribFile.created_at.desc())
    ).all()
    for row in rows:
        if _covers(row.meta, lat, lon):
            return row
    raise Unprocessable(
        f"no stored forecast covers these points ({t0.isoformat()} .. {t1.isoformat()}): "
        "upload one or name grib_id",
        loc=("body", "grib_id"),
    )


def in_body(exc: weather.OutsideGridError) -> weather.OutsideGridError:
    """The library's bounds error in request terms: ``body.points.<i>.<field>``, HTTP units."""
    i = int(exc.extra["index"])
    coord = str(exc.extra["coordinate"])
    name = _HTTP_FIELD.get(coord, coord)
    value = exc.extra["value"]
    lo, hi = exc.extra["valid_range"]
    if coord == "altitude":
        value, hi = round(m_to_ft(float(value)), 1), round(m_to_ft(float(hi)), 1)
        what = f"altitude_ft {value} is above the forecast's top level ({hi} ft here)"
    elif coord == "time":
        value = from_posix(float(value)).isoformat()
        lo, hi = from_posix(float(lo)).isoformat(), from_posix(float(hi)).isoformat()
        what = f"time {value} is outside the forecast's time range {lo} .. {hi}"
    else:
        what = f"{name} {value} is outside the grid ({lo} .. {hi})"
    return weather.OutsideGridError(
        f"point {i}: {what}",
        loc=("body", "points", i, name),
        extra={"index": i, "field": name, "value": value, "valid_range": [lo, hi]},
    )
