"""Safe fly-around of static and moving no-go areas on a digital safety map (Grevtsov §5).

``plan_reroutes`` (WGS-84) and ``plan_local`` (local plane [m]) return every feasible route
with its length, time and exact minimum clearance, and the one chosen by a criterion (the
§5.2 routes plus, for static areas, the shortest path over the safety zones' visibility graph);
``splice_path`` replaces the blocked part of an approach path with the chosen route.
"""

from planner.flyaround.areas import Area, GeoArea
from planner.flyaround.choose import Criterion, choose
from planner.flyaround.frame import LocalFrame
from planner.flyaround.params import FlyAroundParams
from planner.flyaround.plan import (
    GeoRoute,
    LocalPlan,
    LocalRoute,
    RerouteResult,
    RouteMethod,
    plan_local,
    plan_reroutes,
)

__all__ = [
    "Area",
    "Criterion",
    "FlyAroundParams",
    "GeoArea",
    "GeoRoute",
    "LocalFrame",
    "LocalPlan",
    "LocalRoute",
    "RerouteResult",
    "RouteMethod",
    "choose",
    "plan_local",
    "plan_reroutes",
]
