"""Where the live schedule is kept: airport configurations and schedule versions.

Versions are written by the live write path (app/services/airport_updates.py: version + 1
under the airport's lock, the versions beyond ``AMAN_SCHEDULE_VERSIONS_KEPT`` dropped) and by
the demo loader (:func:`add_version`); :func:`remember` keeps the committed documents of this
process so that the next write does not read them back (:func:`last_document`).
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

from sqlalchemy import bindparam, delete, func, select
from sqlalchemy.orm import Session

from app.deps import AppState
from app.errors import NotFound
from app.schemas.schedule import AirportIn
from app.store.models import Airport, ScheduleVersion
from app.store.repo import get_or_404

# (icao, version, document) of a version stored in the current transaction
Stored = tuple[str, int, dict[str, Any]]

_LATEST = "schedule.latest"  # state.caches: {icao: (version, document)} of committed versions


def airport_config(session: Session, icao: str) -> AirportIn:
    """The stored configuration of ``icao`` (404 naming ``path.icao`` if there is none)."""
    row = get_or_404(session, Airport, icao.upper(), what="airport", loc=("path", "icao"))
    return AirportIn.model_validate(row.config)


def last_version(session: Session, icao: str) -> ScheduleVersion | None:
    """The latest stored version of ``icao`` (upper case), if any."""
    return session.scalars(
        select(ScheduleVersion)
        .where(ScheduleVersion.airport_icao == icao)
        .order_by(ScheduleVersion.version.desc())
        .limit(1)
    ).first()


def latest_version(session: Session, icao: str) -> ScheduleVersion:
    """The latest version of a configured airport: 404 for no airport or no version yet."""
    code = icao.upper()
    airport_config(session, code)
    last = last_version(session, code)
    if last is None:
        raise NotFound(f"no schedule for {code} yet", loc=("path", "icao"))
    return last


# built once (building costs more than SQLite's answer); run on the connection, without the ORM
_HEAD = select(func.max(ScheduleVersion.version)).where(
    ScheduleVersion.airport_icao == bindparam("b_icao")
)
_DOCUMENT = select(ScheduleVersion.document).where(
    ScheduleVersion.airport_icao == bindparam("b_icao"),
    ScheduleVersion.version == bindparam("b_version"),
)


def head_version(session: Session, icao: str) -> int | None:
    """The number of the latest stored version of ``icao``, if any."""
    v = session.connection().execute(_HEAD, {"b_icao": icao}).scalar()
    return None if v is None else int(v)


def last_document(
    session: Session, state: AppState | None, icao: str, head: int | None = None
) -> tuple[int, dict[str, Any]] | None:
    """(version, document) of the latest stored version, from the cache when it is current.

    A committed version is never changed and ``(airport, version)`` is unique, so a cached
    document is valid as long as it is still the latest: only the number is read then (or
    given: ``head``, read by the caller in this transaction).
    """
    if head is None:
        head = head_version(session, icao)
    if head is None:
        return None
    cached = state.caches.get(_LATEST, {}).get(icao) if state is not None else None
    if cached is not None and cached[0] == head:
        return int(cached[0]), dict(cached[1])
    doc: dict[str, Any] | None = (
        session.connection().execute(_DOCUMENT, {"b_icao": icao, "b_version": head}).scalar()
    )
    if doc is None:
        return None
    if state is not None:
        remember(state, [(icao, int(head), doc)])
    return int(head), dict(doc)


def add_version(
    session: Session, icao: str, version: int, doc: dict[str, Any], kept: int | None
) -> Stored:
    """Add version ``version`` of ``icao`` and delete its versions older than the newest ``kept``.

    Versions are numbered consecutively (each is the previous + 1 and only the oldest are ever
    deleted), so the newest ``kept`` are ``version - kept + 1 .. version``. ``kept`` None keeps
    every version. Both happen in the caller's transaction.
    """
    session.add(ScheduleVersion(airport_icao=icao, version=version, document=doc))
    if kept is not None:
        session.execute(
            delete(ScheduleVersion).where(
                ScheduleVersion.airport_icao == icao, ScheduleVersion.version <= version - kept
            )
        )
    session.flush()
    return icao, version, doc


def remember(state: AppState, stored: Iterable[Stored]) -> None:
    """Cache versions just committed or read (see :func:`last_document`)."""
    latest = state.caches.setdefault(_LATEST, {})
    for icao, version, doc in stored:
        cached = latest.get(icao)
        if cached is None or cached[0] <= version:  # a slow reader never brings back an older one
            latest[icao] = (version, doc)


def cached_version(state: AppState, icao: str) -> int | None:
    """The newest version of ``icao`` this process committed (or read), if any."""
    cached = state.caches.get(_LATEST, {}).get(icao)
    return None if cached is None else int(cached[0])
