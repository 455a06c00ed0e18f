"""The column-wise validation of wind queries agrees with pydantic's, and the byte-level
nesting check with the walk over the decoded document (issue 11: the fast paths of
app/schemas/weather.py and app/routing.py)."""

from __future__ import annotations

import json
from datetime import datetime
from typing import Any

import numpy as np
import orjson
from hypothesis import given, settings
from hypothesis import strategies as st
from pydantic import ValidationError

from app.routing import nested_deeper_than, too_deep
from app.schemas.weather import ColumnarPoints, WindQuery


def _instants(lo: int, hi: int) -> st.SearchStrategy[str]:
    """ISO-8601 UTC instants of the years ``lo`` to ``hi`` (hypothesis takes naive bounds)."""
    bounds = (datetime.min.replace(year=lo), datetime.max.replace(year=hi))  # noqa: DTZ901
    return st.datetimes(*bounds).map(
        lambda d: d.isoformat(timespec="microseconds" if d.microsecond % 7 else "seconds") + "Z"
    )


_INSTANT = _instants(900, 9999)
_NUMBER = st.one_of(
    st.floats(-200, 200, allow_nan=False), st.integers(-2000, 200_000), st.booleans()
)
_TIME = st.one_of(
    _INSTANT,
    st.sampled_from(
        ["2019-04-10T13:00:00+00:00", "2019-02-30T00:00:00Z", "2019-04-10T24:00:00Z", "x", ""]
    ),
    st.integers(0, 2_000_000_000),
)
_POINT = st.fixed_dictionaries(
    {"lat_deg": _NUMBER, "lon_deg": _NUMBER, "altitude_ft": _NUMBER, "time": _TIME},
    optional={"extra": st.just(1)},
)
_QUERY = st.fixed_dictionaries(
    {"points": st.lists(_POINT, max_size=5)},
    optional={"grib_id": st.one_of(st.none(), st.sampled_from(["demo-esgg-era5", "bad id!", ""]))},
)


@settings(max_examples=500, deadline=None)
@given(_QUERY)
def test_the_fast_path_accepts_only_what_pydantic_accepts_with_the_same_values(
    doc: dict[str, Any],
) -> None:
    fast = WindQuery.validate_fast(doc)
    try:
        slow = WindQuery.model_validate(doc)
    except ValidationError:
        assert fast is None
        return
    if fast is None:  # pydantic's forms the fast path leaves to it
        return
    assert isinstance(fast.points, ColumnarPoints) and fast.grib_id == slow.grib_id
    for a, b in zip(fast.to_domain(), slow.to_domain(), strict=True):
        np.testing.assert_array_equal(a, b)
    assert list(fast.points) == slow.points


_PLAIN_POINT = st.fixed_dictionaries(
    {
        "lat_deg": st.one_of(st.floats(-90, 90), st.integers(-90, 90)),
        "lon_deg": st.one_of(st.floats(-360, 360), st.integers(-360, 360)),
        "altitude_ft": st.one_of(st.floats(-1500, 150_000), st.integers(-1500, 150_000)),
        "time": _instants(1700, 2250),
    }
)


@settings(max_examples=300, deadline=None)
@given(st.lists(_PLAIN_POINT, min_size=1, max_size=20))
def test_plain_points_take_the_fast_path_with_pydantic_s_values(points: list[Any]) -> None:
    doc = {"grib_id": "demo-esgg-era5", "points": points}
    fast, slow = WindQuery.validate_fast(doc), WindQuery.model_validate(doc)
    assert fast is not None
    for a, b in zip(fast.to_domain(), slow.to_domain(), strict=True):
        np.testing.assert_array_equal(a, b)
    assert list(fast.points) == slow.points


def test_the_plain_form_takes_the_fast_path() -> None:
    doc = {
        "grib_id": "demo-esgg-era5",
        "points": [
            {"lat_deg": 57.6, "lon_deg": 12, "altitude_ft": 10000, "time": "2019-04-10T08:30:00Z"},
            {"lat_deg": 58, "lon_deg": 11.5, "altitude_ft": 3e4, "time": "2019-04-10T12:00:00.5Z"},
        ],
    }
    fast = WindQuery.validate_fast(doc)
    assert fast is not None and len(fast.points) == 2
    assert fast.points[1].time.isoformat() == "2019-04-10T12:00:00.500000+00:00"
    assert WindQuery.validate_fast({**doc, "points": []}) is None  # pydantic names the error


_KEY = st.text(alphabet='ab"\\[]{},: ', max_size=4)
_LEAF = st.none() | st.booleans() | st.integers(-9, 9) | st.text(alphabet='x"\\[]{}', max_size=5)
_DOC = st.recursive(
    _LEAF, lambda c: st.lists(c, max_size=3) | st.dictionaries(_KEY, c, max_size=3), max_leaves=60
)


@settings(max_examples=1000, deadline=None)
@given(_DOC, st.integers(1, 6), st.sampled_from(["orjson", "compact", "indented"]))
def test_the_byte_level_nesting_check_agrees_with_the_walk(doc: Any, limit: int, form: str) -> None:
    if form == "orjson":
        body = orjson.dumps(doc)
    else:
        body = json.dumps(doc, indent=2 if form == "indented" else None).encode()
    assert nested_deeper_than(body, limit) == (too_deep(doc, limit) is not None)


_ANY = _NUMBER | _DOC
_ODD_POINT = st.fixed_dictionaries(
    {"lat_deg": _ANY, "lon_deg": _ANY, "altitude_ft": _ANY, "time": _TIME | _DOC}
)


@settings(max_examples=500, deadline=None)
@given(st.lists(_ODD_POINT | _DOC, max_size=4), st.one_of(st.none(), _DOC))
def test_what_the_fast_path_accepts_is_of_its_declared_depth(points: Any, grib_id: Any) -> None:
    # app/routing.py skips the nesting scan of a body the fast path accepted
    doc = {"grib_id": grib_id, "points": points}
    if WindQuery.validate_fast(doc) is not None:
        assert too_deep(doc, WindQuery.FAST_FORM_DEPTH) is None
    deep = {
        "grib_id": "x",
        "points": [{"lat_deg": 1, "lon_deg": 2, "altitude_ft": 3, "time": [[]]}],
    }
    assert WindQuery.validate_fast(deep) is None
