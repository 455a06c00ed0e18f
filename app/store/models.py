"""Database tables. Documents (path libraries, airport configs, schedules) are JSON columns:
their schema lives in the pydantic models of ``app.schemas`` and the library dataclasses."""

from __future__ import annotations

import uuid
from datetime import UTC, datetime
from typing import Any

from sqlalchemy import (
    JSON,
    Float,
    ForeignKey,
    Index,
    Integer,
    LargeBinary,
    String,
    Text,
    UniqueConstraint,
)
from sqlalchemy.dialects.postgresql import JSONB
from sqlalchemy.engine import Dialect
from sqlalchemy.orm import DeclarativeBase, Mapped, mapped_column
from sqlalchemy.types import DateTime as _DateTime
from sqlalchemy.types import TypeDecorator

JsonType = JSON().with_variant(JSONB(), "postgresql")


class DateTime(TypeDecorator[datetime]):
    """Timezone-aware UTC datetimes on every backend (SQLite stores them naive)."""

    impl = _DateTime
    cache_ok = True

    def __init__(self, timezone: bool = True) -> None:
        super().__init__(timezone=True)

    def process_bind_param(self, value: datetime | None, dialect: Dialect) -> datetime | None:
        if value is None:
            return None
        if value.tzinfo is None:
            raise ValueError("naive datetime: store timezone-aware UTC")
        return value.astimezone(UTC)

    def process_result_value(self, value: datetime | None, dialect: Dialect) -> datetime | None:
        if value is None:
            return None
        return value.replace(tzinfo=UTC) if value.tzinfo is None else value.astimezone(UTC)


def utcnow() -> datetime:
    """Now, timezone-aware UTC."""
    return datetime.now(UTC)


def new_id() -> str:
    """A fresh opaque id (32 hex characters)."""
    return uuid.uuid4().hex


class Base(DeclarativeBase):
    """Declarative base of every table."""


class Blob(Base):
    """Binary inputs (GRIB, track files) stored once, addressed by their sha256."""

    __tablename__ = "blobs"
    sha256: Mapped[str] = mapped_column(String(64), primary_key=True)
    size: Mapped[int] = mapped_column(Integer)
    data: Mapped[bytes] = mapped_column(LargeBinary)
    created_at: Mapped[datetime] = mapped_column(DateTime(timezone=True), default=utcnow)


class GribFile(Base):
    """An accepted weather file and its decoded metadata."""

    __tablename__ = "grib_files"
    id: Mapped[str] = mapped_column(String(64), primary_key=True, default=new_id)
    sha256: Mapped[str] = mapped_column(ForeignKey("blobs.sha256"), unique=True)
    filename: Mapped[str] = mapped_column(String(255))
    meta: Mapped[dict[str, Any]] = mapped_column(JsonType)
    time_start: Mapped[datetime | None] = mapped_column(DateTime(timezone=True))
    time_end: Mapped[datetime | None] = mapped_column(DateTime(timezone=True))
    created_at: Mapped[datetime] = mapped_column(DateTime(timezone=True), default=utcnow)


class TrackSet(Base):
    """An accepted file of surveillance tracks and its ingestion report."""

    __tablename__ = "track_sets"
    id: Mapped[str] = mapped_column(String(64), primary_key=True, default=new_id)
    sha256: Mapped[str] = mapped_column(ForeignKey("blobs.sha256"))
    filename: Mapped[str] = mapped_column(String(255))
    # Ingestion options (e.g. a column-mapping preset) are part of identity: the same bytes
    # read with another preset are another track set.
    options_key: Mapped[str] = mapped_column(String(255), default="")
    meta: Mapped[dict[str, Any]] = mapped_column(JsonType)
    created_at: Mapped[datetime] = mapped_column(DateTime(timezone=True), default=utcnow)
    __table_args__ = (UniqueConstraint("sha256", "options_key", name="uq_track_sets_content"),)


class PathLibraryRow(Base):
    """A path library (learnt by a job or PUT by hand) as a JSON document in SI units."""

    __tablename__ = "path_libraries"
    id: Mapped[str] = mapped_column(String(64), primary_key=True, default=new_id)
    airport_icao: Mapped[str] = mapped_column(String(4), index=True)
    runway: Mapped[str | None] = mapped_column(String(8))
    document: Mapped[dict[str, Any]] = mapped_column(JsonType)
    source_job_id: Mapped[str | None] = mapped_column(String(64))
    created_at: Mapped[datetime] = mapped_column(DateTime(timezone=True), default=utcnow)
    updated_at: Mapped[datetime] = mapped_column(
        DateTime(timezone=True), default=utcnow, onupdate=utcnow
    )


