"""Live surveillance in: a batch of position reports -> live tracks, flights, ETAs, schedule.

A batch is one change of the live write path (app/services/airport_updates.py): read and
planned with the airport's in-process lock held, then written in one short transaction, so a
batch that fails leaves nothing behind and two batches of one airport never interleave:

1. screen every report (planner.surveillance.screen_reports) against its flight's newest
   stored fix: future, outside the radius, out of order, duplicate, impossible jump;
2. append the accepted ones to the flights' live tracks (``live_track_points``);
3. per flight with new reports, its state from its recent track
   (planner.surveillance.flight_state): a new inbound flight joins the schedule, a scheduled
   one is updated, or removed when it landed or left (or reported outside the radius); a
   surveillance-tracked flight silent for the airport's ``track_timeout_s`` is removed as lost;
4. predict path, runway and ETA (app/services/surveillance_prediction.py) of the flights whose
   prediction is missing or older than :data:`REMATCH_S`, oldest first, at most
   ``AMAN_SURVEILLANCE_PREDICTIONS_PER_BATCH`` of them; the others keep their ETA. A count,
   not a time budget: the same feed gives the same schedule on any machine and at any replay
   speed (a time budget made STAs depend on how busy the CPU was);
5. store the new schedule version (app/services/live_schedule.compute_schedule, freeze rules
   unchanged) with the batch's newest report time as "now", and commit.

A flight PUT by hand stays as it is until a report of its callsign arrives; from then on its
position, time and ETA come from surveillance (its aircraft type and wake category are kept).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from sqlalchemy.orm import Session

from app.deps import AppState
from app.errors import NotFound
from app.schemas.schedule import AirportIn
from app.schemas.surveillance import (
    DroppedCounts,
    RemovedFlight,
    SurveillanceIn,
    SurveillanceOut,
)
from app.services import path_library_store, surveillance_tracks
from app.services.airport_updates import Change, Context, Draft, apply_airport_update
from app.services.encoding import iso, utc
from app.services.surveillance_prediction import Prediction, Predictor
from app.services.surveillance_tracks import LiveTrack, of_reports
from app.timing import phase
from planner.errors import UnknownAircraftError
from planner.plan import field_elevation
from planner.scheduling.separation import wake_category
from planner.surveillance import Reports, flight_states, screen_reports
from planner.units import FT, NM, from_posix, to_posix

REMATCH_S = 30.0  # a flight's path and ETA are predicted again after this [s of feed time]
UNKNOWN_TYPE = "ZZZZ"  # ICAO Doc 8643's designator for a type without one
# Wake category of a flight whose type is not reported or not known: the medium jets that are
# most arrivals (ICAO M; RECAT-EU D "upper medium", the A320/B737 class).
DEFAULT_CATEGORY = {"icao": "M", "recat_eu": "D"}
_RECORD_ONLY = ("feeder_fix", "eta_feeder", "path_id", "eta_gate", "gate_earliest", "gate_latest")


@dataclass
class _Outcome:
    created: list[str] = field(default_factory=list)
    updated: list[str] = field(default_factory=list)
    removed: list[RemovedFlight] = field(default_factory=list)
    matched: int = 0


def airport_center(airport: AirportIn) -> tuple[float, float]:
    """The airport reference for the surveillance radius: the mean of its thresholds [deg]."""
    lat = float(np.mean([r.threshold_lat_deg for r in airport.runways]))
    lon = float(np.mean([r.threshold_lon_deg for r in airport.runways]))
    return lat, lon


def ingest(state: AppState, icao: str, body: SurveillanceIn) -> SurveillanceOut:
    """Take a batch of reports for ``icao`` (404 for an unknown airport); see the module doc."""
    code = icao.upper()
    callsigns = frozenset(r.callsign for r in body.reports)
    out = apply_airport_update(state, _SurveillanceBatch(code, body, callsigns))
    taken: _Taken = out.result
    return SurveillanceOut(
        airport_icao=code,
        received=len(body.reports),
        accepted=taken.accepted,
        dropped=taken.counts,
        created=taken.outcome.created,
        updated=taken.outcome.updated,
        removed=taken.outcome.removed,
        matched=taken.outcome.matched,
        feed_time=None if taken.feed is None else from_posix(taken.feed),
        version=out.versions.get(code),
        schedule_changed=taken.changed,
    )


@dataclass(frozen=True)
class _Taken:
    accepted: int
    counts: DroppedCounts
    outcome: _Outcome
    feed: float | None
    changed: bool


@dataclass(frozen=True)
class _Row:
    """A stored flight as the batch reads it."""

    airport_icao: str
    data: dict[str, Any]


class _SurveillanceBatch(Change):
    """One batch: screened against the stored tracks, so never coalesced with another."""

    alone = True

    def __init__(self, code: str, body: SurveillanceIn, callsigns: frozenset[str]) -> None:
        self.airports, self.callsigns = frozenset({code}), callsigns
        self.code, self.body = code, body

    def apply(self, ctx: Context, draft: Draft) -> _Taken:
        session, state, code, body = ctx.session, ctx.state, self.code, self.body
        ad = draft.airport(code)
        if ad.config is None:
            raise NotFound(f"no airport {code}", loc=("path", "icao"))
        airport = ad.airport()
        reports = body.to_domain()
        received = time.time()
        center = airport_center(airport)
        newest = float(reports.time.max())
        head = surveillance_tracks.head(session, code)
        tracks, pending = surveillance_tracks.recent_tracks(
            session, state, code, min(newest, received) - surveillance_tracks.HISTORY_S
        )
        last = {cs: tr.last_fix() for cs, tr in tracks.items()}
        screening = screen_reports(
            reports,
            last,
            center,
            airport.surveillance_radius_nm * NM,
            received=received,
            pending=pending,
            seen={cs: tr.time for cs, tr in tracks.items()},
        )
        taken = screening.order
        groups = _by_callsign(reports, taken)
        for cs, idx in groups.items():
            new = of_reports(reports, idx)
            tracks[cs] = tracks[cs].appended(new) if cs in tracks else new
        out = _Outcome()
        timely = reports.time[screening.reason != "future"]
        feed = float(timely.max()) if timely.size else None
        if feed is not None:
            batch = _Batch(code, airport, body, reports, screening.reason, groups, tracks, feed)
            out = _apply(session, state, draft, batch)
        changed = bool(out.created or out.updated or out.removed)
        if changed:
            ad.changed, ad.now = True, feed
        tag: list[int] = []

        def write(s: Session) -> None:
            surveillance_tracks.store_points(
                s,
                code,
                reports,
                taken,
                [r.icao24.lower() if r.icao24 else None for r in body.reports],
                [r.aircraft_type for r in body.reports],
            )
            if feed is not None:
                surveillance_tracks.prune(s, code, feed - surveillance_tracks.RETENTION_S)
            tag.append(surveillance_tracks.head(s, code))

        draft.writes.append(write)
        # another process stored points of the airport since they were read: screen again
        draft.checks.append(lambda s: surveillance_tracks.head(s, code) == head)
        draft.after_commit.append(
            lambda: surveillance_tracks.remember(state, code, tag[-1], tracks, screening.pending)
        )
        counts = DroppedCounts(**screening.counts())
        return _Taken(int(taken.size), counts, out, feed, changed)


def _by_callsign(reports: Reports, taken: np.ndarray[Any, Any]) -> dict[str, np.ndarray[Any, Any]]:
    """The taken reports' indices per callsign, in time order (``taken`` is sorted so)."""
    if taken.size == 0:
        return {}
    cs = reports.callsign[taken]
    cuts = np.flatnonzero(cs[1:] != cs[:-1]) + 1
    return {str(cs[g[0]]): taken[g] for g in np.split(np.arange(taken.size), cuts)}


