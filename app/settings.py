"""Service settings, from the environment with the ``AMAN_`` prefix (DESIGN.md §4).

Read through :func:`get_settings` (cached), never at import time, so tests and the CLI can set
the environment first.
"""

from __future__ import annotations

from enum import StrEnum
from functools import lru_cache
from pathlib import Path

from pydantic import Field, field_validator
from pydantic_settings import BaseSettings, SettingsConfigDict


class Role(StrEnum):
    """Roles of API keys, in increasing privilege."""

    viewer = "viewer"
    planner = "planner"
    admin = "admin"


ROLE_RANK = {Role.viewer: 0, Role.planner: 1, Role.admin: 2}


class Settings(BaseSettings):
    """All service settings. Every field maps to an ``AMAN_<NAME>`` environment variable."""

    model_config = SettingsConfigDict(env_prefix="AMAN_", extra="ignore")

    database_url: str = Field(
        default="",
        description="SQLAlchemy URL; empty means a SQLite file under data_dir (aman.db).",
    )
    data_dir: Path = Field(default=Path("./var"), description="Working directory for files.")
    track_store_dir: Path | None = Field(
        default=None,
        description="Root of the track store (Parquet files by airport and UTC day); empty "
        "means data_dir/tracks. Replicas must share it (one volume, mounted at the same path).",
    )
    api_keys: dict[str, Role] = Field(
        default_factory=dict,
        description='JSON object mapping each bearer key to its role, e.g. {"k1": "planner"}.',
    )
    max_upload_mb: float = Field(default=100.0, gt=0, description="Largest accepted body [MB].")
    load_demo: bool = Field(default=False, description="Load app/demo/ when the DB is empty.")
    demo_traffic: bool = Field(
        default=False,
        description="With the demo: feed the real ESGG morning traffic through surveillance "
        "(app/services/demo_traffic.py), so /timeline/ESGG opens on a real sequence.",
    )
    read_requires_key: bool = Field(default=False, description="GETs under /v1 need a key too.")
    job_workers: int = Field(default=1, ge=0, description="Processes for jobs (0 = in-thread).")
    job_stale_s: float = Field(
        default=60.0,
        gt=0,
        description="The lease on a running job [s]: its replica renews it every quarter of "
        "this; a job whose lease ran out (its replica died) is queued again for any replica.",
    )
    job_max_attempts: int = Field(
        default=3,
        ge=1,
        le=100,
        description="Attempts a job gets when its replica dies under it; then it fails.",
    )
    job_stop_grace_s: float = Field(
        default=3.0,
        gt=0,
        le=60,
        description="On a graceful stop, time a running job's worker gets after SIGTERM before "
        "SIGKILL [s]; its job goes back to the queue and runs again at the next start.",
    )
    shutdown_timeout_s: float = Field(
        default=5.0,
        gt=0,
        le=600,
        description="On SIGTERM, time open requests get to finish before the server stops "
        "[s] (with job_stop_grace_s, within the 10 s that docker stop and process managers "
        "allow).",
    )
    log_level: str = Field(default="INFO")
    express_lanes: bool = Field(
        default=True,
        description="Answer the plain case of the hottest operations (100-point wind queries) "
        "ahead of the framework's request handling (app/express.py): the same answers, a "
        "fraction of the CPU. false: every request takes the general path.",
    )
    telemetry: bool = Field(
        default=False,
        description="FastAPI's native OpenTelemetry (request spans, metrics, logs) through the "
        "global providers that an OpenTelemetry SDK configured in the process sets. Off by "
        "default: without such a provider it records nothing, yet checks for one on every "
        "request (11 us, a twentieth of a /healthz answer).",
    )
    weather_cache_mb: float = Field(default=512.0, gt=0, description="Decoded-field cache [MB].")
    surveillance_predictions_per_batch: int = Field(
        default=16,
        ge=1,
        le=10000,
        description="Flights whose path and ETA a surveillance batch predicts again at most "
        "(those due longest first); the others keep their ETA until a later batch. 16 is about "
        "200 ms on one core of the development machine (13 ms each with a 6-path library) and "
        "re-predicts 50 flights reported every 5 s within the 30 s they are due.",
    )
    schedule_versions_kept: int = Field(
        default=500, ge=1, description="Schedule versions kept per airport (older are deleted)."
    )
    dask_scheduler: str | None = Field(
        default=None,
        description="Dask scheduler address (tcp://host:8786) for path-library builds above "
        "radar_analysis.scale's exact_max arrivals per runway; unset: a LocalCluster on this "
        "machine, started by the job that needs it.",
    )

    @field_validator("api_keys", mode="before")
    @classmethod
    def _no_empty_keys(cls, v: object) -> object:
        if isinstance(v, dict) and any(not str(k).strip() for k in v):
            raise ValueError("AMAN_API_KEYS contains an empty key")
        return v

    @property
    def effective_database_url(self) -> str:
        """The database URL, defaulting to a SQLite file in ``data_dir``."""
        if self.database_url:
            return self.database_url
        return f"sqlite:///{(self.data_dir / 'aman.db').resolve()}"

    @property
    def effective_track_store_dir(self) -> Path:
        """The track store's root, defaulting to ``data_dir/tracks`` (absolute)."""
        return (self.track_store_dir or self.data_dir / "tracks").resolve()

    def keys(self) -> dict[str, Role]:
        """Bearer keys and their roles."""
        return dict(self.api_keys)


@lru_cache(maxsize=1)
def get_settings() -> Settings:
    """The process settings (cached; ``get_settings.cache_clear()`` re-reads the environment)."""
    return Settings()
