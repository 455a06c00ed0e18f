"""planner.fuel.wind: the wind along a route from any WindProvider."""

from __future__ import annotations

import numpy as np
import pytest

from planner.fuel.wind import RouteWind, route_length, route_wind
from planner.wind import SteadyWind


def test_steady_wind_projects_on_the_track():
    # an east-bound great circle at 50 N in a wind blowing towards the east: tail wind; the
    # track turns from 86 to 94 deg, so the ends see a cross wind of 20 sin(4 deg) ~ 1.4 m/s
    w = route_wind(SteadyWind(u=20.0, v=0.0), [50.0, 50.0], [5.0, 15.0], 0.0)
    assert np.allclose(w.along, 20.0, atol=0.1)
    assert np.all(w.cross <= 20.0 * np.sin(np.radians(4.0)) + 1e-6)
    assert w.cross[1, 0] < w.cross[0, 0]  # the middle is nearest east
    # north-bound: the same wind is all cross wind
    w = route_wind(SteadyWind(u=20.0, v=0.0), [40.0, 48.0], [5.0, 5.0], 0.0)
    assert np.allclose(w.along, 0.0, atol=1e-6)
    assert np.allclose(w.cross, 20.0, atol=1e-6)


def test_groundspeed_and_length():
    w = RouteWind.uniform(along=-10.0, cross=30.0)
    assert float(w.groundspeed(1, 200.0, 10000.0)) == pytest.approx(np.sqrt(200**2 - 900) - 10)
    assert np.isnan(w.groundspeed(1, 20.0, 10000.0))
    assert route_length([0.0, 0.0], [0.0, 1.0]) == pytest.approx(111_319.5, rel=1e-3)
