"""Start-up of a server process: the database made ready once, however many workers start.

``aman serve --workers N`` (or ``uvicorn app.main:app --workers N``, or several replicas on one
PostgreSQL) starts N processes at once, and each runs the lifespan. Migrations and the demo
bundle (and the demo's live traffic, fed through surveillance) must run exactly once and be
finished before any process serves: every process takes the *start-up lock* — a lock file next
to the SQLite database, or a PostgreSQL session advisory lock — and, holding it, applies the
pending migrations and loads the demo into a database that is still empty. The first process
does the work; the others wait for the lock and then find nothing left to do. Both locks are
released by the operating system (or the database server) when their holder dies, so a process
killed during start-up never blocks the next one.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from filelock import FileLock, Timeout
from sqlalchemy import Engine, text
from sqlalchemy.exc import OperationalError

from app import demo
from app.deps import AppState
from app.schemas import weather as weather_schemas
from app.services import demo_traffic
from app.store.db import upgrade

log = logging.getLogger("aman.startup")

# Not app.store.db's migration lock key (held inside upgrade() on its own connection): the
# start-up lock wraps the migration, so it needs a key of its own.
_PG_STARTUP_KEY = 0x414D414E + 1
LOCK_TIMEOUT_S = 600.0


class StartupLockTimeout(RuntimeError):
    """Another process held the start-up lock for longer than :data:`LOCK_TIMEOUT_S`."""


def sqlite_path(engine: Engine) -> Path | None:
    """The database file of a file-backed SQLite engine, else None (in-memory, PostgreSQL)."""
    if engine.dialect.name != "sqlite":
        return None
    database = engine.url.database
    if not database or database == ":memory:" or database.startswith("file::memory:"):
        return None
    return Path(database).resolve()


@contextmanager
def startup_lock(engine: Engine, timeout_s: float = LOCK_TIMEOUT_S) -> Iterator[None]:
    """Hold the database's start-up lock (see the module docstring) for the ``with`` body."""
    t0 = time.monotonic()
    db_file = sqlite_path(engine)
    if db_file is not None:
        db_file.parent.mkdir(parents=True, exist_ok=True)
        lock = FileLock(str(db_file) + ".startup-lock", timeout=timeout_s)
        try:
            with lock:
                _waited(t0)
                yield
        except Timeout as exc:
            raise StartupLockTimeout(
                f"start-up lock {lock.lock_file} busy for {timeout_s} s"
            ) from exc
        return
    if engine.dialect.name == "postgresql":
        with engine.connect() as conn:
            # SET LOCAL: the timeout ends with this transaction, the session-level lock does not
            conn.execute(text(f"SET LOCAL lock_timeout = '{int(timeout_s * 1000)}ms'"))
            try:
                conn.execute(text("SELECT pg_advisory_lock(:k)"), {"k": _PG_STARTUP_KEY})
            except OperationalError as exc:
                raise StartupLockTimeout(f"start-up advisory lock busy for {timeout_s} s") from exc
            conn.commit()
            _waited(t0)
            try:
                yield
            finally:
                conn.execute(text("SELECT pg_advisory_unlock(:k)"), {"k": _PG_STARTUP_KEY})
                conn.commit()
        return
    yield  # an in-memory database belongs to this process alone


def _waited(t0: float) -> None:
    waited = time.monotonic() - t0
    if waited > 0.5:
        log.info('{"event": "startup_lock", "waited_s": %.1f}', waited)


def prepare_database(state: AppState, module_names: list[str]) -> list[str]:
    """Migrations, then (``load_demo``) the demo bundle and its live traffic into an empty
    database, all under the start-up lock; returns the demo parts this process loaded (empty
    when another process had already done it)."""
    settings = state.settings
    with startup_lock(state.engine):
        upgrade(state.engine)
        if not settings.load_demo:
            return []
        loaded = demo.load(state.sessions, module_names)
        if settings.demo_traffic and "schedule" in loaded:
            # then the real traffic of the demo day's morning, through surveillance; inside
            # the lock, so that it is fed once, by the process that loaded the demo
            demo_traffic.feed(state, demo.DEMO_DIR)
        return loaded


def warm_up_kernels() -> float:
    """Compile, or load from numba's cache, the compiled kernels of the operations answered on
    the event loop (the wind query's reading, writing and interpolation,
    :func:`app.schemas.weather.warm_up`), before the service answers: compiled on a first
    query, they held the event loop for 15-20 s on a machine without numba's cache (a fresh
    install, a new image), every other request waiting. Once per process (numba keeps what it
    compiled); returns the seconds it took."""
    t0 = time.perf_counter()
    weather_schemas.warm_up()
    wall = time.perf_counter() - t0
    log.info('{"event": "kernels_ready", "wall_s": %.2f}', wall)
    return wall
