"""A wind query's JSON body of the plain form read straight into columns, compiled by numba.

Decoding a 100-point query with orjson builds ~900 Python objects (a dict, four keys, three
numbers and a string per point) that the column-wise validation
(:meth:`app.schemas.weather.WindQuery.validate_fast`) then walks again, key by key and type
by type: together a fifth of the CPU time of the whole request (issue 11, profiled). Here one
compiled pass over the bytes checks the document against the plain form and writes the
columns at once:

    {"grib_id": <id string> | null, "points": [{"lat_deg": <number>, "lon_deg": <number>,
     "altitude_ft": <number>, "time": "YYYY-MM-DDTHH:MM:SS[.f{1,6}]Z"}, ...]}

keys in any order, each at most once (``grib_id`` optional), JSON whitespace anywhere between
tokens. Anything else — another key, an escape or a non-ASCII byte in a string, a number
outside its field's bounds or not exactly convertible (below), an instant of another form or
out of its fields' ranges, no point or more than the limit — is left to the general path
(orjson, then pydantic), which accepts it or names what is wrong as ever. So this accepts only
documents that path accepts, with the same values (tests/app/test_wind_json.py):

- a number is read as its decimal mantissa ``m`` and exponent ``e`` and converted as
  ``m * 10**e`` or ``m / 10**-e`` in one IEEE operation, which is correctly rounded, i.e.
  the double ``float()`` (and orjson) would give, when ``m < 2**53`` and ``|e| <= 22``
  (Clinger's fast path, W. D. Clinger, "How to read floating point numbers accurately",
  PLDI 1990); other numbers are left to the general path. An integer token is the float of
  the integer (``-0`` is 0.0, as pydantic makes of orjson's ``0``);
- an instant is the proleptic Gregorian date and time of day in POSIX microseconds (days from
  the civil date: H. Hinnant's ``days_from_civil``), seconds 0-59, within the microseconds
  a double holds exactly (the years 1685 to 2255).

Hand-written because no JSON library in the dependencies decodes into arrays: orjson and the
standard library build Python objects, and msgspec (not a dependency) builds one object per
point as well.
"""

from __future__ import annotations

from typing import Any

import numba
import numpy as np
import orjson
from numpy.typing import NDArray

from planner.units import FT

# field codes of a point's keys, and of the query's
_LAT, _LON, _ALT, _TIME = 0, 1, 2, 3
_GRIB_ID, _POINTS = 4, 5
_KEYS = [b"lat_deg", b"lon_deg", b"altitude_ft", b"time", b"grib_id", b"points"]
_KEY_WORDS = np.array(
    [[len(k), int.from_bytes(k[:7], "big"), int.from_bytes(k[7:14], "big")] for k in _KEYS],
    dtype=np.int64,
)  # what _key compares: every key is shorter than 15 bytes
assert max(map(len, _KEYS)) < 15
_POW10 = np.array([10.0**k for k in range(23)])  # exact doubles up to 1e22
_MAX_MANTISSA = 2**53
_US_PER_DAY = 86_400_000_000
_SHORTEST_POINT = len(b'{"lat_deg":0,"lon_deg":0,"altitude_ft":0,"time":"2019-04-10T00:00:00Z"}')
_EXACT_US = 2**53  # microseconds [POSIX] a double holds exactly (1685 to 2255)

_jit = numba.njit(cache=True, nogil=True)


@_jit
def _ws(buf: Any, i: int) -> int:
    n = buf.shape[0]
    while i < n and (buf[i] == 32 or buf[i] == 10 or buf[i] == 13 or buf[i] == 9):
        i += 1
    return i


@_jit
def _string(buf: Any, i: int) -> int:
    """The end (past the closing quote) of the string opening at ``i``: printable ASCII
    without escapes only; -1 otherwise."""
    n = buf.shape[0]
    if i >= n or buf[i] != 34:
        return -1
    i += 1
    while i < n:
        c = buf[i]
        if c == 34:
            return i + 1
        if c < 32 or c > 126 or c == 92:
            return -1
        i += 1
    return -1


@_jit
def _key(buf: Any, i: int, keys: Any) -> tuple[int, int]:
    """The end of the string at ``i`` (as :func:`_string`) and which of ``keys`` it is (-1:
    none). ``keys`` (k, 3): each key's length and its first 14 bytes as two integers of 7."""
    n = buf.shape[0]
    if i >= n or buf[i] != 34:
        return -1, -1
    i += 1
    start = i
    w0 = 0
    w1 = 0
    while i < n:
        c = buf[i]
        if c == 34:
            break
        if c < 32 or c > 126 or c == 92:
            return -1, -1
        j = i - start
        if j < 7:
            w0 = w0 * 256 + c
        elif j < 14:
            w1 = w1 * 256 + c
        i += 1
    if i >= n:
        return -1, -1
    length = i - start
    for k in range(keys.shape[0]):
        if keys[k, 0] == length and keys[k, 1] == w0 and keys[k, 2] == w1:
            return i + 1, k
    return i + 1, -1


