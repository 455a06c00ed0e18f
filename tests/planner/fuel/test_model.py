"""planner.fuel.model: the vectorised polar and fuel law equal openap's."""

from __future__ import annotations

import numpy as np
import pytest

from planner.fuel.model import drag_polar, energy_model, fuel_table, tas_to_mach_inv


@pytest.mark.parametrize("icao", ["A320", "B738", "A333", "AT76", "E190"])
def test_polar_and_fuel_table_equal_openap(icao):
    m = energy_model(icao)
    rng = np.random.default_rng(7)
    h = rng.uniform(0.0, m.ceiling, 500)
    v = rng.uniform(70.0, 280.0, 500)
    mass = rng.uniform(m.perf.masses.oew, m.perf.masses.typical_landing * 1.3, 500)
    polar = drag_polar(m.model)
    d = polar.drag(mass, m.dynamic_pressure_area(v, h), v / tas_to_mach_inv(h))
    np.testing.assert_allclose(d, m.drag(mass, v, h), rtol=1e-4)
    table = fuel_table(m.model)
    t = rng.uniform(0.0, table.thrust[-1], 500)
    np.testing.assert_allclose(table(t), m.fuel_flow(t), rtol=1e-4)
