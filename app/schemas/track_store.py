"""Schemas of the track store (months of tracks by UTC day): ingestion answers, per-day reports,
and the day range a path-library build reads. Days are ISO dates (UTC), instants ISO-8601 UTC,
durations ``*_s``."""

from __future__ import annotations

import math
from datetime import date, datetime

from pydantic import BaseModel, Field, model_validator

from planner.units import from_posix
from radar_analysis.store_ingest import IngestResult
from radar_analysis.track_store import DayReport

#: The longest day range one library build reads (two years: a year of tracks plus margin).
MAX_RANGE_DAYS = 731


class TrackStoreRange(BaseModel):
    """UTC days ``from_day`` .. ``to_day`` (inclusive) of the airport's track store."""

    from_day: date = Field(description="First UTC day (ISO date, e.g. 2022-07-08)")
    to_day: date = Field(description="Last UTC day, inclusive (ISO date)")

    @model_validator(mode="after")
    def _ordered(self) -> TrackStoreRange:
        if self.to_day < self.from_day:
            raise ValueError("to_day is before from_day")
        if (self.to_day - self.from_day).days + 1 > MAX_RANGE_DAYS:
            raise ValueError(f"the range spans more than {MAX_RANGE_DAYS} days")
        return self


class DayReportOut(BaseModel):
    """One stored UTC day: what it holds and what ingestion dropped for it."""

    day: date = Field(description="The UTC day (ISO date)")
    n_rows: int = Field(description="Rows read with a time on this day")
    n_points: int = Field(description="Points stored with the day's flights")
    n_flights: int = Field(
        description="Flights (a flight key split at time gaps longer than max_gap_s), each on "
        "the day of its last point, so one landing after midnight keeps the evening's points"
    )
    n_duplicates_dropped: int = Field(description="Rows with a flight and time already stored")
    n_impossible_dropped: int = Field(
        description="Rows outside the possible ranges (lat/lon, altitude -1,500..60,000 ft, "
        "ground speed 0..800 kt, missing position)"
    )
    start: datetime | None = Field(description="First stored point (UTC); null: no point")
    end: datetime | None = Field(description="Last stored point (UTC); null: no point")
    sources: list[str] = Field(description="Files read into this day")
    track_end: str | None = Field(description="Where the files' tracks end (runway / final)")
    airport_icao: str | None
    n_arrivals: int | None = Field(
        description="Flights landing on a runway of the airport (within 60 NM)"
    )
    excluded_by_reason: dict[str, int] = Field(
        description="The other flights by reason (other_airport, stops_short, departure, "
        "overflight, too_short, go_around, too_few_points); with n_arrivals they add up to "
        "n_flights"
    )
    runways: dict[str, int] = Field(description="Arrivals per landing runway")
    max_gap_s: float = Field(description="Time gap that splits a flight key into flights [s]")
    ingested_at: datetime = Field(description="When the day was last written (UTC)")

    @classmethod
    def from_domain(cls, r: DayReport) -> DayReportOut:
        """Serialise a day report (POSIX instants to UTC datetimes)."""

        def instant(t: float) -> datetime | None:
            return from_posix(t) if math.isfinite(t) else None

        return cls(
            day=r.day,
            n_rows=r.n_rows,
            n_points=r.n_points,
            n_flights=r.n_flights,
            n_duplicates_dropped=r.n_duplicates_dropped,
            n_impossible_dropped=r.n_impossible_dropped,
            start=instant(r.start),
            end=instant(r.end),
            sources=list(r.sources),
            track_end=r.track_end,
            airport_icao=r.airport_icao,
            n_arrivals=r.n_arrivals,
            excluded_by_reason=dict(r.excluded_by_reason),
            runways=dict(r.runways),
            max_gap_s=r.max_gap,
            ingested_at=from_posix(r.ingested_at),
        )


class TrackDayList(BaseModel):
    """Stored days, oldest first."""

    items: list[DayReportOut]


class TrackStoreIngestOut(BaseModel):
    """An ingest run: the days it wrote (durable when this answer is sent) and its totals."""

    airport_icao: str
    days: list[DayReportOut] = Field(
        description="Days written: those the file touched and stored neighbours re-joined"
    )
    n_rows: int = Field(description="Rows read")
    n_points: int = Field(description="Valid points read")
    n_batches: int = Field(description="Batches the file was read in (never all at once)")
    n_undated_dropped: int = Field(description="Rows without a usable time (in no day)")

    model_config = {
        "json_schema_extra": {
            "examples": [
                {
                    "airport_icao": "EIDW",
                    "days": [],
                    "n_rows": 43689,
                    "n_points": 43689,
                    "n_batches": 1,
                    "n_undated_dropped": 0,
                }
            ]
        }
    }

    @classmethod
    def from_domain(cls, icao: str, res: IngestResult) -> TrackStoreIngestOut:
        """Serialise an ingest result."""
        return cls(
            airport_icao=icao,
            days=[DayReportOut.from_domain(r) for r in res.days],
            n_rows=res.n_rows,
            n_points=res.n_points,
            n_batches=res.n_batches,
            n_undated_dropped=res.n_undated_dropped,
        )