@dataclass(frozen=True)
class _Batch:
    code: str
    airport: AirportIn
    body: SurveillanceIn
    reports: Reports
    reason: np.ndarray[Any, Any]  # per report, "" when taken
    groups: dict[str, np.ndarray[Any, Any]]  # taken reports per callsign, time order
    tracks: dict[str, LiveTrack]  # recent track per callsign, this batch's reports included
    feed: float  # newest report time [POSIX s]: the schedule's "now"


def _apply(session: Session, state: AppState, draft: Draft, b: _Batch) -> _Outcome:
    """Create, update and remove the batch's flights in ``draft``; predict their ETAs
    (module doc 3-4)."""
    out = _Outcome()
    airport, code = b.airport, b.code
    center = airport_center(airport)
    elevation = field_elevation(code)  # of a threshold whose elevation is not known
    thresholds = np.array(
        [
            [
                r.threshold_lat_deg,
                r.threshold_lon_deg,
                elevation if r.elevation_ft is None else r.elevation_ft * FT,
            ]
            for r in airport.runways
        ]
    )
    rows = {cs: _Row(code, data) for cs, data in draft.airport(code).flights.items()}
    for cs in b.groups:
        if cs not in rows and draft.where(cs) is not None:
            rows[cs] = _Row(str(draft.where(cs)), {})  # a flight of another airport
    live: dict[str, dict[str, Any]] = {}  # created or updated: callsign -> new record
    mine = [cs for cs in b.groups if cs not in rows or rows[cs].airport_icao == code]
    # (a flight of another airport: its reports are stored, the flight is left alone)
    # each point's distance from the airport, kept with the cached tracks: a batch computes
    # only its new points'
    mine_tracks = [b.tracks[cs].with_distances(center) for cs in mine]
    b.tracks.update(zip(mine, mine_tracks, strict=True))
    states = flight_states(
        mine_tracks,
        [cs in rows for cs in mine],
        center=center,
        thresholds=thresholds,
        distances=[t.distance for t in mine_tracks if t.distance is not None],
    )
    gone: set[str] = set()
    for cs, st in zip(mine, states, strict=True):
        row, i = rows.get(cs), int(b.groups[cs][-1])
        if row is not None and st in ("landed", "left"):
            gone.add(cs)
            out.removed.append(RemovedFlight(callsign=cs, reason=st))
        elif row is not None:
            live[cs] = _record(airport, row.data, b, cs, i)
            out.updated.append(cs)
        elif st == "inbound":
            live[cs] = _record(airport, None, b, cs, i)
            out.created.append(cs)
    for cs, why in _silent_or_outside(b, rows, set(live) | gone):
        gone.add(cs)
        out.removed.append(RemovedFlight(callsign=cs, reason=why))
    others = {cs: r.data for cs, r in rows.items() if cs not in live and r.airport_icao == code}
    with phase("predict"):
        out.matched = _predict(session, state, b, live, others)
    for cs in gone:
        draft.delete_flight(cs)
    for cs, data in live.items():
        draft.put_flight(cs, code, data)
    return out


