"""Named fixes to snap path waypoints to: openap's worldwide fix file or a procedure file."""

from __future__ import annotations

import json
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np
from numpy.typing import NDArray
from openap import nav

from radar_analysis.prepare import LocalProjection

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class FixTable:
    """Named points: ``names``, ``lat``/``lon`` [deg]."""

    names: tuple[str, ...]
    lat: FloatArray
    lon: FloatArray

    def near(self, lat0: float, lon0: float, half_width_deg: float = 2.0) -> FixTable:
        """The fixes within a lat/lon box around a point (cheap pre-filter before projecting)."""
        coslat = max(np.cos(np.radians(lat0)), 0.1)
        m = (np.abs(self.lat - lat0) <= half_width_deg) & (
            np.abs(self.lon - lon0) <= half_width_deg / coslat
        )
        idx = np.flatnonzero(m)
        return FixTable(tuple(self.names[i] for i in idx), self.lat[idx], self.lon[idx])

    def nearest(
        self, projection: LocalProjection, x: FloatArray, y: FloatArray, tolerance: float
    ) -> list[tuple[str, float, float] | None]:
        """Per plane point x, y [m], the nearest fix (name, lat, lon) within ``tolerance`` [m]."""
        if not self.names:
            return [None] * x.size
        fx, fy = projection.to_xy(self.lat, self.lon)
        d = np.hypot(x[:, None] - fx[None, :], y[:, None] - fy[None, :])
        best = np.argmin(d, axis=1)
        out: list[tuple[str, float, float] | None] = []
        for i, j in enumerate(best):
            ok = d[i, j] <= tolerance
            out.append((self.names[j], float(self.lat[j]), float(self.lon[j])) if ok else None)
        return out


@lru_cache(maxsize=1)
def openap_fixes() -> FixTable:
    """The worldwide fix database of openap (X-Plane ``fix.dat``, data cycle 2013.10)."""
    df = nav._read_fix()  # openap keeps the reader private but documents the file
    return FixTable(
        tuple(str(n) for n in df["fix"]),
        df["lat"].to_numpy(np.float64),
        df["lon"].to_numpy(np.float64),
    )


def _coordinate(text: str) -> float:
    sign = -1.0 if text[0] in "SW" else 1.0
    return sign * float(text[1:])


def procedure_fixes(path: str | Path) -> FixTable:
    """The named fixes of an openScope airport file (``fixes``: name -> ["N53.4", "W6.2"]).

    Fixes whose names start with ``_`` are openScope's synthetic helper points; skipped.
    """
    data = json.loads(Path(path).read_text(encoding="utf-8"))
    items = [(k, v) for k, v in data.get("fixes", {}).items() if not k.startswith("_")]
    return FixTable(
        tuple(k for k, _ in items),
        np.array([_coordinate(v[0]) for _, v in items], dtype=np.float64),
        np.array([_coordinate(v[1]) for _, v in items], dtype=np.float64),
    )
