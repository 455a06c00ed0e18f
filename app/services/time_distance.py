"""The time-distance diagram of an airport's latest schedule version (SVG or PNG)."""

from __future__ import annotations

from typing import Any

from sqlalchemy.orm import Session

from app.services import schedule_store
from app.services.encoding import iso
from planner.scheduling.diagram import DiagramFlight, render
from planner.units import from_posix, to_posix


def time_distance(session: Session, icao: str, fmt: str) -> bytes:
    """The diagram (``fmt`` "svg" or "png"): one line per flight, blocked intervals shaded.

    404 for an unknown airport or one without a schedule yet.
    """
    last = schedule_store.latest_version(session, icao)
    entries = [_diagram_flight(e) for e in last.document["sequence"]]
    t0 = min((f.t_feeder - f.absorbed for f in entries), default=0.0)
    title = f"{last.airport_icao} schedule v{last.version}"
    if entries:
        title += f", t0 = {from_posix(t0).strftime('%Y-%m-%d %H:%M:%SZ')}"
    return render(entries, fmt=fmt, title=title, t0=t0)


def _diagram_flight(e: dict[str, Any]) -> DiagramFlight:
    """A sequence entry as the diagram draws it (from the entry's ``_`` keys)."""
    absorbed = e["absorption"]["path_stretch_s"] + e["absorption"]["holding_s"]
    return DiagramFlight(
        callsign=e["callsign"],
        t_feeder=e["_eta_feeder_s"] + absorbed,
        absorbed=absorbed,
        t_gate=to_posix(iso(e["sta_gate"])),
        t_runway=to_posix(iso(e["sta_runway"])),
        feeder_distance=e["_feeder_distance_m"],
        gate_distance=e["_gate_distance_m"],
        block_gate=e["_block_gate_s"],
        block_runway=e["_block_runway_s"],
        frozen=e["frozen"],
    )
