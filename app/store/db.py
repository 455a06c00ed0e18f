"""Engine, sessions and migrations.

SQLite (the embedded default) runs in WAL mode with ``synchronous=FULL`` so that a commit that
returned is on disk even if the process is killed right after, and a ``busy_timeout``: a
writer waits for the single write lock instead of failing (the live write path takes it with
``BEGIN IMMEDIATE`` for one short transaction, app/services/airport_updates.py); PostgreSQL is
used as is. JSON columns are encoded with orjson: a schedule version of 50 flights is 150 kB,
which the standard library takes ~7 ms to write and orjson 0.3 ms.
Migrations are Alembic's, applied at start-up (under an advisory lock on PostgreSQL so that
several replicas starting together do not race).
"""

from __future__ import annotations

import json
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import orjson
from alembic import command
from alembic.config import Config
from alembic.runtime.migration import MigrationContext
from alembic.script import ScriptDirectory
from sqlalchemy import Engine, create_engine, event, text
from sqlalchemy.orm import Session, sessionmaker

MIGRATIONS_DIR = Path(__file__).resolve().parent.parent / "migrations"
_PG_LOCK_KEY = 0x414D414E  # "AMAN"


def make_engine(url: str, *, autocheckpoint: bool = True) -> Engine:
    """Create the engine for ``url`` with the pragmas/pool settings the service relies on.

    ``autocheckpoint`` False (SQLite): its connections never checkpoint the WAL in a commit;
    the caller runs app/store/checkpoint.py's thread instead (the service does).
    """
    # A server connection can drop (restart, idle timeout): ping it on checkout. A SQLite
    # connection is a file handle that cannot, and the ping was a query per request.
    kwargs: dict[str, Any] = {"pool_pre_ping": not url.startswith("sqlite")}
    if url.startswith("sqlite"):
        db_path = url.split("///", 1)[-1]
        if db_path and db_path != ":memory:":
            Path(db_path).parent.mkdir(parents=True, exist_ok=True)
        kwargs["connect_args"] = {"check_same_thread": False, "timeout": 30}
    elif url.startswith("postgresql://"):
        # Make the psycopg 3 driver explicit; plain postgresql:// would mean psycopg2.
        url = "postgresql+psycopg://" + url[len("postgresql://") :]
    engine = create_engine(url, json_serializer=json_dumps, json_deserializer=json_loads, **kwargs)
    if engine.dialect.name == "sqlite":

        @event.listens_for(engine, "connect")
        def _sqlite_pragmas(dbapi_conn: Any, _record: Any) -> None:
            cur = dbapi_conn.cursor()
            cur.execute("PRAGMA journal_mode=WAL")
            cur.execute("PRAGMA synchronous=FULL")
            cur.execute("PRAGMA foreign_keys=ON")
            cur.execute("PRAGMA busy_timeout=30000")
            if not autocheckpoint:
                cur.execute("PRAGMA wal_autocheckpoint=0")
            cur.close()

    return engine


def json_dumps(obj: Any) -> str:
    """JSON text of a column's document: orjson, the standard library for what orjson refuses.

    (Non-finite floats are written as null, where the standard library writes the ``NaN``
    that PostgreSQL refuses anyway.)
    """
    try:
        return orjson.dumps(obj, option=orjson.OPT_NON_STR_KEYS).decode()
    except TypeError:
        return json.dumps(obj)


def json_loads(data: str | bytes | bytearray | memoryview) -> Any:
    """A column's document: orjson, the standard library for the ``NaN`` of older rows."""
    try:
        return orjson.loads(data)
    except orjson.JSONDecodeError:
        return json.loads(bytes(data) if isinstance(data, memoryview) else data)


def make_sessionmaker(engine: Engine) -> sessionmaker[Session]:
    """Session factory; objects stay readable after commit (no implicit refresh)."""
    return sessionmaker(engine, expire_on_commit=False)


def _alembic_config(engine: Engine) -> Config:
    cfg = Config()
    cfg.set_main_option("script_location", str(MIGRATIONS_DIR))
    cfg.attributes["engine"] = engine
    return cfg


def upgrade(engine: Engine) -> None:
    """Apply every pending migration."""
    cfg = _alembic_config(engine)
    if engine.dialect.name == "postgresql":
        with engine.connect() as conn:
            conn.execute(text("SELECT pg_advisory_lock(:k)"), {"k": _PG_LOCK_KEY})
            try:
                cfg.attributes["connection"] = conn
                command.upgrade(cfg, "head")
                conn.commit()
            finally:
                conn.execute(text("SELECT pg_advisory_unlock(:k)"), {"k": _PG_LOCK_KEY})
                conn.commit()
    else:
        with engine.begin() as conn:
            cfg.attributes["connection"] = conn
            command.upgrade(cfg, "head")


def migration_status(engine: Engine) -> tuple[str | None, str | None]:
    """(current revision in the database, head revision of the code)."""
    head = ScriptDirectory.from_config(_alembic_config(engine)).get_current_head()
    with engine.connect() as conn:
        current = MigrationContext.configure(conn).get_current_revision()
    return current, head


@contextmanager
def session_scope(factory: sessionmaker[Session]) -> Iterator[Session]:
    """A session that commits on success and rolls back on error."""
    session = factory()
    try:
        yield session
        session.commit()
    except BaseException:
        session.rollback()
        raise
    finally:
        session.close()
