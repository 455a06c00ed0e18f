"""The live schedule of an airport, recomputed and stored as a new version on every change.

DESIGN §1: path + SAP -> ETA window -> scheduler -> planner again. For every flight of the
airport:

1. Window: :func:`app.services.flight_windows.flight_window` (the planner's on the flight's
   library path in the newest covering forecast, else its record's, with the reason).
2. Schedule: freeze horizon + time-distance blocking (planner.scheduling.live.reschedule).
3. Plan: :func:`app.services.flight_plans.entry_plan` (planner.scheduling.live.plan_to_meet:
   entry delayed by the path stretch + holding, SAP iteration to the STA at the threshold).
   On the live write path (app/services/airport_updates.py) a plan not flown yet is left
   pending and flown right after the commit (app/services/pending_plans.py): the STAs do not
   wait for the trajectories.

Windows, plans and whole entries are carried over from the previous version while their
inputs (flight data, library version, the set of stored forecasts, STAs) are unchanged, so an
update only computes the flights it moved. Keys starting with ``_`` are the document's own: reuse
keys, the plan's replay inputs and the time-distance diagram's data; GET .../schedule drops
them.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from typing import Any

import numpy as np
from sqlalchemy import select
from sqlalchemy.orm import Session

from app.deps import AppState
from app.schemas.schedule import AirportIn
from app.services import schedule_store
from app.services.encoding import iso, key, utc
from app.services.flight_plans import PlanSummaries, entry_plan, plan_summaries
from app.services.flight_windows import FlightWindow, WindowMemo, flight_window
from app.services.fuel_advice import advisory_fields
from app.services.planning_inputs import PlanningInputs
from app.store.models import Flight
from planner.scheduling.blocking import BlockingSchedule
from planner.scheduling.live import reschedule
from planner.scheduling.separation import SeparationRules, runway_separation
from planner.units import NM, to_posix

_WINDOWS = "schedule.windows"  # state.caches: {icao: WindowMemo}


def clock() -> float:
    """The current time [POSIX s] (tests and benchmarks replace it to replay a day)."""
    return time.time()


def store_schedule(
    session: Session, icao: str, state: AppState | None = None, now: float | None = None
) -> schedule_store.Stored:
    """Reschedule every stored flight of ``icao``, plans included, and add the new version.

    The demo loader's (``state`` None: no caches, every version kept, the plans flown before
    the version is stored); the live write path is app/services/airport_updates.py, which
    calls :func:`compute_schedule` outside its write transaction. Returns (icao, version,
    document).
    """
    airport = schedule_store.airport_config(session, icao)
    rows = session.execute(
        select(Flight.callsign, Flight.data)
        .where(Flight.airport_icao == icao)
        .order_by(Flight.callsign)
    ).all()
    last = schedule_store.last_document(session, state, icao)
    version, doc = compute_schedule(
        session, state, icao, airport, [(cs, d) for cs, d in rows], last, now, plans_follow=False
    )
    kept = state.settings.schedule_versions_kept if state is not None else None
    return schedule_store.add_version(session, icao, version, doc, kept)


def compute_schedule(
    session: Session,
    state: AppState | None,
    icao: str,
    airport: AirportIn,
    rows: Sequence[tuple[str, dict[str, Any]]],
    last: tuple[int, dict[str, Any]] | None,
    now: float | None = None,
    *,
    plans_follow: bool = True,
) -> tuple[int, dict[str, Any]]:
    """The next version (number, document) of ``icao`` for the flights ``rows``.

    ``rows`` are (callsign, stored record) sorted by callsign, ``last`` the latest version
    (number, document) or None. Each flight's window and plan are carried over from ``last``
    when their inputs (flight data, library version, stored forecasts, STA) are unchanged, so
    an update only computes the flights it touched. ``now`` [POSIX s] is the time the freeze
    horizon counts from: the clock's unless given (a surveillance batch gives its feed's
    time). ``plans_follow``: a plan not flown yet is left pending (app/services/
    pending_plans.py flies it after the commit) instead of being flown here. ``session``
    only reads (library, forecasts).
    """
    before = {e["callsign"]: e for e in last[1].get("sequence", [])} if last is not None else {}
    inputs = PlanningInputs(session, state, airport)
    rules = SeparationRules(airport.separation, gate_spacing=airport.gate_spacing_nm * NM)
    if state is None:
        windows = [flight_window(inputs, airport, cs, data, before.get(cs)) for cs, data in rows]
    else:  # (the caller holds the airport's lock: its memo is this batch's alone)
        memo = state.caches.setdefault(_WINDOWS, {}).setdefault(icao, WindowMemo())
        signature = key(
            airport.model_dump_json(), inputs.library_id, inputs.library_version, inputs.forecasts
        )
        windows = memo.windows(signature, inputs, airport, rows, before)
    now = clock() if now is None else now
    live = reschedule(
        [w.flight for w in windows],
        rules,
        now=now,
        freeze_horizon=airport.freeze_horizon_s,
        previous=_previous_times(before),
        max_path_stretch=airport.max_path_stretch_s,
    )
    summaries = plan_summaries(state) if plans_follow and state is not None else None
    entries = _Entries(inputs, rules, live.result, airport.plan_tolerance_s, summaries)
    entries.max_path_stretch = airport.max_path_stretch_s
    r = live.result
    order = np.lexsort((r.position, r.sta_runway)).tolist() if windows else []
    sequence = [
        entries.entry(
            i, windows[i], str(rows[i][1]["aircraft_type"]), before, rows[i][1].get("feeder_fix")
        )
        for i in order
    ]
    doc = {
        "generated_at": utc(now),
        "freeze_horizon_s": airport.freeze_horizon_s,
        "sequence": sequence,
    }
    return (last[0] + 1) if last is not None else 1, doc


def _previous_times(before: dict[str, dict[str, Any]]) -> dict[str, tuple[float, float, bool]]:
    """{callsign: (sta_gate, sta_runway [POSIX s], frozen)} of the previous version's entries."""
    return {
        cs: (to_posix(iso(e["sta_gate"])), to_posix(iso(e["sta_runway"])), bool(e["frozen"]))
        for cs, e in before.items()
    }


