"""Tests of planner.atmosphere (CAS/Mach/TAS with a forecast temperature)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from openap import aero

from planner.atmosphere import (
    cas_to_tas,
    isa,
    isa_pressure,
    isa_temperature,
    mach_to_tas,
    tas_to_cas,
    tas_to_mach,
)


def test_isa_matches_openap() -> None:
    # with no temperature given the ISA is used: identical to openap.aero's conversions
    cas = np.array([120.0, 150.0, 180.0])
    alt = np.array([0.0, 3000.0, 10000.0])
    assert cas_to_tas(cas, alt) == pytest.approx(aero.cas2tas(cas, alt), rel=1e-12)
    assert mach_to_tas(0.78, 11000.0) == pytest.approx(aero.mach2tas(0.78, 11000.0), rel=1e-12)


@given(st.lists(st.floats(-1000.0, 30000.0), min_size=1, max_size=40))
def test_isa_is_openaps_atmos_to_the_bit(altitudes: list[float]) -> None:
    # the fast ISA (no backend dispatch) is openap.aero.atmos's arithmetic, not an approximation
    h = np.array([*altitudes, 0.0, 11000.0, 20000.0])
    p, t = isa(h)
    p_ref, _, t_ref = aero.atmos(h)
    assert np.array_equal(p, p_ref) and np.array_equal(t, t_ref)
    for x in (altitudes[0], np.float64(altitudes[0]), np.array(altitudes[0])):
        assert float(isa_pressure(x)) == float(aero.pressure(np.asarray(x, dtype=np.float64)))
        assert float(isa_temperature(x)) == float(aero.temperature(np.asarray(x, dtype=np.float64)))
    cas = np.full(h.size, 140.0)
    assert np.array_equal(cas_to_tas(cas, h), cas_to_tas(cas, h, t_ref))


def test_sea_level_isa_cas_equals_tas() -> None:
    # (R_AIR and RHO0 agree to 1e-9, so CAS and TAS agree to 1e-7 m/s)
    assert float(cas_to_tas(100.0, 0.0)) == pytest.approx(100.0, abs=1e-7)


def test_warm_air_raises_tas_at_same_cas() -> None:
    # same pressure, warmer air -> lower density -> higher TAS, ~ sqrt(T/T_isa) (10 K at 3 km)
    t_isa = 288.15 - 0.0065 * 3000.0
    v_isa = float(cas_to_tas(130.0, 3000.0))
    v_warm = float(cas_to_tas(130.0, 3000.0, t_isa + 10.0))
    assert v_warm / v_isa == pytest.approx(np.sqrt((t_isa + 10.0) / t_isa), rel=2e-3)


@given(
    st.floats(60.0, 250.0),
    st.floats(0.0, 13000.0),
    st.floats(-30.0, 30.0),
)
def test_round_trips(cas: float, alt: float, dt: float) -> None:
    t = 288.15 - 0.0065 * min(alt, 11000.0) + dt
    tas = cas_to_tas(cas, alt, t)
    assert float(tas_to_cas(tas, alt, t)) == pytest.approx(cas, rel=1e-9)
    assert float(mach_to_tas(tas_to_mach(tas, alt, t), alt, t)) == pytest.approx(float(tas))
