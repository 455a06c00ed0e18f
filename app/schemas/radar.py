"""Schemas of the radar-analysis routes: track sets, path libraries, flow matching.

Aviation units at the boundary (ft, kt, NM, s; ISO-8601 UTC instants), converted here with
``planner.units``; the libraries (``planner.paths``, ``radar_analysis``) are SI. A path library
reads and writes with the same shape (``GET`` / ``PUT /v1/path-libraries/{id}``), so a library
can be exported, edited by hand and put back.
"""

from __future__ import annotations

import itertools
import math
from datetime import UTC, datetime
from typing import Annotated, Any, ClassVar, Literal

import numpy as np
from pydantic import (
    AwareDatetime,
    BaseModel,
    Field,
    JsonValue,
    field_validator,
    model_validator,
)
from pyproj import Geod

from app.schemas.ids import (
    ID_PATTERN,
    FixName,
    IcaoCode,
    Label,
    MemberId,
    ResourceId,
    RunwayId,
)
from app.schemas.limits import (
    MAX_MEMBERS,
    MAX_PATHS,
    MAX_PROFILE_POINTS,
    MAX_RUNWAYS_IN_USE,
    MAX_TRACK_POINTS,
    MAX_WAYPOINTS,
    PATH_LIBRARY_BODY_BYTES,
    MaxItems,
)
from app.schemas.track_store import TrackStoreRange
from planner.paths import ApproachPath, PathLibrary, PathWaypoint, Range, SpeedProfile
from planner.units import FT, KT, NM, from_posix, to_posix
from radar_analysis.predict import Candidate, Prediction
from radar_analysis.time_to_go import TimeToGoModel

_GEOD = Geod(ellps="WGS84")

LatDeg = Annotated[float, Field(ge=-90, le=90, description="Latitude [deg WGS-84]")]
LonDeg = Annotated[float, Field(ge=-180, le=180, description="Longitude [deg WGS-84]")]
AltitudeFt = Annotated[float, Field(ge=-1500, le=60000, description="Pressure altitude [ft]")]
GroundspeedKt = Annotated[float, Field(ge=0, le=1000, description="Ground speed [kt]")]
LibraryId = Annotated[
    str,
    Field(pattern=ID_PATTERN, description="Path-library id (letters, digits, '.', '_', '-')"),
]
PathId = Annotated[str, Field(pattern=ID_PATTERN, description="Path id, e.g. 'P1'")]
Icao = IcaoCode
# Along-path distances [NM] and durations [s] a path can have: 2,000 NM is the longest
# arrival crop (300 NM radius) many times over, 48 h the longest a track set spans.
PathDistanceNm = Annotated[float, Field(ge=0, le=2000)]
PathTimeS = Annotated[float, Field(ge=0, le=172800)]
PresetName = Literal["opensky", "esgg", "eidw", "osn"]

# Clustering keys stored in SI in the library document and shown in aviation units here.
_CLUSTERING_UNITS: dict[str, tuple[str, float]] = {
    "radius_m": ("radius_nm", NM),
    "airport_lat": ("airport_lat_deg", 1.0),
    "airport_lon": ("airport_lon_deg", 1.0),
}

# ---------------------------------------------------------------------------------------------
# Track sets


class IngestionReport(BaseModel):
    """What ingestion read and dropped."""

    n_rows: int = Field(description="Rows read from the file")
    n_duplicates_dropped: int = Field(description="Rows with a flight and time already seen")
    n_impossible_dropped: int = Field(
        description="Points outside the possible ranges (lat/lon, altitude -1,500..60,000 ft, "
        "ground speed 0..800 kt, missing position or time)"
    )


class TrackSetOut(BaseModel):
    """An accepted track file: what it holds (after validation) and its ingestion report."""

    id: str
    sha256: str = Field(description="Content hash of the uploaded bytes")
    filename: str
    preset: PresetName = Field(description="Column layout the file was read with")
    n_points: int = Field(description="Valid points kept")
    n_flights: int = Field(description="Distinct flights (icao24 + callsign, or the preset's key)")
    start: datetime = Field(description="First point's time (UTC)")
    end: datetime = Field(description="Last point's time (UTC)")
    report: IngestionReport
    created_at: datetime

    model_config = {
        "json_schema_extra": {
            "examples": [
                {
                    "id": "demo-esgg-tracks",
                    "sha256": "25cd0d88ea2b1f36200ea2f1ed62ec8ce7c8c6be02ee2dffa3202e475435593e",
                    "filename": "ESGG_190410_actual_trajectories_with_IDs.csv.gz",
                    "preset": "esgg",
                    "n_points": 9739,
                    "n_flights": 90,
                    "start": "2019-04-10T03:24:06Z",
                    "end": "2019-04-10T21:34:51Z",
                    "report": {
                        "n_rows": 9739,
                        "n_duplicates_dropped": 0,
                        "n_impossible_dropped": 0,
                    },
                    "created_at": "2026-12-12T08:30:00Z",
                }
            ]
        }
    }

    @classmethod
    def from_meta(
        cls, *, id: str, sha256: str, filename: str, meta: dict[str, Any], created_at: datetime
    ) -> TrackSetOut:
        """Serialise a stored track set (``meta`` as written by :func:`track_meta`)."""
        return cls(
            id=id,
            sha256=sha256,
            filename=filename,
            preset=meta["preset"],
            n_points=meta["n_points"],
            n_flights=meta["n_flights"],
            start=from_posix(meta["start"]),
            end=from_posix(meta["end"]),
            report=IngestionReport(**meta["report"]),
            created_at=created_at,
        )


