"""The live tracks of an airport: stored report by report, read back from a per-process cache.

Every accepted report is a row of ``live_track_points`` (durable before the response). What a
batch needs of the tracks - each flight's newest fix and its last minutes for matching and for
the landed/left tests - is kept in ``state.caches`` per airport, tagged with the airport's
newest point id: while no other process (worker, replica) stored points for the airport, the
cache is current and the batch reads nothing back; otherwise the recent points are read again.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray
from sqlalchemy import bindparam, delete, func, insert, select
from sqlalchemy.orm import Session

from app.deps import AppState
from app.store.models import Flight, LiveTrackPoint
from planner.surveillance import Fix, Reports, Track, distance_from

FloatArray = NDArray[np.float64]
HISTORY_S = 1200.0  # the track kept for matching and the state tests [s of feed time]
RETENTION_S = 3600.0  # points of flights no longer scheduled are deleted after this [s]
# state.caches: {icao: (newest point id, {callsign: LiveTrack}, {callsign: pending jumps})}
_CACHE = "surveillance.tracks"


@dataclass(frozen=True)
class LiveTrack(Track):
    """A flight's recent accepted reports (planner.surveillance.Track) as the batch keeps it,
    with each point's distance from the airport reference ``center`` [m] once computed
    (:meth:`with_distances`; NaN for the points appended since)."""

    distance: FloatArray | None = None
    center: tuple[float, float] | None = None

    def last_fix(self) -> Fix:
        """The newest report."""
        return Fix(
            float(self.time[-1]),
            float(self.lat[-1]),
            float(self.lon[-1]),
            float(self.altitude[-1]),
        )

    def appended(self, other: LiveTrack, history: float = HISTORY_S) -> LiveTrack:
        """This track followed by ``other`` (later), trimmed to the last ``history`` [s]."""
        cols = [np.concatenate([a, b]) for a, b in zip(self._cols(), other._cols(), strict=True)]
        k = int(np.searchsorted(cols[0], cols[0][-1] - history, side="left"))
        if self.distance is None:
            return _of_columns([c[k:] for c in cols])
        more = (
            other.distance
            if other.distance is not None and other.center == self.center
            else np.full(other.time.size, np.nan)
        )
        dist = np.concatenate([self.distance, more])
        return replace(_of_columns([c[k:] for c in cols]), distance=dist[k:], center=self.center)

    def with_distances(self, center: tuple[float, float]) -> LiveTrack:
        """The track with every point's distance from ``center`` [m] (planner.surveillance.
        distance_from, point by point: only the points without one are computed)."""
        if self.center != center or self.distance is None:
            d = distance_from(center[0], center[1], self.lat, self.lon)
            return replace(self, distance=d, center=center)
        todo = np.isnan(self.distance)
        if not todo.any():
            return self
        d = self.distance.copy()
        d[todo] = distance_from(center[0], center[1], self.lat[todo], self.lon[todo])
        return replace(self, distance=d)

    def _cols(self) -> tuple[FloatArray, ...]:
        return (self.time, self.lat, self.lon, self.altitude, self.groundspeed, self.track)


def _of_columns(cols: list[FloatArray]) -> LiveTrack:
    """A track of (time, lat, lon, altitude, groundspeed, track) columns."""
    time, lat, lon, altitude, groundspeed, track = cols
    return LiveTrack(time, lat, lon, altitude, groundspeed, track)


def of_reports(reports: Reports, idx: NDArray[np.int64]) -> LiveTrack:
    """The reports ``idx`` (one flight's, in time order) as a track."""
    return LiveTrack(
        reports.time[idx],
        reports.lat[idx],
        reports.lon[idx],
        reports.altitude[idx],
        reports.groundspeed[idx],
        reports.track[idx],
    )


# The write path's statements, built once (building one costs more than SQLite's answer) and
# run on the session's connection without the ORM (app/services/airport_updates.py does the
# same): a surveillance batch runs the head query three times and stores and prunes once.
_HEAD = select(func.max(LiveTrackPoint.id)).where(
    LiveTrackPoint.airport_icao == bindparam("b_icao")
)
_INSERT_POINTS = insert(LiveTrackPoint)
_PRUNE = delete(LiveTrackPoint).where(
    LiveTrackPoint.airport_icao == bindparam("b_icao"),
    LiveTrackPoint.time_s < bindparam("b_before"),
    LiveTrackPoint.callsign.not_in(
        select(Flight.callsign).where(Flight.airport_icao == bindparam("b_icao"))
    ),
)


def _head(session: Session, icao: str) -> int:
    """The airport's newest point id (0 without any)."""
    return int(session.connection().execute(_HEAD, {"b_icao": icao}).scalar() or 0)


Pending = dict[str, tuple[Fix, ...]]


def recent_tracks(
    session: Session, state: AppState, icao: str, since: float
) -> tuple[dict[str, LiveTrack], Pending]:
    """Every callsign's track of the airport from ``since`` [POSIX s] (cache when current),
    and the runs of dropped jumps pending per callsign (planner.surveillance.screen_reports;
    kept by this process only: after a restart a run starts again).

    Call with the airport locked. The cached tracks may reach further back than ``since``.
    """
    head = _head(session, icao)
    cached = state.caches.get(_CACHE, {}).get(icao)
    if cached is not None and cached[0] == head:
        return dict(cached[1]), dict(cached[2])
    rows = session.execute(
        select(*_POINT_COLUMNS)
        .where(LiveTrackPoint.airport_icao == icao, LiveTrackPoint.time_s >= since)
        .order_by(LiveTrackPoint.callsign, LiveTrackPoint.time_s)
    ).all()
    # the newest fix of every callsign, however old, for the out-of-order test
    last = session.execute(
        select(LiveTrackPoint.callsign, func.max(LiveTrackPoint.time_s))
        .where(LiveTrackPoint.airport_icao == icao, LiveTrackPoint.time_s < since)
        .group_by(LiveTrackPoint.callsign)
    ).all()
    tracks = _group(rows)
    older = {cs: t for cs, t in last if cs not in tracks}
    if older:
        tracks.update(_newest(session, icao, older))
    pending = cached[2] if cached is not None else {}
    return tracks, dict(pending)


# The columns a LiveTrack is built from, in _group's order.
_POINT_COLUMNS = (
    LiveTrackPoint.callsign,
    LiveTrackPoint.time_s,
    LiveTrackPoint.lat_deg,
    LiveTrackPoint.lon_deg,
    LiveTrackPoint.altitude_m,
    LiveTrackPoint.groundspeed_m_s,
    LiveTrackPoint.track_deg,
)


def _group(rows: Iterable[Any]) -> dict[str, LiveTrack]:
    """Rows (callsign, time, lat, lon, alt, gs, track), sorted by callsign, as tracks."""
    out: dict[str, LiveTrack] = {}
    data = list(rows)
    if not data:
        return out
    cs = np.array([r[0] for r in data], dtype=np.str_)
    vals = np.array([r[1:] for r in data], dtype=np.float64)  # None -> NaN
    cuts = np.flatnonzero(cs[1:] != cs[:-1]) + 1
    for chunk, block in zip(np.split(np.arange(cs.size), cuts), np.split(vals, cuts), strict=True):
        out[str(cs[chunk[0]])] = _of_columns([block[:, j].copy() for j in range(6)])
    return out


def _newest(session: Session, icao: str, times: Mapping[str, float]) -> dict[str, LiveTrack]:
    """The single newest point of each callsign of ``times`` (callsign -> its newest time)."""
    rows = session.execute(
        select(*_POINT_COLUMNS)
        .where(
            LiveTrackPoint.airport_icao == icao,
            LiveTrackPoint.callsign.in_(list(times)),
        )
        .order_by(LiveTrackPoint.callsign, LiveTrackPoint.time_s)
    ).all()
    return {cs: _of_columns([a[-1:] for a in t._cols()]) for cs, t in _group(rows).items()}


# built once, run on the session's connection (Core executemany: the ORM's bulk-insert path
# cost more than the statement for a batch of 200 reports)
_INSERT_POINTS = insert(LiveTrackPoint)


def store_points(
    session: Session,
    icao: str,
    reports: Reports,
    idx: NDArray[np.int64],
    icao24: list[str | None],
    aircraft_type: list[str | None],
) -> None:
    """Insert the reports ``idx`` (``icao24``/``aircraft_type`` per report of the batch)."""
    if idx.size == 0:
        return
    sel = idx.tolist()

    def col(a: FloatArray) -> list[float]:
        return [float(x) for x in a[idx].tolist()]

    def opt(a: FloatArray) -> list[float | None]:
        return [None if x != x else float(x) for x in a[idx].tolist()]  # NaN -> NULL

    rows = [
        {
            "airport_icao": icao,
            "callsign": cs,
            "icao24": icao24[i],
            "time_s": t,
            "lat_deg": lat,
            "lon_deg": lon,
            "altitude_m": alt,
            "groundspeed_m_s": gs,
            "track_deg": trk,
            "aircraft_type": aircraft_type[i],
        }
        for i, cs, t, lat, lon, alt, gs, trk in zip(
            sel,
            [str(c) for c in reports.callsign[idx].tolist()],
            col(reports.time),
            col(reports.lat),
            col(reports.lon),
            col(reports.altitude),
            opt(reports.groundspeed),
            opt(reports.track),
            strict=True,
        )
    ]
    session.connection().execute(_INSERT_POINTS, rows)


def prune(session: Session, icao: str, before: float) -> None:
    """Delete the points older than ``before`` [POSIX s] of callsigns no longer scheduled."""
    session.connection().execute(_PRUNE, {"b_icao": icao, "b_before": before})


def head(session: Session, icao: str) -> int:
    """The airport's newest point id (0 without any): the cache tag of :func:`remember`."""
    return _head(session, icao)


def remember(
    state: AppState, icao: str, tag: int, tracks: dict[str, LiveTrack], pending: Pending
) -> None:
    """Cache the tracks as of point id ``tag`` (read with the airport locked, before the
    commit: after it another process may already have stored newer points)."""
    state.caches.setdefault(_CACHE, {})[icao] = (tag, tracks, pending)


def forget(state: AppState, icao: str) -> None:
    """Drop the cached tracks of the airport (a failed batch)."""
    state.caches.get(_CACHE, {}).pop(icao, None)
