"""Schemas of ``POST /v1/reroutes`` (Grevtsov §5 fly-around of no-go areas), GeoJSON in and out.

Aviation units at the boundary (NM, kt, deg, s), converted here with ``planner.units``.
Extensions to DESIGN.md §4 (all optional): a GeoJSON ``Point`` feature with a ``radius_nm``
property is a circle (radius 0: another aircraft, the safety distance being its proximity
radius); ``criterion`` may also be ``fewest_turns``; a steady ``wind`` makes ``fastest``
differ from ``shortest`` (``groundspeed_kt`` is then the true airspeed); the response adds
``n_turns``, ``max_turn_deg``, ``notes`` (repaired polygons), ``message`` and ``geojson``.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Annotated, Any, Literal

import shapely
import shapely.geometry
from pydantic import BaseModel, Field, ValidationInfo, field_validator
from shapely.geometry.base import BaseGeometry

from app.errors import Unprocessable
from app.schemas.limits import MAX_NO_GO_AREAS, MAX_NO_GO_VERTICES, MaxItems
from planner.errors import FlyAroundError
from planner.flyaround import Criterion, FlyAroundParams, GeoArea, RerouteResult
from planner.units import DEG, KT, NM, uv_from_wind
from planner.wind import SteadyWind

EXAMPLE_FILE = Path(__file__).resolve().parent.parent / "demo" / "reroutes" / "esgg_reroute.json"
EXAMPLE: dict[str, Any] = json.loads(EXAMPLE_FILE.read_text(encoding="utf-8"))

# Physical ranges of the fly-around inputs (also used by ``POST /v1/plans``' ``fly_around``).
# Below them the safety map's arithmetic degenerates (a step of 1e-300 NM overflows the node
# count before the memory bound can refuse it) and no aircraft flies that way anyway.
SafetyDistanceNm = Annotated[
    float, Field(ge=0.5, le=100, description="Least distance from every area [NM]")
]
CorridorWidthNm = Annotated[
    float,
    Field(ge=0, le=100, description="Corridor beyond the safety line for the waypoints [NM]"),
]
GridStepNm = Annotated[
    float,
    Field(
        ge=0.1,
        le=50,
        description="Safety-map grid step [NM]; a map over the node limit is a 422 naming it",
    ),
]
GroundSpeedKt = Annotated[
    float,
    Field(ge=50, le=800, description="Ground speed [kt] (the true airspeed when a wind is given)"),
]
# A moving area's motion (GeoJSON properties): a storm cell drifts at tens of knots, another
# aircraft at up to a few hundred.
AREA_SPEED_MAX_KT = 800.0
AREA_RADIUS_MAX_NM = 500.0


def check_lonlat(geom: BaseGeometry, k: int, loc: tuple[str | int, ...]) -> None:
    """Unprocessable (naming feature ``k``) unless every vertex is a WGS-84 lon/lat [deg]."""
    if geom.is_empty:
        raise Unprocessable(f"feature {k}: the geometry is empty", loc=loc)
    lon0, lat0, lon1, lat1 = geom.bounds
    if not (-180.0 <= lon0 <= lon1 <= 180.0 and -90.0 <= lat0 <= lat1 <= 90.0):
        raise Unprocessable(
            f"feature {k}: coordinates must be [lon, lat] in degrees (-180..180, -90..90)",
            loc=loc,
        )


def check_vertices(geom: BaseGeometry, before: int, k: int, loc: tuple[str | int, ...]) -> int:
    """The vertex count of feature ``k``; Unprocessable when it takes the request's areas
    (``before`` vertices so far) over the limit."""
    n = int(shapely.get_num_coordinates(geom))
    if before + n > MAX_NO_GO_VERTICES:
        raise Unprocessable(
            f"feature {k}: the no-go areas have more than {MAX_NO_GO_VERTICES} vertices in all; "
            "simplify their outlines",
            loc=loc,
        )
    return n


def area_property(
    props: dict[str, Any],
    name: str,
    lo: float,
    hi: float,
    k: int,
    loc: tuple[str | int, ...],
) -> float:
    """A numeric GeoJSON property of feature ``k`` in [lo, hi] (0 when absent or null)."""
    raw = props.get(name)
    if raw is None:
        return 0.0
    if isinstance(raw, bool) or not isinstance(raw, int | float):
        raise Unprocessable(f"feature {k}: {name} must be a number", loc=(*loc, "properties", name))
    value = float(raw)
    if not lo <= value <= hi:  # also refuses NaN
        raise Unprocessable(
            f"feature {k}: {name} must lie in {lo:g}..{hi:g}", loc=(*loc, "properties", name)
        )
    return value


def area_name(props: dict[str, Any], k: int, loc: tuple[str | int, ...]) -> str:
    """Feature ``k``'s ``name`` property: visible text of at most 64 characters."""
    raw = props.get("name", "")
    if raw is None:
        return ""
    if not isinstance(raw, str) or len(raw) > 64 or (raw and not raw.isprintable()):
        raise Unprocessable(
            f"feature {k}: name must be text of at most 64 visible characters",
            loc=(*loc, "properties", "name"),
        )
    return raw


