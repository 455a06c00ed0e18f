"""The WGS-84 entry point, bad input and the choice of the active route."""

from __future__ import annotations

import numpy as np
import pytest
import shapely

from planner.errors import FlyAroundError
from planner.flyaround import (
    Area,
    Criterion,
    FlyAroundParams,
    GeoArea,
    LocalFrame,
    plan_local,
    plan_reroutes,
)
from planner.flyaround.timing import WindTimer
from planner.wind import SteadyWind
from tests.planner.flyaround.helpers import KM, box_km
from tests.planner.flyaround.test_routes import AREA1, FIG5, F, S

ESGG = (57.66, 12.29)


def test_circle_around_esgg_route_keeps_distance_in_metres() -> None:
    # A 10 km circle halfway between a point 100 km west of ESGG and ESGG itself; clearance is
    # checked in our own frame centred on the circle (aeqd: exact distances from the centre).
    frame = LocalFrame(*ESGG)
    lat0, lon0 = frame.to_latlon(-100 * KM, 0.0)
    clat, clon = frame.to_latlon(-50 * KM, 0.0)
    circle = GeoArea(shapely.Point(float(clon), float(clat)), radius=10 * KM)
    res = plan_reroutes((float(lat0), float(lon0)), ESGG, [circle], FIG5)
    assert res.success
    centre = LocalFrame(float(clat), float(clon))
    for r in res.routes:
        x, y = centre.to_xy(r.lat, r.lon)
        d = shapely.Point(0, 0).distance(shapely.LineString(np.column_stack([x, y])))
        assert d >= 10 * KM + FIG5.safety_distance - FIG5.grid_step / 2
        assert abs(r.lat[-1] - ESGG[0]) < 1e-9 and abs(r.lon[-1] - ESGG[1]) < 1e-9


def test_origin_inside_an_area_names_the_origin() -> None:
    with pytest.raises(FlyAroundError) as err:
        plan_local(np.array([100 * KM, 20 * KM]), F, [Area(box_km(80, 0, 40, 40))], FIG5)
    assert err.value.loc == ("origin",)
    assert err.value.extra["area_index"] == 0


def test_destination_inside_an_area_names_it() -> None:
    with pytest.raises(FlyAroundError) as err:
        plan_local(S, np.array([100 * KM, 20 * KM]), [Area(box_km(80, 0, 40, 40))], FIG5)
    assert err.value.loc == ("destination",)


def test_self_intersecting_polygon_is_repaired_with_make_valid() -> None:
    bow = shapely.Polygon([(90e3, -20e3), (130e3, 20e3), (130e3, -20e3), (90e3, 20e3)])
    assert not bow.is_valid
    plan = plan_local(S, F, [Area(bow)], FIG5)
    assert any("make_valid" in n for n in plan.notes)
    assert plan.success
    for r in plan.routes:
        assert shapely.make_valid(bow).distance(shapely.LineString(r.points)) >= 15 * KM - 2.5 * KM


def test_fastest_with_a_wind_picks_the_least_time() -> None:
    # An asymmetric pair of areas gives routes of different shapes; through a 40 m/s wind
    # towards the north their times are no longer length / airspeed, and "fastest" picks the
    # least time (which need not be the shortest route).
    frame = LocalFrame(*ESGG)
    timer = WindTimer(230.0, SteadyWind(0.0, 40.0), frame)
    areas = [Area(box_km(90, -30, 40, 50)), Area(box_km(60, 45, 20, 20))]
    plan = plan_local(S, F, areas, FIG5, Criterion.FASTEST, timer)
    assert len(plan.routes) >= 2
    times = [r.time for r in plan.routes]
    assert plan.chosen_index == int(np.argmin(times))
    assert all(abs(r.time - r.length / 230.0) > 1.0 for r in plan.routes)


def test_fewest_turns_criterion() -> None:
    plan = plan_local(S, F, [AREA1], FIG5, Criterion.FEWEST_TURNS)
    turns = [r.n_turns for r in plan.routes]
    assert plan.routes[plan.chosen_index].n_turns == min(turns)


def test_params_validate() -> None:
    with pytest.raises(ValueError, match="grid_step"):
        FlyAroundParams(15 * KM, 10 * KM, 0.0, 230.0)