class _Entries:
    """The sequence entries of one new version, from the scheduler's result ``r``."""

    def __init__(
        self,
        inputs: PlanningInputs,
        rules: SeparationRules,
        r: BlockingSchedule,
        tolerance: float,
        summaries: PlanSummaries | None = None,
    ) -> None:
        self.inputs, self.rules, self.r, self.tolerance = inputs, rules, r, tolerance
        self.summaries = summaries  # plans already flown; None: fly the missing ones now
        self._blocks: dict[tuple[str, float], float] = {}  # runway block per (category, gs)
        self.max_path_stretch = 180.0  # s, the airport's (priced window of path stretching)

    def entry(
        self,
        i: int,
        w: FlightWindow,
        aircraft_type: str,
        before: dict[str, dict[str, Any]],
        feeder_fix: str | None = None,
    ) -> dict[str, Any]:
        """Flight ``i``'s entry: the previous version's, as is, if nothing of it changed."""
        f, r = w.flight, self.r
        old = before.get(f.callsign)
        upstream = float(r.path_stretch[i] + r.holding[i])
        planned = entry_plan(
            self.inputs,
            w,
            aircraft_type,
            float(r.sta_gate[i]),
            float(r.sta_runway[i]),
            upstream,
            self.tolerance,
            old,
            self.summaries,
        )
        sig = self._signature(i, w, planned["_plan_key"])
        if old is not None and old.get("_sig") == sig and "fuel_kg" in old:
            if bool(old.get("_plan_pending")) == bool(planned.get("_plan_pending")):
                return old
            return {**{k: v for k, v in old.items() if k != "_plan_pending"}, **planned}
        split = (float(r.speed[i]), float(r.path_stretch[i]), float(r.holding[i]))
        advice = advisory_fields(
            aircraft_type,
            float(r.delay[i]),
            split,
            max_path_stretch_s=self.max_path_stretch,
            feeder_fix=feeder_fix,
        )
        return {**self._times(i, w), **planned, **advice, **self._private(w, sig)}

    def _signature(self, i: int, w: FlightWindow, plan_key: str | None) -> str:
        """Digest of every input and result of the entry (equal: the entry is unchanged)."""
        f, r = w.flight, self.r
        times = (r.sta_gate[i], r.sta_runway[i], r.delay[i], r.speed[i], r.path_stretch[i])
        return key(
            w.key or sorted(w.public.items()),
            w.runway_id,
            int(r.position[i]),
            *(float(x) for x in times),
            float(r.holding[i]),
            bool(r.frozen[i]),
            plan_key,
            f.gate_groundspeed,
            f.final_groundspeed,
            f.wake_category,
            sorted((w.prediction or {}).items()),
        )

    def _times(self, i: int, w: FlightWindow) -> dict[str, Any]:
        """The entry's scheduled times, delay and its absorption, and its window."""
        f, r = w.flight, self.r
        return {
            "callsign": f.callsign,
            "runway": w.runway_id,
            "position": int(r.position[i]),
            "eta_gate": utc(f.eta_gate),
            "sta_gate": utc(r.sta_gate[i]),
            "eta_runway": utc(f.eta_runway),
            "sta_runway": utc(r.sta_runway[i]),
            "delay_s": float(r.delay[i]),
            "absorption": {
                "speed_s": float(r.speed[i]),
                "path_stretch_s": float(r.path_stretch[i]),
                "holding_s": float(r.holding[i]),
            },
            "frozen": bool(r.frozen[i]),
            "eta_window": w.public,
            "prediction": w.prediction,
        }

    def _private(self, w: FlightWindow, sig: str) -> dict[str, Any]:
        """What the next version reuses and what the time-distance diagram draws."""
        f = w.flight
        return {
            # for reuse by the next version
            "_sig": sig,
            "_window_key": w.key,
            "_window": (
                None
                if w.planned is None
                else {
                    **w.planned.to_json(),
                    "grib_id": w.grib_id,
                    "wind_source": w.public["wind_source"],
                }
            ),
            # for the time-distance diagram
            "_eta_feeder_s": f.eta_feeder,
            "_feeder_distance_m": f.feeder_distance,
            "_gate_distance_m": f.gate_distance,
            "_block_gate_s": self.rules.gate_spacing / f.gate_groundspeed,
            "_block_runway_s": self._runway_block(f.wake_category, f.final_groundspeed),
        }

    def _runway_block(self, category: str, groundspeed: float) -> float:
        """Runway separation behind a flight of the same category and speed [s]."""
        bk = (category, groundspeed)
        if bk not in self._blocks:
            s = runway_separation([category] * 2, self.rules, [groundspeed] * 2)
            self._blocks[bk] = float(s[0, 1])
        return self._blocks[bk]