class TrackSetList(BaseModel):
    """Every stored track set, newest first."""

    items: list[TrackSetOut]


def track_meta(preset: str, report: Any) -> dict[str, Any]:
    """The ``TrackSet.meta`` document of an ingestion report (POSIX seconds for instants)."""
    return {
        "preset": preset,
        "n_points": report.n_points,
        "n_flights": report.n_flights,
        "start": report.start,
        "end": report.end,
        "report": {
            "n_rows": report.n_rows,
            "n_duplicates_dropped": report.n_duplicates_dropped,
            "n_impossible_dropped": report.n_impossible_dropped,
        },
    }


# ---------------------------------------------------------------------------------------------
# Learning a library (job submission)


class PathLibraryBuildIn(BaseModel):
    """Learn an airport's approach paths from a stored track set, or from a range of days of
    the airport's track store (runs as a job). Exactly one of ``track_set_id`` and
    ``track_store`` is given."""

    track_set_id: ResourceId | None = Field(None, description="A track set from POST /v1/tracks")
    track_store: TrackStoreRange | None = Field(
        None,
        description="Learn from these UTC days of the airport's track store "
        "(POST /v1/track-store/{airport_icao}; GET .../days lists them)",
    )
    airport_icao: Icao
    runway: RunwayId | None = Field(
        None,
        description="Learn only from the arrivals that landed on this runway (omitted: every "
        "runway; each path carries the runway its members landed on)",
    )
    track_end: Literal["runway", "final"] | None = Field(
        None,
        description="Where the data's tracks end: 'runway' (touchdown) or 'final' (cut on final "
        "approach by construction; the runway is found from the final course and the threshold "
        "ahead). Omitted: as the track set's preset declares (esgg: final), else runway",
    )
    include_go_arounds: bool = Field(
        False, description="Learn from flights flagged as go-arounds too (their final landing)"
    )
    learn_eta_model: bool = Field(
        True, description="Fit the learnt P10/P50/P90 time-to-go model (clustering.eta_model)"
    )
    radius_nm: float = Field(
        60.0, gt=0, le=300, description="Crop each arrival to this distance from the airport [NM]"
    )
    n_clusters: int | None = Field(
        None, ge=1, le=50, description="Number of flows; omitted: chosen by silhouette"
    )
    dtw_window_fraction: float | None = Field(
        0.1, gt=0, le=1, description="Sakoe–Chiba window as a fraction of the resampled length"
    )
    resample_points: int = Field(100, ge=10, le=1000, description="Points per resampled track")
    min_cluster_size: int = Field(
        3, ge=1, le=1000, description="Smaller clusters are outliers, not paths"
    )

    model_config = {
        "json_schema_extra": {
            "examples": [{"track_set_id": "demo-esgg-tracks", "airport_icao": "ESGG"}]
        }
    }


class JobAccepted(BaseModel):
    """A job was queued; poll ``GET /v1/jobs/{job_id}``."""

    job_id: str


# ---------------------------------------------------------------------------------------------
# Path libraries


class _Range(BaseModel):
    min: float
    median: float
    max: float

    @model_validator(mode="after")
    def _ordered(self) -> _Range:
        if not (self.min <= self.median <= self.max):
            raise ValueError(f"range not ordered: need min <= median <= max, got {self}")
        return self


class AltitudeRangeFt(_Range):
    """Altitude range over a flow's members at a waypoint [ft]."""

    min: AltitudeFt
    median: AltitudeFt
    max: AltitudeFt

    def to_domain(self) -> Range:
        """In metres."""
        return Range(self.min * FT, self.median * FT, self.max * FT)

    @classmethod
    def from_domain(cls, r: Range) -> AltitudeRangeFt:
        """From metres."""
        return cls(min=r.min / FT, median=r.median / FT, max=r.max / FT)


class GroundspeedRangeKt(_Range):
    """Ground-speed range over a flow's members at a waypoint [kt]."""

    min: GroundspeedKt
    median: GroundspeedKt
    max: GroundspeedKt

    def to_domain(self) -> Range:
        """In m/s."""
        return Range(self.min * KT, self.median * KT, self.max * KT)

    @classmethod
    def from_domain(cls, r: Range) -> GroundspeedRangeKt:
        """From m/s."""
        return cls(min=r.min / KT, median=r.median / KT, max=r.max / KT)


