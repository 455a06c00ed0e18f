"""``POST /v1/plans``'s answer written as JSON directly (the schema is ``PlanOut``).

A plan's trajectory holds a few hundred samples of 13 fields. Building a pydantic model per
sample, then a datetime per sample, cost more than the planning itself (two thirds of a
request's CPU, profiled under load); here the columns are converted with numpy, the instants
formatted by ``numpy.datetime_as_string`` in one call, the numbers written by orjson in one
call (the shortest round-trip form, as ``json.dumps`` writes floats too) and set with one
``%`` into a fixed template of the rows (half the time of a dict per row), as
``WindOut.json_bytes`` does. The rest of the answer (small) is the ``PlanOut`` model dumped by
pydantic. The bytes are what ``PlanOut`` would serialise to,
field for field (tested).

``trajectory_interval_s`` lets the client choose the sampling: the first sample at or after
each multiple of the interval from the entry, and always the entry, the gate and the runway
threshold.
"""

from __future__ import annotations

import numpy as np
import orjson

from app.schemas.plans import PlanOut
from planner.kinematics import Trajectory
from planner.units import m_to_ft, m_to_nm, ms_to_kt

FIELDS = ("lat_deg", "lon_deg", "altitude_ft", "distance_nm", "tas_kt", "cas_kt", "mach",
          "groundspeed_kt", "heading_deg", "track_deg", "wind_u_kt", "wind_v_kt")  # fmt: skip
_ROW = ('{"time":"%s",' + ",".join(f'"{k}":%s' for k in FIELDS) + "}").encode()


def sample_indices(time: np.ndarray, interval: float | None, keep: tuple[int, ...]) -> np.ndarray:
    """Indices of the samples to answer: all when ``interval`` [s] is None, else the first at
    or after each multiple of ``interval`` from the first, with ``keep`` and both ends."""
    n = time.shape[0]
    if interval is None or n < 2:
        return np.arange(n)
    marks = time[0] + interval * np.arange(int((time[-1] - time[0]) // interval) + 1)
    picked = np.searchsorted(time, marks, side="left")
    return np.unique(np.concatenate((picked[picked < n], [0, n - 1], keep)))


def iso_instants(posix: np.ndarray) -> list[str]:
    """ISO-8601 UTC strings of instants [POSIX s] as pydantic writes aware datetimes:
    microseconds, ``Z``, no fraction when it is zero."""
    t = np.asarray(posix, dtype=np.float64)
    # as datetime.fromtimestamp rounds: the whole seconds exactly, then the fraction to the
    # nearest microsecond (half to even), not the product t * 1e6 (off by one at times)
    whole = np.trunc(t)
    us = whole.astype(np.int64) * 1_000_000 + np.round((t - whole) * 1e6).astype(np.int64)
    text = np.datetime_as_string(us.astype("datetime64[us]"), unit="us")
    return [s[:-7] + "Z" if s.endswith(".000000") else s + "Z" for s in text.tolist()]


def trajectory_json(tr: Trajectory, index: np.ndarray) -> bytes:
    """The trajectory's samples ``index`` as a JSON array of ``TrajectoryPointOut`` rows."""
    cols = (tr.lat, tr.lon, m_to_ft(tr.altitude), m_to_nm(tr.distance), ms_to_kt(tr.tas),
            ms_to_kt(tr.cas), tr.mach, ms_to_kt(tr.groundspeed), tr.heading, tr.course,
            ms_to_kt(tr.wind_u), ms_to_kt(tr.wind_v))  # fmt: skip
    table = np.round(np.column_stack([np.asarray(c)[index] for c in cols]), 6)
    if not np.all(np.isfinite(table)):  # never from the planner; JSON has no NaN
        raise ValueError("trajectory with non-finite values")
    n, k = table.shape
    if n == 0:
        return b"[]"
    # orjson writes every number at once (the shortest round-trip form, as for Python
    # floats); the instants and numbers are then set into one template of all the rows
    numbers = orjson.dumps(table.ravel(), option=orjson.OPT_SERIALIZE_NUMPY)[1:-1].split(b",")
    args: list[bytes] = [b""] * (n * (k + 1))
    args[0 :: k + 1] = [t.encode() for t in iso_instants(tr.time[index])]
    for j in range(k):
        args[j + 1 :: k + 1] = numbers[j::k]
    return b"[" + b",".join([_ROW] * n) % tuple(args) + b"]"


def plan_json(out: PlanOut, tr: Trajectory, index: np.ndarray) -> bytes:
    """``out`` (its ``trajectory`` left empty) with the trajectory's samples ``index``."""
    head = out.model_dump_json(exclude={"trajectory"}).encode()
    return head[:-1] + b',"trajectory":' + trajectory_json(tr, index) + b"}"
