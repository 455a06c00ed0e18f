"""Replay, evaluate, report: what ``aman replay`` and ``benchmarks/replay.py`` run."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

from replay.driver import ReplayOptions, run_replay
from replay.evaluate import evaluate, time_distance_tracks
from replay.report import write_report


def replay_and_report(
    opts: ReplayOptions, out: Path, log: Callable[[str], None] = print
) -> dict[str, Any]:
    """Run the replay, compute its figures and write ``out`` (HTML) and its JSON."""
    rec = run_replay(opts, log)
    results = evaluate(rec, rec.setup.get("airport_config"))
    write_report(results, time_distance_tracks(rec, results), out)
    return results
