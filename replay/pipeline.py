"""Replay, evaluate, report: what ``aman replay`` and ``benchmarks/replay.py`` run."""

from __future__ import annotations

import gzip
import pickle
from collections.abc import Callable
from pathlib import Path
from typing import Any

from replay.driver import ReplayOptions, run_replay
from replay.evaluate import evaluate, time_distance_tracks
from replay.recording import Recording
from replay.report import write_report


def replay_and_report(
    opts: ReplayOptions, out: Path, log: Callable[[str], None] = print
) -> dict[str, Any]:
    """Run the replay, compute its figures and write ``out`` (HTML) and its JSON."""
    rec = run_replay(opts, log)
    out.parent.mkdir(parents=True, exist_ok=True)
    # the raw answers, to compute the figures again without replaying (report_from_recording)
    with gzip.open(out.with_suffix(".recording.pkl.gz"), "wb") as fh:
        pickle.dump(rec, fh)
    return report(rec, out)


def report(rec: Recording, out: Path) -> dict[str, Any]:
    """The figures of a recording, written to ``out`` (HTML) and its JSON."""
    results = evaluate(rec, rec.setup.get("airport_config"))
    write_report(results, time_distance_tracks(rec, results), out)
    return results


def report_from_recording(path: Path, out: Path) -> dict[str, Any]:
    """:func:`report` of a recording saved by :func:`replay_and_report` (a local file this
    project wrote: pickle is only ever read from there)."""
    with gzip.open(path, "rb") as fh:
        rec = pickle.load(fh)
    if not isinstance(rec, Recording):
        raise TypeError(f"{path} holds no replay recording")
    return report(rec, out)