class WaypointDoc(BaseModel):
    """One waypoint: position, altitude and ground-speed ranges, distance to the path's end."""

    name: FixName | None = Field(None, description="Named fix it was snapped to")
    lat_deg: LatDeg
    lon_deg: LonDeg
    distance_to_go_nm: PathDistanceNm | None = Field(
        None,
        description="Along the path to its last waypoint [NM]; on PUT give it for every "
        "waypoint or none (then computed along the great circles)",
    )
    altitude_ft: AltitudeRangeFt
    groundspeed_kt: GroundspeedRangeKt


class SpeedProfilePoint(BaseModel):
    """One sample of a path's nominal speed profile (median over its members)."""

    distance_to_go_nm: PathDistanceNm = Field(description="Along the path to its end [NM]")
    groundspeed_kt: GroundspeedKt
    time_to_go_s: PathTimeS = Field(description="Nominal time to the path's end [s]")


class PathIn(BaseModel):
    """One flow's path as given on PUT (derived fields optional)."""

    id: PathId
    n_tracks: int = Field(
        0, ge=0, le=MAX_MEMBERS, description="Tracks (flights) in the flow's cluster"
    )
    distance_nm: float | None = Field(
        None, gt=0, le=2000, description="Along-path length [NM]; omitted: from the waypoints"
    )
    nominal_time_s: float | None = Field(
        None,
        gt=0,
        le=172800,
        description="Nominal time to fly the path [s]; omitted: from the speed profile, else "
        "from the waypoints' median ground speeds",
    )
    runway: RunwayId | None = None
    member_ids: Annotated[list[MemberId], MaxItems(MAX_MEMBERS, "member ids")] = Field(
        default_factory=list, description="Flights of the cluster"
    )
    waypoints: Annotated[list[WaypointDoc], MaxItems(MAX_WAYPOINTS, "waypoints")] = Field(
        min_length=2
    )
    speed_profile: (
        Annotated[list[SpeedProfilePoint], MaxItems(MAX_PROFILE_POINTS, "speed-profile points")]
        | None
    ) = Field(
        None,
        min_length=2,
        description="Nominal ground speed against distance to go (distance strictly "
        "decreasing to 0, time to go decreasing to 0)",
    )

    @model_validator(mode="after")
    def _consistent(self) -> PathIn:
        dtg = [w.distance_to_go_nm for w in self.waypoints]
        given = [d for d in dtg if d is not None]
        if given and len(given) != len(dtg):
            raise ValueError("give distance_to_go_nm for every waypoint or for none")
        if given:
            if any(b > a for a, b in itertools.pairwise(given)):
                raise ValueError("waypoints' distance_to_go_nm must not increase along the path")
            if given[-1] > 0.01:
                raise ValueError("the last waypoint's distance_to_go_nm must be 0")
        sp = self.speed_profile
        if sp is not None:
            d = [p.distance_to_go_nm for p in sp]
            t = [p.time_to_go_s for p in sp]
            if any(b >= a for a, b in itertools.pairwise(d)):
                raise ValueError("speed_profile distance_to_go_nm must strictly decrease")
            if any(b > a for a, b in itertools.pairwise(t)):
                raise ValueError("speed_profile time_to_go_s must not increase")
            if d[-1] > 0.01 or t[-1] > 1.0:
                raise ValueError("speed_profile must end at the path's end (distance and time 0)")
        return self

    def to_domain(self) -> ApproachPath:
        """The SI path, deriving the optional distances and nominal time."""
        lat = np.array([w.lat_deg for w in self.waypoints])
        lon = np.array([w.lon_deg for w in self.waypoints])
        if self.waypoints[0].distance_to_go_nm is not None:
            dtg = np.array([w.distance_to_go_nm or 0.0 for w in self.waypoints]) * NM
        else:
            _, _, step = _GEOD.inv(lon[:-1], lat[:-1], lon[1:], lat[1:])
            dtg = np.concatenate((np.cumsum(np.asarray(step)[::-1])[::-1], [0.0]))
        profile = None
        if self.speed_profile is not None:
            profile = SpeedProfile(
                distance_to_go=np.array([p.distance_to_go_nm for p in self.speed_profile]) * NM,
                groundspeed=np.array([p.groundspeed_kt for p in self.speed_profile]) * KT,
                time_to_go=np.array([p.time_to_go_s for p in self.speed_profile]),
            )
        distance = self.distance_nm * NM if self.distance_nm is not None else float(dtg[0])
        waypoints = tuple(
            PathWaypoint(
                lat=w.lat_deg,
                lon=w.lon_deg,
                altitude=w.altitude_ft.to_domain(),
                groundspeed=w.groundspeed_kt.to_domain(),
                distance_to_go=float(d),
                name=w.name,
            )
            for w, d in zip(self.waypoints, dtg, strict=True)
        )
        return ApproachPath(
            id=self.id,
            waypoints=waypoints,
            distance=distance,
            nominal_time=self._nominal_time(profile, waypoints, distance),
            n_tracks=self.n_tracks,
            speed_profile=profile,
            member_ids=tuple(self.member_ids),
            runway=self.runway,
        )

    def _nominal_time(
        self,
        profile: SpeedProfile | None,
        waypoints: tuple[PathWaypoint, ...],
        distance: float,
    ) -> float:
        if self.nominal_time_s is not None:
            return self.nominal_time_s
        if profile is not None:
            return float(profile.time_to_go_at(distance))
        # Each leg flown at the mean of its end waypoints' median ground speeds.
        legs = [a.distance_to_go - b.distance_to_go for a, b in itertools.pairwise(waypoints)]
        speeds = [
            0.5 * (a.groundspeed.median + b.groundspeed.median)
            for a, b in itertools.pairwise(waypoints)
        ]
        if any(v <= 0 for v in speeds):
            raise ValueError(f"path {self.id}: give nominal_time_s (a median ground speed is 0)")
        return float(sum(d / v for d, v in zip(legs, speeds, strict=True)))