def _silent_or_outside(b: _Batch, rows: dict[str, _Row], seen: set[str]) -> list[tuple[str, str]]:
    """Tracked flights of the airport to remove: reported (newest) outside the radius ->
    ``left``; no report for ``track_timeout_s`` -> ``lost``."""
    outside: dict[str, float] = {}
    far = b.reason == "outside_radius"
    for cs, t in zip(b.reports.callsign[far].tolist(), b.reports.time[far].tolist(), strict=True):
        outside[cs] = max(t, outside.get(cs, -np.inf))
    out = []
    for cs, row in rows.items():
        if cs in seen or row.airport_icao != b.code:
            continue
        sv = row.data.get("_surveillance")
        if cs in outside and (sv is None or outside[cs] > float(sv["last_report_s"])):
            out.append((cs, "left"))
        elif sv is not None and b.feed - float(sv["last_report_s"]) > b.airport.track_timeout_s:
            out.append((cs, "lost"))
    return out


def _record(
    airport: AirportIn, old: dict[str, Any] | None, b: _Batch, cs: str, i: int
) -> dict[str, Any]:
    """The flight's record after its newest report ``i`` (prediction added by _predict)."""
    r = b.body.reports[i]
    data = {k: v for k, v in (old or {}).items() if k not in _RECORD_ONLY}
    kind = data.get("aircraft_type")
    if r.aircraft_type and (kind is None or kind == UNKNOWN_TYPE):
        data.pop("wake_category", None)  # the reported type decides it
        kind = r.aircraft_type
    data["aircraft_type"] = kind or UNKNOWN_TYPE
    if data.get("wake_category") is None:
        data["wake_category"] = _category(airport, data["aircraft_type"])
    data["airport_icao"] = b.code
    data["position"] = {"lat_deg": r.lat_deg, "lon_deg": r.lon_deg}
    data["time"] = utc(float(b.reports.time[i]))
    sv = dict((old or {}).get("_surveillance") or {})
    sv.setdefault("since_s", float(b.tracks[cs].time[0]))
    sv.setdefault("created_by", "surveillance" if old is None else "hand")
    sv.update(
        last_report_s=float(b.reports.time[i]),
        icao24=r.icao24.lower() if r.icao24 else sv.get("icao24"),
        altitude_ft=r.altitude_ft,
        groundspeed_kt=r.groundspeed_kt,
        track_deg=r.track_deg,
    )
    data["_surveillance"] = sv
    data.setdefault("_prediction", None)
    data.setdefault("runway", None)
    data.setdefault("eta_runway", None)
    return data


