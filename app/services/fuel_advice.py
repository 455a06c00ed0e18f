"""Fuel-priced absorption advisories for schedule entries (planner.fuel.absorption).

Called by the live schedule for each entry: the flight's delay and the scheduler's split
(speed, path stretch, holding) go in, the entry's ``advisory`` and ``fuel_kg`` come out. The
fuel curves are cached per aircraft type and setting in the library, so a new schedule
version only prices the flights (about a millisecond each).
"""

from __future__ import annotations

from typing import Any

from app.schemas.fuel import AdvisoryOut
from planner.errors import PlannerError
from planner.fuel.absorption import ArrivalSetting, advise


def advisory_fields(
    aircraft_type: str,
    delay_s: float,
    split_s: tuple[float, float, float],
    *,
    max_path_stretch_s: float,
    feeder_fix: str | None = None,
) -> dict[str, Any]:
    """``{"advisory": ..., "fuel_kg": ...}`` of one entry (both None if it cannot be priced:
    a type openap does not know)."""
    try:
        a = advise(
            aircraft_type,
            max(float(delay_s), 0.0),
            split_s,
            ArrivalSetting(path_stretch_window=float(max_path_stretch_s)),
        )
    except PlannerError:
        return {"advisory": None, "fuel_kg": None}
    out = AdvisoryOut.from_domain(a, feeder_fix)
    return {"advisory": out.model_dump(mode="json"), "fuel_kg": out.fuel_kg}
