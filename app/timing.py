"""Where a request's time goes: named phases and the collector's pauses, as ``Server-Timing``.

The middleware (app/middleware.py) opens a :class:`Phases` per request; code on the request's
path marks its phases with :func:`phase`: wall time, the CPU time of the thread running it,
and the time it was runnable but waited for a core (Linux ``schedstat``). Wall = CPU +
run-queue wait + blocked: a phase far above its CPU time either waited for a core (a machine
busy with other processes) or was blocked (a lock, the disk, the GIL). The cyclic garbage
collector's pauses are timed by a ``gc.callbacks`` hook (:func:`install_gc_timer`) and those
that fell inside the request are reported with it. The answer carries them all in one
``Server-Timing`` header (W3C Server Timing: ``name;dur=<ms>;desc="cpu=<ms> rq=<ms>"``), which
the replay driver records per surveillance batch (replay/driver.py) to tell a late batch's
cause. Outside a request (a job, a test calling a service) :func:`phase` times nothing.
"""

from __future__ import annotations

import gc
import os
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from contextvars import ContextVar
from typing import Any

_current: ContextVar[Phases | None] = ContextVar("aman_phases", default=None)


class Phases:
    """The phases of one request: ``(name, wall, thread CPU, run-queue wait)`` [s], in the
    order they ended."""

    __slots__ = ("cpu0", "entries", "gc_at_start", "t0")

    def __init__(self) -> None:
        self.entries: list[tuple[str, float, float, float]] = []
        self.gc_at_start = GC.snapshot()
        self.t0 = time.perf_counter()
        self.cpu0 = time.process_time()

    def add(self, name: str, wall: float, cpu: float, wait: float) -> None:
        """Record a phase (a name seen before adds to it: a phase run in a loop)."""
        for i, (n, w, c, q) in enumerate(self.entries):
            if n == name:
                self.entries[i] = (n, w + wall, c + cpu, q + wait)
                return
        self.entries.append((name, wall, cpu, wait))

    def header(self) -> bytes:
        """The ``Server-Timing`` value: ``app`` (the request in this process until its
        answer starts; desc: the CPU time of the whole process meanwhile, every thread),
        ``gc`` (the collector's pauses meanwhile; desc: how many), then each phase (desc: its
        thread's CPU time and run-queue wait)."""
        wall = time.perf_counter() - self.t0
        cpu = time.process_time() - self.cpu0
        parts = [f'app;dur={1000 * wall:.2f};desc="cpu={1000 * cpu:.2f}"']
        pause, n = GC.since(self.gc_at_start)
        parts.append(f'gc;dur={1000 * pause:.2f};desc="n={n}"')
        for name, w, c, q in self.entries:
            parts.append(f'{name};dur={1000 * w:.2f};desc="cpu={1000 * c:.2f} rq={1000 * q:.2f}"')
        return ", ".join(parts).encode()


def start() -> Phases:
    """Open the phases of the request running in this context."""
    p = Phases()
    _current.set(p)
    return p


@contextmanager
def phase(name: str) -> Iterator[None]:
    """Time the block as phase ``name`` of the current request (nothing outside one)."""
    p = _current.get()
    if p is None:
        yield
        return
    w0, (c0, q0) = time.perf_counter(), _thread_times()
    try:
        yield
    finally:
        c1, q1 = _thread_times()
        p.add(name, time.perf_counter() - w0, c1 - c0, q1 - q0)


_local = threading.local()


def _thread_times() -> tuple[float, float]:
    """(CPU time, run-queue wait) of the calling thread so far [s]: ``time.thread_time()``
    and the wait of Linux's ``/proc/self/task/<tid>/schedstat`` (read through a descriptor
    kept per thread: 4 us, where opening it each time is 100 us; its CPU time is only brought
    up to date at a tick or a switch, too coarse for a phase); elsewhere no wait."""
    fd = getattr(_local, "fd", None)
    if fd is None:
        try:
            fd = os.open(f"/proc/self/task/{threading.get_native_id()}/schedstat", os.O_RDONLY)
        except OSError:
            fd = -1
        _local.fd = fd
    if fd >= 0:
        try:
            wait = int(os.pread(fd, 64, 0).split()[1])
            return time.thread_time(), wait * 1e-9
        except (OSError, ValueError):
            pass
    return time.thread_time(), 0.0


class _GcTimer:
    """The collector's pauses in this process: their running total [s] and count."""

    def __init__(self) -> None:
        self.total = 0.0
        self.count = 0
        self._t0: dict[int, float] = {}
        self._lock = threading.Lock()
        self.installed = False

    def __call__(self, event: str, info: dict[str, Any]) -> None:
        now = time.perf_counter()
        tid = threading.get_ident()
        if event == "start":
            self._t0[tid] = now
            return
        t0 = self._t0.pop(tid, None)
        if t0 is None:
            return
        with self._lock:
            self.total += now - t0
            self.count += 1

    def snapshot(self) -> tuple[float, int]:
        """(total pause [s], collections) so far."""
        with self._lock:
            return self.total, self.count

    def since(self, then: tuple[float, int]) -> tuple[float, int]:
        """(pause [s], collections) since the :meth:`snapshot` ``then``."""
        with self._lock:
            return self.total - then[0], self.count - then[1]


GC = _GcTimer()


def install_gc_timer() -> None:
    """Time every collection of this process (once; idempotent)."""
    if not GC.installed:
        gc.callbacks.append(GC)
        GC.installed = True
