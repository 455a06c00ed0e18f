"""Request/response models of the weather endpoints (``/v1/weather/...``).

Aviation units at the boundary: ``altitude_ft``, ``*_kt``, ``*_deg``, ISO-8601 UTC instants.
``to_domain``/``from_domain`` helpers convert with ``planner.units``; ``weather`` stays SI.
"""

from __future__ import annotations

import re
from collections.abc import Iterator, Sequence
from datetime import UTC, datetime, timedelta
from itertools import chain
from operator import itemgetter
from typing import Annotated, Any, ClassVar, Literal, overload

import numpy as np
import orjson
from numpy.typing import NDArray
from pydantic import AwareDatetime, BaseModel, Field, TypeAdapter, ValidationError

from app.schemas.ids import ResourceId
from app.schemas.limits import MAX_WIND_POINTS, WIND_QUERY_BODY_BYTES, MaxItems
from app.schemas.wind_json import json_rows, read_wind_query
from planner.units import FT, from_posix, ms_to_kt, wind_from_uv
from weather import FieldMetadata, WindSample, kernel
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
    # what validate_fast accepts: {"points": [{...numbers and strings...}]}, 3 levels deep
    FAST_FORM_DEPTH: ClassVar[int] = 3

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

    @classmethod
    def validate_fast(cls, doc: Any) -> WindQuery | None:
        """The query of the JSON document ``doc`` validated column-wise, when every point is
        of the plain form (four numbers-or-instants keys, numbers within the fields' bounds,
        instants ``YYYY-MM-DDTHH:MM:SS[.ffffff]Z``); None otherwise, for pydantic to validate
        and name what is wrong.

        What this accepts pydantic accepts with the same values (the instants to the
        microsecond): it only skips building a model per point, which cost more than the
        interpolation of a 100-point query (issue 11).
        """
        if type(doc) is not dict or not doc.keys() <= _QUERY_KEYS:
            return None
        points, grib_id = doc.get("points"), doc.get("grib_id")
        if type(points) is not list or not 1 <= len(points) <= MAX_WIND_POINTS:
            return None
        if grib_id is not None:
            try:
                grib_id = _RESOURCE_ID.validate_python(grib_id)
            except ValidationError:
                return None
        # map / zip / set over the points: loops in C (a Python loop per point and key was
        # a fifth of a 100-point query's CPU, issue 11)
        if set(map(type, points)) != {dict} or set(map(len, points)) != {4}:
            return None
        try:
            *columns, times = zip(*map(_POINT_KEYS, points), strict=True)
        except KeyError:
            return None
        if not set(map(type, chain(*columns))) <= {float, int}:
            return None
        if set(map(type, times)) != {str} or not _plain_instants(times):
            return None
        table = np.array(columns, dtype=np.float64)
        lo, hi = _POINT_BOUNDS
        if not ((table >= lo[:, None]).all() and (table <= hi[:, None]).all()):
            return None
        try:  # numpy refuses days, hours, minutes and seconds out of range
            us = np.array([x[:-1] for x in times], dtype="datetime64[us]").astype(np.int64)
        except ValueError:
            return None
        if not np.all(np.abs(us) < _EXACT_US):  # beyond, us / 1e6 could round unlike timestamp()
            return None
        points = ColumnarPoints(table, us)  # a Sequence[WindPoint] standing in for the list
        return cls.model_construct(grib_id=grib_id, points=points)  # type: ignore[arg-type]

    @classmethod
    def validate_json_fast(cls, body: bytes) -> WindQuery | None:
        """The query of the JSON body ``body`` read into columns in one compiled pass, when
        the document is of the plain form (:mod:`app.schemas.wind_json`; the form
        :meth:`validate_fast` takes, written plainly); None otherwise, for the general path.

        Accepts what :meth:`validate_fast` and pydantic accept with the same values; skips
        building a Python object per value (issue 11).
        """
        plain = read_plain_query(body)
        if plain is None:
            return None
        grib_id, table, us = plain
        points = ColumnarPoints(table[:3], us, (table[0], table[1], table[3], table[4]))
        return cls.model_construct(grib_id=grib_id, points=points)  # type: ignore[arg-type]

    def to_domain(self) -> tuple[NDArray[np.float64], ...]:
        """Arrays lat [deg], lon [deg], altitude [m], time [POSIX s] of the points (the
        query's own: read, not written, by their users)."""
        if isinstance(self.points, ColumnarPoints):
            if self.points.domain is not None:
                return self.points.domain
            table, us = self.points.table, self.points.microseconds
            return table[0].copy(), table[1].copy(), table[2] * FT, us / 1e6
        # one pass over the points, one array (4, N): a third of four list comprehensions
        table = np.array(
            [(p.lat_deg, p.lon_deg, p.altitude_ft, p.time.timestamp()) for p in self.points],
            dtype=np.float64,
        ).T
        return table[0].copy(), table[1].copy(), table[2] * FT, table[3].copy()


def read_plain_query(
    body: bytes,
) -> tuple[str | None, NDArray[np.float64], NDArray[np.int64]] | None:
    """The ``grib_id`` (validated; None: absent or null), the columns (5, N) — lat, lon
    [deg], altitude [ft], altitude [m], time [POSIX s] — and the instants [POSIX us] of a
    wind query's JSON body of the plain form (:mod:`app.schemas.wind_json`), or None (another
    form, or an id the schema refuses: for the general path to name)."""
    read = read_wind_query(body, _POINT_BOUNDS[0], _POINT_BOUNDS[1], MAX_WIND_POINTS)
    if read is None:
        return None
    table, us, grib_id = read
    if grib_id is not None:
        valid = _VALID_IDS.get(grib_id)
        if valid is None:
            try:
                valid = _RESOURCE_ID.validate_python(grib_id)
            except ValidationError:
                return None
            if len(_VALID_IDS) < 1024:  # the ids queried (a few forecasts), bounded
                _VALID_IDS[grib_id] = valid
        grib_id = valid
    return grib_id, table, us