class PathOut(BaseModel):
    """One flow's representative path (Ma Table 2: distance and nominal time)."""

    id: str
    n_tracks: int = Field(description="Tracks (flights) in the flow's cluster")
    distance_nm: float = Field(description="Along-path length from the first waypoint [NM]")
    nominal_time_s: float = Field(description="Time to fly the path on its speed profile [s]")
    runway: str | None = None
    member_ids: list[str] = Field(description="Flights of the cluster")
    waypoints: list[WaypointDoc]
    speed_profile: list[SpeedProfilePoint] | None = None

    @classmethod
    def from_domain(cls, p: ApproachPath) -> PathOut:
        """From the SI path."""
        sp = p.speed_profile
        return cls(
            id=p.id,
            n_tracks=p.n_tracks,
            distance_nm=p.distance / NM,
            nominal_time_s=p.nominal_time,
            runway=p.runway,
            member_ids=list(p.member_ids),
            waypoints=[
                WaypointDoc(
                    name=w.name,
                    lat_deg=w.lat,
                    lon_deg=w.lon,
                    distance_to_go_nm=w.distance_to_go / NM,
                    altitude_ft=AltitudeRangeFt.from_domain(w.altitude),
                    groundspeed_kt=GroundspeedRangeKt.from_domain(w.groundspeed),
                )
                for w in p.waypoints
            ],
            speed_profile=None
            if sp is None
            else [
                SpeedProfilePoint(
                    distance_to_go_nm=float(d) / NM,
                    groundspeed_kt=float(v) / KT,
                    time_to_go_s=float(t),
                )
                for d, v, t in zip(sp.distance_to_go, sp.groundspeed, sp.time_to_go, strict=True)
            ],
        )


_DEFAULT_TIME_MODEL = TimeToGoModel()


class TimeModelDoc(BaseModel):
    """How a matched flight's state conditions its time to go (``radar_analysis.time_to_go``):
    each remaining leg's nominal time is divided by ``1 + (rho - 1) exp(-s / speed_decay)``
    (``rho`` the flight's speed over the flow's, ``s`` the distance from the flight to the
    leg), and ``altitude_time_s_per_ft`` is added per foot above the path's median altitude.
    Learnt from the member tracks when a library is built; the defaults are the unfitted
    model's."""

    speed_decay_nm: float = Field(
        _DEFAULT_TIME_MODEL.speed_decay / NM,
        ge=0,
        le=1000,
        description="Distance over which a speed deviation decays [NM] (0: speed ignored)",
    )
    altitude_time_s_per_ft: float = Field(
        _DEFAULT_TIME_MODEL.altitude_time * FT,
        ge=-1,
        le=1,
        description="Time added per foot above the path's median altitude [s/ft]",
    )
    speed_window_s: float = Field(
        _DEFAULT_TIME_MODEL.speed_window,
        gt=0,
        le=3600,
        description="The track's last stretch the speed ratio is measured over [s]",
    )
    ratio_min: float = Field(
        _DEFAULT_TIME_MODEL.ratio_limits[0],
        ge=0.1,
        le=1,
        description="The speed ratio is clipped to [ratio_min, ratio_max]",
    )
    ratio_max: float = Field(_DEFAULT_TIME_MODEL.ratio_limits[1], ge=1, le=10)

    def to_domain(self) -> TimeToGoModel:
        """The SI model."""
        return TimeToGoModel(
            speed_decay=self.speed_decay_nm * NM,
            altitude_time=self.altitude_time_s_per_ft / FT,
            speed_window=self.speed_window_s,
            ratio_limits=(self.ratio_min, self.ratio_max),
        )

    @classmethod
    def from_domain(cls, m: TimeToGoModel) -> TimeModelDoc:
        """From the SI model, as stored: not re-validated (a fit outside the PUT ranges is
        still shown as it is applied)."""
        return cls.model_construct(
            speed_decay_nm=m.speed_decay / NM,
            altitude_time_s_per_ft=m.altitude_time * FT,
            speed_window_s=m.speed_window,
            ratio_min=m.ratio_limits[0],
            ratio_max=m.ratio_limits[1],
        )

    @classmethod
    def from_stored(cls, stored: Any) -> TimeModelDoc | None:
        """From the document's ``clustering["time_model"]`` (SI); None if absent or not a
        model (``POST .../match`` then says why)."""
        if not isinstance(stored, dict):
            return None
        try:
            return cls.from_domain(TimeToGoModel.from_dict(stored))
        except (TypeError, ValueError):
            return None


