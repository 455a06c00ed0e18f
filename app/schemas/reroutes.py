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
from pydantic import BaseModel, Field

from app.errors import Unprocessable
from planner.errors import FlyAroundError
from planner.flyaround import Criterion, FlyAroundParams, GeoArea, RerouteResult
from planner.units import DEG, KT, NM, uv_from_wind
from planner.wind import SteadyWind

EXAMPLE_FILE = Path(__file__).resolve().parent.parent / "demo" / "reroutes" / "esgg_reroute.json"
EXAMPLE: dict[str, Any] = json.loads(EXAMPLE_FILE.read_text(encoding="utf-8"))

Nm = Annotated[float, Field(gt=0, le=500)]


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
    features: list[Feature] = Field(max_length=200)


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
    safety_distance_nm: Nm = Field(description="Least distance from every area [NM]")
    corridor_width_nm: float = Field(
        ge=0, le=500, description="Corridor beyond the safety line for the waypoints [NM]"
    )
    grid_step_nm: float = Field(gt=0, le=50, description="Safety-map grid step [NM]")
    groundspeed_kt: float = Field(
        gt=0, le=1000, description="Ground speed [kt] (the true airspeed when a wind is given)"
    )
    criterion: Literal["shortest", "fastest", "fewest_turns"] = "shortest"
    wind: Wind | None = None

    def areas(self) -> list[GeoArea]:
        """The no-go areas as library objects (422 naming a malformed feature)."""
        out = []
        for k, f in enumerate(self.no_go_areas.features):
            loc: tuple[str | int, ...] = ("body", "no_go_areas", "features", k)
            try:
                geom = shapely.geometry.shape(f.geometry)
            except Exception as exc:  # shapely raises several types for bad GeoJSON
                raise Unprocessable(
                    f"feature {k}: invalid GeoJSON geometry ({exc})", loc=loc
                ) from exc
            props = f.properties or {}
            if geom.geom_type not in ("Polygon", "MultiPolygon", "Point"):
                raise Unprocessable(
                    f"feature {k}: a {geom.geom_type}; expected Polygon, MultiPolygon or Point",
                    loc=(*loc, "geometry"),
                )
            try:
                radius = float(props.get("radius_nm", 0.0)) * NM
                speed = float(props.get("speed_kt", 0.0)) * KT
                track = float(props.get("track_deg", 0.0)) * DEG
            except (TypeError, ValueError) as exc:
                raise Unprocessable(f"feature {k}: {exc}", loc=(*loc, "properties")) from exc
            if radius < 0 or not math.isfinite(radius + speed + track):
                raise Unprocessable(
                    f"feature {k}: bad radius_nm/speed_kt/track_deg", loc=(*loc, "properties")
                )
            velocity = (speed * math.sin(track), speed * math.cos(track))
            out.append(GeoArea(geom, radius, velocity, str(props.get("name", ""))))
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
