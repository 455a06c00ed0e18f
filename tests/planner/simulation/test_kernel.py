"""The compiled step loop (planner.simulation.kernel) flies as the numpy loop it replaced.

The pinned figures are those of the numpy formulation (main at 2fca4e7, before the kernel),
to float noise: Fig. 9's circle from the two initial offsets (E72 response and ideal command
following, calm and with the 5 kt wind error, with and without the estimator), a run stopping
by itself once every aircraft has crossed its end (records every 7 steps), and the E72 worked
example with and without time control and the estimator, and an openap type (forces).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from planner.simulation import (
    InitialOffset,
    SimulationConfig,
    UniformWindError,
    circle,
    from_synthesis,
    from_types,
    simulate,
    stack,
    stol,
)
from planner.units import DEG, FT, KT, uv_from_wind
from planner.wind import CALM, SteadyWind
from tests.planner.synthesis.example import run

OFFSETS = InitialOffset(
    along=np.array([0.0, -200.0]) * FT,
    cross=np.array([-250.0, 250.0]) * FT,
    heading=np.array([10.0, -10.0]) * DEG,
)
FT_NOISE = 1e-6  # [ft]: float noise on a closed loop of 567 steps
S_NOISE = 1e-6  # [s]


@pytest.fixture(scope="module")
def ring():  # type: ignore[no-untyped-def]
    return circle(1220.0 * FT, 135.0 * FT, dt=0.1)


def test_fig9_offsets_as_before(ring) -> None:  # type: ignore[no-untyped-def]
    cfg = SimulationConfig(dt=0.1, duration=56.7)
    res = simulate(stack([ring, ring]), stol(2), CALM, CALM, cfg, OFFSETS)
    err = res.position_error() / FT
    assert err[:, 300] == pytest.approx([41.90883837618061, 36.35388039395382], abs=FT_NOISE)
    assert err[:, -1] == pytest.approx([4.975647050210029, 10.498920112667047], abs=FT_NOISE)
    assert res.max_bank == pytest.approx([0.4505703616388625, 0.47283995840355003], abs=1e-9)
    ideal = simulate(
        stack([ring, ring]), stol(2), CALM, CALM, replace(cfg, response="ideal"), OFFSETS
    )
    assert ideal.position_error()[:, -1] / FT == pytest.approx(
        [18.19320583729769, 17.360387353500396], abs=FT_NOISE
    )


def test_fig9_wind_error_as_before(ring) -> None:  # type: ignore[no-untyped-def]
    cfg = SimulationConfig(dt=0.1, duration=56.7)
    wind = SteadyWind(*uv_from_wind(8.45 * FT, 0.0))
    res = simulate(ring, stol(1), wind, CALM, cfg)
    assert res.position_error()[0, -1] / FT == pytest.approx(174.33522692500782, abs=FT_NOISE)
    est = replace(cfg, wind_estimator=True, estimator_time_constant=5.0)
    res = simulate(ring, stol(1), wind, CALM, est)
    assert res.position_error()[0, -1] / FT == pytest.approx(19.63502010535014, abs=FT_NOISE)


def test_run_stops_after_every_end_and_records_every_k_steps(ring) -> None:  # type: ignore[no-untyped-def]
    cfg = SimulationConfig(dt=0.1, record_every=7)
    res = simulate(stack([ring, ring]), stol(2), CALM, CALM, cfg, OFFSETS)
    # both cross the end (56.7 s) and the run stops at the next 20-step check, not at the
    # reference's 86.7 s span
    assert res.steps == 581
    assert res.time.size == 83 and res.time[1] == pytest.approx(0.7)
    assert res.along_error[1, -1] == pytest.approx(1.8697387488817054, abs=1e-6)
    assert res.end_time_error == pytest.approx(
        [-0.025250338988158205, -0.04793268470236001], abs=S_NOISE
    )


def test_e72_example_as_before() -> None:
    ref = from_synthesis(run(), dt=0.5)
    fc = SteadyWind(*uv_from_wind(25.0 * FT, 0.0))
    res = simulate(ref, stol(1), fc, fc, SimulationConfig(dt=0.5))
    assert res.end_time_error[0] == pytest.approx(0.0009535345982953913, abs=S_NOISE)
    assert res.gate_time_error[0] == pytest.approx(-0.10861633431312612, abs=S_NOISE)
    truth = UniformWindError(fc, *uv_from_wind(10.0 * KT, 0.0))
    cfg = SimulationConfig(
        dt=0.5, time_control=(True, False, True), wind_estimator=(False, False, True)
    )
    res = simulate(stack([ref] * 3), stol(3), truth, fc, cfg)
    assert res.end_time_error == pytest.approx(
        [4.812412963812278, 18.3730112406638, -0.015407009025636853], abs=S_NOISE
    )
    assert res.gate_time_error == pytest.approx(
        [3.7885802695185475, 7.231496786489629, -0.3010363143653194], abs=S_NOISE
    )


def test_forces_as_before() -> None:
    # an E190 flying E72's STOL reference (slower than its envelope: the speed command is
    # clamped, so it is early) exercises the envelope, thrust and idle limits and the fuel
    ref = from_synthesis(run(), dt=0.5)
    fc = SteadyWind(*uv_from_wind(25.0 * FT, 0.0))
    truth = UniformWindError(fc, *uv_from_wind(10.0 * KT, 90.0))
    cfg = SimulationConfig(dt=0.5, time_control=(True, False))
    res = simulate(stack([ref, ref]), from_types(["E190", "E190"]), truth, fc, cfg)
    assert res.end_time_error == pytest.approx(
        [-16.820110614026532, -32.050346706087964], abs=S_NOISE
    )
    assert res.fuel == pytest.approx([253.5790424483904, 239.33288163839552], abs=1e-6)
    assert res.throttle[:, 200] == pytest.approx([0.46854813993062167, 0.5742375959135684])
    assert res.speed_limited.tolist() == [65.0, 48.0]
