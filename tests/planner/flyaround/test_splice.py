"""Splicing a fly-around route into an approach path."""

from __future__ import annotations

import itertools

import numpy as np
import shapely

from planner.flyaround import FlyAroundParams, GeoArea, LocalFrame
from planner.flyaround.splice import splice_path
from planner.paths import ApproachPath, PathWaypoint, Range, SpeedProfile
from planner.units import KM, KT, NM

# A straight 120 km path due east at 57.66N towards ESGG's longitude (our layout), descending
# from 3000 m to 600 m at 250 -> 180 kt; 5 waypoints every 30 km.
FRAME = LocalFrame(57.66, 11.0)
XS = np.linspace(0.0, 120 * KM, 5)
LAT, LON = FRAME.to_latlon(XS, np.zeros(5))
ALT = np.linspace(3000.0, 600.0, 5)
GS = np.linspace(250.0, 180.0, 5) * KT


def _path() -> ApproachPath:
    dtg = 120 * KM - XS
    wps = tuple(
        PathWaypoint(
            float(LAT[k]),
            float(LON[k]),
            Range(ALT[k] - 300, ALT[k], ALT[k] + 300),
            Range(GS[k] - 5, GS[k], GS[k] + 5),
            float(dtg[k]),
            name=f"W{k}",
        )
        for k in range(5)
    )
    d = np.linspace(120 * KM, 0.0, 25)
    gs = np.interp(d, dtg[::-1], GS[::-1])
    inv = 1 / gs
    ttg = np.concatenate([np.cumsum((0.5 * (inv[:-1] + inv[1:]) * -np.diff(d))[::-1])[::-1], [0]])
    return ApproachPath("p1", wps, 120 * KM, float(ttg[0]), 10, SpeedProfile(d, gs, ttg))


PARAMS = FlyAroundParams(5 * NM, 3 * NM, 2 * KM, 220 * KT)


def _cell() -> GeoArea:
    # A 10 km square straddling the path between W1 and W3 (60 km along).
    ring = [(55 * KM, -5 * KM), (65 * KM, -5 * KM), (65 * KM, 5 * KM), (55 * KM, 5 * KM)]
    lat, lon = FRAME.to_latlon(np.array([p[0] for p in ring]), np.array([p[1] for p in ring]))
    return GeoArea(shapely.Polygon(np.column_stack([lon, lat])), name="cell")


def test_unblocked_path_is_returned_unchanged() -> None:
    far = GeoArea(shapely.Point(11.5, 58.5), radius=5 * KM)
    p = _path()
    assert splice_path(p, [far], PARAMS) is p


def test_blocked_part_is_replaced_and_ranges_interpolated() -> None:
    p = _path()
    new = splice_path(p, [_cell()], PARAMS)
    names = [w.name for w in new.waypoints]
    # The legs W1-W2 and W2-W3 pass through the cell: W2 is replaced, W1 and W3 are kept.
    assert names[:2] == ["W0", "W1"] and names[-2:] == ["W3", "W4"] and "W2" not in names
    fa = [w for w in new.waypoints if w.name and w.name.startswith("FA")]
    assert fa
    for w in fa:
        # Between W1's and W3's ranges (interpolated), ordered.
        assert p.waypoints[3].altitude.median <= w.altitude.median <= p.waypoints[1].altitude.median
        assert w.altitude.min <= w.altitude.median <= w.altitude.max
    # Longer than before by the detour; distances to go decrease to 0, the last unchanged.
    assert new.distance > p.distance
    dtg = [w.distance_to_go for w in new.waypoints]
    assert all(a > b for a, b in itertools.pairwise(dtg)) and dtg[-1] == 0.0
    assert np.isclose(dtg[0], new.distance)
    assert new.nominal_time > p.nominal_time
    # The new path keeps the safety distance from the cell (exact, local plane).
    x, y = FRAME.to_xy(new.lat, new.lon)
    cell = shapely.box(55 * KM, -5 * KM, 65 * KM, 5 * KM)
    # Floor: safety minus half the 2 km grid step (acceptance 2), in this test's own frame.
    assert cell.distance(shapely.LineString(np.column_stack([x, y]))) >= 5 * NM - 1 * KM
