"""A small flow is not lost to a fine cut (radar_analysis.cluster's outlier limit), on the
ESGG OpenSky runway-03 arrivals of April 2019 (tests/data/tracks, PROVENANCE.md).

The two files are two route clusters of the data's authors (LucieSmetanova/Opensky_Symposium_2024):
``cluster5_no_outliers`` (31 arrivals from the south, ~25 NM out) and ``cluster4`` (5 arrivals
from the north-east, ~50 NM out). That split is independent of our clustering, so every
``cluster4`` arrival learnt from must be a member of one path, and a ``cluster4`` flight
predicted by a library learnt without it must get that flow's time to go: its actual time
from 20 NM to its track's end (665 s for 190405VKG4858), not a southern path's (363 s when the
north-eastern flow's 4 training arrivals were all made outliers at k = 12).
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from planner.aerodromes import runway_end, runway_ends
from planner.units import NM
from radar_analysis.build import BuildParams
from radar_analysis.evaluate import Dataset, _learn, _time_within, arrivals, evaluate
from radar_analysis.io import read_tracks
from radar_analysis.predict import NOMINAL, TrackPoints, added_final_leg, final_leg, predict
from radar_analysis.presets import PRESETS

DATA = Path(__file__).parents[1] / "data" / "tracks"
PARAMS = BuildParams(snap_to_fixes=False, learn_eta_model=False)


@pytest.fixture(scope="module")
def osn() -> tuple[Dataset, set[str]]:
    south = read_tracks(
        DATA / "osn_ESGG_states_TMA_rwy03_2019_04_cluster5_no_outliers.csv.gz", PRESETS["osn"]
    )
    north_east = read_tracks(
        DATA / "osn_ESGG_states_TMA_rwy03_2019_04_cluster4.csv.gz", PRESETS["osn"]
    )
    table = replace(south, frame=pd.concat([south.frame, north_east.frame], ignore_index=True))
    ne_ids = {str(c) for c in north_east.frame["callsign"].unique()}
    return arrivals(table, "ESGG", PARAMS), ne_ids


def test_the_north_eastern_flow_keeps_its_path_and_time(osn: tuple[Dataset, set[str]]) -> None:
    data, ne_ids = osn
    assert len(data.prepared) == 36
    ids = list(data.prepared.ids)
    ne = [k for k in ids if k in ne_ids]
    assert len(ne) == 5
    # Learn from every arrival but the first eight landed (the benchmark's first fold).
    test_id = ids[2]
    assert test_id == "190405VKG4858" and test_id in ne_ids
    train = np.arange(8, len(ids), dtype=np.intp)
    lib = _learn(data, train, PARAMS, None, None)
    ne_train = {ids[i] for i in train} & ne_ids
    assert len(ne_train) == 4
    owners = {p.id for p in lib.paths if ne_train & set(p.member_ids)}
    assert len(owners) == 1
    (own,) = owners
    assert ne_train <= set(lib.path(own).member_ids)
    outliers = set(lib.clustering["outlier_ids"])
    assert len(outliers) <= 0.1 * train.size

    t = data.full[test_id]
    end = runway_end("ESGG", data.runway_of[test_id])
    k = _time_within(t, end.lat, end.lon, 20.0 * NM)
    assert k is not None
    actual = float(t.time[-1] - t.time[k])
    assert actual == pytest.approx(665.0, abs=1.0)
    sl = slice(0, k + 1)
    pred = predict(lib, TrackPoints(t.time[sl], t.lat[sl], t.lon[sl], t.altitude[sl]), ["03"])
    assert pred.path_id == own
    best = pred.match.candidates[[c.path_id for c in pred.match.candidates].index(own)]
    assert abs(best.time_to_go - actual) < 90.0
    # The 80 % interval's P50 is the same time plus the rest of the final to the threshold,
    # flown at the flight's own speed still left at the path's end: the leg the evaluation
    # takes back off (radar_analysis.evaluate), to the millisecond.
    assert pred.method == NOMINAL
    leg = added_final_leg(lib, lib.path(own), best, runway_ends("ESGG"))
    assert pred.time_to_go.p50 - best.time_to_go == pytest.approx(leg, abs=1e-3)
    assert leg == pytest.approx(final_leg(lib.path(own), [end]), abs=15.0)


def test_without_a_learnt_model_the_evaluations_learnt_column_is_the_nominal(
    osn: tuple[Dataset, set[str]],
) -> None:
    # The evaluation takes back off the final leg predict added (at the flight's own speed):
    # with no learnt model to add anything else, what is left is the conditioned nominal.
    data, _ = osn
    preds = evaluate(data, PARAMS, (20.0,), k=3)
    assert len(preds) >= 30
    for p in preds:
        assert p.learnt == pytest.approx(p.nominal, abs=1e-6), p.flight_id
        assert p.learnt_p10 <= p.learnt <= p.learnt_p90