@_jit
def _number(buf: Any, i: int, pow10: Any) -> tuple[int, float]:
    """The end of the JSON number at ``i`` (-1: not a JSON number, or not within Clinger's
    fast path) and its value."""
    n = buf.shape[0]
    neg = False
    if i < n and buf[i] == 45:  # -
        neg = True
        i += 1
    if i >= n:
        return -1, 0.0
    mant = 0
    exp10 = 0
    if buf[i] == 48:  # a leading 0 stands alone
        i += 1
    elif 49 <= buf[i] <= 57:
        while i < n and 48 <= buf[i] <= 57:
            mant = mant * 10 + (buf[i] - 48)
            if mant >= _MAX_MANTISSA:
                return -1, 0.0
            i += 1
    else:
        return -1, 0.0
    integer = True
    if i < n and buf[i] == 46:  # .
        integer = False
        i += 1
        if i >= n or not (48 <= buf[i] <= 57):
            return -1, 0.0
        while i < n and 48 <= buf[i] <= 57:
            mant = mant * 10 + (buf[i] - 48)
            if mant >= _MAX_MANTISSA:
                return -1, 0.0
            exp10 -= 1
            i += 1
    if i < n and (buf[i] == 101 or buf[i] == 69):  # e E
        integer = False
        i += 1
        eneg = False
        if i < n and (buf[i] == 43 or buf[i] == 45):
            eneg = buf[i] == 45
            i += 1
        if i >= n or not (48 <= buf[i] <= 57):
            return -1, 0.0
        e = 0
        while i < n and 48 <= buf[i] <= 57:
            e = e * 10 + (buf[i] - 48)
            if e > 1000:
                return -1, 0.0
            i += 1
        exp10 += -e if eneg else e
    v = float(mant)
    if exp10 > 22 or exp10 < -22:
        if mant != 0:
            return -1, 0.0
    elif exp10 > 0:
        v = v * pow10[exp10]
    elif exp10 < 0:
        v = v / pow10[-exp10]
    if neg and not integer:  # an integer -0 is orjson's int 0, made 0.0 by pydantic
        v = -v
    elif neg:
        v = -v if mant != 0 else 0.0
    return i, v


@_jit
def _digits(buf: Any, i: int, k: int) -> int:
    """The ``k`` decimal digits at ``i`` as an integer, or -1."""
    v = 0
    for j in range(i, i + k):
        c = buf[j]
        if c < 48 or c > 57:
            return -1
        v = v * 10 + (c - 48)
    return v


@_jit
def _instant(buf: Any, i: int) -> tuple[int, int]:
    """The end of the string ``"YYYY-MM-DDTHH:MM:SS[.f{1,6}]Z"`` at ``i`` (-1: not one)
    and its instant [POSIX us]."""
    n = buf.shape[0]
    if i + 22 > n or buf[i] != 34:
        return -1, 0
    p = i + 1
    if (buf[p + 4] != 45 or buf[p + 7] != 45 or buf[p + 10] != 84 or buf[p + 13] != 58
            or buf[p + 16] != 58):  # fmt: skip
        return -1, 0
    y = _digits(buf, p, 4)
    mo = _digits(buf, p + 5, 2)
    d = _digits(buf, p + 8, 2)
    hh = _digits(buf, p + 11, 2)
    mi = _digits(buf, p + 14, 2)
    ss = _digits(buf, p + 17, 2)
    if y < 1000 or mo < 1 or mo > 12 or d < 1 or hh < 0 or hh > 23 or mi < 0 or mi > 59:
        return -1, 0
    if ss < 0 or ss > 59:
        return -1, 0
    leap = (y % 4 == 0 and y % 100 != 0) or y % 400 == 0
    if mo == 2:
        dim = 29 if leap else 28
    elif mo == 4 or mo == 6 or mo == 9 or mo == 11:
        dim = 30
    else:
        dim = 31
    if d > dim:
        return -1, 0
    p += 19
    frac = 0
    if p < n and buf[p] == 46:  # .ffffff, 1 to 6 digits
        p += 1
        k = 0
        while p < n and 48 <= buf[p] <= 57 and k < 7:
            frac = frac * 10 + (buf[p] - 48)
            k += 1
            p += 1
        if k == 0 or k > 6:
            return -1, 0
        for _ in range(6 - k):
            frac *= 10
    if p + 1 >= n or buf[p] != 90 or buf[p + 1] != 34:  # Z"
        return -1, 0
    yy = y - 1 if mo <= 2 else y  # days_from_civil (Hinnant), y >= 1000: no negative era
    era = yy // 400
    yoe = yy - era * 400
    doy = (153 * (mo - 3 if mo > 2 else mo + 9) + 2) // 5 + d - 1
    doe = yoe * 365 + yoe // 4 - yoe // 100 + doy
    days = era * 146097 + doe - 719468
    return p + 2, days * _US_PER_DAY + ((hh * 60 + mi) * 60 + ss) * 1_000_000 + frac


