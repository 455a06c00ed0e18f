"""Arrivals land on a runway of this airport (acceptance 1), every path carries the runway its
members landed on and matching with a runway in use never returns another's (acceptance 2),
and the prediction API's candidates, probabilities and intervals."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from planner.aerodromes import UnknownRunwayError, runway_end, runway_frame
from planner.units import FT, KT, NM
from radar_analysis.build import BuildParams, BuildResult, build_path_library
from radar_analysis.errors import NoArrivalsError
from radar_analysis.eta_model import EtaParams
from radar_analysis.io import TrackTable, read_tracks
from radar_analysis.landing import LandingCriteria, classify, neighbour_ends
from radar_analysis.predict import NoPathForRunwayError, TrackPoints, predict
from radar_analysis.presets import PRESETS
from radar_analysis.segment import Track, airport_position, segment_flights

DATA = Path(__file__).parents[1] / "data" / "tracks"
SMALL = BuildParams(snap_to_fixes=False, eta=EtaParams(max_iter=30))


def _esgg() -> TrackTable:
    return read_tracks(DATA / "ESGG_190410_actual_trajectories_with_IDs.csv", PRESETS["esgg"])


def _eidw() -> TrackTable:
    return read_tracks(DATA / "EIDW_PM_WEST_dataset_week2.csv.gz", PRESETS["eidw"])


@pytest.fixture(scope="module")
def esgg() -> BuildResult:
    return build_path_library(_esgg(), "ESGG", SMALL)


@pytest.fixture(scope="module")
def eidw() -> BuildResult:
    return build_path_library(_eidw(), "EIDW", SMALL)


# ---- acceptance 1: neighbouring airports are never taken


@pytest.mark.parametrize(
    ("table", "field", "home"),
    [(_esgg, "ESGP", "ESGG"), (_eidw, "EIME", "EIDW"), (_eidw, "EIWT", "EIDW")],
)
def test_a_field_near_the_airport_gets_no_arrival(table, field, home) -> None:  # type: ignore[no-untyped-def]
    # Save (ESGP) is 13 km from Landvetter, Casement (EIME) 12 km and Weston (EIWT) 16 km
    # from Dublin: their tracks end low within 15 NM of each, which the old arrival test took.
    with pytest.raises(NoArrivalsError) as info:
        build_path_library(table(), field, SMALL)
    counts = info.value.extra["excluded_by_reason"]
    n_segments = info.value.extra["n_segments"]
    assert sum(counts.values()) == n_segments
    # Every flight that landed is counted as landing at the other airport.
    assert counts["other_airport"] >= (90 if home == "ESGG" else 24)
    assert "other_airport" in str(info.value)


def test_merged_two_airport_upload_keeps_each_airports_own(esgg: BuildResult) -> None:
    # The ESGG day (tracks cut on final) and the EIDW week (to touchdown) in one upload; both
    # files are read with their own preset and joined, as a merged feed would arrive.
    a, b = _esgg(), _eidw()
    merged = TrackTable(pd.concat([a.frame, b.frame], ignore_index=True), a.report)
    segs = segment_flights(merged)
    for icao, mode, want in (("ESGG", "final", 90), ("EIDW", "runway", 22)):
        res = build_path_library(
            replace(merged, track_end=mode), icao, replace(SMALL, learn_eta_model=False)
        )
        ids = set(res.prepared.ids)
        assert len(ids) == want
        prefix = {"ESGG": "190410", "EIDW": "220"}[icao]
        assert all(i.startswith(prefix) for i in ids)
        counts = res.library.clustering["excluded_by_reason"]
        assert sum(counts.values()) + want == len(segs)
    assert len(esgg.prepared.ids) == 90


def _synthetic(kind: str) -> Track:
    """A departure climbing out of ESGG 21 and an overflight at FL350 over the field."""
    e = runway_end("ESGG", "21")
    s = np.linspace(0.0, 40 * NM, 200)
    if kind == "departure":
        from pyproj import Geod

        lon, lat, _ = Geod(ellps="WGS84").fwd(
            np.full(s.size, e.lon), np.full(s.size, e.lat), np.full(s.size, 206.0), s
        )
        alt = e.elevation + s * math.tan(6 * math.pi / 180)
    else:
        lat = np.linspace(57.3, 58.0, s.size)
        lon = np.full(s.size, 12.27)
        alt = np.full(s.size, 35000 * FT)
    t = 1.5e9 + s / (250 * KT)
    return Track(kind, t, np.asarray(lat), np.asarray(lon), alt, np.full(s.size, 250 * KT))


@pytest.mark.parametrize("kind", ["departure", "overflight"])
def test_departures_and_overflights_are_excluded_by_reason(kind: str) -> None:
    ap = airport_position("ESGG")
    from planner.aerodromes import runway_ends

    c = LandingCriteria(track_end="runway")
    landing, reason = classify(
        _synthetic(kind), ap, runway_ends("ESGG"), neighbour_ends(ap, c.neighbour_radius), c
    )
    assert landing is None and reason == kind


def test_go_arounds_are_flagged_and_keep_their_final_landing(eidw: BuildResult) -> None:
    sel = eidw.selection
    assert set(sel.flagged) == {"220709UAL980", "220711EIN4XH"}
    assert sel.counts["go_around"] == 2
    withga = build_path_library(
        _eidw(), "EIDW", replace(SMALL, include_go_arounds=True, learn_eta_model=False)
    )
    assert len(withga.selection.arrivals) == 24
    landed = dict(
        zip([t.id for t in withga.selection.arrivals], withga.selection.landings, strict=True)
    )
    assert landed["220709UAL980"].go_around and landed["220709UAL980"].runway == "28L"


# ---- acceptance 2: every path carries its members' runway


@pytest.mark.parametrize("which", ["esgg", "eidw"])
def test_paths_labelled_with_their_members_runway(which: str, request) -> None:  # type: ignore[no-untyped-def]
    res: BuildResult = request.getfixturevalue(which)
    icao = res.library.airport_icao
    mode = res.library.clustering["track_end"]
    for path in res.library.paths:
        assert path.runway is not None
        assert {res.runway_of[m] for m in path.member_ids} == {path.runway}
        # Checked against the threshold: each member's last point is on that runway's final
        # (threshold ahead, close to the centreline) or over it.
        end = runway_end(icao, path.runway)
        pos = {k: i for i, k in enumerate(res.prepared.ids)}
        idx = [pos[m] for m in path.member_ids]
        lat, lon = res.prepared.projection.to_latlon(
            res.prepared.features[idx, -1, 0], res.prepared.features[idx, -1, 1]
        )
        along, cross = runway_frame(end, lat, lon)
        if mode == "final":
            assert np.all((along > 5 * NM) & (along < 15 * NM))
            assert np.all(np.abs(cross) < 0.2 * along)
        else:
            assert np.all((along > -end.length) & (along < 2 * NM))
            assert np.all(np.abs(cross) < 300.0)
    shares = res.library.clustering["runways"]
    assert sum(r["share"] for r in shares) == pytest.approx(1.0)
    assert sorted(p for r in shares for p in r["path_ids"]) == sorted(
        p.id for p in res.library.paths
    )


def _partial(res: BuildResult, flight: str, radius: float) -> TrackPoints:
    tab = _esgg() if res.library.airport_icao == "ESGG" else _eidw()
    seg = next(s for s in segment_flights(tab) if s.id == flight)
    ap = airport_position(res.library.airport_icao)
    from radar_analysis.segment import distance_from

    r = distance_from(ap, seg.lat, seg.lon)
    k = max(int(np.argmax(r <= radius)) + 1, 10)
    return TrackPoints(
        seg.time[:k], seg.lat[:k], seg.lon[:k], seg.altitude[:k], seg.groundspeed[:k]
    )


def test_match_with_runway_in_use_returns_only_its_paths(esgg: BuildResult) -> None:
    lib = esgg.library
    # A library with the ESGG day's paths and a copy of them labelled 21 (as if learnt on
    # a westerly day): with 03 in use no candidate may be a 21 path, and vice versa.
    twin = replace(
        lib,
        paths=(
            *lib.paths,
            *(replace(p, id=f"W{p.id}", runway="21") for p in lib.paths),
        ),
    )
    longest = max(lib.paths, key=lambda p: p.distance)
    track = _partial(esgg, longest.member_ids[0], 40 * NM)
    for rwy in ("03", "21"):
        pred = predict(twin, track, [rwy])
        assert {c.runway for c in pred.candidates} == {rwy}
        assert pred.runway == rwy and pred.runways_considered == (rwy,)
    both = predict(twin, track)
    assert {c.runway for c in both.candidates} == {"03", "21"}
    assert sum(c.probability for c in both.candidates) == pytest.approx(1.0)


def test_unknown_runway_is_named(esgg: BuildResult) -> None:
    track = _partial(esgg, esgg.library.paths[0].member_ids[0], 40 * NM)
    with pytest.raises(UnknownRunwayError, match="'09'"):
        predict(esgg.library, track, ["09"])
    # A real runway without a path in the library (all the day's arrivals used 03).
    with pytest.raises(NoPathForRunwayError, match="21"):
        predict(esgg.library, track, ["21"])


def test_prediction_interval_and_threshold_time(esgg: BuildResult) -> None:
    lib = esgg.library
    member = lib.paths[1].member_ids[0]
    track = _partial(esgg, member, 40 * NM)
    pred = predict(lib, track, ["03"])
    assert pred.method == "learnt-quantiles"
    t = pred.time_to_go
    assert t.p10 <= t.p50 <= t.p90
    # The ESGG day ends ~11 NM before the threshold: the time to go includes that final
    # (path end to threshold at the path end's median ground speed, > 2 min) on top of the time
    # to the track's end.
    seg_end = esgg.prepared.time[list(esgg.prepared.ids).index(member), -1]
    to_end = seg_end - track.time[-1]
    assert t.p50 - to_end > 120.0
    # Without the learnt model: the conditioned nominal with its build-time residual quantiles.
    bare = replace(lib, clustering={k: v for k, v in lib.clustering.items() if k != "eta_model"})
    nom = predict(bare, track, ["03"])
    assert nom.method == "conditioned-nominal"
    assert nom.time_to_go.p10 < nom.time_to_go.p50 < nom.time_to_go.p90
