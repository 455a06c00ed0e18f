"""The disk probe: a real child process syncing a real file, and the attribution of late
batches to the stalls it saw."""

from __future__ import annotations

import time

import numpy as np
import pytest

from replay import disk_probe
from replay.disk_probe import DiskProbe, stalled_batches, summary


def test_probe_process_times_real_syncs(tmp_path):
    p = DiskProbe(tmp_path, interval=0.01)
    p.start()
    time.sleep(1.0)
    t_stop = time.perf_counter()
    out = p.stop()
    start, sync = np.array(out["start"]), np.array(out["sync_s"])
    assert start.size == sync.size >= 5
    assert np.all(np.diff(start) > 0) and np.all(sync > 0)
    # the probe's clock is this process's perf_counter (CLOCK_MONOTONIC, shared)
    assert t_stop - 5.0 < start[0] < start[-1] < t_stop + 1.0
    assert not (tmp_path / "disk-probe.bin").exists()  # its file is removed
    assert p.stop()["sync_s"] == []  # stopped twice: nothing more


def test_stalled_batches_need_a_late_batch_and_an_overlapping_stall():
    stall = disk_probe.STALL_S + 0.05
    timings = {"start": [10.0, 10.05, 20.0, 30.0], "sync_s": [0.002, stall, 0.003, stall]}
    sent = [10.02, 19.99, 29.0, 30.05]
    elapsed = [0.1, 0.1, 0.1, 0.01]
    # batch 0: late, the stall (10.05-10.14) inside it; batch 1: late, the probe fast then;
    # batch 2: late, the stall after it; batch 3: during a stall but not late
    assert stalled_batches(timings, sent, elapsed, budget=0.083) == [0]


def test_summary_counts_stalls_and_over_budget_syncs():
    s = summary({"sync_s": [0.001, 0.002, 0.05, 0.1]}, budget=0.083)
    assert s["n"] == 4 and s["stalls"] == 2 and s["over_budget"] == 1
    assert s["max_ms"] == pytest.approx(100.0) and s["p50_ms"] == pytest.approx(26.0)
    assert summary({}, budget=0.083)["n"] == 0