@_jit
def _null(buf: Any, i: int) -> bool:
    """Whether ``null`` starts at ``i``."""
    if i + 4 > buf.shape[0]:
        return False
    return bool(buf[i] == 110 and buf[i + 1] == 117 and buf[i + 2] == 108 and buf[i + 3] == 108)


@_jit
def _point(
    buf: Any, i: int, p: int, table: Any, us: Any, lo: Any, hi: Any, keys: Any, pw: Any
) -> int:
    """Read the point object at ``i`` into column ``p``; its end, or -1."""
    n = buf.shape[0]
    if i >= n or buf[i] != 123:  # {
        return -1
    i = _ws(buf, i + 1)
    seen = 0
    while True:
        end, k = _key(buf, i, keys)
        if end < 0 or k < 0 or k > _TIME or (seen >> k) & 1:
            return -1
        seen |= 1 << k
        i = _ws(buf, end)
        if i >= n or buf[i] != 58:  # :
            return -1
        i = _ws(buf, i + 1)
        if k == _TIME:
            i, t = _instant(buf, i)
            if i < 0 or not -_EXACT_US < t < _EXACT_US:  # beyond, us / 1e6 could round unlike
                return -1  # datetime.timestamp() (app.schemas.weather.WindQuery.to_domain)
            us[p] = t
        else:
            i, v = _number(buf, i, pw)
            if i < 0 or not (lo[k] <= v <= hi[k]):
                return -1
            table[k, p] = v
        i = _ws(buf, i)
        if i >= n:
            return -1
        if buf[i] == 125:  # }
            return i + 1 if seen == 15 else -1
        if buf[i] != 44:  # ,
            return -1
        i = _ws(buf, i + 1)


@_jit
def _scan(
    buf: Any, cap: int, lo: Any, hi: Any, max_points: int, ft: float, keys: Any, pw: Any
) -> tuple[int, Any, Any, int, int]:
    """(points read or -1, table (5, cap): lat, lon [deg], altitude [ft], altitude [m] (times
    ``ft``), time [POSIX s]; microseconds (cap,); grib_id's start and end in ``buf`` (-1, -1:
    absent or null))."""
    n = buf.shape[0]
    table = np.empty((5, cap))
    us = np.empty(cap, dtype=np.int64)
    gid0, gid1 = -1, -1
    count = -1
    i = _ws(buf, 0)
    if i >= n or buf[i] != 123:
        return -1, table, us, gid0, gid1
    i = _ws(buf, i + 1)
    seen = 0
    while True:
        end, k = _key(buf, i, keys)
        if end < 0 or k < _GRIB_ID or (seen >> k) & 1:
            return -1, table, us, gid0, gid1
        seen |= 1 << k
        i = _ws(buf, end)
        if i >= n or buf[i] != 58:
            return -1, table, us, gid0, gid1
        i = _ws(buf, i + 1)
        if k == _GRIB_ID:
            if _null(buf, i):
                i += 4
            else:
                end = _string(buf, i)
                if end < 0:
                    return -1, table, us, gid0, gid1
                gid0, gid1 = i + 1, end - 1
                i = end
        else:
            if i >= n or buf[i] != 91:  # [
                return -1, table, us, gid0, gid1
            i = _ws(buf, i + 1)
            count = 0
            while True:
                if count >= cap or count >= max_points:
                    return -1, table, us, gid0, gid1
                i = _point(buf, i, count, table, us, lo, hi, keys, pw)
                if i < 0:
                    return -1, table, us, gid0, gid1
                count += 1
                i = _ws(buf, i)
                if i >= n:
                    return -1, table, us, gid0, gid1
                if buf[i] == 93:  # ]
                    i += 1
                    break
                if buf[i] != 44:
                    return -1, table, us, gid0, gid1
                i = _ws(buf, i + 1)
        i = _ws(buf, i)
        if i >= n:
            return -1, table, us, gid0, gid1
        if buf[i] == 125:  # }
            break
        if buf[i] != 44:
            return -1, table, us, gid0, gid1
        i = _ws(buf, i + 1)
    if _ws(buf, i + 1) != n or count < 1:  # nothing after the document; some point
        return -1, table, us, gid0, gid1
    for p in range(count):  # the domain's units: altitude [m], time [POSIX s]
        table[3, p] = table[2, p] * ft
        table[4, p] = us[p] / 1e6
    return count, table, us, gid0, gid1


