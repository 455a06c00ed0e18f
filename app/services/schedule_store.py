"""Where the live schedule is kept: airport locks, airport configurations and schedule versions.

Every write takes :func:`lock_airports` before it reads anything, stores version + 1 with
:func:`add_version` (which also drops the versions beyond ``AMAN_SCHEDULE_VERSIONS_KEPT``) and
then :func:`commit`, which remembers the committed documents so that the next write does not
read them back.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

from sqlalchemy import delete, func, select, update
from sqlalchemy.orm import Session

from app.deps import AppState
from app.errors import Conflict, NotFound
from app.schemas.schedule import AirportIn
from app.store.models import Airport, Flight, ScheduleVersion
from app.store.repo import get_or_404

# (icao, version, document) of a version stored in the current transaction
Stored = tuple[str, int, dict[str, Any]]

_LATEST = "schedule.latest"  # state.caches: {icao: (version, document)} of committed versions


def lock_airports(session: Session, codes: Iterable[str]) -> set[str]:
    """Lock the rows of these airports until the transaction ends; the codes that exist.

    Every operation that stores a schedule version takes this lock before it reads anything,
    so that "read the latest version, store version + 1" is serialised per airport and two
    concurrent writers never race for ``uq_schedule_version``. Codes are locked in sorted
    order, so two operations on the same pair of airports cannot deadlock.
    """
    found = set()
    sqlite = session.get_bind().dialect.name == "sqlite"
    for code in sorted(set(codes)):
        if sqlite:
            # SQLite has no row locks (FOR UPDATE is dropped) and pysqlite opens its
            # transaction at the first write, not at a SELECT: a no-op write takes the
            # database's write lock now (waiting busy_timeout), before the reads below.
            session.execute(
                update(Airport)
                .where(Airport.icao == code)
                .values(updated_at=Airport.updated_at)
                .execution_options(synchronize_session=False)
            )
        row = session.scalars(
            select(Airport)
            .where(Airport.icao == code)
            .with_for_update()
            .execution_options(populate_existing=True)
        ).first()
        if row is not None:
            found.add(code)
    return found


def locked_flight(session: Session, callsign: str, also: str | None = None) -> Flight | None:
    """The flight's row, read after locking its airport (and ``also``) (see lock_airports)."""
    for _ in range(3):
        current = session.scalar(select(Flight.airport_icao).where(Flight.callsign == callsign))
        wanted = {c for c in (current, also) if c is not None}
        lock_airports(session, wanted)
        row = session.get(Flight, callsign, populate_existing=True)
        if row is None or row.airport_icao in wanted:
            return row
        # moved to another airport between the read and the lock: lock that one too
    raise Conflict("the flight is being moved between airports concurrently; retry")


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


def last_document(
    session: Session, state: AppState | None, icao: str
) -> tuple[int, dict[str, Any]] | None:
    """(version, document) of the latest stored version, from the cache when it is current.

    A committed version is never changed and ``(airport, version)`` is unique, so a cached
    document is valid as long as it is still the latest: only the number is read then.
    """
    head = session.scalar(
        select(func.max(ScheduleVersion.version)).where(ScheduleVersion.airport_icao == icao)
    )
    if head is None:
        return None
    cached = state.caches.get(_LATEST, {}).get(icao) if state is not None else None
    if cached is not None and cached[0] == head:
        return int(cached[0]), dict(cached[1])
    doc: dict[str, Any] | None = session.scalar(
        select(ScheduleVersion.document).where(
            ScheduleVersion.airport_icao == icao, ScheduleVersion.version == head
        )
    )
    return (int(head), doc) if doc is not None else None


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


def commit(session: Session, state: AppState, stored: list[Stored]) -> None:
    """Commit, then cache the versions just stored (see :func:`last_document`)."""
    session.commit()
    latest = state.caches.setdefault(_LATEST, {})
    for icao, version, doc in stored:
        latest[icao] = (version, doc)