def area_velocity(props: dict[str, Any], k: int, loc: tuple[str | int, ...]) -> tuple[float, float]:
    """(east, north) velocity [m/s] of a moving area from ``speed_kt`` and ``track_deg``."""
    speed = area_property(props, "speed_kt", 0.0, AREA_SPEED_MAX_KT, k, loc) * KT
    track = area_property(props, "track_deg", -360.0, 360.0, k, loc) * DEG
    return speed * math.sin(track), speed * math.cos(track)


class LatLon(BaseModel):
    """A position [deg WGS-84]."""

    lat_deg: float = Field(ge=-90, le=90, description="Latitude [deg]")
    lon_deg: float = Field(ge=-180, le=180, description="Longitude [deg]")


class Feature(BaseModel):
    """A GeoJSON Feature: Polygon/MultiPolygon, or Point with ``radius_nm``; properties may
    carry ``speed_kt`` and ``track_deg`` (a moving area) and ``name``."""

    type: Literal["Feature"]
    geometry: dict[str, Any]
    properties: dict[str, Any] | None = None


class FeatureCollection(BaseModel):
    """A GeoJSON FeatureCollection of no-go areas."""

    type: Literal["FeatureCollection"]
    features: Annotated[list[Feature], MaxItems(MAX_NO_GO_AREAS, "no-go areas")]


class Wind(BaseModel):
    """A steady wind."""

    speed_kt: float = Field(ge=0, le=300, description="Wind speed [kt]")
    direction_from_deg: float = Field(ge=0, le=360, description="Direction it blows from [deg]")


class RerouteIn(BaseModel):
    """A fly-around request."""

    model_config = {"json_schema_extra": {"examples": [EXAMPLE]}}

    origin: LatLon
    destination: LatLon
    no_go_areas: FeatureCollection
    safety_distance_nm: SafetyDistanceNm
    corridor_width_nm: CorridorWidthNm
    grid_step_nm: GridStepNm
    groundspeed_kt: GroundSpeedKt
    criterion: Literal["shortest", "fastest", "fewest_turns"] = "shortest"
    wind: Wind | None = None

    @field_validator("wind")
    @classmethod
    def _slower_than_the_aircraft(cls, wind: Wind | None, info: ValidationInfo) -> Wind | None:
        # the wind triangle has no solution on some tracks when the wind is at least the
        # airspeed (every route would come back unflyable, infinite times)
        tas = info.data.get("groundspeed_kt")
        if wind is not None and tas is not None and wind.speed_kt >= tas:
            raise ValueError(
                f"the wind ({wind.speed_kt:g} kt) must be slower than the true airspeed "
                f"groundspeed_kt ({tas:g} kt)"
            )
        return wind

    def areas(self) -> list[GeoArea]:
        """The no-go areas as library objects (422 naming a malformed feature)."""
        out = []
        vertices = 0
        for k, f in enumerate(self.no_go_areas.features):
            loc: tuple[str | int, ...] = ("body", "no_go_areas", "features", k)
            try:
                geom = shapely.geometry.shape(f.geometry)
            except Exception as exc:  # shapely raises several types for bad GeoJSON
                # the library's own text stays in the log: it names C++ internals, not fields
                raise Unprocessable(
                    f"feature {k}: not a valid GeoJSON geometry (a Polygon, MultiPolygon or "
                    "Point with [lon, lat] coordinates)",
                    loc=(*loc, "geometry"),
                ) from exc
            props = f.properties or {}
            if geom.geom_type not in ("Polygon", "MultiPolygon", "Point"):
                raise Unprocessable(
                    f"feature {k}: a {geom.geom_type}; expected Polygon, MultiPolygon or Point",
                    loc=(*loc, "geometry"),
                )
            check_lonlat(geom, k, (*loc, "geometry"))
            vertices += check_vertices(geom, vertices, k, (*loc, "geometry"))
            radius = area_property(props, "radius_nm", 0.0, AREA_RADIUS_MAX_NM, k, loc) * NM
            velocity = area_velocity(props, k, loc)
            out.append(GeoArea(geom, radius, velocity, area_name(props, k, loc)))
        return out

    def params(self) -> FlyAroundParams:
        """Library parameters in SI."""
        return FlyAroundParams(
            safety_distance=self.safety_distance_nm * NM,
            corridor_width=self.corridor_width_nm * NM,
            grid_step=self.grid_step_nm * NM,
            speed=self.groundspeed_kt * KT,
        )

    def wind_provider(self) -> SteadyWind | None:
        """The steady wind [m/s], if any."""
        if self.wind is None:
            return None
        u, v = uv_from_wind(self.wind.speed_kt * KT, self.wind.direction_from_deg)
        return SteadyWind(u, v)

    def criterion_enum(self) -> Criterion:
        """The choice criterion."""
        return Criterion(self.criterion)


