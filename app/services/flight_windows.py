"""A flight's ETA window for the scheduler: the planner's on its path, else its record's.

1. Path: the path of the airport's library the flight names (``path_id``), else the path whose
   first waypoint lies within 5 NM of its ``position`` or feeder fix
   (planner.scheduling.live.tie_to_path).
2. Window: planner.scheduling.live.planned_window on that path, in the newest stored forecast
   covering the flight from its entry to its still-air latest landing + 5 min (calm air, ISA,
   when none does). Carried over from the previous version while its key (flight data, library
   version, set of stored forecasts) is unchanged.
3. Fallback: a flight on no path, or that the planner cannot fly, gets its record's window
   (explicit or default margins) and ``eta_window.note`` says why.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from pyproj import Geod

from app.errors import NotFound
from app.schemas.schedule import AirportIn, FeederFix, FlightIn, RunwayConfig
from app.services.encoding import key, utc
from app.services.planning_inputs import PlanningInputs
from planner.errors import PlannerError
from planner.scheduling.live import (
    ENTRY_RADIUS,
    LiveFlight,
    PathTie,
    PlannedWindow,
    default_window,
    planned_flight,
    planned_window,
)
from planner.scheduling.separation import SeparationRules
from planner.units import KT, NM, to_posix
from planner.wind import CALM
from weather.errors import WeatherError

WINDOW_MODEL = "planner-window-1"  # part of every window key: bump when the model changes
FORECAST_MARGIN_S = 300.0  # beyond the still-air latest landing, for the wind's effect [s]
UPSTREAM_GS = 250.0 * KT  # default ground speed feeder -> gate without a plan [m/s]
GATE_GS = 180.0 * KT  # default ground speed at the gate [m/s]
FINAL_GS = 150.0 * KT  # default mean ground speed gate -> threshold [m/s]
DEFAULT_FEEDER_NM = 40.0  # feeder distance of a flight with neither position nor fix [NM]
_GEOD = Geod(ellps="WGS84")


@dataclass
class FlightWindow:
    """A flight's window for the scheduler, its description and its reuse key."""

    flight: LiveFlight
    runway_id: str
    public: dict[str, Any]  # the entry's ``eta_window``
    planned: PlannedWindow | None = None  # the planner's, None for a record's window
    key: str | None = None
    grib_id: str | None = None
    path_id: str | None = None
    prediction: dict[str, Any] | None = None  # the entry's ``prediction`` (surveillance)


@dataclass(frozen=True)
class _Planned:
    window: PlannedWindow
    key: str
    grib_id: str | None
    wind_source: str
    reused: bool


def flight_window(
    inputs: PlanningInputs,
    airport: AirportIn,
    callsign: str,
    data: dict[str, Any],
    prev: dict[str, Any] | None,
) -> FlightWindow:
    """The flight's window: the planner's on its path, else the record's (with the reason).

    ``data`` is the stored flight record (with its ``wake_category``), ``prev`` the flight's
    entry of the previous schedule version, whose window is reused while its key matches.
    """
    d = FlightIn.model_validate(data)
    category = str(data["wake_category"])
    if data.get("_surveillance") is not None:
        return surveillance_window(airport, callsign, category, d, data.get("_prediction"))
    tie, note = _path_tie(inputs, airport, d)
    if tie is not None:
        try:
            planned = _planned(inputs, tie, d, prev)
        except PlannerError as exc:
            note = f"the planner cannot fly it: {exc.message}"
        else:
            return _planner_window(airport, callsign, category, d, tie, planned, prev)
    flight, runway_id, public = record_window(airport, callsign, category, d, note)
    return FlightWindow(flight, runway_id, public)


