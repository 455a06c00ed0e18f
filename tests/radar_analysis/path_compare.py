"""Path statistics of two libraries of the same tracks, side by side (issue 16, acceptance 2).

Used by tests/radar_analysis/test_scale.py and benchmarks/radar_scale.py to compare the scaled
path (sample, cluster, assign) with the exact one. Each exact path is paired with the scaled
path sharing most of its members. The two representatives (medoids) may be different tracks,
so their waypoints need not coincide: each exact waypoint is compared with the scaled path's
statistics linearly interpolated at the same fraction of the path from its entry
(``1 - distance_to_go / distance``); the speed profiles likewise, at the exact profile's grid.

Relative differences, all against the exact path's value:

- ``altitude_{low,median,high}``, ``groundspeed_{low,median,high}``: ``|b - a| / |a|`` per
  waypoint, a the exact range's min / median / max (altitude [m] as stored, so above mean sea
  level: at the last waypoints, a few hundred metres, this is the strictest measure);
- ``altitude_width``, ``groundspeed_width``: ``|wb - wa| / wa`` with ``w = max - min``, the
  range's width (its ends are the 2.5 / 97.5 % order statistics, so the width is the noisiest);
- ``profile_groundspeed``: ``|b - a| / a`` per grid point of the nominal speed profile;
- ``profile_time_to_go``: ``|b - a| / T`` per grid point, T the exact path's nominal time (the
  time to go is 0 at the end, so relative to its own value it is undefined there).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from planner.paths import ApproachPath

FloatArray = NDArray[np.float64]

STATISTICS = (
    "altitude_low",
    "altitude_median",
    "altitude_high",
    "altitude_width",
    "groundspeed_low",
    "groundspeed_median",
    "groundspeed_high",
    "groundspeed_width",
    "profile_groundspeed",
    "profile_time_to_go",
)


def paired_paths(
    exact: Sequence[ApproachPath], scaled: Sequence[ApproachPath]
) -> list[tuple[ApproachPath, ApproachPath]]:
    """Each exact path with the scaled path sharing most of its members."""
    out = []
    for a in exact:
        ma = set(a.member_ids)
        out.append((a, max(scaled, key=lambda q: len(ma & set(q.member_ids)))))
    return out


def _waypoint_table(p: ApproachPath) -> tuple[FloatArray, dict[str, FloatArray]]:
    """Fraction from the entry of each waypoint, and its statistics by name."""
    u = 1.0 - np.array([w.distance_to_go for w in p.waypoints]) / p.distance
    cols: dict[str, FloatArray] = {}
    for q in ("altitude", "groundspeed"):
        lo = np.array([getattr(w, q).min for w in p.waypoints])
        hi = np.array([getattr(w, q).max for w in p.waypoints])
        cols[f"{q}_low"] = lo
        cols[f"{q}_median"] = np.array([getattr(w, q).median for w in p.waypoints])
        cols[f"{q}_high"] = hi
        cols[f"{q}_width"] = hi - lo
    return u, cols


def relative_differences(a: ApproachPath, b: ApproachPath) -> dict[str, FloatArray]:
    """Per statistic of :data:`STATISTICS`, the relative differences of ``b`` against the exact
    path ``a`` at each of ``a``'s waypoints (or profile grid points), as the module states."""
    ua, ca = _waypoint_table(a)
    ub, cb = _waypoint_table(b)
    out: dict[str, FloatArray] = {}
    for k, va in ca.items():
        vb = np.interp(ua, ub, cb[k])
        out[k] = np.abs(vb - va) / np.maximum(np.abs(va), 1e-9)
    pa, pb = a.speed_profile, b.speed_profile
    if pa is not None and pb is not None:
        ga = 1.0 - pa.distance_to_go / pa.distance_to_go[0]
        gb = 1.0 - pb.distance_to_go / pb.distance_to_go[0]
        gs = np.interp(ga, gb, pb.groundspeed)
        ttg = np.interp(ga, gb, pb.time_to_go)
        out["profile_groundspeed"] = np.abs(gs - pa.groundspeed) / pa.groundspeed
        out["profile_time_to_go"] = np.abs(ttg - pa.time_to_go) / a.nominal_time
    return out


def library_differences(
    exact: Sequence[ApproachPath], scaled: Sequence[ApproachPath]
) -> dict[str, FloatArray]:
    """:func:`relative_differences` of every paired path, concatenated per statistic."""
    parts: dict[str, list[FloatArray]] = {k: [] for k in STATISTICS}
    for a, b in paired_paths(exact, scaled):
        for k, v in relative_differences(a, b).items():
            parts[k].append(v)
    return {k: np.concatenate(v) if v else np.zeros(0) for k, v in parts.items()}
