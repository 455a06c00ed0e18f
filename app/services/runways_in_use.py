"""The runways of an airport: their ends (registry default) and the ones in use."""

from __future__ import annotations

import re

import numpy as np
from sqlalchemy.orm import Session

from app.deps import AppState
from app.errors import NotFound, Unprocessable
from app.schemas.ids import RUNWAY_PATTERN
from app.schemas.references import check_airport_references
from app.schemas.schedule import (
    AirportIn,
    RunwayConfig,
    RunwaysInUseIn,
    RunwaysInUseOut,
    unknown_runway,
)
from app.services import schedule_store
from app.services.airport_updates import Change, Context, Draft, apply_airport_update
from planner.aerodromes import runway_ends
from planner.units import FT, to_posix


def set_runways_in_use(state: AppState, icao: str, body: RunwaysInUseIn) -> RunwaysInUseOut:
    """Store the runways in use (422 naming an unknown one) and commit a new schedule version.

    Flights without a runway of their own go to the first runway in use; surveillance-tracked
    flights are matched again against the paths of these runways at their next report.
    """
    code = icao.upper()
    out = apply_airport_update(state, _SetRunwaysInUse(code, body))
    version = out.versions.get(code)
    assert version is not None
    return RunwaysInUseOut(airport_icao=code, runways_in_use=out.result, version=version)


class _SetRunwaysInUse(Change):
    def __init__(self, code: str, body: RunwaysInUseIn) -> None:
        self.airports, self.code, self.body = frozenset({code}), code, body
        self.alone = body.time is not None  # its own "now"

    def apply(self, ctx: Context, draft: Draft) -> list[str]:
        ad = draft.airport(self.code)
        if ad.config is None:
            raise NotFound(f"no airport {self.code}", loc=("path", "icao"))
        config = AirportIn.model_validate(ad.config)
        unknown_runway(config.runways, self.body.runways, ("body", "runways"))
        wanted = list(dict.fromkeys(self.body.runways))  # each once, in the order given
        ad.config = {**ad.config, "runways_in_use": wanted}
        ad.config_changed = ad.changed = True
        if self.body.time is not None:
            ad.now = to_posix(self.body.time)
        return wanted


def runways_in_use(session: Session, icao: str) -> RunwaysInUseOut:
    """The runways in use (every runway when none was set) and the latest schedule version."""
    code = icao.upper()
    config = schedule_store.airport_config(session, code)
    last = schedule_store.last_version(session, code)
    return RunwaysInUseOut(
        airport_icao=code,
        runways_in_use=[r.id for r in config.runways_active()],
        version=0 if last is None else last.version,
    )


def with_registry_runways(icao: str, body: AirportIn) -> AirportIn:
    """The configuration with its runways: as given, else the registry's runway ends of
    ``icao`` (planner.aerodromes: OurAirports), 422 when the registry has none.

    The gate distance is the default of :class:`RunwayConfig`; the runways in use are checked
    against the runways filled in.
    """
    if body.runways:
        return body
    ends = [e for e in runway_ends(icao.upper()) if re.fullmatch(RUNWAY_PATTERN, e.ident)]
    if not ends:
        raise Unprocessable(
            f"the registry has no runway of {icao.upper()}: give runways",
            loc=("body", "runways"),
        )
    runways = [
        RunwayConfig(
            id=e.ident,
            threshold_lat_deg=e.lat,
            threshold_lon_deg=e.lon,
            heading_deg=float(np.degrees(e.heading)) % 360.0,
            elevation_ft=None if not np.isfinite(e.elevation) else e.elevation / FT,
        )
        for e in ends
    ]
    filled = body.model_copy(update={"runways": runways})
    check_airport_references(filled)  # runways in use, feeder fixes' runways: among these
    return filled
