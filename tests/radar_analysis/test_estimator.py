"""PathLearner learns the time-to-go model as the build does, and its ``match`` gives the answers
the saved library gives to the service's matcher (times passed, the stored model applied)."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from planner.units import NM
from radar_analysis.build import BuildParams, BuildResult, build_path_library, learn_library
from radar_analysis.estimator import PathLearner
from radar_analysis.io import read_tracks
from radar_analysis.library_io import library_from_dict, library_to_dict
from radar_analysis.match import match_track
from radar_analysis.prepare import prepare_tracks
from radar_analysis.presets import PRESETS
from radar_analysis.segment import Track, airport_position, distance_from
from radar_analysis.time_to_go import TimeToGoModel, fit_time_model
from tests.radar_analysis.synthetic import AIRPORT, make_tracks

DATA = Path(__file__).parents[1] / "data" / "tracks"


def _cut(t: Track, k: int) -> Track:
    return Track(t.id, t.time[:k], t.lat[:k], t.lon[:k], t.altitude[:k], t.groundspeed[:k])


@pytest.fixture(scope="module")
def esgg() -> BuildResult:
    table = read_tracks(DATA / "ESGG_190410_actual_trajectories_with_IDs.csv", PRESETS["esgg"])
    return build_path_library(table, "ESGG", BuildParams(snap_to_fixes=False))


def test_fit_learns_the_time_model_like_the_build() -> None:
    tracks, _ = make_tracks(3, per_route=12, seed=4)
    prepared = prepare_tracks(tracks, AIRPORT, 100)
    learner = PathLearner("ESGG").fit(prepared)
    want = fit_time_model(prepared, learner.library_.paths)
    assert learner.time_model_ == want
    assert learner.library_.clustering["time_model"] == want.to_dict()
    # learn_library (the build's core) stores the same model.
    library, _ = learn_library(prepared, "ESGG", BuildParams(snap_to_fixes=False))
    assert library.clustering["time_model"] == want.to_dict()
    # The synthetic flights keep their speed factor all along: a long decay, not "ignored".
    assert learner.time_model_.speed_decay >= 40.0 * NM


def test_fit_without_learning_keeps_the_given_model() -> None:
    tracks, _ = make_tracks(3, per_route=8, seed=5)
    prepared = prepare_tracks(tracks, AIRPORT, 100)
    given = TimeToGoModel(speed_decay=7.0 * NM, altitude_time=0.01, speed_window=45.0)
    learner = PathLearner("ESGG", time_model=given, learn_time_model=False).fit(prepared)
    assert learner.time_model_ == given
    assert TimeToGoModel.from_dict(learner.library_.clustering["time_model"]) == given
    # A learnt model keeps the given ratio limits.
    limited = replace(given, ratio_limits=(0.8, 1.25))
    learnt = PathLearner("ESGG", time_model=limited).fit(prepared).time_model_
    assert learnt.ratio_limits == (0.8, 1.25)


def test_match_uses_the_tracks_times() -> None:
    tracks, _ = make_tracks(3, per_route=12, seed=4)
    learner = PathLearner("ESGG").fit(prepare_tracks(tracks, AIRPORT, 100))
    new, _ = make_tracks(3, per_route=4, seed=77)
    ratios = []
    for t in new:
        part = _cut(t, len(t) // 3)
        res = learner.match(part)
        want = match_track(
            learner.library_,
            part.lat,
            part.lon,
            part.altitude,
            learner.center_,
            learner.n_points_,
            time=part.time,
            model=learner.time_model_,
        )
        assert res == want
        ratios.append(res.speed_ratio)
    # The generator gives each flight a speed factor of 0.85-1.15: measured, not taken as 1.
    assert np.ptp(ratios) > 0.05


def test_estimator_and_saved_library_agree_on_esgg(esgg: BuildResult) -> None:
    """What the service does (library JSON → match_track with the points' times and the stored
    model) equals the estimator's match, flight for flight."""
    saved = library_from_dict(json.loads(json.dumps(library_to_dict(esgg.library))))
    model = TimeToGoModel.from_dict(saved.clustering["time_model"])
    assert model == esgg.learner.time_model_
    center = (saved.clustering["airport_lat"], saved.clustering["airport_lon"])
    n_points = int(saved.clustering["resample_points"])
    assert center == esgg.learner.center_ and n_points == esgg.learner.n_points_
    airport = airport_position("ESGG")
    checked = 0
    for t in esgg.selection.arrivals[::6]:
        r = distance_from(airport, t.lat, t.lon)
        k = max(int(np.argmax(r <= 40.0 * NM)), 2)
        part = _cut(t, k + 1)
        mine = esgg.learner.match(part)
        service = match_track(
            saved, part.lat, part.lon, part.altitude, center, n_points, time=part.time, model=model
        )
        assert mine.path_id == service.path_id
        assert mine.time_to_go == pytest.approx(service.time_to_go, rel=1e-12)
        assert mine.nominal_time_to_go == pytest.approx(service.nominal_time_to_go, rel=1e-12)
        assert mine.speed_ratio == pytest.approx(service.speed_ratio, rel=1e-12)
        assert np.isfinite(mine.time_to_go) and mine.time_to_go > 0
        checked += 1
    assert checked == 15
