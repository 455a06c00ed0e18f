"""Response models of the timeline page's read endpoint (flights' latest known positions)."""

from __future__ import annotations

from typing import Literal

from pydantic import AwareDatetime, BaseModel, Field


class FlightPosition(BaseModel):
    """Where a flight of the airport was last known to be."""

    callsign: str
    lat_deg: float
    lon_deg: float
    time: AwareDatetime = Field(description="When it was there")
    altitude_ft: float | None = None
    groundspeed_kt: float | None = None
    track_deg: float | None = None
    source: Literal["surveillance", "flight_record", "feeder_fix", "path_entry"] = Field(
        description="surveillance: the latest position report; flight_record: the `position` "
        "of its PUT; feeder_fix: its feeder fix at `eta_feeder`; path_entry: the first "
        "waypoint of its `path_id` at `eta_feeder`"
    )


class PositionList(BaseModel):
    """The latest known position of every flight of an airport that has one."""

    airport_icao: str
    items: list[FlightPosition]

    model_config = {
        "json_schema_extra": {
            "examples": [
                {
                    "airport_icao": "ESGG",
                    "items": [
                        {
                            "callsign": "DEMO06",
                            "lat_deg": 58.3,
                            "lon_deg": 13.28,
                            "time": "2019-04-10T08:03:30Z",
                            "altitude_ft": None,
                            "groundspeed_kt": None,
                            "track_deg": None,
                            "source": "flight_record",
                        }
                    ],
                }
            ]
        }
    }
