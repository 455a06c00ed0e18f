"""The demo's live traffic: the real ESGG arrivals of 2019-04-10 fed through surveillance.

After the demo bundle is loaded (an empty database), the radar picture of the ESGG day from
:data:`DEMO_MOMENT` - :data:`HISTORY_S` up to :data:`DEMO_MOMENT` (the real tracks of the demo
bundle, ``app/demo/radar/``) goes through ``POST /v1/airports/ESGG/surveillance``'s service
as one batch every :data:`PERIOD_S`, so ``/timeline/ESGG`` opens on the real sequence of that
moment: the arrivals in radar contact with their learnt ETAs, STAs and frozen flags, with the
schedule's "now" at the moment (the feed's time), next to the demo's flights registered by
hand for later that morning.

The file carries neither aircraft types nor ground speeds nor tracks: the reports give no
type (the service's default category applies) and a ground speed and track from consecutive
positions.
"""

from __future__ import annotations

import logging
import re
from pathlib import Path

import numpy as np
from pyproj import Geod

from app.deps import AppState
from app.schemas.surveillance import SurveillanceIn
from app.services import surveillance
from app.services.encoding import iso, utc
from app.store.models import Airport
from planner.units import FT, KT, to_posix
from radar_analysis.io import read_tracks
from radar_analysis.presets import PRESETS

log = logging.getLogger("aman.demo")

ICAO = "ESGG"
TRACKS = Path("radar") / "ESGG_190410_actual_trajectories_with_IDs.csv.gz"
# 07:04Z: the morning peak of the day (five arrivals in radar contact, more entering)
DEMO_MOMENT = "2019-04-10T07:04:00+00:00"
HISTORY_S = 240.0
PERIOD_S = 30.0
_GEOD = Geod(ellps="WGS84")
_DATE_PREFIX = re.compile(r"^\d{6}")


def demo_batches(demo_dir: Path, end: float, history: float, period: float) -> list[SurveillanceIn]:
    """The radar picture in ``(end - history, end]`` as batches every ``period`` [s].

    Each batch holds every point of every flight in its interval, in time order; a flight's
    ground speed and track are those from each point to the next (to the last from the one
    before it).
    """
    table = read_tracks(demo_dir / TRACKS, PRESETS["esgg"])
    frame = table.frame.sort_values(["flight_id", "time"])
    batches: dict[int, list[dict[str, object]]] = {}
    for _, f in frame.groupby("flight_id", sort=False):
        t = f["time"].to_numpy(dtype=np.float64)
        lat = f["lat"].to_numpy(dtype=np.float64)
        lon = f["lon"].to_numpy(dtype=np.float64)
        alt = f["altitude"].to_numpy(dtype=np.float64)
        if t.size < 2:
            continue
        az, _, dist = _GEOD.inv(lon[:-1], lat[:-1], lon[1:], lat[1:])
        dt = np.maximum(np.diff(t), 1e-3)
        gs = np.append(dist / dt, dist[-1] / dt[-1])
        course = np.mod(np.append(az, az[-1]), 360.0)
        callsign = _DATE_PREFIX.sub("", str(f["callsign"].iloc[0]))[:8]
        inside = np.flatnonzero((t > end - history) & (t <= end))
        for i in inside:
            k = int(np.ceil((t[i] - (end - history)) / period))
            batches.setdefault(k, []).append(
                {
                    "callsign": callsign,
                    "time": utc(float(t[i])),
                    "lat_deg": float(lat[i]),
                    "lon_deg": float(lon[i]),
                    "altitude_ft": round(float(alt[i]) / FT, 1),
                    "groundspeed_kt": round(float(gs[i]) / KT, 1),
                    "track_deg": round(float(course[i]), 1) % 360.0,
                }
            )
    out = []
    for k in sorted(batches):
        reports = sorted(batches[k], key=lambda r: str(r["time"]))
        out.append(SurveillanceIn.model_validate({"reports": reports}))
    return out


def feed(state: AppState, demo_dir: Path) -> int:
    """Feed the demo moment's radar picture into ESGG's live schedule; returns the batches.

    Does nothing when the demo airport or its tracks are not there.
    """
    if not (demo_dir / TRACKS).exists():
        return 0
    with state.sessions() as session:
        if session.get(Airport, ICAO) is None:
            return 0
    batches = demo_batches(demo_dir, to_posix(iso(DEMO_MOMENT)), HISTORY_S, PERIOD_S)
    for body in batches:
        surveillance.ingest(state, ICAO, body)
    log.info("demo: %d surveillance batches of the ESGG day up to %s", len(batches), DEMO_MOMENT)
    return len(batches)
