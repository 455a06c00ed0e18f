"""Reader for J.E. Beasley's OR-Library aircraft landing files (``airland1.txt`` ... ``13``).

Format (Beasley et al. 2000; OR-Library ``airlandinfo``): ``p`` and the freeze time, then per
plane the appearance time, ``E_i``, ``T_i``, ``L_i``, ``g_i``, ``h_i`` and ``p`` separations
``S_ij``. Lines wrap at arbitrary points, so the file is read as one token stream.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from planner.errors import SchedulingError
from planner.scheduling.problem import FloatArray, LandingProblem, make_problem


@dataclass(frozen=True)
class OrLibInstance:
    """One OR-Library instance.

    Attributes:
        name: file stem, e.g. ``"airland1"``.
        freeze_time: the file's freeze time [time units, read as s].
        appearance: appearance time per plane [s].
        problem: the landing problem with ``n_runways = 1``.
    """

    name: str
    freeze_time: float
    appearance: FloatArray
    problem: LandingProblem

    def with_runways(self, n_runways: int) -> LandingProblem:
        """The same problem on ``n_runways`` identical runways (no cross-runway separation)."""
        p = self.problem
        return make_problem(
            p.earliest,
            p.target,
            p.latest,
            p.separation,
            cost_early=p.cost_early,
            cost_late=p.cost_late,
            n_runways=n_runways,
            ids=p.ids,
        )


def parse_airland(text: str, name: str = "airland") -> OrLibInstance:
    """Parse the text of an OR-Library airland file.

    Raises:
        SchedulingError: when the token count does not match ``2 + p (6 + p)``.
    """
    tokens = text.split()
    if len(tokens) < 2:
        raise SchedulingError("empty airland file", loc=("file",))
    p = int(float(tokens[0]))
    expected = 2 + p * (6 + p)
    if len(tokens) != expected:
        raise SchedulingError(
            f"{name}: {len(tokens)} tokens, expected {expected} for {p} planes", loc=("file",)
        )
    data = np.asarray(tokens[2:], dtype=np.float64).reshape(p, 6 + p)
    problem = make_problem(
        data[:, 1],
        data[:, 2],
        data[:, 3],
        data[:, 6:],
        cost_early=data[:, 4],
        cost_late=data[:, 5],
        ids=[str(i + 1) for i in range(p)],
    )
    return OrLibInstance(name, float(tokens[1]), data[:, 0].copy(), problem)


def read_airland(path: str | Path) -> OrLibInstance:
    """Read an OR-Library airland file from ``path``."""
    p = Path(path)
    return parse_airland(p.read_text(encoding="ascii"), name=p.stem)
