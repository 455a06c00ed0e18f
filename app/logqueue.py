"""Logging that never blocks the event loop: records are formatted into a buffer that one
thread writes out in batches.

A ``StreamHandler`` writes under a lock, and a write to stderr blocks while the pipe or
terminal behind it is full (a process manager reading slowly, a paused terminal): every
request that logs would wait on it. The standard library's ``QueueHandler`` avoids that but
wakes its ``QueueListener`` thread for every record: under load (one access-log line per
request) the two threads hand the GIL back and forth at every request, which cost more than
the rest of a ``/healthz`` answer together (profiled, issue 11). :class:`BatchingHandler`
only appends the formatted line to a deque (thread-safe, no lock, no wake-up); its writer
thread wakes every :data:`FLUSH_INTERVAL_S` and writes what accumulated in one call.

Hand-written because the standard library's queue handlers are per record and no logging
library in the dependencies batches (``logging.handlers.MemoryHandler`` flushes under a lock
in the calling thread).
"""

from __future__ import annotations

import atexit
import collections
import logging
import sys
import threading
from typing import TextIO

# How long a log line may wait before it is written [s].
FLUSH_INTERVAL_S = 0.05

_handler: BatchingHandler | None = None


class BatchingHandler(logging.Handler):
    """Formats each record in the caller and leaves writing to a thread that writes the lines
    gathered every ``interval_s`` in one write (and what is left at :meth:`close`)."""

    def __init__(self, stream: TextIO, interval_s: float = FLUSH_INTERVAL_S) -> None:
        super().__init__()
        self._stream = stream
        self._interval_s = interval_s
        self._lines: collections.deque[str] = collections.deque()
        self._plain = False
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name="aman-log-writer", daemon=True)
        self._thread.start()

    def handle(self, record: logging.LogRecord) -> bool:
        """Filter and emit without the handler lock (``deque.append`` is thread-safe)."""
        rv = self.filter(record)
        if isinstance(rv, logging.LogRecord):  # a filter may replace the record (3.12+)
            record = rv
        if rv:
            self.emit(record)
        return bool(rv)

    def setFormatter(self, fmt: logging.Formatter | None) -> None:
        """Set the formatter; a plain ``%(message)s`` one is applied without its machinery."""
        super().setFormatter(fmt)
        self._plain = type(fmt) is logging.Formatter and fmt._fmt == "%(message)s"

    def emit(self, record: logging.LogRecord) -> None:
        """Format now (the record's arguments may change later) and queue the line."""
        try:
            if self._plain and record.exc_info is None and record.stack_info is None:
                line = record.getMessage()  # what the plain formatter would write
            else:
                line = self.format(record)
            self._lines.append(line)
        except Exception:
            self.handleError(record)

    def append_line(self, line: str) -> None:
        """Queue ``line`` as it is: what :meth:`emit` queues for a record of that message
        without arguments or exception, when the formatter is the plain one."""
        self._lines.append(line)

    def flush(self) -> None:
        """Write every queued line (in the caller's thread)."""
        lines = self._lines
        out = []
        while lines:
            out.append(lines.popleft())
        if out:
            try:
                self._stream.write("\n".join(out) + "\n")
                self._stream.flush()
            except (OSError, ValueError):  # a closed or broken stream: nothing to write to
                pass

    def _run(self) -> None:
        while not self._stop.wait(self._interval_s):
            self.flush()

    def close(self) -> None:
        """Stop the writer thread and write what is still queued."""
        self._stop.set()
        if self._thread.is_alive() and self._thread is not threading.current_thread():
            self._thread.join(timeout=5)
        self.flush()
        super().close()


def sole_batching_handler(logger: logging.Logger, level: int) -> BatchingHandler | None:
    """The :class:`BatchingHandler` with the plain formatter that a record of ``logger`` at
    ``level`` (enabled) would reach alone, no filter on its way; else None (another handler,
    a filter: a test's capture, a configuration of the operator's)."""
    found = None
    c: logging.Logger | None = logger
    while c is not None:
        if c.filters or c.disabled:
            return None
        for h in c.handlers:
            if found is not None or type(h) is not BatchingHandler or not h._plain:
                return None
            if h.filters or level < h.level:
                return None
            found = h
        c = c.parent if c.propagate else None
    return found


def start_queue_logging(level: str, fmt: str = "%(message)s") -> None:
    """Route the root logger through a :class:`BatchingHandler` on stderr (once per process;
    a later call only sets the level)."""
    global _handler
    root = logging.getLogger()
    root.setLevel(level.upper())
    if _handler is not None:
        return
    _handler = BatchingHandler(sys.stderr)
    _handler.setFormatter(logging.Formatter(fmt))
    for h in list(root.handlers):
        if type(h) is logging.StreamHandler:  # a basicConfig's direct writer (not a test's)
            root.removeHandler(h)
    root.addHandler(_handler)
    atexit.register(_handler.close)  # writes what is still queued
