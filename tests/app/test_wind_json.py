"""The compiled reading of a wind query's body (app/schemas/wind_json.py) accepts only what the
general path (orjson, then pydantic) accepts, with the same values (issue 11)."""

from __future__ import annotations

import json
import random
import re
from datetime import datetime
from typing import Any

import numpy as np
import orjson
from hypothesis import given, settings
from hypothesis import strategies as st
from pydantic import ValidationError

from app.schemas.weather import ColumnarPoints, WindQuery


def _general(body: bytes) -> WindQuery | None:
    try:
        return WindQuery.model_validate(orjson.loads(body))
    except (orjson.JSONDecodeError, ValidationError):
        return None


def _same(fast: WindQuery, slow: WindQuery) -> None:
    assert isinstance(fast.points, ColumnarPoints) and fast.grib_id == slow.grib_id
    for a, b in zip(fast.to_domain(), slow.to_domain(), strict=True):
        np.testing.assert_array_equal(a, b)
        assert np.array_equal(np.signbit(a), np.signbit(b))
    assert list(fast.points) == slow.points


def _instants(lo: int, hi: int) -> st.SearchStrategy[str]:
    bounds = (datetime.min.replace(year=lo), datetime.max.replace(year=hi))  # noqa: DTZ901
    return st.datetimes(*bounds).map(
        lambda d: d.isoformat(timespec="microseconds" if d.microsecond % 7 else "seconds") + "Z"
    )


# numbers as JSON writes them, and as a client might: exponents, -0, long mantissas
_NUMBER_TEXT = st.one_of(
    st.floats(-200_000, 200_000, allow_nan=False).map(repr),
    st.integers(-3000, 200_000).map(str),
    st.tuples(st.integers(-99999, 99999), st.integers(-30, 30)).map(lambda t: f"{t[0]}e{t[1]}"),
    st.tuples(st.integers(0, 10**17), st.integers(0, 20)).map(
        lambda t: f"{str(t[0])[: -t[1] or None]}.{str(t[0])[-t[1]:] if t[1] else '0'}"
    ),
    st.sampled_from(["-0", "-0.0", "0", "0e0", "-0E-0", "1E+2", "90", "-90.0", "150000", "true",
                     "null", '"1"', "01", "1.", ".5", "-", "1e", "+1", "NaN", "1e400",
                     "9007199254740993", "123456789012345678901234567890"]),
)  # fmt: skip
_TIME_TEXT = st.one_of(
    _instants(1600, 2300).map(json.dumps),
    st.sampled_from(['"2019-02-29T00:00:00Z"', '"2020-02-29T23:59:59Z"', '"2019-04-10T24:00:00Z"',
                     '"2019-04-10T13:00:60Z"', '"2019-04-10T13:00:00.1234567Z"',
                     '"2019-04-10T13:00:00.Z"', '"2019-04-10t13:00:00Z"', '"2019-04-10T13:00:00"',
                     '"2019-04-10T13:00:00+00:00"', '"0999-04-10T13:00:00Z"', "0", '"x"']),
)  # fmt: skip
_KEYS = ("lat_deg", "lon_deg", "altitude_ft", "time")
_WS = st.sampled_from(["", " ", "\n  ", "\t", "\r\n"])


@st.composite
def _bodies(draw: Any) -> bytes:
    ws = draw(_WS)
    points = []
    for _ in range(draw(st.integers(0, 4))):
        members = {k: draw(_TIME_TEXT if k == "time" else _NUMBER_TEXT) for k in _KEYS}
        keys = list(_KEYS)
        random.Random(draw(st.integers(0, 99))).shuffle(keys)
        if draw(st.integers(0, 20)) == 0:
            keys = keys[:3]  # a key missing
        if draw(st.integers(0, 20)) == 0:
            keys.append(keys[0])  # a key twice
        if draw(st.integers(0, 20)) == 0:
            keys.append("extra")
            members["extra"] = "1"
        sep = ws + "," + ws
        points.append("{" + ws + sep.join(f'"{k}"{ws}:{ws}{members[k]}' for k in keys) + ws + "}")
    top = {"points": "[" + ws + ("," + ws).join(points) + ws + "]"}
    gid = draw(st.sampled_from([None, "null", '"demo-esgg-era5"', '"bad id!"', '""', '"\\u0041"',
                                '"\u00e9"', "1"]))  # fmt: skip
    if gid is not None:
        top["grib_id"] = gid
    keys = list(top)
    if draw(st.booleans()):
        keys.reverse()
    return ("{" + ws + ",".join(f'"{k}":{ws}{top[k]}' for k in keys) + ws + "}" + ws).encode()


