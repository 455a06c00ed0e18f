"""Truth = forecast + error: the correlated random wind error has the stated size."""

from __future__ import annotations

import numpy as np
import pytest

from planner.simulation import CorrelatedWindError, UniformWindError, WindErrorSpec
from planner.wind import CALM, SteadyWind


def _points(n: int, seed: int = 0) -> tuple[np.ndarray, ...]:
    rng = np.random.default_rng(seed)
    return (
        58.0 + rng.uniform(-20, 20, n),
        12.0 + rng.uniform(-30, 30, n),
        rng.uniform(0, 10000, n),
        rng.uniform(0, 86400, n),
    )


def test_rms_is_sigma_and_seeded() -> None:
    spec = WindErrorSpec(sigma=3.0, seed=7, lat0=58.0, lon0=12.0, modes=256)
    err = CorrelatedWindError(CALM, spec)
    u, v = err.wind(*_points(4000))
    assert np.sqrt(np.mean(u * u)) == pytest.approx(3.0, rel=0.2)
    assert np.sqrt(np.mean(v * v)) == pytest.approx(3.0, rel=0.2)
    again = CorrelatedWindError(CALM, spec).wind(*_points(10))
    assert np.array_equal(again[0], err.wind(*_points(10))[0])


def test_correlated_over_its_length_not_beyond() -> None:
    spec = WindErrorSpec(sigma=2.0, length=100e3, seed=3, lat0=58.0, lon0=12.0, modes=256)
    err = CorrelatedWindError(CALM, spec)
    lat, lon, h, t = _points(3000, 1)
    du0, _ = err.error(lat, lon, h, t)
    dlat = 10e3 / 111e3  # 10 km north: strongly correlated
    du1, _ = err.error(lat + dlat, lon, h, t)
    dlat_far = 400e3 / 111e3  # 4 correlation lengths: nearly independent
    du2, _ = err.error(lat + dlat_far, lon, h, t)
    assert np.corrcoef(du0, du1)[0, 1] > 0.9
    assert abs(np.corrcoef(du0, du2)[0, 1]) < 0.2


def test_uniform_error_adds_to_the_base() -> None:
    w = UniformWindError(SteadyWind(3.0, -1.0), 1.0, 2.0)
    u, v = w.wind(58.0, 12.0, 1000.0, 0.0)
    assert (float(u), float(v)) == (4.0, 1.0)
    assert float(w.temperature(58.0, 12.0, 0.0, 0.0)) == pytest.approx(288.15)


def test_bad_spec_is_refused() -> None:
    with pytest.raises(ValueError):
        CorrelatedWindError(CALM, WindErrorSpec(sigma=-1.0))
