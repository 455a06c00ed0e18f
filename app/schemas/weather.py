"""Request/response models of the weather endpoints (``/v1/weather/...``).

Aviation units at the boundary: ``altitude_ft``, ``*_kt``, ``*_deg``, ISO-8601 UTC instants.
``to_domain``/``from_domain`` helpers convert with ``planner.units``; ``weather`` stays SI.
"""

from __future__ import annotations

import math
from datetime import datetime
from typing import Annotated, Any, ClassVar, Literal

import numpy as np
import orjson
from numpy.typing import NDArray
from pydantic import AwareDatetime, BaseModel, Field

from app.schemas.ids import ResourceId
from app.schemas.limits import MAX_WIND_POINTS, WIND_QUERY_BODY_BYTES, MaxItems
from planner.units import FT, from_posix, ms_to_kt, wind_from_uv
from weather import FieldMetadata, WindSample
from weather.metadata import VerticalCoordinate

# Geopotential/pressure altitude of a query point. Wider than a flight level range: the global
# forecasts reach 10 hPa (about 100,000 ft) and a point below the lowest level is still valid.
AltitudeFt = Annotated[
    float, Field(ge=-1500, le=150000, description="Altitude [ft] (see vertical_coordinate)")
]
LatDeg = Annotated[float, Field(ge=-90, le=90, description="Latitude [deg WGS-84]")]
LonDeg = Annotated[
    float, Field(ge=-360, le=360, description="Longitude [deg WGS-84], -180..180 or 0..360")
]
MAX_POINTS = MAX_WIND_POINTS


class BBoxOut(BaseModel):
    """Horizontal extent; ``lon_min_deg > lon_max_deg`` when the grid crosses 180 deg."""

    lat_min_deg: float
    lat_max_deg: float
    lon_min_deg: float
    lon_max_deg: float


class GribOut(BaseModel):
    """A stored forecast file and what it holds."""

    id: str
    sha256: str
    filename: str
    variables: list[str] = Field(description="CF short names held: u, v and maybe t, z")
    pressure_levels_hpa: list[float] = Field(description="Isobaric levels used, bottom up [hPa]")
    valid_times: list[AwareDatetime]
    time_range: tuple[AwareDatetime, AwareDatetime] = Field(
        description="Interval in which queries are accepted (a one-time file: ±3 h)"
    )
    bbox: BBoxOut
    grid_type: str = Field(description="regular_ll, regular_gg or lambert")
    grid_shape: tuple[int, int] = Field(description="(ny, nx) nodes")
    vertical_coordinate: Literal["geopotential", "pressure"] = Field(
        description="What altitude_ft is interpolated on: geopotential height (when the file "
        "holds z or gh) or ISA pressure altitude"
    )
    notes: list[str] = Field(description="What was chosen while decoding, and why")
    created_at: datetime


class GribList(BaseModel):
    """Stored forecast files, newest first."""

    items: list[GribOut]


class WindPoint(BaseModel):
    """A 4-D query point."""

    lat_deg: LatDeg
    lon_deg: LonDeg
    altitude_ft: AltitudeFt
    time: AwareDatetime


class WindQuery(BaseModel):
    """Points to query; without ``grib_id`` the newest file covering them answers."""

    grib_id: ResourceId | None = Field(
        default=None,
        description="Forecast to use; else the newest whose time range and area cover every point",
    )
    points: Annotated[list[WindPoint], MaxItems(MAX_WIND_POINTS, "points")] = Field(min_length=1)

    MAX_BODY_BYTES: ClassVar[int] = WIND_QUERY_BODY_BYTES

    model_config = {
        "json_schema_extra": {
            "examples": [
                {
                    "grib_id": "demo-esgg-era5",
                    "points": [
                        {
                            "lat_deg": 57.66,
                            "lon_deg": 12.28,
                            "altitude_ft": 10000,
                            "time": "2019-04-10T08:30:00Z",
                        },
                        {
                            "lat_deg": 58.2,
                            "lon_deg": 11.5,
                            "altitude_ft": 35000,
                            "time": "2019-04-10T12:00:00Z",
                        },
                    ],
                }
            ]
        }
    }

    def to_domain(self) -> tuple[NDArray[np.float64], ...]:
        """Arrays lat [deg], lon [deg], altitude [m], time [POSIX s] of the points."""
        # one pass over the points, one array (4, N): a third of four list comprehensions
        table = np.array(
            [(p.lat_deg, p.lon_deg, p.altitude_ft, p.time.timestamp()) for p in self.points],
            dtype=np.float64,
        ).T
        return table[0].copy(), table[1].copy(), table[2] * FT, table[3].copy()