def _category(airport: AirportIn, aircraft_type: str) -> str:
    """The type's wake category in the airport's scheme, else :data:`DEFAULT_CATEGORY`'s."""
    try:
        return wake_category(aircraft_type, airport.separation)
    except UnknownAircraftError:
        return DEFAULT_CATEGORY[airport.separation]


def _predict(
    session: Session,
    state: AppState,
    b: _Batch,
    live: dict[str, dict[str, Any]],
    others: dict[str, dict[str, Any]],
) -> int:
    """Predict path, runway and ETA of the ``live`` flights that need it, at most
    ``AMAN_SURVEILLANCE_PREDICTIONS_PER_BATCH``.

    Missing predictions first, then the oldest; a prediction is due after :data:`REMATCH_S`,
    when its runway is no longer in use or its ETA has passed. The others keep theirs. Returns
    the number of flights predicted. ``others`` are the airport's other flights (their ETAs
    count in the traffic load).
    """
    predictor = _predictor(session, state, b.code, b.airport)
    if predictor is None or not live:
        return 0
    in_use = {r.id for r in b.airport.runways_active()}

    def age(cs: str) -> float:
        p = live[cs]["_prediction"]
        if p is None:
            return np.inf
        if (p["runway"] is not None and p["runway"] not in in_use) or (
            p["at_s"] + p["time_to_go_s"] < b.feed
        ):
            return 1e12
        return b.feed - float(p["at_s"])

    due = sorted((cs for cs in live if age(cs) >= REMATCH_S), key=age, reverse=True)
    due = due[: state.settings.surveillance_predictions_per_batch]
    etas = {cs: _eta(d) for cs, d in others.items()} | {cs: _eta(d) for cs, d in live.items()}
    table = predictor.table(etas)
    n = 0
    for cs in due:
        data = live[cs]
        p = predictor.predict(b.tracks[cs], table.load(cs, b.feed))
        n += 1
        if p is not None:
            _set_prediction(b.airport, data, p)
            table.set(cs, *_eta(data))
    return n


def _eta(data: dict[str, Any]) -> tuple[str | None, float]:
    """(runway, ETA at the threshold [POSIX s]) of a record (NaN without one)."""
    eta = data.get("eta_runway")
    return data.get("runway"), (to_posix(iso(eta)) if eta else float("nan"))


def _set_prediction(airport: AirportIn, data: dict[str, Any], p: Prediction) -> None:
    """Store the prediction in the record: ETA at the threshold and its runway."""
    data["_prediction"] = {
        "path_id": p.path_id,
        "runway": p.runway,
        "distance_to_go_m": p.distance_to_go,
        "time_to_go_s": p.time_to_go,
        "time_to_go_low_s": p.time_to_go_low,
        "time_to_go_high_s": p.time_to_go_high,
        "probability": p.probability,
        "at_s": p.at,
        "model": p.model,
    }
    data["eta_runway"] = utc(p.at + p.time_to_go)
    if p.runway is not None and p.runway in {r.id for r in airport.runways}:
        data["runway"] = p.runway


def _predictor(
    session: Session, state: AppState, icao: str, airport: AirportIn
) -> Predictor | None:
    """The airport's predictor, None without a (stored) path library."""
    if airport.path_library_id is None:
        return None
    try:
        library = path_library_store.load_library(session, state, airport.path_library_id)
    except NotFound:
        return None
    return Predictor(library, icao, airport)
