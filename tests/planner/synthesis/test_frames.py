"""Runway frame (pyproj azimuthal equidistant about the threshold, rotated to the runway)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from pyproj import Geod

from planner.synthesis import RunwayFrame
from planner.units import DEG

GEOD = Geod(ellps="WGS84")


@pytest.mark.parametrize("heading_deg", [0.0, 90.0, 213.0, 327.5])
def test_axes_follow_the_runway(heading_deg):
    # A point 10 km along the true landing heading from the threshold is at x = 10 km, y = 0;
    # one 5 km to the right (heading + 90°) at x = 0, y = 5 km (pyproj's geodesic forward
    # problem as the independent reference; the projection is exact for bearings/distances
    # from its centre).
    frame = RunwayFrame(57.66, 12.28, heading_deg * DEG)
    lon1, lat1, _ = GEOD.fwd(12.28, 57.66, heading_deg, 10_000.0)
    lon2, lat2, _ = GEOD.fwd(12.28, 57.66, heading_deg + 90.0, 5_000.0)
    x, y = frame.to_xy([lat1, lat2], [lon1, lon2])
    assert x == pytest.approx([10_000.0, 0.0], abs=1e-3)
    assert y == pytest.approx([0.0, 5_000.0], abs=1e-3)


@settings(max_examples=50, deadline=None)
@given(
    st.floats(-60.0, 60.0),
    st.floats(-179.0, 179.0),
    st.floats(0.0, 360.0),
    st.floats(-80e3, 80e3),
    st.floats(-80e3, 80e3),
)
def test_round_trip(lat0, lon0, hdg, x, y):
    frame = RunwayFrame(lat0, lon0, hdg * DEG)
    lat, lon = frame.to_latlon(x, y)
    xb, yb = frame.to_xy(lat, lon)
    # 1 mm: PROJ's azimuthal-equidistant projection snaps points within ~0.5 mm of its centre
    # to the centre (hypothesis found x = 0.4 mm -> 0); far below anything a path needs.
    assert float(xb) == pytest.approx(x, abs=1e-3)
    assert float(yb) == pytest.approx(y, abs=1e-3)
    # Distance from the origin is preserved (azimuthal equidistant).
    _, _, dist = GEOD.inv(lon0, lat0, float(lon), float(lat))
    assert dist == pytest.approx(math.hypot(x, y), abs=1e-3)
    assert math.isfinite(frame.true_heading(0.5)) and 0 <= frame.true_heading(-1.0) < 2 * np.pi