class ColumnarPoints(Sequence[WindPoint]):
    """The points of a query validated column-wise (:meth:`WindQuery.validate_fast`): lat,
    lon [deg] and altitude [ft] rows of ``table`` (3, N), the instants in POSIX
    ``microseconds``; a point model is built only if one is asked for. ``domain``: the
    arrays of :meth:`WindQuery.to_domain`, when they were computed with the columns."""

    def __init__(
        self,
        table: NDArray[np.float64],
        microseconds: NDArray[np.int64],
        domain: tuple[NDArray[np.float64], ...] | None = None,
    ) -> None:
        self.table = table
        self.microseconds = microseconds
        self.domain = domain

    def __len__(self) -> int:
        return int(self.microseconds.shape[0])

    @overload
    def __getitem__(self, i: int) -> WindPoint: ...
    @overload
    def __getitem__(self, i: slice) -> list[WindPoint]: ...
    def __getitem__(self, i: int | slice) -> WindPoint | list[WindPoint]:
        if isinstance(i, slice):
            return [self[k] for k in range(*i.indices(len(self)))]
        lat, lon, alt = self.table[:, i].tolist()
        time = _EPOCH + timedelta(microseconds=int(self.microseconds[i]))
        return WindPoint(lat_deg=lat, lon_deg=lon, altitude_ft=alt, time=time)

    def __iter__(self) -> Iterator[WindPoint]:
        return (self[k] for k in range(len(self)))


_QUERY_KEYS = frozenset(WindQuery.model_fields)
_EPOCH = datetime(1970, 1, 1, tzinfo=UTC)
_EXACT_US = 2**53  # microseconds [POSIX] a double holds exactly (1685 to 2255)
_POINT_NUMBERS = ("lat_deg", "lon_deg", "altitude_ft")
_POINT_KEYS = itemgetter(*_POINT_NUMBERS, "time")  # a point's values, in this order
assert set(WindPoint.model_fields) == {*_POINT_NUMBERS, "time"}
_RESOURCE_ID: TypeAdapter[str] = TypeAdapter(ResourceId)
_VALID_IDS: dict[str, str] = {}  # ids validated by _RESOURCE_ID, as validated
# the bounds of the number fields (from their Field constraints, not repeated here)
_POINT_BOUNDS = tuple(
    np.array([getattr(m, key) for k in _POINT_NUMBERS for m in WindPoint.model_fields[k].metadata
              if hasattr(m, key)], dtype=np.float64)
    for key in ("ge", "le")
)  # fmt: skip
assert _POINT_BOUNDS[0].shape == _POINT_BOUNDS[1].shape == (3,)
_INSTANTS = re.compile(r"(?:[1-9]\d{3}-\d\d-\d\dT\d\d:\d\d:\d\d(?:\.\d{1,6})?Z\n)+")
_DIGITS_TO_0 = bytes.maketrans(b"123456789", b"000000000")
_WHOLE_SECONDS = b"0000-00-00T00:00:00Z\n"  # an instant of whole seconds, its digits zeroed


def _plain_instants(times: Sequence[str]) -> bool:
    """Whether every string of ``times`` is an instant ``YYYY-MM-DDTHH:MM:SS[.ffffff]Z``
    (a year 1000-9999; the fields' ranges are numpy's to check).

    The usual case, whole seconds, by a byte translation compared to a template (a quarter
    of the regular expression's time, issue 11); any other, the regular expression.
    """
    text = "\n".join(times) + "\n"
    if text.isascii() and set(map(len, times)) == {len(_WHOLE_SECONDS) - 1}:
        raw = text.encode("ascii")
        if raw.translate(_DIGITS_TO_0) == _WHOLE_SECONDS * len(times):
            return b"0" not in raw[:: len(_WHOLE_SECONDS)]  # the years' first digits
    return _INSTANTS.fullmatch(text) is not None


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
        orjson writes the numbers of all rows at once (floats in their shortest round-trip
        form, as ``json.dumps`` does; missing values in the file, a GRIB bitmap, and any
        other non-finite value as null), and the rows' keys are set between them in one
        compiled pass (:func:`app.schemas.wind_json.json_rows`).
        """
        u, v = ms_to_kt(s.u), ms_to_kt(s.v)
        speed, direction = wind_from_uv(u, v)
        columns = np.array([u, v, speed, direction, s.temperature], dtype=np.float64)
        head = orjson.dumps({"grib_id": grib_id, "vertical_coordinate": vertical})[:-1]
        return json_rows(columns.T, _WIND_KEYS, head + b',"points":[', b"]}")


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


def warm_up() -> None:
    """Compile the wind query's compiled reading and writing and the wind kernels, or load them
    from numba's cache (:func:`weather.kernel.warm_up`): a process's first query would
    otherwise compile them on the event loop (15-20 s on a 2-core machine without a cache)."""
    point = b'{"lat_deg":0,"lon_deg":0,"altitude_ft":0,"time":"2019-04-10T00:00:00Z"}'
    if read_plain_query(b'{"grib_id":"warm-up","points":[' + point + b"]}") is None:
        raise RuntimeError("the plain form's reading refused its own example")
    one = np.zeros(1)
    WindOut.json_bytes("warm-up", "pressure", WindSample(u=one, v=one, temperature=one))
    kernel.warm_up()
