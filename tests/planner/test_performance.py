"""Tests of the openap performance adapter (planner.performance)."""

from __future__ import annotations

import numpy as np
import pytest
from openap import prop

from planner.errors import UnknownAircraftError
from planner.performance import performance, supported_aircraft
from planner.units import FT, KT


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
