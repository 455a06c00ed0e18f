"""Open-end matching of partial tracks to a learnt library."""

from __future__ import annotations

import numpy as np
import pytest

from planner.units import NM
from radar_analysis.estimator import PathLearner
from radar_analysis.prepare import prepare_tracks
from radar_analysis.segment import Track
from tests.radar_analysis.synthetic import AIRPORT, make_tracks


def _cut(t: Track, k: int) -> Track:
    return Track(t.id, t.time[:k], t.lat[:k], t.lon[:k], t.altitude[:k], t.groundspeed[:k])


def test_partial_tracks_match_their_flow() -> None:
    tracks, _ = make_tracks(4, per_route=15, seed=21)
    learner = PathLearner("ESGG").fit(prepare_tracks(tracks, AIRPORT, 100))
    # Member ids are "R<route>-<i>": the route each path was learnt from.
    path_of_label = {int(p.member_ids[0].split("-")[0][1:]): p.id for p in learner.library_.paths}
    assert len(path_of_label) == 4
    new, new_truth = make_tracks(4, per_route=3, seed=99)
    for t, lab in zip(new, new_truth, strict=True):
        half = _cut(t, len(t) // 2)
        res = learner.match(half)
        assert res.path_id == path_of_label[int(lab)]
        path = learner.library_.path(res.path_id)
        # Distance to go: about half the path is left (noise of ~1 NM on the waypoints).
        assert 0.2 * path.distance < res.distance_to_go < 0.8 * path.distance
        assert res.candidates[0].distance <= res.candidates[-1].distance
        # The nominal time to go is from the path's own speed profile.
        assert path.speed_profile is not None
        assert res.nominal_time_to_go == pytest.approx(
            float(
                np.interp(
                    res.distance_to_go,
                    path.speed_profile.distance_to_go[::-1],
                    path.speed_profile.time_to_go[::-1],
                )
            )
        )
        assert res.distance < 2 * NM


def test_distance_to_go_is_never_below_the_straight_line_to_the_path_end() -> None:
    tracks, _ = make_tracks(3, per_route=10, seed=5)
    learner = PathLearner("ESGG").fit(prepare_tracks(tracks, AIRPORT, 100))
    lib = learner.library_
    from pyproj import Geod

    geod = Geod(ellps="WGS84")
    new, _ = make_tracks(3, per_route=2, seed=17)
    for t in new:
        for k in (len(t) // 4, len(t) // 2, 3 * len(t) // 4, len(t) - 1):
            res = learner.match(_cut(t, k))
            for c in res.candidates:
                end = lib.path(c.path_id).waypoints[-1]
                _, _, d = geod.inv(t.lon[k - 1], t.lat[k - 1], end.lon, end.lat)
                # the library's plane is a local projection: allow its small distortion
                assert c.distance_to_go >= 0.99 * d - 50.0
