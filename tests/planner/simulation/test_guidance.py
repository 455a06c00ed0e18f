"""E72 control law (eqs. 45-50): the reconstruction of eq. 49 and the autopilot (eqs. 47-48)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from planner.simulation import E72_AUTOPILOT, E72_GAINS, SecondOrderLag, control_law
from planner.simulation.guidance import closed_loop_matrix
from planner.units import DEG, FT

V_STOL = 135.0 * FT


def _least_damping(signs: tuple[float, float], rate_deg: float) -> float:
    ev = np.linalg.eigvals(closed_loop_matrix(V_STOL, rate_deg * DEG, coupling_signs=signs))
    return float(min(-e.real / abs(e) for e in ev))


@pytest.mark.parametrize("rate_deg", [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0])
def test_closed_loop_stable_over_the_papers_turn_rates(rate_deg: float) -> None:
    # E72: "reasonable frequency and damping for all values of psi_dot from zero to 6 deg/sec"
    ev = np.linalg.eigvals(closed_loop_matrix(V_STOL, rate_deg * DEG))
    assert ev.real.max() < -0.02
    assert _least_damping((1.0, 1.0), rate_deg) > 0.2


def test_printed_k_vy_sign_is_the_damped_one() -> None:
    # flipping the k_vy coupling term loses most of the damping at 6 deg/s (eq. 50 as printed)
    assert _least_damping((1.0, 1.0), 6.0) > 2 * _least_damping((1.0, -1.0), 6.0)


def test_gains_are_the_papers_in_si() -> None:
    assert E72_GAINS.k_phi_y * FT == pytest.approx(0.0002)
    assert E72_GAINS.k_phi_psi * FT == pytest.approx(0.004)
    assert E72_GAINS.k_phi_x * FT == pytest.approx(0.0001)
    assert (E72_GAINS.k_v_x, E72_GAINS.k_v_y) == (0.04, 0.15)


def test_law_signs_null_the_errors() -> None:
    one, zero = np.array([1.0]), np.array([0.0])
    v = np.array([V_STOL])
    phi, vc = control_law(E72_GAINS, zero, 30.0 * one, zero, v, zero)  # right of track
    assert phi[0] < 0.0 and vc[0] == 0.0
    phi, vc = control_law(E72_GAINS, 30.0 * one, zero, zero, v, zero)  # ahead of schedule
    assert vc[0] < 0.0 and phi[0] == 0.0
    phi, _ = control_law(E72_GAINS, zero, zero, 0.1 * one, v, zero)  # heading right of ref
    assert phi[0] < 0.0


def test_autopilot_step_reaches_the_command_whatever_the_step() -> None:
    # eq. 47: unit static gain, the exact discretisation independent of dt
    lag = E72_AUTOPILOT.roll
    out = {}
    for dt in (0.05, 1.0):
        y, yd = np.zeros(1), np.zeros(1)
        u = np.array([10.0 * DEG])
        for _ in range(round(20.0 / dt)):
            y, yd = lag.step(y, yd, u, dt)
        out[dt] = float(y[0])
    assert out[1.0] == pytest.approx(10.0 * DEG, rel=1e-3)
    assert out[0.05] == pytest.approx(out[1.0], rel=1e-9)


def test_speed_lag_damping_matches_the_papers_constants() -> None:
    # tau v'' + v' + k v = k u: zeta = 1 / (2 sqrt(k tau)); E72's values give ~0.6 and ~0.8
    for lag, zeta in ((E72_AUTOPILOT.speed, 0.60), (E72_AUTOPILOT.roll, 0.80)):
        assert 1.0 / (2.0 * math.sqrt(lag.k * lag.tau)) == pytest.approx(zeta, abs=0.02)
    assert isinstance(E72_AUTOPILOT.roll, SecondOrderLag)