def read_wind_query(
    body: bytes, lo: NDArray[np.float64], hi: NDArray[np.float64], max_points: int
) -> tuple[NDArray[np.float64], NDArray[np.int64], str | None] | None:
    """The plain form's columns of the JSON document ``body`` (see the module's docstring):
    lat, lon [deg], altitude [ft] rows within the bounds ``lo``, ``hi`` (3,) and the altitude
    [m] and time [POSIX s] (``alt_ft * FT``, ``us / 1e6``: numpy's arithmetic) (5, N), the
    instants [POSIX us] and the ``grib_id`` (None: absent or null); or None (another form,
    for the general path)."""
    # at most that many points: the shortest point of the plain form has 71 bytes,
    # {"lat_deg":0,"lon_deg":0,"altitude_ft":0,"time":"2019-04-10T00:00:00Z"}
    cap = len(body) // _SHORTEST_POINT + 1
    buf = np.frombuffer(body, dtype=np.uint8)
    n, table, us, g0, g1 = _scan(buf, cap, lo, hi, max_points, FT, _KEY_WORDS, _POW10)
    if n < 1:
        return None
    grib_id = body[g0:g1].decode("ascii") if g0 >= 0 else None
    if n < cap:
        table, us = table[:, :n], us[:n]
    return table, us, grib_id


@_jit
def _rows(
    numbers: Any, rows: int, ncols: int, prefixes: Any, prefix_len: Any, head: Any, tail: Any
) -> Any:
    """``head``, the objects of the ``rows`` rows of ``numbers`` (JSON numbers,
    comma-separated, ``ncols`` per row), then ``tail``: ``prefixes[c]`` (``{"key":`` for the
    first column, ``,"key":`` for the others) before the c-th number of a row, ``}`` after
    its last, rows separated by commas."""
    n = numbers.shape[0]
    values = rows * ncols
    size = head.shape[0] + n - (values - 1) + rows * (prefix_len.sum() + 1) + (rows - 1)
    out = np.empty(size + tail.shape[0], dtype=np.uint8)
    out[: head.shape[0]] = head
    o = head.shape[0]
    i = 0
    for r in range(rows):
        if r > 0:
            out[o] = 44
            o += 1
        for c in range(ncols):
            for j in range(prefix_len[c]):
                out[o + j] = prefixes[c, j]
            o += prefix_len[c]
            while i < n and numbers[i] != 44:
                out[o] = numbers[i]
                o += 1
                i += 1
            i += 1  # the comma
        out[o] = 125  # }
        o += 1
    out[o:] = tail
    return out


def _prefix_table(keys: tuple[str, ...]) -> tuple[NDArray[np.uint8], NDArray[np.int64]]:
    parts = [("{" if c == 0 else ",") + f'"{k}":' for c, k in enumerate(keys)]
    table = np.zeros((len(parts), max(map(len, parts))), dtype=np.uint8)
    for c, p in enumerate(parts):
        table[c, : len(p)] = np.frombuffer(p.encode(), dtype=np.uint8)
    return table, np.array([len(p) for p in parts], dtype=np.int64)


def json_rows(
    table: NDArray[np.float64], keys: tuple[str, ...], head: bytes = b"", tail: bytes = b""
) -> bytes:
    """``head``, the rows of ``table`` (N, len(keys)) as JSON objects of ``keys``,
    comma-separated (``{"k0":v,"k1":v,...},{...}``), then ``tail``; the numbers as orjson
    writes them (the shortest repr that round-trips, as ``json.dumps``; NaN and infinities
    as null).

    orjson formats the numbers of all rows in one call; the keys are set between them here,
    in one compiled pass (a template filled with ``bytes %`` took as long as the rest of the
    answer, issue 11).
    """
    if table.shape[0] == 0:
        return head + tail
    flat = table.ravel()  # row by row (a copy of a transposed table)
    numbers = orjson.dumps(flat, option=orjson.OPT_SERIALIZE_NUMPY)[1:-1]
    prefixes = _PREFIXES.get(keys)
    if prefixes is None:
        prefixes = _PREFIXES.setdefault(keys, _prefix_table(keys))
    out = _rows(
        np.frombuffer(numbers, dtype=np.uint8), table.shape[0], len(keys), *prefixes,
        np.frombuffer(head, dtype=np.uint8), np.frombuffer(tail, dtype=np.uint8),
    )  # fmt: skip
    body: bytes = out.tobytes()
    return body


_PREFIXES: dict[tuple[str, ...], tuple[NDArray[np.uint8], NDArray[np.int64]]] = {}
