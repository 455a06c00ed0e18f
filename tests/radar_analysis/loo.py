"""Leave-one-out time-to-go evaluation on real arrivals (issue 4, acceptance 2).

For each arrival, the library is learnt from the other arrivals (``learn_library`` on the
prepared tracks without it; the same as building from the file without that flight, since
selection and preparation are per track) and the flight's track up to its prediction point is
matched. The prediction point is the first point inside ``cut`` (40 NM), or, for a flight whose
track begins inside it, its second point (the first with a speed). The error is predicted minus
actual time from there to the end of the flight's track.

The baseline is the flow-median predictor: the median actual time of the matched path's other
members from the same distance from the airport (their first point inside the flight's radius at
its prediction point; members that begin inside it do not vote).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from planner.units import NM
from radar_analysis.build import BuildParams, BuildResult, learn_library
from radar_analysis.match import match_track
from radar_analysis.segment import Airport, distance_from


@dataclass(frozen=True)
class LooFlight:
    """One flight's prediction: radii [m], times [s]; ``baseline`` NaN when no member votes."""

    id: str
    path_id: str
    start_radius: float
    predict_radius: float
    actual: float
    nominal: float
    conditioned: float
    baseline: float


def _first_inside(r: np.ndarray, radius: float) -> int:
    inside = np.flatnonzero(r <= radius)
    return int(inside[0]) if inside.size else r.size - 1


def leave_one_out(
    built: BuildResult,
    airport: Airport,
    cut: float = 40.0 * NM,
    indices: Sequence[int] | None = None,
    params: BuildParams | None = None,
) -> list[LooFlight]:
    """Leave-one-out predictions for the arrivals at ``indices`` (default: all) of ``built``."""
    p = params or BuildParams(snap_to_fixes=False)
    arrivals = built.selection.arrivals
    prepared = built.prepared
    radii = {t.id: distance_from(airport, t.lat, t.lon) for t in arrivals}
    by_id = {t.id: t for t in arrivals}
    base_id = [i.split("#")[0] for i in prepared.ids]
    out: list[LooFlight] = []
    for i in range(len(arrivals)) if indices is None else indices:
        t = arrivals[i]
        # Every segment of the same flight leaves the training set with it.
        keep = np.array([b != base_id[i] for b in base_id])
        library, _ = learn_library(prepared.subset(np.flatnonzero(keep)), airport.icao, p)
        r = radii[t.id]
        k = max(_first_inside(r, cut), 1)
        sl = slice(0, k + 1)
        res = match_track(
            library,
            t.lat[sl],
            t.lon[sl],
            t.altitude[sl],
            (airport.lat, airport.lon),
            time=t.time[sl],
        )
        votes = []
        for m in library.path(res.path_id).member_ids:
            rm = radii[m]
            if rm[0] > r[k]:
                om = by_id[m]
                votes.append(om.time[-1] - om.time[_first_inside(rm, r[k])])
        out.append(
            LooFlight(
                id=t.id,
                path_id=res.path_id,
                start_radius=float(r[0]),
                predict_radius=float(r[k]),
                actual=float(t.time[-1] - t.time[k]),
                nominal=res.nominal_time_to_go,
                conditioned=res.time_to_go,
                baseline=float(np.median(votes)) if votes else float("nan"),
            )
        )
    return out


@dataclass(frozen=True)
class ErrorStats:
    """Median, median absolute and standard deviation of errors [s] over ``n`` flights."""

    n: int
    median: float
    median_abs: float
    sigma: float


def stats(errors: Sequence[float] | np.ndarray) -> ErrorStats:
    """Statistics of prediction errors [s] (NaNs, where a predictor had no vote, dropped)."""
    e = np.asarray(errors, dtype=np.float64)
    e = e[np.isfinite(e)]
    return ErrorStats(
        n=int(e.size),
        median=float(np.median(e)),
        median_abs=float(np.median(np.abs(e))),
        sigma=float(np.std(e, ddof=1)),
    )


def compare(flights: Sequence[LooFlight]) -> dict[str, ErrorStats]:
    """Error statistics of the three predictors on the flights where the baseline votes."""
    common = [f for f in flights if np.isfinite(f.baseline)]
    return {
        "conditioned": stats([f.conditioned - f.actual for f in common]),
        "nominal": stats([f.nominal - f.actual for f in common]),
        "flow_median": stats([f.baseline - f.actual for f in common]),
    }
