"""Column-mapping presets for real track files whose layout differs from the contract.

Layouts from ``tests/data/tracks/PROVENANCE`` (the LucieSmetanova/Opensky_Symposium files):

- ``esgg``: ``ESGG_190410_actual_trajectories_with_IDs.csv``, headerless CSV, 16 columns. It has
  no icao24, callsign, ground speed or track: ``flightID`` becomes the flight key (as the
  callsign, icao24 empty) and ground speed is derived later from positions and time.
- ``eidw``: ``EIDW_PM_WEST_dataset_week2.csv``, space-separated, headerless; ``velocity`` is the
  ground speed [kt], ``altitude`` the barometric altitude [ft].
"""

from __future__ import annotations

import io
from collections.abc import Mapping
from dataclasses import dataclass, field

import pandas as pd


@dataclass(frozen=True)
class Preset:
    """How to read one real file layout and rename its columns to the contract's."""

    name: str
    names: tuple[str, ...] | None  # column names of a headerless file; None: the file has a header
    sep: str
    rename: Mapping[str, str] = field(default_factory=dict)
    flight_key_is_callsign: bool = False  # no icao24: the callsign column alone keys a flight

    def read_csv(self, data: bytes) -> pd.DataFrame:
        """Parse the file's bytes with this layout."""
        if self.names is None:
            return pd.read_csv(io.BytesIO(data), sep=self.sep)
        return pd.read_csv(io.BytesIO(data), sep=self.sep, header=None, names=list(self.names))

    def apply(self, raw: pd.DataFrame) -> pd.DataFrame:
        """Rename the columns to the contract's; add an empty ``icao24`` when the file has none."""
        out = raw.rename(columns=dict(self.rename))
        if "icao24" not in out.columns and self.flight_key_is_callsign:
            out = out.assign(icao24="")
        return out


ESGG = Preset(
    name="esgg",
    names=(
        "time_to_go",
        "timestamp",
        "flightID",
        "dist_to_go",
        "MACH",
        "TAS",
        "CAS",
        "baroAltitude",
        "velocity",  # in practice the vertical rate [ft/min] (PROVENANCE.md)
        "lat",
        "lon",
        "CL",
        "CD",
        "fuel_flow",
        "fuel_burnt",
        "thrust",
    ),
    sep=",",
    rename={
        "flightID": "callsign",
        "lat": "latitude",
        "lon": "longitude",
        "baroAltitude": "altitude",
        "velocity": "vertical_rate",
    },
    flight_key_is_callsign=True,
)

EIDW = Preset(
    name="eidw",
    names=(
        "flightID",
        "sequence",
        "timestamp",
        "lat",
        "lon",
        "rawAltitude",
        "baroAltitude",
        "velocity",
        "beginDate",
        "endDate",
    ),
    sep=r"\s+",
    rename={
        "flightID": "callsign",
        "lat": "latitude",
        "lon": "longitude",
        "baroAltitude": "altitude",
        "velocity": "groundspeed",
    },
    flight_key_is_callsign=True,
)

PRESETS: dict[str, Preset] = {p.name: p for p in (ESGG, EIDW)}