class Clustering(BaseModel):
    """How the paths were learnt (``method`` "dtw-ward") or "manual" for a hand-made library;
    further keys (silhouettes per k, outlier ids, radius_nm, ...) are kept as given."""

    method: Label = "manual"
    n_clusters: int | None = Field(None, ge=0, le=MAX_PATHS)
    silhouette: float | None = Field(None, ge=-1, le=1)
    time_model: TimeModelDoc | None = Field(
        None,
        description="Conditions a matched flight's time to go on its speed and altitude "
        "(POST .../match); omitted: the unfitted defaults",
    )

    eta_model: dict[str, Any] | None = Field(
        None,
        description="The learnt P10/P50/P90 time-to-go model (radar_analysis.eta_model, SI): "
        "format, version, features, quantiles, path ids, training report and its boosted trees "
        "('ensembles', base64 arrays), so a GET document PUT back keeps it; a model without "
        "its trees is dropped",
    )

    model_config = {"extra": "allow"}

    def to_domain(self, n_paths: int) -> dict[str, Any]:
        """The SI clustering dict of the library document."""
        out: dict[str, Any] = _finite(self.model_dump(exclude={"time_model", "eta_model"}))
        if isinstance(self.eta_model, dict) and "ensembles" in self.eta_model:
            out["eta_model"] = self.eta_model
        if out.get("n_clusters") is None:
            out["n_clusters"] = n_paths
        for si_key, (http_key, factor) in _CLUSTERING_UNITS.items():
            if out.get(http_key) is not None:
                out[si_key] = float(out.pop(http_key)) * factor
        if self.time_model is not None:
            out["time_model"] = self.time_model.to_domain().to_dict()
        return out

    @classmethod
    def from_domain(cls, clustering: dict[str, Any]) -> Clustering:
        """From the SI clustering dict."""
        out = _finite(dict(clustering))
        for si_key, (http_key, factor) in _CLUSTERING_UNITS.items():
            if out.get(si_key) is not None:
                out[http_key] = float(out.pop(si_key)) / factor
        if "time_model" in out:
            out["time_model"] = TimeModelDoc.from_stored(out["time_model"])
        return cls(**out)


# Path P1 of the demo library (south-west flow into ESGG), rounded; distances and nominal time
# are derived on PUT (from the great circles and the median ground speeds).
_EXAMPLE_WAYPOINTS: list[JsonValue] = [
    {
        "lat_deg": 57.1481,
        "lon_deg": 11.6486,
        "altitude_ft": {"min": 9275, "median": 10049, "max": 13297},
        "groundspeed_kt": {"min": 253, "median": 291, "max": 398},
    },
    {
        "name": "GG717",
        "lat_deg": 57.3405,
        "lon_deg": 11.9895,
        "altitude_ft": {"min": 4407, "median": 5777, "max": 6798},
        "groundspeed_kt": {"min": 189, "median": 250, "max": 353},
    },
    {
        "lat_deg": 57.4813,
        "lon_deg": 12.1155,
        "altitude_ft": {"min": 2697, "median": 3586, "max": 4323},
        "groundspeed_kt": {"min": 169, "median": 240, "max": 338},
    },
]


class PathLibraryIn(BaseModel):
    """A whole path library as PUT by hand or imported (the shape GET returns)."""

    id: LibraryId | None = Field(None, description="If given, must equal the id in the path")
    airport_icao: Icao
    runway: RunwayId | None = None
    clustering: Clustering = Field(default_factory=Clustering)
    paths: Annotated[list[PathIn], MaxItems(MAX_PATHS, "paths")] = Field(min_length=1)

    MAX_BODY_BYTES: ClassVar[int] = PATH_LIBRARY_BODY_BYTES

    model_config = {
        "json_schema_extra": {
            "examples": [
                {
                    "airport_icao": "ESGG",
                    "clustering": {"method": "manual"},
                    "paths": [{"id": "SW", "n_tracks": 25, "waypoints": _EXAMPLE_WAYPOINTS}],
                }
            ]
        }
    }

    @model_validator(mode="after")
    def _unique_paths(self) -> PathLibraryIn:
        seen: set[str] = set()
        dup: set[str] = set()
        for p in self.paths:
            (dup if p.id in seen else seen).add(p.id)
        if dup:
            raise ValueError(f"duplicate path ids: {', '.join(sorted(dup))}")
        return self

    def to_domain(self) -> PathLibrary:
        """The SI library."""
        return PathLibrary(
            airport_icao=self.airport_icao,
            paths=tuple(p.to_domain() for p in self.paths),
            runway=self.runway,
            clustering=self.clustering.to_domain(len(self.paths)),
        )


