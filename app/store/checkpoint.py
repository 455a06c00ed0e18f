"""SQLite's WAL checkpoints, off the request path.

In WAL mode a commit appends its pages to the ``-wal`` file and, with ``synchronous=FULL``,
syncs that file before it returns: that is what makes an accepted batch durable. Copying the
pages back into the database file (a *checkpoint*: sync the WAL, write the pages, sync the
database file) is not needed for durability, but SQLite's default does it inside the commit
that takes the WAL past 1000 pages: that commit, one in about 60 at the ESGG day's peak, took
50-240 ms where the others take 5 (benchmarks/replay.py, a surveillance batch's ``commit``
phase in its Server-Timing). So the service turns the automatic checkpoint off on its own
connections (``make_engine(..., autocheckpoint=False)``) and this thread checkpoints instead,
on a connection of its own, every :data:`INTERVAL_S`: ``PASSIVE``, so it never waits for a
writer or a reader and none waits for it (the writer keeps appending meanwhile, and starts the
WAL over once a checkpoint has copied all of it). Durability is unchanged: every commit still
syncs the WAL before it returns.

Other processes on the database (a job's worker, ``aman paths``) keep SQLite's automatic
checkpoint. When the service stops, closing its last connection checkpoints what is left.
"""

from __future__ import annotations

import logging
import sqlite3
import threading
from typing import Any

from sqlalchemy import Engine

log = logging.getLogger("aman.store")

INTERVAL_S = 1.0  # between two checkpoints: ~200 WAL pages (0.8 MB) at the ESGG peak


class WalCheckpointer:
    """A daemon thread running ``PRAGMA wal_checkpoint(PASSIVE)`` on ``database`` (a SQLite
    file path) every ``interval_s``; :attr:`last` is the newest result ``(busy, WAL frames,
    frames checkpointed)``."""

    def __init__(self, database: str, interval_s: float = INTERVAL_S) -> None:
        self.database = database
        self.interval_s = interval_s
        self.last: tuple[int, int, int] | None = None
        self.checkpoints = 0
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name="aman-wal-checkpoint", daemon=True)

    def start(self) -> None:
        """Start the thread."""
        self._thread.start()

    def stop(self, timeout_s: float = 5.0) -> None:
        """Stop the thread (it does a last checkpoint first)."""
        self._stop.set()
        if self._thread.is_alive():
            self._thread.join(timeout_s)

    def checkpoint(self, conn: sqlite3.Connection) -> tuple[int, int, int]:
        """One passive checkpoint: ``(busy, WAL frames, frames checkpointed)``."""
        row = conn.execute("PRAGMA wal_checkpoint(PASSIVE)").fetchone()
        self.last = (int(row[0]), int(row[1]), int(row[2]))
        self.checkpoints += 1
        return self.last

    def _run(self) -> None:
        conn = sqlite3.connect(self.database, timeout=30, check_same_thread=False)
        try:
            # the checkpoint syncs the WAL before it copies it, and the database file after
            conn.execute("PRAGMA synchronous=FULL")
            conn.execute("PRAGMA busy_timeout=30000")
            while not self._stop.wait(self.interval_s):
                try:
                    self.checkpoint(conn)
                except sqlite3.Error:  # the database is busy or away: the next round
                    log.exception("WAL checkpoint failed")
            self.checkpoint(conn)
        finally:
            conn.close()


def sqlite_path(engine: Engine) -> str | None:
    """The database file of a SQLite engine (None: not SQLite, or in memory)."""
    if engine.dialect.name != "sqlite":
        return None
    db = engine.url.database
    return db if db and db != ":memory:" else None


def start_checkpointer(engine: Engine, caches: dict[str, Any]) -> WalCheckpointer | None:
    """Start checkpointing ``engine``'s database (a SQLite file made with
    ``autocheckpoint=False``); kept in ``caches`` so :func:`stop_checkpointer` finds it."""
    path = sqlite_path(engine)
    if path is None:
        return None
    cp = WalCheckpointer(path)
    cp.start()
    caches[_KEY] = cp
    return cp


def stop_checkpointer(caches: dict[str, Any]) -> None:
    """Stop the checkpointer started by :func:`start_checkpointer`, if any."""
    cp = caches.pop(_KEY, None)
    if isinstance(cp, WalCheckpointer):
        cp.stop()


_KEY = "store.wal_checkpointer"
