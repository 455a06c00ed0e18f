"""The whole pipeline on the real ESGG and EIDW tracks (acceptance 1)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from radar_analysis.build import BuildParams, BuildResult, build_path_library
from radar_analysis.errors import NoArrivalsError
from radar_analysis.extract import member_samples
from radar_analysis.io import read_tracks
from radar_analysis.library_io import library_from_dict, library_to_dict
from radar_analysis.presets import PRESETS
from radar_analysis.time_to_go import TimeToGoModel

DATA = Path(__file__).parents[1] / "data" / "tracks"


@pytest.fixture(scope="module")
def esgg() -> BuildResult:
    table = read_tracks(DATA / "ESGG_190410_actual_trajectories_with_IDs.csv", PRESETS["esgg"])
    return build_path_library(table, "ESGG")


def test_esgg_every_arrival_is_member_or_outlier(esgg: BuildResult) -> None:
    # PROVENANCE.md: the file holds 90 arrivals into ESGG on 2019-04-10.
    assert len(esgg.selection.arrivals) == 90
    members = [m for p in esgg.library.paths for m in p.member_ids]
    outliers = esgg.library.clustering["outlier_ids"]
    assert len(members) == len(set(members))
    assert sorted([*members, *outliers]) == sorted(esgg.prepared.ids)
    # The day's flows: north-east, south, south-west, west (visible on a plot of the tracks);
    # at least three distinct paths, and most arrivals on a path rather than outliers.
    assert len(esgg.library.paths) >= 3
    assert len(outliers) <= 9


def _member_index(res: BuildResult, ids: tuple[str, ...]) -> np.ndarray:
    pos = {k: i for i, k in enumerate(res.prepared.ids)}
    return np.array([pos[m] for m in ids])


def test_esgg_ranges_cover_members(esgg: BuildResult) -> None:
    proj = esgg.prepared.projection
    for path in esgg.library.paths:
        idx = _member_index(esgg, path.member_ids)
        wx, wy = proj.to_xy(path.lat, path.lon)
        # The waypoints' fractions along the representative, recovered from distance to go.
        frac = 1.0 - np.array([w.distance_to_go for w in path.waypoints]) / path.distance
        # Each member's altitude and ground speed at its point nearest each waypoint (the
        # library's documented sampling: searched within a quarter of the path around it).
        alt, spd = member_samples(esgg.prepared, idx, wx, wy, frac, 0.25)
        for k, w in enumerate(path.waypoints):
            cov_alt = np.mean((alt[k] >= w.altitude.min) & (alt[k] <= w.altitude.max))
            cov_gs = np.mean((spd[k] >= w.groundspeed.min) & (spd[k] <= w.groundspeed.max))
            # Acceptance 1: each waypoint's ranges cover >= 90% of the members.
            assert cov_alt >= 0.9, (path.id, w.name, cov_alt)
            assert cov_gs >= 0.9, (path.id, w.name, cov_gs)
            assert w.altitude.max - w.altitude.min > 0.0


def test_esgg_nominal_time_close_to_members(esgg: BuildResult) -> None:
    for path in esgg.library.paths:
        idx = _member_index(esgg, path.member_ids)
        actual = esgg.prepared.time[idx, -1] - esgg.prepared.time[idx, 0]
        # Acceptance 1: nominal time within 5% of the members' median actual time.
        assert path.nominal_time == pytest.approx(np.median(actual), rel=0.05), path.id
        assert path.speed_profile is not None
        assert path.speed_profile.time_to_go[-1] == 0.0
        assert np.all(np.diff(path.speed_profile.distance_to_go) < 0)
        assert path.distance == pytest.approx(path.speed_profile.distance_to_go[0])


def test_library_json_round_trip(esgg: BuildResult) -> None:
    back = library_from_dict(library_to_dict(esgg.library))
    assert [p.id for p in back.paths] == [p.id for p in esgg.library.paths]
    for a, b in zip(back.paths, esgg.library.paths, strict=True):
        assert a.waypoints == b.waypoints
        assert a.speed_profile is not None and b.speed_profile is not None
        np.testing.assert_array_equal(a.speed_profile.time_to_go, b.speed_profile.time_to_go)


def test_eidw_builds() -> None:
    table = read_tracks(DATA / "EIDW_PM_WEST_dataset_week2.csv.gz", PRESETS["eidw"])
    res = build_path_library(table, "EIDW", BuildParams(radius=55 * 1852.0))
    # PROVENANCE.md: 24 arrivals that flew the western point-merge system; two of them flew a
    # missed approach first (down to ~1,100 ft near 28L, a circuit, then the landing): flagged
    # and left out of learning by default.
    assert len(res.selection.arrivals) == 22
    assert set(res.selection.flagged) == {"220709UAL980", "220711EIN4XH"}
    assert res.selection.counts["go_around"] == 2
    assert {x.runway for x in res.selection.landings} == {"28L"}
    assert len(res.library.paths) >= 1
    n_members = sum(p.n_tracks for p in res.library.paths)
    assert n_members + res.library.clustering["n_outliers"] == 22


def test_no_arrival_for_airport() -> None:
    table = read_tracks(DATA / "ESGG_190410_actual_trajectories_with_IDs.csv", PRESETS["esgg"])
    with pytest.raises(NoArrivalsError, match="no arrival into EIDW"):
        build_path_library(table, "EIDW")


def test_time_model_learnt_and_serialised(esgg: BuildResult) -> None:
    stored = esgg.library.clustering["time_model"]
    model = TimeToGoModel.from_dict(json.loads(json.dumps(stored)))
    # Learnt from the day's member tracks: one of the candidate decays (0-120 NM) and windows.
    assert 0.0 <= model.speed_decay <= 120 * 1852.0
    assert model.speed_window in (30.0, 60.0, 120.0)
    assert model == TimeToGoModel.from_dict(stored)
    # The library round trip keeps it, so a loaded library matches with the same model.
    back = library_from_dict(json.loads(json.dumps(library_to_dict(esgg.library))))
    assert TimeToGoModel.from_dict(back.clustering["time_model"]) == model