class RunwayShare(BaseModel):
    """One landing runway of a library's arrivals."""

    runway: str
    n_arrivals: int = Field(description="Arrivals that landed on it")
    share: float = Field(description="Their share of the library's arrivals (0..1)")
    path_ids: list[str] = Field(description="The paths learnt from them")


def runway_shares(lib: PathLibrary) -> list[RunwayShare]:
    """The runways and shares stored at build time; for a hand-made library, from its paths'
    runways and member counts."""
    stored = lib.clustering.get("runways")
    if isinstance(stored, list):
        try:
            return [RunwayShare.model_validate(r) for r in stored]
        except ValueError:
            pass
    counts: dict[str, list[ApproachPath]] = {}
    for p in lib.paths:
        if p.runway:
            counts.setdefault(p.runway, []).append(p)
    total = sum(p.n_tracks for p in lib.paths) or 1
    return [
        RunwayShare(
            runway=r,
            n_arrivals=sum(p.n_tracks for p in ps),
            share=sum(p.n_tracks for p in ps) / total,
            path_ids=[p.id for p in ps],
        )
        for r, ps in sorted(counts.items())
    ]


class PathLibraryOut(BaseModel):
    """A stored path library in aviation units."""

    id: str
    airport_icao: str
    runway: str | None = Field(None, description="Set when all the library's paths share one")
    runways: list[RunwayShare] = Field(
        description="The runways the library's arrivals landed on, with their share"
    )
    clustering: Clustering
    paths: list[PathOut]
    source_job_id: str | None = Field(None, description="The job that learnt it, if any")
    created_at: datetime
    updated_at: datetime

    @classmethod
    def from_domain(
        cls,
        lib: PathLibrary,
        *,
        id: str,
        source_job_id: str | None,
        created_at: datetime,
        updated_at: datetime,
    ) -> PathLibraryOut:
        """From the SI library and its row's metadata."""
        return cls(
            id=id,
            airport_icao=lib.airport_icao,
            runway=lib.runway,
            runways=runway_shares(lib),
            clustering=Clustering.from_domain(lib.clustering),
            paths=[PathOut.from_domain(p) for p in lib.paths],
            source_job_id=source_job_id,
            created_at=created_at,
            updated_at=updated_at,
        )


class PathLibrarySummary(BaseModel):
    """One library in the collection (without its paths' geometry)."""

    id: str
    airport_icao: str
    runway: str | None = None
    runways: list[str] = Field(default_factory=list, description="Runways its paths land on")
    method: str | None = None
    n_paths: int
    path_ids: list[str]
    n_tracks: int = Field(description="Tracks over all paths (outliers excluded)")
    source_job_id: str | None = None
    created_at: datetime
    updated_at: datetime


class PathLibraryList(BaseModel):
    """Stored path libraries, newest first."""

    items: list[PathLibrarySummary]


# ---------------------------------------------------------------------------------------------
# GeoJSON


class LineString(BaseModel):
    """A GeoJSON LineString: ``[lon_deg, lat_deg]`` positions (RFC 7946 order)."""

    type: Literal["LineString"] = "LineString"
    coordinates: list[tuple[float, float]]


class PathFeature(BaseModel):
    """One path as a GeoJSON Feature; its properties carry the aviation-unit attributes."""

    type: Literal["Feature"] = "Feature"
    id: str
    geometry: LineString
    properties: dict[str, Any]


class PathFeatureCollection(BaseModel):
    """The library's paths as GeoJSON (``application/geo+json``)."""

    type: Literal["FeatureCollection"] = "FeatureCollection"
    features: list[PathFeature]

    @classmethod
    def from_domain(cls, lib: PathLibrary, library_id: str) -> PathFeatureCollection:
        """One LineString Feature per path."""
        features = []
        for p in lib.paths:
            features.append(
                PathFeature(
                    id=p.id,
                    geometry=LineString(coordinates=[(w.lon, w.lat) for w in p.waypoints]),
                    properties={
                        "library_id": library_id,
                        "path_id": p.id,
                        "airport_icao": lib.airport_icao,
                        "runway": p.runway or lib.runway,
                        "n_tracks": p.n_tracks,
                        "distance_nm": p.distance / NM,
                        "nominal_time_s": p.nominal_time,
                        "waypoint_names": [w.name for w in p.waypoints],
                        "altitude_ft_median": [w.altitude.median / FT for w in p.waypoints],
                        "groundspeed_kt_median": [w.groundspeed.median / KT for w in p.waypoints],
                        "distance_to_go_nm": [w.distance_to_go / NM for w in p.waypoints],
                    },
                )
            )
        return cls(features=features)


# ---------------------------------------------------------------------------------------------
# Matching a live flight


# Instants a live track may carry: its ETA must stay a representable instant.
TRACK_TIME_RANGE = (datetime(1970, 1, 1, tzinfo=UTC), datetime(3000, 1, 1, tzinfo=UTC))