class WindValue(BaseModel):
    """Wind and temperature at one point."""

    u_kt: float | None = Field(description="Towards east [kt] (null: missing in the file)")
    v_kt: float | None = Field(description="Towards north [kt]")
    speed_kt: float | None
    direction_from_deg: float | None = Field(
        description="Meteorological: where the wind blows from, clockwise from north [deg]"
    )
    temperature_k: float | None


class WindOut(BaseModel):
    """The answer, one value per query point, in order."""

    grib_id: str
    vertical_coordinate: Literal["geopotential", "pressure"]
    points: list[WindValue]

    @staticmethod
    def json_bytes(grib_id: str, vertical: VerticalCoordinate, s: WindSample) -> bytes:
        """The response body as JSON bytes, built from the arrays (knots, met direction).

        Serialised directly: validating and dumping 10,000s of response models through
        pydantic costs far more than the interpolation; the schema above still documents it.
        orjson writes the rows (floats in their shortest round-trip form, as ``json.dumps``
        does; missing values in the file, a GRIB bitmap, as null), 5x faster than formatting
        them with ``repr`` into a template.
        """
        u, v = ms_to_kt(s.u), ms_to_kt(s.v)
        speed, direction = wind_from_uv(u, v)
        table = np.column_stack([u, v, speed, direction, s.temperature])
        rows = table.tolist()
        if not np.all(np.isfinite(table)):
            rows = [[x if math.isfinite(x) else None for x in row] for row in rows]
        points = [dict(zip(_WIND_KEYS, row, strict=True)) for row in rows]
        return orjson.dumps({"grib_id": grib_id, "vertical_coordinate": vertical, "points": points})


_WIND_KEYS = ("u_kt", "v_kt", "speed_kt", "direction_from_deg", "temperature_k")


def meta_to_json(m: FieldMetadata) -> dict[str, Any]:
    """The metadata as stored in ``GribFile.meta`` (JSON)."""
    return {
        "variables": list(m.variables),
        "pressure_levels_hpa": list(m.pressure_levels_hpa),
        "valid_times": [t.isoformat() for t in m.valid_times],
        "time_range_s": list(m.time_range),
        "bbox": {
            "lat_min_deg": m.bbox.lat_min,
            "lat_max_deg": m.bbox.lat_max,
            "lon_min_deg": m.bbox.lon_min,
            "lon_max_deg": m.bbox.lon_max,
        },
        "grid_type": m.grid_type,
        "grid_shape": list(m.grid_shape),
        "vertical_coordinate": m.vertical,
        "sources": list(m.sources),
        "notes": list(m.notes),
    }


def grib_out(
    *, id: str, sha256: str, filename: str, meta: dict[str, Any], created_at: datetime
) -> GribOut:
    """Serialise a stored file's row."""
    lo, hi = meta["time_range_s"]
    return GribOut(
        id=id,
        sha256=sha256,
        filename=filename,
        variables=meta["variables"],
        pressure_levels_hpa=meta["pressure_levels_hpa"],
        valid_times=meta["valid_times"],
        time_range=(from_posix(lo), from_posix(hi)),
        bbox=BBoxOut(**meta["bbox"]),
        grid_type=meta["grid_type"],
        grid_shape=tuple(meta["grid_shape"]),
        vertical_coordinate=meta["vertical_coordinate"],
        notes=meta["notes"],
        created_at=created_at,
    )
