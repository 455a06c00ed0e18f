"""SQLite's WAL checkpoints off the request path (app/store/checkpoint.py): the service's
connections never checkpoint in a commit, its own thread does, and a commit is still durable
(in the WAL, synced) before it returns."""

from __future__ import annotations

import sqlite3
from pathlib import Path

from fastapi.testclient import TestClient
from sqlalchemy import text

from app.store.checkpoint import WalCheckpointer, sqlite_path
from app.store.db import make_engine

PAGE = 4096


def _write(url: str, rows: int, autocheckpoint: bool) -> None:
    engine = make_engine(url, autocheckpoint=autocheckpoint)
    try:
        with engine.begin() as conn:
            conn.execute(text("CREATE TABLE IF NOT EXISTS t (id INTEGER PRIMARY KEY, b BLOB)"))
        for i in range(rows):  # one commit per row, as the live write path commits per batch
            with engine.begin() as conn:
                conn.execute(text("INSERT INTO t (b) VALUES (:b)"), {"b": bytes([i % 256]) * 20000})
        # what a new connection reads: every commit, whether checkpointed or still in the WAL
        with engine.connect() as conn:
            assert conn.execute(text("SELECT count(*) FROM t")).scalar() == rows
            wal_pages = Path(f"{url.split('///', 1)[1]}-wal").stat().st_size // PAGE
            if autocheckpoint:  # SQLite's default: the commit past 1000 pages checkpoints
                assert wal_pages < 1100
            else:
                assert wal_pages > 1500  # 300 commits of 5 pages: nobody checkpointed
    finally:
        engine.dispose()


def test_without_autocheckpoint_a_commit_never_checkpoints(tmp_path: Path) -> None:
    _write(f"sqlite:///{tmp_path / 'auto.db'}", 300, autocheckpoint=True)
    _write(f"sqlite:///{tmp_path / 'off.db'}", 300, autocheckpoint=False)


def test_the_checkpointer_copies_the_whole_wal_and_the_writer_starts_it_over(
    tmp_path: Path,
) -> None:
    db = tmp_path / "cp.db"
    engine = make_engine(f"sqlite:///{db}", autocheckpoint=False)
    cp = WalCheckpointer(str(db), interval_s=3600.0)
    conn = sqlite3.connect(db)
    try:
        with engine.begin() as c:
            c.execute(text("CREATE TABLE t (id INTEGER PRIMARY KEY, b BLOB)"))
        for _ in range(50):
            with engine.begin() as c:
                c.execute(text("INSERT INTO t (b) VALUES (:b)"), {"b": b"x" * 20000})
        busy, frames, copied = cp.checkpoint(conn)
        assert busy == 0 and frames > 200 and copied == frames
        size = (tmp_path / "cp.db-wal").stat().st_size
        for _ in range(10):  # after a complete checkpoint the next writer reuses the WAL
            with engine.begin() as c:
                c.execute(text("INSERT INTO t (b) VALUES (:b)"), {"b": b"y" * 20000})
        assert (tmp_path / "cp.db-wal").stat().st_size == size
        busy, frames_after, copied_after = cp.checkpoint(conn)
        assert busy == 0 and 0 < frames_after < frames and copied_after == frames_after
        ro = sqlite3.connect(db)
        try:
            assert ro.execute("SELECT count(*) FROM t").fetchone() == (60,)
        finally:
            ro.close()
    finally:
        conn.close()
        engine.dispose()


def test_the_service_checkpoints_in_its_own_thread(client: TestClient) -> None:
    state = client.app.state.aman  # type: ignore[attr-defined]
    with state.engine.connect() as conn:
        assert conn.execute(text("PRAGMA wal_autocheckpoint")).scalar() == 0
        assert conn.execute(text("PRAGMA synchronous")).scalar() == 2  # FULL
    cp = state.caches["store.wal_checkpointer"]
    assert isinstance(cp, WalCheckpointer)
    assert cp.database == sqlite_path(state.engine)
    assert cp._thread.is_alive()
