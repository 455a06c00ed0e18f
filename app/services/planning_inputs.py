"""What planning an airport's flights needs, read once per reschedule: library and forecasts."""

from __future__ import annotations

import numpy as np
from sqlalchemy import select
from sqlalchemy.orm import Session

from app.deps import AppState
from app.errors import NotFound, Unprocessable
from app.schemas.schedule import AirportIn
from app.services import path_library_store, weather_store
from app.services.encoding import key
from app.store.blobs import get_blob
from app.store.models import GribFile, PathLibraryRow
from planner.paths import ApproachPath, PathLibrary
from planner.plan import field_elevation
from planner.scheduling.live import PathTie, tie_to_path
from planner.wind import CALM, WindProvider
from radar_analysis.library_io import library_from_dict


class PlanningInputs:
    """The airport's path library, the stored forecasts and their decoded fields.

    The library comes from ``path_library_store`` (store and parse cache), forecasts and
    decoded fields from ``weather_store`` (``state`` None: the demo loader, parsed directly).
    ``library`` is None when the airport has none (or it is gone); ``note`` then says why.
    """

    def __init__(self, session: Session, state: AppState | None, airport: AirportIn) -> None:
        self.session, self.state = session, state
        self.library: PathLibrary | None = None
        self.library_id = airport.path_library_id
        self.library_version = ""
        self.note: str | None = None
        self.elevation = 0.0  # of the library's airport [m]
        self.airport_icao: str | None = None  # the library's airport (where finals head)
        self._fingerprint: str | None = None
        self._fields: dict[str, WindProvider] = {}
        self._ties: dict[tuple[str | None, tuple[float, float] | None], PathTie | None] = {}
        if self.library_id is None:
            self.note = "the airport has no path_library_id"
            return
        updated = session.scalar(
            select(PathLibraryRow.updated_at).where(PathLibraryRow.id == self.library_id)
        )
        if updated is None:
            self.note = f"path library {self.library_id} not found"
            return
        self.library_version = updated.isoformat()
        self.library = self._load_library(self.library_id)
        self.elevation = field_elevation(self.library.airport_icao)
        self.airport_icao = self.library.airport_icao

    def _load_library(self, library_id: str) -> PathLibrary:
        if self.state is not None:
            return path_library_store.load_library(self.session, self.state, library_id)
        row = self.session.get(PathLibraryRow, library_id)
        assert row is not None
        return library_from_dict(row.document)

    def tie(self, path_id: str | None, point: tuple[float, float] | None) -> PathTie | None:
        """live.tie_to_path, once per (path_id, point): flights share a few feeder fixes."""
        assert self.library is not None
        k = (path_id, point)
        if k not in self._ties:
            self._ties[k] = tie_to_path(self.library, path_id=path_id, point=point)
        return self._ties[k]

    @property
    def forecasts(self) -> str:
        """Fingerprint of the stored forecasts (any upload or delete changes it)."""
        if self._fingerprint is None:
            ids = self.session.scalars(select(GribFile.id).order_by(GribFile.id)).all()
            self._fingerprint = key(*ids)
        return self._fingerprint

    def covering(self, path: ApproachPath, t0: float, t1: float) -> GribFile | None:
        """The newest stored forecast covering the path from ``t0`` to ``t1`` [POSIX s]."""
        lat = np.array([w.lat for w in path.waypoints])
        lon = np.array([w.lon for w in path.waypoints])
        try:
            return weather_store.latest_covering(self.session, lat, lon, np.array([t0, t1]))
        except Unprocessable:
            return None

    def wind(self, grib_id: str | None) -> WindProvider:
        """The decoded field of ``grib_id`` (calm air for None)."""
        if grib_id is None:
            return CALM
        field = self._fields.get(grib_id)
        if field is None:
            field = self._decode(grib_id)
            self._fields[grib_id] = field
        return field

    def _decode(self, grib_id: str) -> WindProvider:
        row = self.session.get(GribFile, grib_id)
        if row is None:
            raise NotFound(f"no GRIB file {grib_id}")
        if self.state is not None:
            return weather_store.wind_field(self.session, self.state, row)
        data = get_blob(self.session, row.sha256)
        if data is None:
            raise NotFound(f"the content of GRIB file {grib_id} is missing")
        return weather_store.decode(data)
