"""Cross-fitting: every replayed flight is predicted with a path library learnt without it.

The day is cut in two at an idle moment (no flight in sight), the one nearest the median
landing time: flights that land before the cut form fold A, the others fold B. Fold A is
replayed with the library learnt from fold B and fold B with the library learnt from fold A;
the airport's library is switched at the cut, when no flight is airborne, so no prediction of
a flight ever uses a library that saw it. (Time-ordered splitting would leave the first half
of a one-day data set without a library.)
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Folds:
    """The cut [POSIX s], whether it fell in an idle gap, and each flight's fold (0: A, 1: B)."""

    cut: float
    idle: bool
    fold: tuple[int, ...]


def crossfit_folds(first_seen: Sequence[float], landed: Sequence[float]) -> Folds:
    """Two time-blocked folds of the flights seen from ``first_seen`` to ``landed`` [s].

    The cut is the middle of the idle gap (a time no flight's ``[first_seen, landed]`` covers)
    nearest the median landing time; without an idle gap, the median landing time itself
    (``idle`` False: the flights airborne then are predicted with a library that saw their
    fold's other half only, never themselves, but the switch happens with them in the air).
    """
    a = np.asarray(first_seen, dtype=np.float64)
    b = np.asarray(landed, dtype=np.float64)
    if a.size == 0:
        return Folds(0.0, False, ())
    median = float(np.median(b))
    order = np.argsort(a)
    reach = np.maximum.accumulate(b[order])  # latest landing among flights seen so far
    starts = a[order]
    # an idle gap between reach[k] and starts[k + 1]
    gap_lo, gap_hi = reach[:-1], starts[1:]
    idle = gap_hi > gap_lo
    if idle.any():
        mids = 0.5 * (gap_lo[idle] + gap_hi[idle])
        cut = float(mids[np.argmin(np.abs(mids - median))])
        found = True
    else:
        cut, found = median, False
    fold = tuple(int(x >= cut) for x in b)
    return Folds(cut, found, fold)
