"""Tests of the SAP iteration (planner.sap, Ma eqs. 1-8)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from planner.sap import solve_sap


def linear(t_nom: float):  # Ma eqs. 3-7 in still air: ETA = T_nom (1 - SAP), dETA/dSAP = -T_nom
    return lambda sap: (t_nom * (1.0 - sap), -t_nom)


def test_linear_eta_converges_in_one_newton_step() -> None:
    # Ma §4.3: path 5, nominal 1352 s, STA 1410 s -> SAP = 1 - 1410/1352 (exact in one step)
    res = solve_sap(linear(1352.0), 1410.0, -0.2, 0.2, tolerance=1.0)
    assert res.success
    assert res.nit == 1
    assert res.sap == pytest.approx(1.0 - 1410.0 / 1352.0, abs=1e-12)
    assert res.history[0] == (0.0, 1352.0)
    assert abs(res.time_error) <= 1.0


def test_no_iteration_when_nominal_meets_sta() -> None:
    res = solve_sap(linear(1000.0), 1002.0, -0.2, 0.2, tolerance=3.0)
    assert res.success and res.nit == 0 and res.sap == 0.0


def test_outside_window_fails_with_bound() -> None:
    # window [1000*(1-0.2), 1000*(1+0.2)] = [800, 1200]
    late = solve_sap(linear(1000.0), 1300.0, -0.2, 0.2, eta_at_bounds=(1200.0, 800.0))
    assert not late.success and "later" in late.message and late.sap == -0.2
    early = solve_sap(linear(1000.0), 700.0, -0.2, 0.2)
    assert not early.success and "earlier" in early.message and early.sap == 0.2


def clipped(sap: float) -> tuple[float, float]:
    # 5 legs of 20 km whose speeds saturate at different bounds: piecewise-smooth, kinked,
    # derivative 0 once all legs are clipped - Newton alone would stall here
    nom = np.array([150.0, 140.0, 130.0, 120.0, 110.0])
    lo, hi = (
        nom * np.array([0.95, 0.8, 0.9, 0.7, 0.99]),
        nom * np.array([1.02, 1.3, 1.1, 1.2, 1.01]),
    )
    raw = nom / (1.0 - sap)
    v = np.clip(raw, lo, hi)
    active = (raw > lo) & (raw < hi)
    t = 20_000.0 / v
    return float(t.sum()), float(-(t * active).sum() / (1.0 - sap))


@given(st.floats(0.0, 1.0))
def test_safeguarded_newton_converges_across_window(frac: float) -> None:
    sap_min, sap_max = 1.0 - 1.0 / 0.7, 1.0 - 1.0 / 1.3
    late, early = clipped(sap_min)[0], clipped(sap_max)[0]
    sta = early + frac * (late - early)
    res = solve_sap(clipped, sta, sap_min, sap_max, tolerance=1.0, eta_at_bounds=(late, early))
    assert res.success, res
    assert abs(res.time_error) <= 1.0
    assert sap_min <= res.sap <= sap_max
    assert res.nit <= 20


def test_invalid_arguments() -> None:
    with pytest.raises(ValueError):
        solve_sap(linear(1.0), 1.0, 0.2, -0.2)
    with pytest.raises(ValueError):
        solve_sap(linear(1.0), 1.0, -0.2, 0.2, tolerance=0.0)
