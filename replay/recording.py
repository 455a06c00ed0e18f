"""What a replay saw and the service answered (filled by :mod:`replay.driver`)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from replay.feed import ReplayFlight
from replay.folds import Folds
from replay.truth import Landing, Runway


@dataclass
class Recording:
    """Everything the replay saw and answered, for :mod:`replay.evaluate`.

    ``answers``: one row per flight per schedule read (scan time ``t``, the entry's times as
    POSIX s); ``batches``: one row per surveillance batch (timing, counts, server memory);
    ``reported``: per flight, the (scan time, point index) pairs it was reported with;
    ``disk``: the disk probe's syncs while streaming (replay/disk_probe.py; empty when the
    replay did not start the server).
    """

    flights: list[ReplayFlight]
    landings: dict[str, Landing]
    runways: dict[str, Runway]
    folds: Folds
    libraries: dict[int, str]
    library_paths: dict[str, dict[str, Any]]
    answers: list[dict[str, Any]] = field(default_factory=list)
    batches: list[dict[str, Any]] = field(default_factory=list)
    reported: dict[str, list[tuple[float, int]]] = field(default_factory=dict)
    versions: list[dict[str, Any]] = field(default_factory=list)
    flow_median: list[dict[str, Any]] = field(default_factory=list)
    resume: list[dict[str, Any]] = field(default_factory=list)
    disk: dict[str, Any] = field(default_factory=dict)
    setup: dict[str, Any] = field(default_factory=dict)
    speed: float = 60.0
    period: float = 5.0
    airport: str = ""
    source: str = ""