def http_loc(err: FlyAroundError) -> tuple[str | int, ...] | None:
    """The library's ``loc`` as a path into this request body."""
    if err.loc is None:
        return None
    head, *rest = err.loc
    mapping: dict[str | int, tuple[str | int, ...]] = {
        "origin": ("body", "origin"),
        "destination": ("body", "destination"),
        "grid_step": ("body", "grid_step_nm"),
        "no_go_areas": ("body", "no_go_areas", "features"),
    }
    return (*mapping.get(head, ("body", head)), *rest)


class WaypointOut(BaseModel):
    """A route waypoint [deg WGS-84]."""

    lat_deg: float
    lon_deg: float


class RouteOut(BaseModel):
    """One fly-around route."""

    waypoints: list[WaypointOut]
    length_nm: float
    time_s: float
    min_clearance_nm: float | None = Field(
        description="Least distance to any area [NM]; null without areas"
    )
    n_turns: int
    max_turn_deg: float
    method: Literal["tangents", "visibility"] = Field(
        description="How it was found: the paper's tangent/pseudo-waypoint generation "
        "(Grevtsov §5.2) or the shortest-path safety net over the safety-distance contours"
    )


class RerouteOut(BaseModel):
    """Every route found (the direct one first when clear) and the chosen one."""

    routes: list[RouteOut]
    chosen_index: int | None
    criterion: str
    message: str
    notes: list[str]
    geojson: dict[str, Any] = Field(
        description="The routes as a GeoJSON FeatureCollection of LineStrings"
    )

    @classmethod
    def from_domain(cls, res: RerouteResult) -> RerouteOut:
        """Serialise a library result in aviation units."""
        routes = []
        features = []
        for k, r in enumerate(res.routes):
            routes.append(
                RouteOut(
                    waypoints=[
                        WaypointOut(lat_deg=float(a), lon_deg=float(b))
                        for a, b in zip(r.lat, r.lon, strict=True)
                    ],
                    length_nm=r.length / NM,
                    time_s=r.time,
                    min_clearance_nm=r.min_clearance / NM
                    if math.isfinite(r.min_clearance)
                    else None,
                    n_turns=r.n_turns,
                    max_turn_deg=r.max_turn / DEG,
                    method=r.method,
                )
            )
            features.append(
                {
                    "type": "Feature",
                    "properties": {
                        "index": k,
                        "chosen": k == res.chosen_index,
                        "length_nm": r.length / NM,
                        "time_s": r.time,
                    },
                    "geometry": {
                        "type": "LineString",
                        "coordinates": [
                            [float(b), float(a)] for a, b in zip(r.lat, r.lon, strict=True)
                        ],
                    },
                }
            )
        return cls(
            routes=routes,
            chosen_index=res.chosen_index,
            criterion=str(res.criterion),
            message=res.message,
            notes=list(res.notes),
            geojson={"type": "FeatureCollection", "features": features},
        )
