"""The surveillance batch's fast paths against their references (issue 12 acceptance 5: a
200-flight batch in 200 ms): same answers, whatever the inputs."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from app.services.surveillance_prediction import TrafficTable, traffic_load
from app.services.surveillance_tracks import LiveTrack
from planner.surveillance import distance_from, flight_states

T0 = 1554883200.0
_RUNWAYS = st.sampled_from([None, "03", "21", "12"])
_ETAS = st.one_of(st.just(math.nan), st.floats(T0 - 600.0, T0 + 3600.0))
_FLIGHTS = st.dictionaries(
    st.sampled_from([f"F{k:02d}" for k in range(30)]), st.tuples(_RUNWAYS, _ETAS), max_size=30
)


@given(
    _FLIGHTS,
    st.lists(st.tuples(st.sampled_from([f"F{k:02d}" for k in range(34)]), _RUNWAYS, _ETAS)),
    st.floats(T0 - 300.0, T0 + 300.0),
)
def test_traffic_table_counts_as_the_loop(
    etas: dict[str, tuple[str | None, float]],
    changes: list[tuple[str, str | None, float]],
    at: float,
) -> None:
    # every flight's load before and after each prediction of the batch changes one ETA
    # (and a flight not known yet is added), boundaries and NaN ETAs included
    table = TrafficTable(etas)
    etas = dict(etas)
    for cs in [*etas, "NEW"]:
        assert table.load(cs, at).by_runway == traffic_load(etas, cs, at).by_runway
    for cs, runway, eta in changes:
        table.set(cs, runway, eta)
        etas[cs] = (runway, eta)
        for other in etas:
            assert table.load(other, at).by_runway == traffic_load(etas, other, at).by_runway
        edge = [e for _, e in etas.values() if not math.isnan(e)]
        for t in edge[:3]:  # a flight due exactly at the window's ends
            assert table.load(cs, t).by_runway == traffic_load(etas, cs, t).by_runway
            assert (
                table.load(cs, t - 1200.0).by_runway == traffic_load(etas, cs, t - 1200.0).by_runway
            )


def _track(rng: np.random.Generator, t0: float, n: int) -> LiveTrack:
    t = t0 + 5.0 * np.arange(n)
    lat = 57.66 + np.cumsum(rng.normal(0.0, 0.01, n)) + rng.uniform(-0.8, 0.8)
    lon = 12.28 + np.cumsum(rng.normal(0.0, 0.02, n)) + rng.uniform(-1.5, 1.5)
    alt = np.maximum(3000.0 + np.cumsum(rng.normal(-30.0, 20.0, n)), 0.0)
    nan = np.full(n, np.nan)
    return LiveTrack(t, lat, lon, alt, nan, nan)


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2**31 - 1), st.lists(st.integers(1, 4), min_size=1, max_size=12))
def test_kept_distances_are_every_points_distance_after_any_appends(
    seed: int, batches: list[int]
) -> None:
    # a track's kept distances (its new points computed at each batch, the history trimmed,
    # the airport's reference moved once) are always distance_from over the whole track, and
    # flight_states answers the same with them as without
    rng = np.random.default_rng(seed)
    centers = [(57.6628, 12.2798), (57.70, 12.30)]
    tr = _track(rng, T0, 1).with_distances(centers[0])
    t = T0 + 5.0
    for k, n in enumerate(batches):
        center = centers[1] if k == len(batches) // 2 else centers[0]
        tr = tr.appended(_track(rng, t, n), history=60.0).with_distances(center)
        t += 5.0 * n
        assert tr.center == center and tr.distance is not None
        assert np.array_equal(tr.distance, distance_from(center[0], center[1], tr.lat, tr.lon))
        thr = np.array([[57.6366, 12.2538, 150.0]])
        for tracked in (True, False):
            kw = {"center": center, "thresholds": thr}
            assert flight_states([tr], [tracked], **kw, distances=[tr.distance]) == (
                flight_states([tr], [tracked], **kw)
            )
