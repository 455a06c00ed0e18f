"""The learnt quantile model: exported trees predict as scikit-learn does, survive JSON, and
refuse malformed documents; the evaluation protocol with loose floors (acceptance 3)."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from sklearn.ensemble import HistGradientBoostingRegressor

from planner.units import NM
from radar_analysis.build import BuildParams
from radar_analysis.eta_model import (
    FEATURES,
    EtaModel,
    EtaParams,
    TreeEnsemble,
    stored_model,
    weighted_quantile,
)
from radar_analysis.evaluate import arrivals, evaluate, folds, table
from radar_analysis.io import read_tracks
from radar_analysis.presets import PRESETS

DATA = Path(__file__).parents[1] / "data" / "tracks"


def _fitted(q: float, with_nan: bool) -> tuple[HistGradientBoostingRegressor, np.ndarray]:
    rng = np.random.default_rng(3)
    x = rng.normal(size=(400, len(FEATURES)))
    if with_nan:
        x[rng.random(x.shape) < 0.1] = np.nan
    y = 3 * np.nan_to_num(x[:, 0]) - np.nan_to_num(x[:, 4]) ** 2 + rng.normal(size=400)
    est = HistGradientBoostingRegressor(
        loss="quantile", quantile=q, max_iter=25, max_leaf_nodes=8, early_stopping=False
    ).fit(x, y)
    return est, x


@pytest.mark.parametrize(("q", "with_nan"), [(0.1, False), (0.5, True), (0.9, True)])
def test_exported_trees_predict_like_sklearn(q: float, with_nan: bool) -> None:
    est, x = _fitted(q, with_nan)
    ens = TreeEnsemble.from_sklearn(est)
    np.testing.assert_allclose(ens.predict(x), est.predict(x), rtol=0, atol=1e-9)
    back = TreeEnsemble.from_dict(json.loads(json.dumps(ens.to_dict())))
    np.testing.assert_array_equal(back.predict(x), ens.predict(x))
    # the compiled walk and the numpy steps over all trees at once agree
    np.testing.assert_allclose(back.predict(x), back.predict_reference(x), rtol=0, atol=1e-9)


def test_malformed_tree_documents_are_refused() -> None:
    est, _ = _fitted(0.5, False)
    d = TreeEnsemble.from_sklearn(est).to_dict()
    with pytest.raises(ValueError, match="entries"):
        TreeEnsemble.from_dict({**d, "shape": [d["shape"][0], d["shape"][1] + 1]})
    import base64

    bad = np.frombuffer(base64.b64decode(d["left"]), dtype="<i4").copy()
    bad[0] = 10_000
    with pytest.raises(ValueError, match="child index"):
        TreeEnsemble.from_dict({**d, "left": base64.b64encode(bad.tobytes()).decode()})
    with pytest.raises(ValueError, match="aman-eta-model"):
        EtaModel.from_dict({"format": "pickle", "version": 1})


@pytest.fixture(scope="module")
def esgg_day():  # type: ignore[no-untyped-def]
    table_ = read_tracks(DATA / "ESGG_190410_actual_trajectories_with_IDs.csv", PRESETS["esgg"])
    params = BuildParams(snap_to_fixes=False, eta=EtaParams(max_iter=40))
    return arrivals(table_, "ESGG", params), params


def test_folds_are_consecutive_blocks() -> None:
    b = folds(10, 3)
    assert [list(x) for x in b] == [[0, 1, 2, 3], [4, 5, 6], [7, 8, 9]]


def test_evaluation_protocol_loose_floors(esgg_day) -> None:  # type: ignore[no-untyped-def]
    data, params = esgg_day
    # Landing times are in order (the folds are blocks of time).
    assert np.all(np.diff(data.end_time) >= 0)
    preds = evaluate(data, params, (40.0,), k=3)
    t = table(preds, 40.0)
    fm, nom, le = t["flow_median"], t["nominal"], t["learnt"]
    assert fm.n >= 20 and le.n == fm.n == nom.n
    # Loose floors, far from the targets: the learnt model is not much worse than the flow
    # median and its 80 % interval covers between half and nearly all of the flights.
    assert le.median_abs <= 1.5 * fm.median_abs
    assert le.rms <= 1.5 * fm.rms
    assert 0.4 <= le.coverage <= 0.99
    # Every prediction is of a flight not in its fold's training set (grouped folds).
    ids = [p.flight_id for p in preds]
    assert len(ids) == len(set(ids))


def test_stored_model_from_a_library(esgg_day) -> None:  # type: ignore[no-untyped-def]
    from radar_analysis.evaluate import _learn

    data, params = esgg_day
    lib = _learn(data, np.arange(len(data.prepared)), params, None, None)
    model = stored_model(lib)
    assert model is not None and model.report["n_flights"] >= 80
    assert model.path_ids == tuple(p.id for p in lib.paths)
    assert model.report["step_m"] == pytest.approx(2 * NM)
    # The interval is calibrated out of sample: the held-out groups' scores widen it (the
    # in-sample trees cover far fewer than 80 % of held-out flights), and it survives storage.
    cal = model.report["calibration"]
    assert cal is not None and cal["folds"] == 3
    assert cal["out_of_sample_coverage_uncalibrated"] < 0.8
    assert model.interval_scale == cal["interval_scale"] > 0.0
    assert EtaModel.from_dict(model.to_dict()).interval_scale == model.interval_scale
    broken = replace(lib, clustering={**lib.clustering, "eta_model": {"format": "x"}})
    with pytest.raises(ValueError):
        stored_model(broken)


@settings(max_examples=50, deadline=None)
@given(
    values=st.lists(st.floats(-1e3, 1e3), min_size=1, max_size=40),
    q=st.floats(0.0, 1.0),
)
def test_weighted_quantile_with_equal_weights_is_the_inverted_cdf(
    values: list[float], q: float
) -> None:
    v = np.array(values)
    expected = float(np.quantile(v, q, method="inverted_cdf"))
    assert weighted_quantile(v, np.ones(v.size), q) == expected


def test_weighted_quantile_counts_a_flight_once_however_many_samples() -> None:
    # one flight of 100 samples at 10, three flights of one sample each at 1, 2, 3
    v = np.array([10.0] * 100 + [1.0, 2.0, 3.0])
    w = np.array([1 / 100] * 100 + [1.0, 1.0, 1.0])
    assert weighted_quantile(v, w, 0.5) == 2.0
    assert weighted_quantile(v, w, 0.8) == 10.0


def test_traffic_counts_only_arrivals_already_in_contact() -> None:
    from radar_analysis.eta_model import traffic_counts

    # landing 10 min (a), 15 min (b, other runway) and 30 min (c) after t = 0; c enters the
    # radius only at 600 s, a has been in contact since -300 s
    arrivals = {"own": ("03", 900.0), "a": ("03", 600.0), "b": ("21", 900.0), "c": ("03", 1800.0)}
    contact = {"own": -100.0, "a": -300.0, "b": -50.0, "c": 600.0}
    n20, n40 = traffic_counts(np.array([0.0, 700.0]), "03", "own", arrivals, contact)
    # at 0: a within 20 min; c not known yet. At 700: a has landed, c known and due in 18:20
    assert list(n20) == [1.0, 1.0] and list(n40) == [1.0, 1.0]
    all20, all40 = traffic_counts(np.array([0.0]), "03", "own", arrivals)
    assert (all20[0], all40[0]) == (1.0, 2.0)


def test_nominal_interval_is_calibrated_out_of_sample(esgg_day) -> None:  # type: ignore[no-untyped-def]
    from radar_analysis.eta_model import residual_quantiles, training_samples
    from radar_analysis.evaluate import _learn

    data, params = esgg_day
    # 30 flights: too few samples for the learnt model, the conditioned nominal's interval
    # serves, and it comes from groups of flights each predicted by a library without them
    lib = _learn(data, np.arange(30), params, None, None)
    assert "eta_model" not in lib.clustering
    tm = lib.clustering["time_model"]
    report = tm["residual_quantiles_report"]
    assert report["method"].startswith("split conformal") and report["n_flights"] >= 25
    lo, hi = tm["residual_quantiles"]
    assert lo < 1.0 < hi
    sub = data.prepared.subset(np.arange(30))
    rw = {k: data.runway_of[k] for k in sub.ids}
    in_lo, in_hi = residual_quantiles(training_samples(lib, sub, rw))
    # out of sample the flows' medians no longer include the flight itself: a wider interval
    assert hi - lo > in_hi - in_lo
