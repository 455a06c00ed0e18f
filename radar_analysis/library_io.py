"""Path library ⇄ JSON-ready dict, in SI (the file format shared by the app and the planner).

Layout: ``{"format": "aman-path-library", "version": 1, "airport_icao", "runway",
"clustering", "paths": [{"id", "distance" [m], "nominal_time" [s], "n_tracks", "runway",
"member_ids", "waypoints": [{"name", "lat", "lon" [deg], "distance_to_go" [m], "altitude"
{min, median, max} [m], "groundspeed" {...} [m/s]}], "speed_profile": {"distance_to_go" [m],
"groundspeed" [m/s], "time_to_go" [s]} | null}]}``.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from planner.paths import ApproachPath, PathLibrary, PathWaypoint, Range, SpeedProfile

FORMAT = "aman-path-library"
VERSION = 1


def _range(r: Range) -> dict[str, float]:
    return {"min": r.min, "median": r.median, "max": r.max}


def _path_to_dict(p: ApproachPath) -> dict[str, Any]:
    sp = p.speed_profile
    return {
        "id": p.id,
        "distance": p.distance,
        "nominal_time": p.nominal_time,
        "n_tracks": p.n_tracks,
        "runway": p.runway,
        "member_ids": list(p.member_ids),
        "waypoints": [
            {
                "name": w.name,
                "lat": w.lat,
                "lon": w.lon,
                "distance_to_go": w.distance_to_go,
                "altitude": _range(w.altitude),
                "groundspeed": _range(w.groundspeed),
            }
            for w in p.waypoints
        ],
        "speed_profile": None
        if sp is None
        else {
            "distance_to_go": sp.distance_to_go.tolist(),
            "groundspeed": sp.groundspeed.tolist(),
            "time_to_go": sp.time_to_go.tolist(),
        },
    }


def library_to_dict(lib: PathLibrary) -> dict[str, Any]:
    """The library as a JSON-ready dict (SI units; module doc)."""
    return {
        "format": FORMAT,
        "version": VERSION,
        "airport_icao": lib.airport_icao,
        "runway": lib.runway,
        "clustering": lib.clustering,
        "paths": [_path_to_dict(p) for p in lib.paths],
    }


def _range_from(d: dict[str, Any]) -> Range:
    return Range(float(d["min"]), float(d["median"]), float(d["max"]))


def _path_from_dict(d: dict[str, Any]) -> ApproachPath:
    sp = d.get("speed_profile")
    profile = (
        None
        if sp is None
        else SpeedProfile(
            distance_to_go=np.asarray(sp["distance_to_go"], dtype=np.float64),
            groundspeed=np.asarray(sp["groundspeed"], dtype=np.float64),
            time_to_go=np.asarray(sp["time_to_go"], dtype=np.float64),
        )
    )
    return ApproachPath(
        id=str(d["id"]),
        waypoints=tuple(
            PathWaypoint(
                lat=float(w["lat"]),
                lon=float(w["lon"]),
                altitude=_range_from(w["altitude"]),
                groundspeed=_range_from(w["groundspeed"]),
                distance_to_go=float(w["distance_to_go"]),
                name=w.get("name"),
            )
            for w in d["waypoints"]
        ),
        distance=float(d["distance"]),
        nominal_time=float(d["nominal_time"]),
        n_tracks=int(d.get("n_tracks", 0)),
        speed_profile=profile,
        member_ids=tuple(str(m) for m in d.get("member_ids", ())),
        runway=d.get("runway"),
    )


def library_from_dict(d: dict[str, Any]) -> PathLibrary:
    """The library from :func:`library_to_dict`'s layout (``ValueError``/``KeyError`` if bad)."""
    if d.get("format", FORMAT) != FORMAT:
        raise ValueError(f"not an {FORMAT} document: format={d.get('format')!r}")
    return PathLibrary(
        airport_icao=str(d["airport_icao"]),
        paths=tuple(_path_from_dict(p) for p in d["paths"]),
        runway=d.get("runway"),
        clustering=dict(d.get("clustering") or {}),
    )


def save_library(lib: PathLibrary, path: str | Path) -> None:
    """Write the library as JSON (SI) to ``path``."""
    Path(path).write_text(json.dumps(library_to_dict(lib), indent=1) + "\n", encoding="utf-8")


def load_library(path: str | Path) -> PathLibrary:
    """Read a library written by :func:`save_library`."""
    return library_from_dict(json.loads(Path(path).read_text(encoding="utf-8")))