class TrackPoint(BaseModel):
    """One surveillance point of the flight so far."""

    time: AwareDatetime = Field(description="UTC instant, from 1970 to 2999")
    lat_deg: LatDeg
    lon_deg: LonDeg
    altitude_ft: AltitudeFt
    groundspeed_kt: GroundspeedKt | None = Field(
        None,
        description="Optional. The flight's speed is measured from its positions and times over "
        "the library's speed window; the last point's ground speed is used instead only when "
        "the points span no time",
    )

    @field_validator("time")
    @classmethod
    def _in_range(cls, v: datetime) -> datetime:
        if not TRACK_TIME_RANGE[0] <= v < TRACK_TIME_RANGE[1]:
            raise ValueError("time must lie between 1970 and 2999")
        return v


_EXAMPLE_POINTS = [
    ("2019-04-10T19:29:55Z", 58.52414, 13.30212, 25574, 380),
    ("2019-04-10T19:30:30Z", 58.47735, 13.22522, 24947, 382),
    ("2019-04-10T19:31:05Z", 58.42959, 13.15185, 24373, 379),
    ("2019-04-10T19:31:40Z", 58.38236, 13.07990, 23773, 368),
    ("2019-04-10T19:32:15Z", 58.33600, 13.00900, 23199, 365),
    ("2019-04-10T19:32:50Z", 58.29009, 12.93922, 22624, 361),
    ("2019-04-10T19:33:25Z", 58.24461, 12.86996, 22047, 362),
]


class MatchIn(BaseModel):
    """A live flight's track so far, in time order (at least two points)."""

    points: Annotated[list[TrackPoint], MaxItems(MAX_TRACK_POINTS, "track points")] = Field(
        min_length=2
    )
    runways_in_use: Annotated[list[RunwayId], MaxItems(MAX_RUNWAYS_IN_USE, "runways")] | None = (
        Field(
            None,
            description="Only paths landing on these runways are candidates (e.g. ['03']); an "
            "unknown runway is a 422 naming it. Omitted or empty: every path",
        )
    )

    model_config = {
        "json_schema_extra": {
            "examples": [
                {
                    # TAY143K into ESGG on 2019-04-10 from 62 to 40 NM out (the demo tracks)
                    "points": [
                        {
                            "time": t,
                            "lat_deg": la,
                            "lon_deg": lo,
                            "altitude_ft": alt,
                            "groundspeed_kt": gs,
                        }
                        for t, la, lo, alt, gs in _EXAMPLE_POINTS
                    ]
                }
            ]
        }
    }

    @model_validator(mode="after")
    def _time_ordered(self) -> MatchIn:
        for i in range(1, len(self.points)):
            if self.points[i].time < self.points[i - 1].time:
                raise ValueError(
                    f"points must be in time order (point {i} is earlier than {i - 1})"
                )
        return self

    def arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``lat``, ``lon`` [deg] and ``altitude`` [m]."""
        lat = np.array([p.lat_deg for p in self.points], dtype=np.float64)
        lon = np.array([p.lon_deg for p in self.points], dtype=np.float64)
        alt = np.array([p.altitude_ft for p in self.points], dtype=np.float64) * FT
        return lat, lon, alt

    def times(self) -> np.ndarray:
        """POSIX times [s] of the points."""
        return np.array([to_posix(p.time) for p in self.points], dtype=np.float64)

    def groundspeeds(self) -> np.ndarray | None:
        """Ground speeds [m/s] (NaN where a point has none), or None if no point has one."""
        if all(p.groundspeed_kt is None for p in self.points):
            return None
        gs = [np.nan if p.groundspeed_kt is None else p.groundspeed_kt for p in self.points]
        return np.array(gs, dtype=np.float64) * KT


_DISTANCE_DOC = "DTW match distance, RMS per query point [NM]"
_DTG_DOC = "From the flight's last point to the path end [NM]"
_NOMINAL_DOC = "The path's nominal profile alone (members' median time from there) [s]"
_TTG_DOC = (
    "Conditioned on the flight's speed ratio and altitude excess by the library's time model "
    "(clustering.time_model) [s]; equals the nominal time on a path without a profile"
)
_RATIO_DOC = (
    "The flight's calibrated airspeed over the flow's at the same place, over the track's last "
    "speed_window_s (1 when unknown), clipped to the model's limits"
)
_EXCESS_DOC = "The last point's altitude above the path's median altitude there [ft]"


_P_DOC = "Probability the flight is on this path (the candidates' sum to 1)"
_P10_DOC = "10th percentile of the time to go to the runway threshold [s]"
_P50_DOC = "Median (P50) time to go to the runway threshold [s]"
_P90_DOC = "90th percentile of the time to go to the runway threshold [s]"


class MatchCandidateOut(BaseModel):
    """One path's match."""

    path_id: str
    runway: str | None = Field(description="The runway the path's members landed on")
    probability: float = Field(description=_P_DOC)
    distance_nm: float = Field(description=_DISTANCE_DOC)
    distance_to_go_nm: float = Field(description=_DTG_DOC)
    nominal_time_to_go_s: float = Field(description=_NOMINAL_DOC)
    time_to_go_s: float = Field(description=_TTG_DOC)
    time_to_go_p10_s: float = Field(description=_P10_DOC)
    time_to_go_p50_s: float = Field(description=_P50_DOC)
    time_to_go_p90_s: float = Field(description=_P90_DOC)
    speed_ratio: float = Field(description=_RATIO_DOC)
    altitude_excess_ft: float = Field(description=_EXCESS_DOC)

    @classmethod
    def from_domain(cls, c: Candidate, pred: Prediction) -> MatchCandidateOut:
        """From the SI candidate (and its DTW match in the prediction)."""
        m = next(x for x in pred.match.candidates if x.path_id == c.path_id)
        return cls(
            path_id=c.path_id,
            runway=c.runway,
            probability=c.probability,
            distance_nm=c.distance / NM,
            distance_to_go_nm=c.distance_to_go / NM,
            nominal_time_to_go_s=c.nominal_time_to_go,
            time_to_go_s=m.time_to_go,
            time_to_go_p10_s=c.time_to_go.p10,
            time_to_go_p50_s=c.time_to_go.p50,
            time_to_go_p90_s=c.time_to_go.p90,
            speed_ratio=m.speed_ratio,
            altitude_excess_ft=m.altitude_excess / FT,
        )


