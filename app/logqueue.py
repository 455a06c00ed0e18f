"""Logging that never blocks the event loop: records go through a queue to one thread.

A ``StreamHandler`` writes under a lock, and a write to stderr blocks while the pipe or
terminal behind it is full (a process manager reading slowly, a paused terminal): every
request that logs would wait on it. The standard library's ``QueueHandler`` only puts the
record on an unbounded queue; a ``QueueListener`` thread formats and writes it.
"""

from __future__ import annotations

import atexit
import logging
import queue
import sys
from logging.handlers import QueueHandler, QueueListener

_listener: QueueListener | None = None


def start_queue_logging(level: str, fmt: str = "%(message)s") -> None:
    """Route the root logger through a queue to a stderr writer thread (once per process; a
    later call only sets the level)."""
    global _listener
    root = logging.getLogger()
    root.setLevel(level.upper())
    if _listener is not None:
        return
    records: queue.SimpleQueue[logging.LogRecord] = queue.SimpleQueue()
    writer = logging.StreamHandler(sys.stderr)
    writer.setFormatter(logging.Formatter(fmt))
    _listener = QueueListener(records, writer, respect_handler_level=True)
    for h in list(root.handlers):
        if type(h) is logging.StreamHandler:  # a basicConfig's direct writer (not a test's)
            root.removeHandler(h)
    root.addHandler(QueueHandler(records))
    _listener.start()
    atexit.register(_listener.stop)  # writes what is still queued