@settings(max_examples=1500, deadline=None)
@given(_bodies())
def test_what_the_compiled_reading_accepts_the_general_path_accepts_alike(body: bytes) -> None:
    fast = WindQuery.validate_json_fast(body)
    slow = _general(body)
    if slow is None:
        assert fast is None
    elif fast is not None:
        _same(fast, slow)


@settings(max_examples=300, deadline=None)
@given(
    st.lists(
        st.fixed_dictionaries(
            {
                "lat_deg": st.one_of(st.floats(-90, 90), st.integers(-90, 90)),
                "lon_deg": st.one_of(st.floats(-360, 360), st.integers(-360, 360)),
                "altitude_ft": st.one_of(st.floats(-1500, 150_000), st.integers(-1500, 150_000)),
                "time": _instants(1700, 2250),
            }
        ),
        min_size=1,
        max_size=20,
    ),
    st.sampled_from([None, (",", ":"), (", ", ": ")]),
)
def test_json_written_by_libraries_is_read_plainly(points: list[Any], separators: Any) -> None:
    doc = {"grib_id": "demo-esgg-era5", "points": points}
    for body in (orjson.dumps(doc), json.dumps(doc, separators=separators).encode()):
        fast, slow = WindQuery.validate_json_fast(body), WindQuery.model_validate(doc)
        if fast is None:  # only numbers beyond Clinger's fast path are left to the general path
            assert any(_digits(p[k]) >= 16 or "e" in repr(p[k]) for p in points for k in _KEYS[:3])
            continue
        _same(fast, slow)


def _digits(x: float) -> int:
    """Significant digits of the shortest repr of ``x``."""
    return len(re.sub(r"\D", "", repr(x).split("e")[0]).lstrip("0"))


def test_the_plain_body_is_read_and_other_forms_are_left_to_the_general_path() -> None:
    body = (
        b'{"grib_id": "demo-esgg-era5", "points": [{"lat_deg": 57.6, "lon_deg": 12, '
        b'"altitude_ft": 1e4, "time": "2019-04-10T08:30:00Z"}, {"time": '
        b'"2019-04-10T12:00:00.5Z", "altitude_ft": 30000, "lat_deg": -0, "lon_deg": 11.5}]}'
    )
    fast, slow = WindQuery.validate_json_fast(body), _general(body)
    assert fast is not None and slow is not None and len(fast.points) == 2
    _same(fast, slow)
    assert fast.points[1].time.isoformat() == "2019-04-10T12:00:00.500000+00:00"
    for other in (
        b'{"points": []}',  # pydantic names the error
        body.replace(b"57.6", b"91"),  # out of bounds
        body.replace(b"57.6", b"5.76e1x"),  # not JSON
        body + b"{",
        body.replace(b'"demo-esgg-era5"', b'"demo\\u002desgg"'),  # an escape
        b'{"grib_id": null}',
    ):
        assert WindQuery.validate_json_fast(other) is None
    assert WindQuery.validate_json_fast(body.replace(b'"demo-esgg-era5"', b"null")) is not None


def test_the_shortest_points_fit_the_columns_made_for_them() -> None:
    # the columns are made for len(body) // 71 + 1 points: the shortest point is 71 bytes
    point = b'{"lat_deg":0,"lon_deg":0,"altitude_ft":0,"time":"2019-04-10T00:00:00Z"}'
    for n in (1, 2, 50):
        body = b'{"points":[' + b",".join([point] * n) + b"]}"
        fast = WindQuery.validate_json_fast(body)
        assert fast is not None and len(fast.points) == n
        _same(fast, WindQuery.model_validate(orjson.loads(body)))
