"""Tests of planner.atmosphere (CAS/Mach/TAS with a forecast temperature)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from openap import aero

from planner.atmosphere import cas_to_tas, mach_to_tas, tas_to_cas, tas_to_mach


def test_isa_matches_openap() -> None:
    # with no temperature given the ISA is used: identical to openap.aero's conversions
    cas = np.array([120.0, 150.0, 180.0])
    alt = np.array([0.0, 3000.0, 10000.0])
    assert cas_to_tas(cas, alt) == pytest.approx(aero.cas2tas(cas, alt), rel=1e-12)
    assert mach_to_tas(0.78, 11000.0) == pytest.approx(aero.mach2tas(0.78, 11000.0), rel=1e-12)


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