class Job(Base):
    """Long work executed outside the request (clustering, batch planning).

    Queued jobs have no owner; a replica's worker claims one (app/job_queue.py), recording
    itself as ``owner`` and counting the attempt; ``heartbeat_at`` is its lease.
    """

    __tablename__ = "jobs"
    id: Mapped[str] = mapped_column(String(64), primary_key=True, default=new_id)
    kind: Mapped[str] = mapped_column(String(64), index=True)
    status: Mapped[str] = mapped_column(String(16), index=True, default="queued")
    progress: Mapped[float] = mapped_column(Float, default=0.0)
    params: Mapped[dict[str, Any]] = mapped_column(JsonType, default=dict)
    result: Mapped[dict[str, Any] | None] = mapped_column(JsonType)
    error: Mapped[str | None] = mapped_column(Text)
    owner: Mapped[str | None] = mapped_column(String(128))
    attempts: Mapped[int] = mapped_column(Integer, default=0, server_default="0")
    created_at: Mapped[datetime] = mapped_column(DateTime(timezone=True), default=utcnow)
    started_at: Mapped[datetime | None] = mapped_column(DateTime(timezone=True))
    finished_at: Mapped[datetime | None] = mapped_column(DateTime(timezone=True))
    heartbeat_at: Mapped[datetime | None] = mapped_column(DateTime(timezone=True))
    __table_args__ = (Index("ix_jobs_status_created_at", "status", "created_at"),)


class Airport(Base):
    """An airport's configuration: runways, gates, feeder fixes, separation, path library."""

    __tablename__ = "airports"
    icao: Mapped[str] = mapped_column(String(4), primary_key=True)
    config: Mapped[dict[str, Any]] = mapped_column(JsonType)
    updated_at: Mapped[datetime] = mapped_column(
        DateTime(timezone=True), default=utcnow, onupdate=utcnow
    )


class Flight(Base):
    """A flight registered with the live schedule of an airport."""

    __tablename__ = "flights"
    callsign: Mapped[str] = mapped_column(String(16), primary_key=True)
    airport_icao: Mapped[str] = mapped_column(String(4), index=True)
    data: Mapped[dict[str, Any]] = mapped_column(JsonType)
    updated_at: Mapped[datetime] = mapped_column(
        DateTime(timezone=True), default=utcnow, onupdate=utcnow
    )


class ScheduleVersion(Base):
    """One computed schedule of an airport; every change to its flights stores a new version."""

    __tablename__ = "schedule_versions"
    id: Mapped[int] = mapped_column(Integer, primary_key=True, autoincrement=True)
    airport_icao: Mapped[str] = mapped_column(String(4), index=True)
    version: Mapped[int] = mapped_column(Integer)
    document: Mapped[dict[str, Any]] = mapped_column(JsonType)
    generated_at: Mapped[datetime] = mapped_column(DateTime(timezone=True), default=utcnow)
    __table_args__ = (UniqueConstraint("airport_icao", "version", name="uq_schedule_version"),)


class LiveTrackPoint(Base):
    """One accepted surveillance report of a flight near an airport (its live track).

    SI with the unit in the column name; ``time_s`` is POSIX seconds. ``(airport, callsign,
    time)`` is unique: a report is never stored twice.
    """

    __tablename__ = "live_track_points"
    id: Mapped[int] = mapped_column(Integer, primary_key=True, autoincrement=True)
    airport_icao: Mapped[str] = mapped_column(String(4))
    callsign: Mapped[str] = mapped_column(String(16))
    icao24: Mapped[str | None] = mapped_column(String(6))
    time_s: Mapped[float] = mapped_column(Float)
    lat_deg: Mapped[float] = mapped_column(Float)
    lon_deg: Mapped[float] = mapped_column(Float)
    altitude_m: Mapped[float] = mapped_column(Float)
    groundspeed_m_s: Mapped[float | None] = mapped_column(Float)
    track_deg: Mapped[float | None] = mapped_column(Float)
    aircraft_type: Mapped[str | None] = mapped_column(String(4))
    __table_args__ = (
        UniqueConstraint("airport_icao", "callsign", "time_s", name="uq_live_track_point"),
        Index("ix_live_track_points_airport_time", "airport_icao", "time_s"),
        Index("ix_live_track_points_airport_id", "airport_icao", "id"),
    )
