"""The batched :func:`radar_analysis.match.match_track` against its per-candidate reference
(radar_analysis.match_reference) on real ESGG arrivals cut at several horizons, with the
flight's speed from its times, from a ground speed, and unknown: every field of every
candidate, and the predictions built on them."""

from __future__ import annotations

import csv
import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from planner.units import FT
from radar_analysis.library_io import load_library
from radar_analysis.match import MatchCandidate, match_track
from radar_analysis.match_reference import match_track_reference
from radar_analysis.predict import TrackPoints, TrafficLoad, _center, predict, restrict_to_runways

DATA = Path(__file__).resolve().parents[1] / "data"
LIBRARY = load_library(DATA / "planner" / "esgg_path_library.json")


def _tracks() -> list[TrackPoints]:
    """60 ESGG arrivals (tracks/ESGG_190410...), each cut at 20, 50 and 80 % of its points."""
    by: dict[str, list[tuple[float, float, float, float]]] = {}
    with (DATA / "tracks" / "ESGG_190410_actual_trajectories_with_IDs.csv").open() as f:
        for r in csv.reader(f):
            by.setdefault(r[2], []).append(
                (float(r[1]), float(r[9]), float(r[10]), float(r[7]) * FT)
            )
    out = []
    for k in sorted(by)[:60]:
        a = np.array(sorted(by[k]))
        for frac in (0.2, 0.5, 0.8):
            b = a[: max(3, int(frac * len(a)))]
            out.append(TrackPoints(b[:, 0], b[:, 1], b[:, 2], b[:, 3]))
    return out


TRACKS = _tracks()


def _same(a: MatchCandidate, b: MatchCandidate) -> None:
    for f in dataclasses.fields(a):
        x, y = getattr(a, f.name), getattr(b, f.name)
        if isinstance(y, str):
            assert x == y
        else:
            assert math.isclose(x, y, rel_tol=1e-9, abs_tol=1e-9), (f.name, x, y)


@pytest.mark.parametrize("speed", ["time", "groundspeed", "none"])
def test_the_batched_match_equals_the_per_candidate_reference(speed: str) -> None:
    lib = restrict_to_runways(LIBRARY, ["03"])
    center = _center(LIBRARY)
    for t in TRACKS:
        kw = {
            "time": {"time": t.time},
            "groundspeed": {"groundspeed": np.linspace(150.0, 90.0, t.time.size)},
            "none": {},
        }[speed]
        got = match_track(lib, t.lat, t.lon, t.altitude, center, 100, **kw)  # type: ignore[arg-type]
        ref = match_track_reference(lib, t.lat, t.lon, t.altitude, center, 100, **kw)  # type: ignore[arg-type]
        assert [c.path_id for c in got.candidates] == [c.path_id for c in ref.candidates]
        assert len(got.candidates) == len(lib.paths)
        for a, b in zip(got.candidates, ref.candidates, strict=True):
            _same(a, b)
        assert got.path_id == ref.path_id and got.time_to_go == got.candidates[0].time_to_go


def test_predictions_carry_the_reference_match() -> None:
    load = TrafficLoad({"03": (3, 7)})
    lib = restrict_to_runways(LIBRARY, ["03"])
    for t in TRACKS:
        p = predict(LIBRARY, t, ["03"], load, None)
        ref = match_track_reference(
            lib, t.lat, t.lon, t.altitude, _center(LIBRARY), 100, time=t.time
        )
        by_id = {c.path_id: c for c in ref.candidates}
        for c in p.candidates:
            r = by_id[c.path_id]
            assert math.isclose(c.distance_to_go, r.distance_to_go, rel_tol=1e-9)
            assert math.isclose(c.nominal_time_to_go, r.nominal_time_to_go, rel_tol=1e-9)
            assert math.isclose(c.distance, r.distance, rel_tol=1e-9)
        for a, b in zip(p.match.candidates, ref.candidates, strict=True):
            _same(a, b)
