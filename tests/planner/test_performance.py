"""Tests of the openap performance adapter (planner.performance)."""

from __future__ import annotations

import numpy as np
import openap
import pytest
from openap import prop

from planner.errors import OutOfEnvelopeError, UnknownAircraftError
from planner.performance import performance, supported_aircraft
from planner.units import FPM, FT, KT


def test_a320_limits_and_masses_match_openap_data() -> None:
    # expected values: openap's a320.yml (VMO 350 kt, MMO 0.82, MLW 66 t, OEW 42.6 t)
    p = performance("a320")
    ac = prop.aircraft("a320")
    assert p.icao == "A320"
    assert p.model == "a320"
    assert p.envelope.vmo == pytest.approx(ac["vmo"] * KT, rel=1e-12)
    assert p.envelope.mmo == pytest.approx(0.82, abs=1e-12)
    assert p.masses.mlw == pytest.approx(66000.0)
    assert p.masses.oew == pytest.approx(42600.0)
    assert p.masses.oew < p.masses.typical_landing < p.masses.mlw


def test_envelope_is_ordered_and_plausible() -> None:
    # WRAP ranges come as min <= default <= max; approach speeds well below VMO
    e = performance("B738").envelope
    for r in (e.descent_mach, e.descent_cas, e.final_approach_cas, e.landing_cas):
        assert r.min <= r.default <= r.max
    assert 100 * KT < e.cas_min < 160 * KT
    assert e.descent_cas.max <= e.vmo
    assert e.descent_mach.max <= e.mmo + 0.02


def test_synonym_maps_to_an_openap_type() -> None:
    # openap's _synonym.csv maps at76 -> e145
    p = performance("AT76")
    assert p.icao == "AT76"
    assert p.model == "e145"


def test_unknown_type_lists_supported_types() -> None:
    with pytest.raises(UnknownAircraftError) as info:
        performance("ZZZZ")
    err = info.value
    assert err.loc == ("aircraft_type",)
    assert "A320" in err.extra["supported_types"]
    assert err.extra["supported_types"] == supported_aircraft()
    assert "A320" in str(err)


def test_drag_thrust_fuel_in_si() -> None:
    p = performance("A320")
    mass, tas, alt = 60000.0, 230.0, 11000.0
    # lift = weight at cruise: a jet's L/D lies between 14 and 20
    lift_over_drag = mass * 9.80665 / float(p.drag(mass, tas, alt))
    assert 14.0 < lift_over_drag < 20.0
    # idle thrust is a small fraction of the drag; fuel flow in kg/s (cruise ~0.6-0.8 kg/s)
    assert 0.0 < float(p.idle_thrust(tas, alt)) < 0.5 * float(p.drag(mass, tas, alt))
    ff = float(p.fuel_flow(mass, tas, alt))
    assert 0.4 < ff < 1.0
    assert 0.0 < float(p.idle_fuel_flow(tas, alt)) < ff
    # vectorised over points
    out = p.drag(mass, np.array([120.0, 230.0]), np.array([1000 * FT, 35000 * FT]))
    assert out.shape == (2,)


@pytest.mark.parametrize("mass", [699999.0, 5e-324, 0.0, -1.0, float("nan"), float("inf")])
def test_mass_outside_oew_mtow_is_an_envelope_error(mass: float) -> None:
    # fuzz regressions: 699999 kg overflowed exp in openap's fuel law, 5e-324 kg divided by ~0
    # in the descent; the A320's range is openap's OEW 42 600 kg .. MTOW 78 000 kg
    p = performance("A320")
    with pytest.raises(OutOfEnvelopeError) as info:
        p.check_mass(mass, loc=("mass_kg",))
    assert info.value.loc == ("mass_kg",)
    assert info.value.extra["mass_range_kg"] == {"min": 42600.0, "max": 78000.0}
    assert "42600..78000 kg" in info.value.message


def test_mass_range_bounds_are_accepted() -> None:
    p = performance("A320")
    assert p.check_mass(p.masses.oew) == p.masses.oew
    assert p.check_mass(p.masses.mtow) == p.masses.mtow


def test_fuel_flow_matches_openap_enroute_and_never_overflows() -> None:
    p = performance("A320")
    fuel = openap.FuelFlow("a320")
    mass, tas, alt = 60000.0, np.array([120.0, 150.0, 230.0]), np.array([300.0, 1000.0, 11000.0])
    vs = np.array([-5.0, -10.0, 0.0])
    # same formula as openap's FuelFlow.enroute (which takes kt, ft, ft/min and g = 9.81)
    ours = p.fuel_flow(mass, tas, alt, vs)
    theirs = fuel.enroute(mass, tas / KT, alt / FT, vs / FPM)
    np.testing.assert_allclose(ours, theirs, rtol=1e-3)
    # a thrust far beyond the engines' (a 700 t A320, a vertical climb) is capped at 1.2 x
    # max thrust, openap's limiter corner, instead of overflowing exp: finite and equal
    capped = p.fuel_flow(700000.0, tas, alt, vs)
    climb = p.fuel_flow(mass, tas, alt, 1e6)
    assert np.all(np.isfinite(capped)) and np.all(np.isfinite(climb))
    np.testing.assert_allclose(capped, climb, rtol=1e-12)
    assert np.all(capped > ours)