class MatchOut(BaseModel):
    """The most probable path (and its runway) and every candidate, most probable first."""

    path_id: str
    runway: str | None = Field(description="The runway the path's members landed on")
    probability: float = Field(description=_P_DOC)
    distance_nm: float = Field(description=_DISTANCE_DOC)
    distance_to_go_nm: float = Field(description=_DTG_DOC)
    nominal_time_to_go_s: float = Field(description=_NOMINAL_DOC)
    time_to_go_s: float = Field(description=_TTG_DOC)
    eta_path_end: datetime = Field(
        description="Last point's time plus time_to_go_s: arrival at the path's end (UTC)"
    )
    time_to_go_p10_s: float = Field(description=_P10_DOC)
    time_to_go_p50_s: float = Field(description=_P50_DOC)
    time_to_go_p90_s: float = Field(description=_P90_DOC)
    eta_p10: datetime = Field(description="Last point's time plus time_to_go_p10_s (UTC)")
    eta_p50: datetime = Field(description="Last point's time plus time_to_go_p50_s (UTC)")
    eta_p90: datetime = Field(description="Last point's time plus time_to_go_p90_s (UTC)")
    method: Literal["learnt-quantiles", "conditioned-nominal"] = Field(
        description="learnt-quantiles: the library's learnt model (clustering.eta_model) gave "
        "P10/P50/P90; conditioned-nominal: the library has none, the conditioned nominal with "
        "its build-time residual quantiles did"
    )
    runways_considered: list[str] = Field(
        description="Runways whose paths were candidates (the runways in use, else all)"
    )
    speed_ratio: float = Field(description=_RATIO_DOC)
    altitude_excess_ft: float = Field(description=_EXCESS_DOC)
    candidates: list[MatchCandidateOut]

    @classmethod
    def from_domain(cls, pred: Prediction, last_time: datetime) -> MatchOut:
        """From the SI prediction."""
        best = MatchCandidateOut.from_domain(pred.candidates[0], pred)
        t0 = to_posix(last_time)
        return cls(
            path_id=best.path_id,
            runway=best.runway,
            probability=best.probability,
            distance_nm=best.distance_nm,
            distance_to_go_nm=best.distance_to_go_nm,
            nominal_time_to_go_s=best.nominal_time_to_go_s,
            time_to_go_s=best.time_to_go_s,
            eta_path_end=from_posix(t0 + best.time_to_go_s),
            time_to_go_p10_s=best.time_to_go_p10_s,
            time_to_go_p50_s=best.time_to_go_p50_s,
            time_to_go_p90_s=best.time_to_go_p90_s,
            eta_p10=from_posix(t0 + best.time_to_go_p10_s),
            eta_p50=from_posix(t0 + best.time_to_go_p50_s),
            eta_p90=from_posix(t0 + best.time_to_go_p90_s),
            method=pred.method,
            runways_considered=list(pred.runways_considered),
            speed_ratio=best.speed_ratio,
            altitude_excess_ft=best.altitude_excess_ft,
            candidates=[MatchCandidateOut.from_domain(c, pred) for c in pred.candidates],
        )


def _finite(obj: Any) -> Any:
    """``obj`` with NaN/inf floats replaced by ``None`` (JSON and JSONB refuse them)."""
    if isinstance(obj, float | np.floating):
        return float(obj) if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {str(k): _finite(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_finite(v) for v in obj]
    if isinstance(obj, np.integer):
        return int(obj)
    return obj


json_safe = _finite
