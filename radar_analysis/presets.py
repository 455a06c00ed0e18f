"""Column-mapping presets for real track files whose layout differs from the contract.

Layouts from ``tests/data/tracks/PROVENANCE`` (the LucieSmetanova/Opensky_Symposium files):

- ``esgg``: ``ESGG_190410_actual_trajectories_with_IDs.csv``, headerless CSV, 16 columns. It has
  no icao24, callsign, ground speed or track: ``flightID`` becomes the flight key (as the
  callsign, icao24 empty) and ground speed is derived later from positions and time.
- ``eidw``: ``EIDW_PM_WEST_dataset_week2.csv``, space-separated, headerless; ``velocity`` is the
  ground speed and ``altitude`` the barometric altitude in OpenSky's state-vector units, m/s and
  m (not kt and ft: 100 s of a track cover 18.7 km where ``velocity`` reads 187, and touchdown
  reads 65, i.e. 126 kt), converted here to the contract's kt and ft. The same layout holds
  the ESGG ``W2`` file.
- ``osn``: the OpenSky state files with a header (``osn_ESGG_states_TMA_rwy03_*_cluster*.csv``,
  comma- or space-separated, sniffed): ``flightID``, ``lat``, ``lon``, ``baroAltitude`` [m],
  ``velocity`` (ground speed [m/s]), the same units as ``eidw``; they reach the runway.
"""

from __future__ import annotations

import io
from collections.abc import Mapping
from dataclasses import dataclass, field

import pandas as pd

from planner.units import FT, KT


@dataclass(frozen=True)
class Preset:
    """How to read one real file layout and rename its columns to the contract's."""

    name: str
    names: tuple[str, ...] | None  # column names of a headerless file; None: the file has a header
    sep: str | None
    rename: Mapping[str, str] = field(default_factory=dict)
    flight_key_is_callsign: bool = False  # no icao24: the callsign column alone keys a flight
    # Where the file's tracks end: "runway" (touchdown) or "final" (cut on final approach by
    # construction; radar_analysis.landing finds the runway from the final course).
    track_end: str = "runway"
    # Factors to the contract's units (ft, kt) for files in others, applied after renaming.
    scale: Mapping[str, float] = field(default_factory=dict)

    def read_csv(self, data: bytes) -> pd.DataFrame:
        """Parse the file's bytes with this layout."""
        if self.names is None:
            return pd.read_csv(io.BytesIO(data), sep=self.sep, engine="python")
        return pd.read_csv(io.BytesIO(data), sep=self.sep, header=None, names=list(self.names))

    def apply(self, raw: pd.DataFrame) -> pd.DataFrame:
        """Rename the columns to the contract's; add an empty ``icao24`` when the file has none."""
        out = raw.rename(columns=dict(self.rename))
        for col, factor in self.scale.items():
            if col in out.columns:
                out[col] = pd.to_numeric(out[col], errors="coerce") * factor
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
    track_end="final",  # ends at 3,400-4,400 ft on final (PROVENANCE.md)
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
    scale={"altitude": 1.0 / FT, "groundspeed": 1.0 / KT},
)

OSN = Preset(
    name="osn",
    names=None,
    sep=None,
    rename={
        "flightID": "callsign",
        "lat": "latitude",
        "lon": "longitude",
        "baroAltitude": "altitude",
        "velocity": "groundspeed",
    },
    flight_key_is_callsign=True,
    scale={"altitude": 1.0 / FT, "groundspeed": 1.0 / KT},
)

PRESETS: dict[str, Preset] = {p.name: p for p in (ESGG, EIDW, OSN)}