class WindowMemo:
    """One airport's flight windows as last computed, by callsign, for the next version.

    A window depends on the flight's record, the airport's configuration and the planning
    inputs (library version, stored forecasts): while the inputs' ``signature`` is the same and
    the record is the very object the window was computed from (records are never changed in
    place: a change stores a new one), the window is the same, so an update computes only the
    flights it changed instead of validating and keying every record again.
    """

    def __init__(self) -> None:
        self.signature: str | None = None
        self._items: dict[str, tuple[dict[str, Any], FlightWindow]] = {}

    def windows(
        self,
        signature: str,
        inputs: PlanningInputs,
        airport: AirportIn,
        rows: Sequence[tuple[str, dict[str, Any]]],
        before: dict[str, dict[str, Any]],
    ) -> list[FlightWindow]:
        """:func:`flight_window` of every (callsign, record) of ``rows``, reused when it can."""
        if signature != self.signature:
            self._items.clear()
            self.signature = signature
        items: dict[str, tuple[dict[str, Any], FlightWindow]] = {}
        out = []
        for cs, data in rows:
            hit = self._items.get(cs)
            if hit is not None and hit[0] is data:
                w = hit[1]
            else:
                w = flight_window(inputs, airport, cs, data, before.get(cs))
            items[cs] = (data, w)
            out.append(w)
        self._items = items
        return out


def runway_of(airport: AirportIn, d: FlightIn) -> tuple[int, RunwayConfig, FeederFix | None]:
    """(runway index, runway, feeder fix): the flight's, else its fix's, else the first in use."""
    rw_ids = [r.id for r in airport.runways]
    fix = next((f for f in airport.feeder_fixes if f.name == d.feeder_fix), None)
    first = airport.runways_active()[0].id  # the first runway in use
    rw_id = d.runway or (fix.runway if fix and fix.runway else None) or first
    k = rw_ids.index(rw_id) if rw_id in rw_ids else 0
    return k, airport.runways[k], fix


def final_groundspeed(airport: AirportIn, d: FlightIn, category: str) -> float:
    """Final-approach ground speed [m/s]: the record's, else the category's approach speed."""
    if d.final_groundspeed_kt:
        return d.final_groundspeed_kt * KT
    return SeparationRules(airport.separation).approach_speed(category)


def _planner_window(
    airport: AirportIn,
    callsign: str,
    category: str,
    d: FlightIn,
    tie: PathTie,
    planned: _Planned,
    prev: dict[str, Any] | None,
) -> FlightWindow:
    pw = planned.window
    k, runway, _ = runway_of(airport, d)
    live = planned_flight(
        callsign,
        pw,
        runway=k,
        wake_category=category,
        final_groundspeed=final_groundspeed(airport, d, category),
    )
    offset = None if np.isnan(tie.entry_offset) else round(tie.entry_offset / NM, 3)
    public = prev.get("eta_window") if planned.reused and prev is not None else None
    if (
        public is None
        or public.get("path_match") != tie.method
        or public.get("entry_offset_nm") != offset
    ):
        public = _planner_description(pw, tie, offset, planned.wind_source)
    return FlightWindow(live, runway.id, public, pw, planned.key, planned.grib_id, pw.path_id)


def _planner_description(
    pw: PlannedWindow, tie: PathTie, offset: float | None, wind_source: str
) -> dict[str, Any]:
    """The entry's ``eta_window`` for a planner's window."""
    return {
        "source": "planner",
        "path_id": pw.path_id,
        "path_match": tie.method,
        "entry_offset_nm": offset,
        "wind_source": wind_source,
        "gate_earliest": utc(pw.gate_earliest),
        "gate_nominal": utc(pw.eta_gate),
        "gate_latest": utc(pw.gate_latest),
        "runway_earliest": utc(pw.runway_earliest),
        "runway_nominal": utc(pw.eta_runway),
        "runway_latest": utc(pw.runway_latest),
        "note": None,
    }


