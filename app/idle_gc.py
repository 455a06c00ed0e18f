"""Full garbage collections in idle time, not inside a request.

CPython runs a full (generation-2) collection once the long-lived heap has grown by a
quarter: it walks every tracked object not frozen at start-up, and in a replayed day
(benchmarks/replay.py) that stopped one surveillance batch for 74-251 ms, once per run (the
``gc`` entry of the batch's Server-Timing, app/timing.py), where a batch takes 20 ms. So the
service leaves the young generations to the automatic collector but takes the full
collection out of its hands (a generation-2 threshold never reached) and runs it here: when
no request has been in flight for :data:`IDLE_S` and at least :data:`MIN_INTERVAL_S` after
the last one, or after :data:`MAX_INTERVAL_S` whatever the load, so that the cyclic garbage
that outlived the young generations stays bounded. A live feed (a batch every few seconds)
leaves that idle time between batches; a replay at 60x leaves none, and gets its full
collection after :data:`MAX_INTERVAL_S` only.
"""

from __future__ import annotations

import gc
import logging
import threading
import time

log = logging.getLogger("aman.gc")

IDLE_S = 0.5  # no request in flight for this long: the process is idle [s]
MIN_INTERVAL_S = 60.0  # between two full collections in idle time at least [s]
MAX_INTERVAL_S = 1800.0  # ... and at most, idle or not [s]
_NEVER = 2**30  # a generation-2 threshold the collector's count never reaches


class _InFlight:
    """Requests being answered (the middleware counts them on the event loop's thread) and
    when the last one ended [perf_counter s]."""

    def __init__(self) -> None:
        self.n = 0
        self.last_end = time.perf_counter()

    def begin(self) -> None:
        self.n += 1

    def end(self) -> None:
        self.n -= 1
        self.last_end = time.perf_counter()

    def idle_for(self) -> float:
        """How long no request has been in flight [s] (0 while one is)."""
        return 0.0 if self.n > 0 else time.perf_counter() - self.last_end


REQUESTS = _InFlight()
_lock = threading.Lock()
_active: set[IdleCollector] = set()
_saved: tuple[int, int, int] | None = None  # the thresholds before the first collector


class IdleCollector:
    """The thread running the full collections (see the module doc)."""

    def __init__(self, check_s: float = 0.25) -> None:
        self.check_s = check_s
        self.collections = 0
        self._last = time.perf_counter()
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name="aman-idle-gc", daemon=True)

    def start(self) -> None:
        """Take the full collection from the automatic collector and start the thread."""
        global _saved
        with _lock:
            _active.add(self)
            if _saved is None:  # the first of the process's apps (tests start several)
                _saved = gc.get_threshold()
                gc.set_threshold(_saved[0], _saved[1], _NEVER)
        self._thread.start()

    def stop(self) -> None:
        """Stop the thread; the last one stopped gives the full collection back to the
        automatic collector."""
        global _saved
        self._stop.set()
        if self._thread.is_alive():
            self._thread.join(5.0)
        with _lock:
            _active.discard(self)
            if not _active and _saved is not None:
                gc.set_threshold(*_saved)
                _saved = None

    def due(self, now: float) -> bool:
        """Whether to collect now: idle long enough and not too soon, or too long since."""
        since = now - self._last
        if since >= MAX_INTERVAL_S:
            return True
        return since >= MIN_INTERVAL_S and REQUESTS.idle_for() >= IDLE_S

    def _run(self) -> None:
        while not self._stop.wait(self.check_s):
            now = time.perf_counter()
            if self.due(now):
                gc.collect()
                self.collections += 1
                self._last = time.perf_counter()
                log.debug("full collection in %.3f s", self._last - now)
