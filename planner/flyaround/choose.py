"""Choice of the active fly-around route (Grevtsov §5.3: "chosen automatically in accordance
with a specified criterion or manually by a crew")."""

from __future__ import annotations

from collections.abc import Sequence
from enum import StrEnum
from typing import Protocol


class Criterion(StrEnum):
    """How the active route is chosen."""

    SHORTEST = "shortest"
    FASTEST = "fastest"
    FEWEST_TURNS = "fewest_turns"


class _Scored(Protocol):
    @property
    def length(self) -> float: ...
    @property
    def time(self) -> float: ...
    @property
    def n_turns(self) -> int: ...


def choose(routes: Sequence[_Scored], criterion: Criterion | str) -> int | None:
    """Index of the best route: least ``length`` [m], least ``time`` [s] (ties: shorter), or
    fewest turns (ties: shorter); ``None`` when there is no route."""
    if not routes:
        return None
    c = Criterion(criterion)

    def key(k: int) -> tuple[float, float]:
        r = routes[k]
        if c is Criterion.SHORTEST:
            return (r.length, r.time)
        if c is Criterion.FASTEST:
            return (r.time, r.length)
        return (float(r.n_turns), r.length)

    return min(range(len(routes)), key=key)