def _path_tie(
    inputs: PlanningInputs, airport: AirportIn, d: FlightIn
) -> tuple[PathTie | None, str | None]:
    """The flight's path in the airport's library (live.tie_to_path), or why there is none."""
    if inputs.library is None:
        return None, inputs.note
    fix = next((f for f in airport.feeder_fixes if f.name == d.feeder_fix), None)
    point = None
    if d.position is not None:
        point = (d.position.lat_deg, d.position.lon_deg)
    elif fix is not None:
        point = (fix.lat_deg, fix.lon_deg)
    tie = inputs.tie(d.path_id, point)
    if tie is not None:
        return tie, None
    if d.path_id is not None:
        return None, f"no path {d.path_id} in library {inputs.library_id}"
    if point is None:
        return None, "neither a position nor a known feeder fix to match a path with"
    radius = ENTRY_RADIUS / NM
    where = "position" if d.position is not None else "feeder fix"
    return (
        None,
        f"no path of library {inputs.library_id} starts within {radius:g} NM of its {where}",
    )


def _planned(
    inputs: PlanningInputs, tie: PathTie, d: FlightIn, prev: dict[str, Any] | None
) -> _Planned:
    """The planner's window on the path - the previous version's if its key matches.

    Else planner.scheduling.live.planned_window on the path in the newest stored forecast that
    covers the flight from its entry to its still-air latest landing (+ a margin for the wind),
    or in calm air when none does. Raises PlannerError (e.g. an aircraft type openap does not
    know).
    """
    entry = d.entry_time
    window_key = key(
        WINDOW_MODEL,
        inputs.library_id,
        inputs.library_version,
        tie.path.id,
        d.aircraft_type.upper(),
        to_posix(entry),
        inputs.forecasts,
    )
    if prev is not None and prev.get("_window_key") == window_key:
        w = prev["_window"]
        pw = PlannedWindow.from_json(w)
        return _Planned(pw, window_key, w.get("grib_id"), str(w["wind_source"]), True)
    elev, icao = inputs.elevation, inputs.airport_icao

    def still_air() -> PlannedWindow:
        return planned_window(
            tie.path, d.aircraft_type, entry, CALM, elevation=elev, airport_icao=icao
        )

    t1 = to_posix(entry) + _still_air_span(inputs, tie, d.aircraft_type, still_air)
    t1 += FORECAST_MARGIN_S
    row = inputs.covering(tie.path, to_posix(entry), t1)
    if row is None:
        source = f"calm air, ISA: no stored forecast covers {entry.isoformat()} .. {utc(t1)}"
        return _Planned(still_air(), window_key, None, source, False)
    try:
        wind = inputs.wind(row.id)
        pw = planned_window(
            tie.path, d.aircraft_type, entry, wind, elevation=elev, airport_icao=icao
        )
    except (WeatherError, NotFound) as exc:
        reason = getattr(exc, "message", None) or getattr(exc, "detail", str(exc))
        source = f"calm air, ISA: forecast {row.id} unusable ({reason})"
        return _Planned(still_air(), window_key, None, source, False)
    return _Planned(pw, window_key, row.id, f"grib:{row.id}", False)


_SPANS = "schedule.still_air_spans"  # state.caches: {key: still-air entry -> latest landing}


def _still_air_span(
    inputs: PlanningInputs,
    tie: PathTie,
    aircraft_type: str,
    still_air: Callable[[], PlannedWindow],
) -> float:
    """Still-air latest landing - entry on the tie's path [s]: in calm air and the ISA the
    window does not depend on the entry time, so this process flies it once per path and
    type (the forecast that covers the flight is chosen with it)."""
    if inputs.state is None:
        w = still_air()
        return w.runway_latest - w.eta_feeder
    spans: dict[str, float] = inputs.state.caches.setdefault(_SPANS, {})
    k = key(
        inputs.library_id,
        inputs.library_version,
        tie.path.id,
        aircraft_type.upper(),
        inputs.elevation,
        inputs.airport_icao,
    )
    if k not in spans:
        if len(spans) > 4096:  # libraries replaced many times: start again
            spans.clear()
        w = still_air()
        spans[k] = w.runway_latest - w.eta_feeder
    return spans[k]


