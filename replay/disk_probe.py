"""The disk under the service, timed apart from it: is a slow commit the service's or the disk's?

A replay's batch is acknowledged only after its commit has synced the database's log to disk
(SQLite's WAL, PostgreSQL's WAL): a batch can be late because that one sync was slow. The
probe is a small process of its own on the same filesystem as the server's data folder: every
``interval`` [s] it overwrites one 4 KiB block of a file it allocated at start and
``fdatasync``s it, the cheapest synced write there is (no allocation, no metadata), and keeps
how long each sync took. A sync of the probe that stalled while a batch's commit stalled says
the disk (a shared virtual disk here) stalled both: nothing the service does differently would
have avoided it but not syncing, which would break the rule that an acknowledged batch is
durable. :func:`stalled_batches` makes that attribution for the report.

The probe runs as ``python -m replay.disk_probe FOLDER OUT INTERVAL`` and writes, when it is
sent SIGTERM, a JSON of its syncs: start times on the machine's monotonic clock (``perf_counter``
is CLOCK_MONOTONIC on Linux, the same clock in every process) and durations [s].
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

BLOCK = 4096  # bytes overwritten per sync: one filesystem block
INTERVAL_S = 0.05  # between two syncs: 20 a second, a load far below the service's own
STALL_S = 0.04  # a sync this slow is a stall (the probe's p99 is a few ms on an idle disk)


def probe(folder: Path, out: Path, interval: float = INTERVAL_S) -> None:
    """Sync one block every ``interval`` [s] until SIGTERM, then write the timings to ``out``."""
    path = folder / "disk-probe.bin"
    fd = os.open(path, os.O_CREAT | os.O_RDWR, 0o600)
    block = os.urandom(BLOCK)
    os.pwrite(fd, block, 0)
    os.fsync(fd)  # allocated and its size on disk: later syncs carry no metadata
    starts: list[float] = []
    durations: list[float] = []
    stop = False

    def _stop(*_: Any) -> None:
        nonlocal stop
        stop = True

    signal.signal(signal.SIGTERM, _stop)
    try:
        t_next = time.perf_counter()
        while not stop:
            os.pwrite(fd, block, 0)
            t0 = time.perf_counter()
            os.fdatasync(fd)
            t1 = time.perf_counter()
            starts.append(t0)
            durations.append(t1 - t0)
            t_next += interval
            time.sleep(max(t_next - time.perf_counter(), 0.0))
    finally:
        os.close(fd)
        path.unlink(missing_ok=True)
        out.write_text(json.dumps({"interval_s": interval, "start": starts, "sync_s": durations}))


class DiskProbe:
    """:func:`probe` in a child process on ``folder``'s filesystem; :meth:`stop` returns its
    timings (``{"interval_s", "start", "sync_s"}``; empty lists if it could not run)."""

    def __init__(self, folder: Path, interval: float = INTERVAL_S) -> None:
        self.folder = folder
        self.out = folder / "disk-probe.json"
        self.interval = interval
        self.proc: subprocess.Popen[bytes] | None = None

    def start(self) -> None:
        """Start the probe."""
        self.folder.mkdir(parents=True, exist_ok=True)
        self.out.unlink(missing_ok=True)
        cmd = [sys.executable, "-m", "replay.disk_probe", str(self.folder), str(self.out)]
        self.proc = subprocess.Popen([*cmd, str(self.interval)])

    def stop(self) -> dict[str, Any]:
        """Stop the probe and read what it measured."""
        if self.proc is None:
            return {"interval_s": self.interval, "start": [], "sync_s": []}
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        self.proc = None
        try:
            data: dict[str, Any] = json.loads(self.out.read_text())
        except (OSError, ValueError):
            return {"interval_s": self.interval, "start": [], "sync_s": []}
        return data


def summary(timings: Mapping[str, Any], budget: float) -> dict[str, Any]:
    """The probe's syncs: count, p50 / p99 / max [ms], how many stalled (over :data:`STALL_S`)
    and how many took longer than the batch ``budget`` [s] on their own."""
    d = np.asarray(timings.get("sync_s") or [], dtype=np.float64)
    if d.size == 0:
        return {"n": 0, "p50_ms": None, "p99_ms": None, "max_ms": None, "stalls": 0,
                "over_budget": 0}  # fmt: skip
    return {
        "n": int(d.size),
        "p50_ms": float(np.median(d) * 1000),
        "p99_ms": float(np.percentile(d, 99) * 1000),
        "max_ms": float(d.max() * 1000),
        "stalls": int(np.sum(d > STALL_S)),
        "over_budget": int(np.sum(d > budget)),
    }


def stalled_batches(
    timings: Mapping[str, Any], sent: Sequence[float], elapsed: Sequence[float], budget: float
) -> list[int]:
    """Indices of the late batches (``elapsed`` [s] over ``budget`` [s]; sent at ``sent``,
    monotonic [s]) during which a sync of the probe stalled (took over :data:`STALL_S`):
    the disk was slow for everyone while that batch waited for its commit."""
    start = np.asarray(timings.get("start") or [], dtype=np.float64)
    dur = np.asarray(timings.get("sync_s") or [], dtype=np.float64)
    slow = dur > STALL_S
    s0, s1 = start[slow], start[slow] + dur[slow]
    out = []
    for i, (t, e) in enumerate(zip(sent, elapsed, strict=True)):
        if e > budget and np.any((s0 < t + e) & (s1 > t)):
            out.append(i)
    return out


if __name__ == "__main__":
    probe(Path(sys.argv[1]), Path(sys.argv[2]), float(sys.argv[3]))
