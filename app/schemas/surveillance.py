"""Request/response models of live surveillance (``POST /v1/airports/{icao}/surveillance``)."""

from __future__ import annotations

from datetime import UTC, datetime
from typing import Annotated

import numpy as np
from pydantic import AwareDatetime, BaseModel, Field, field_validator

from app.schemas.ids import Callsign
from app.schemas.limits import MAX_REPORTS, MaxItems
from planner.surveillance import Reports
from planner.units import FT, KT, to_posix

_EPOCH = datetime(1970, 1, 1, tzinfo=UTC)
_END = datetime(2200, 1, 1, tzinfo=UTC)


class PositionReport(BaseModel):
    """One position report of an aircraft, as an ASTERIX / ADS-B feed adapter sends it."""

    callsign: Callsign
    icao24: str | None = Field(
        None,
        pattern=r"^[0-9a-fA-F]{6}$",
        description="24-bit ICAO address, hex (null when the feed has none)",
    )
    time: AwareDatetime = Field(description="Time of the position (ISO-8601 UTC)")
    lat_deg: float = Field(ge=-90, le=90)
    lon_deg: float = Field(ge=-180, le=180)
    altitude_ft: float = Field(ge=-1500, le=60000, description="Pressure altitude [ft]")
    groundspeed_kt: float | None = Field(None, ge=0, le=800, description="Ground speed [kt]")
    track_deg: float | None = Field(None, ge=0, le=360, description="True track [deg]")
    aircraft_type: str | None = Field(
        None, pattern=r"^[A-Z0-9]{2,4}$", description="ICAO type designator (e.g. A320)"
    )

    @field_validator("icao24", mode="before")
    @classmethod
    def _blank_is_none(cls, v: object) -> object:
        # feeds without the address (the ESGG data set) send an empty string
        return None if isinstance(v, str) and not v.strip() else v

    @field_validator("time")
    @classmethod
    def _plausible(cls, v: datetime) -> datetime:
        if not _EPOCH <= v < _END:
            raise ValueError("time must lie in 1970 .. 2200")
        return v


class SurveillanceIn(BaseModel):
    """A batch of position reports for one airport."""

    reports: Annotated[list[PositionReport], MaxItems(MAX_REPORTS, "reports")] = Field(min_length=1)

    model_config = {
        "json_schema_extra": {
            "examples": [
                {
                    "reports": [
                        {
                            "callsign": "SAS123",
                            "icao24": "4ca7b5",
                            "time": "2019-04-10T07:50:00Z",
                            "lat_deg": 57.95,
                            "lon_deg": 11.62,
                            "altitude_ft": 14000,
                            "groundspeed_kt": 320,
                            "track_deg": 120,
                            "aircraft_type": "A320",
                        }
                    ]
                }
            ]
        }
    }

    def to_domain(self) -> Reports:
        """The batch as arrays in SI (missing speed/track: NaN)."""
        rs = self.reports
        nan = float("nan")
        return Reports(
            callsign=np.array([r.callsign for r in rs], dtype=np.str_),
            time=np.array([to_posix(r.time) for r in rs]),
            lat=np.array([r.lat_deg for r in rs]),
            lon=np.array([r.lon_deg for r in rs]),
            altitude=np.array([r.altitude_ft for r in rs]) * FT,
            groundspeed=np.array(
                [nan if r.groundspeed_kt is None else r.groundspeed_kt for r in rs]
            )
            * KT,
            track=np.array([nan if r.track_deg is None else r.track_deg % 360.0 for r in rs]),
        )


class DroppedCounts(BaseModel):
    """Reports not taken, by reason."""

    future: int = Field(description="Time more than 60 s ahead of the server's clock")
    outside_radius: int = Field(description="Farther than the airport's surveillance radius")
    out_of_order: int = Field(description="Older than the flight's newest report")
    duplicate: int = Field(description="Same time as a report of the flight already taken")
    impossible_jump: int = Field(
        description="A ground speed or climb/descent rate no aircraft has since its previous report"
    )


class RemovedFlight(BaseModel):
    """A flight the batch took out of the schedule."""

    callsign: str
    reason: str = Field(
        description="landed (low over a threshold, or slow on the ground), left (outside the "
        "radius, or flying away), or lost (no report for the airport's track_timeout_s)"
    )


class SurveillanceOut(BaseModel):
    """What the batch changed."""

    airport_icao: str
    received: int = Field(description="Reports in the batch")
    accepted: int = Field(description="Reports appended to the flights' live tracks")
    dropped: DroppedCounts
    created: list[str] = Field(description="Inbound flights that joined the schedule")
    updated: list[str] = Field(description="Scheduled flights whose position was updated")
    removed: list[RemovedFlight]
    matched: int = Field(description="Flights whose path, runway and ETA were predicted again")
    feed_time: AwareDatetime | None = Field(
        None, description="Newest report time taken: the schedule's 'now' for the freeze horizon"
    )
    version: int | None = Field(
        description="The schedule version after the batch (a new one when flights changed)"
    )
    schedule_changed: bool