def record_window(
    airport: AirportIn, callsign: str, category: str, d: FlightIn, note: str | None
) -> tuple[LiveFlight, str, dict[str, Any]]:
    """The window from the flight record (explicit or default margins): the fallback.

    Returns the scheduler's flight, the runway id and the entry's ``eta_window``.
    """
    k, runway, fix = runway_of(airport, d)
    feeder = _record_feeder_distance(d, runway, fix)
    gate = min(runway.gate_distance_nm * NM, feeder)
    t_feeder = to_posix(d.entry_time)
    if d.eta_runway is not None:
        t_runway = to_posix(d.eta_runway)
    else:
        t_runway = t_feeder + (feeder - gate) / UPSTREAM_GS + gate / FINAL_GS
    t_gate = to_posix(d.eta_gate) if d.eta_gate is not None else t_runway - gate / FINAL_GS
    g_lo, g_hi, f_lo, f_hi = default_window(t_feeder, t_gate, t_runway)
    if d.gate_earliest is not None:
        g_lo = min(to_posix(d.gate_earliest), t_gate)
    if d.gate_latest is not None:
        g_hi = max(to_posix(d.gate_latest), t_gate)
    flight = LiveFlight(
        callsign=callsign,
        runway=k,
        wake_category=category,
        eta_feeder=t_feeder,
        eta_gate=t_gate,
        eta_runway=t_runway,
        gate_earliest=g_lo,
        gate_latest=g_hi,
        final_min=f_lo,
        final_max=f_hi,
        final_groundspeed=final_groundspeed(airport, d, category),
        gate_groundspeed=GATE_GS,
        feeder_distance=feeder,
        gate_distance=gate,
    )
    public = {
        "source": "flight_record",
        "gate_earliest": utc(g_lo),
        "gate_nominal": utc(t_gate),
        "gate_latest": utc(g_hi),
        "runway_earliest": utc(g_lo + f_lo),
        "runway_nominal": utc(t_runway),
        "runway_latest": utc(g_hi + f_hi),
        "note": note,
    }
    return flight, runway.id, public


def _record_feeder_distance(d: FlightIn, runway: RunwayConfig, fix: FeederFix | None) -> float:
    """Distance to the threshold [m]: geodesic from the position, else the fix's, else 40 NM."""
    if d.position is not None:
        _, _, dist = _GEOD.inv(
            d.position.lon_deg,
            d.position.lat_deg,
            runway.threshold_lon_deg,
            runway.threshold_lat_deg,
        )
        return max(float(dist), 1.0)
    return (fix.distance_to_threshold_nm if fix else DEFAULT_FEEDER_NM) * NM


def surveillance_window(
    airport: AirportIn,
    callsign: str,
    category: str,
    d: FlightIn,
    prediction: dict[str, Any] | None,
) -> FlightWindow:
    """The window of a flight tracked by surveillance: from its newest position and its ETA.

    The record (app/services/surveillance.py) holds the newest report as ``position``/``time``
    and, when the path library predicted it, the P50 ETA at the threshold as ``eta_runway``
    and the predicted runway: :func:`record_window`'s controllability margins around them.
    Without a prediction the ETA is the record's default (straight to the threshold).
    """
    note = None if prediction is not None else "no prediction (no path library or match)"
    flight, runway_id, public = record_window(airport, callsign, category, d, note)
    public = {**public, "source": "surveillance"}
    entry = None
    if prediction is not None:
        public["path_id"] = prediction["path_id"]
        entry = prediction_entry(prediction)
    return FlightWindow(flight, runway_id, public, prediction=entry)


def prediction_entry(p: dict[str, Any]) -> dict[str, Any]:
    """The schedule entry's ``prediction`` from a stored one (SI, POSIX s)."""
    at = float(p["at_s"])

    def eta(ttg: float | None) -> str | None:
        return None if ttg is None else utc(at + ttg)

    return {
        "path_id": p["path_id"],
        "runway": p["runway"],
        "eta_runway_p50": eta(p["time_to_go_s"]),
        "eta_runway_p10": eta(p["time_to_go_low_s"]),
        "eta_runway_p90": eta(p["time_to_go_high_s"]),
        "time_to_go_s": p["time_to_go_s"],
        "distance_to_go_nm": round(float(p["distance_to_go_m"]) / NM, 3),
        "probability": p["probability"],
        "at": utc(at),
        "model": p["model"],
    }
