import numpy as np
import pytest

from planner.errors import SchedulingError
from planner.scheduling.separation import (
    SeparationRules,
    final_groundspeed,
    runway_separation,
    wake_category,
)
from planner.units import KT, NM
from planner.wind import SteadyWind


def test_icao_heavy_light_distance_to_time():
    # ICAO Doc 4444: H -> L 6 NM; follower at 120 kt -> 180 s (ROT of the heavy is 60 s)
    s = runway_separation(["H", "L"], SeparationRules("icao"), [140 * KT, 120 * KT])
    assert s[0, 1] == pytest.approx(6 * NM / (120 * KT))
    # L -> H: MRS 3 NM at 140 kt = 77.1 s, above the light's 45 s ROT
    assert s[1, 0] == pytest.approx(3 * NM / (140 * KT))


def test_recat_a_behind_f_and_rot():
    rules = SeparationRules("recat_eu")
    s = runway_separation(["A", "F", "D"], rules, [150 * KT, 100 * KT, 100 * KT])
    assert s[0, 1] == pytest.approx(8 * NM / (100 * KT))  # RECAT-EU A -> F 8 NM
    assert s[1, 2] == pytest.approx(3 * NM / (100 * KT))  # F -> D: MRS
    # ROT dominates a short distance at a high speed: D -> A MRS at 150 kt is 72 s > 55 s
    assert s[2, 0] == pytest.approx(max(3 * NM / (150 * KT), 55.0))


def test_headwind_lengthens_separation():
    rules = SeparationRules("icao")
    # runway heading 030, wind from 030 at 20 kt: pure headwind of 20 kt
    u, v = -20 * KT * np.sin(np.radians(30)), -20 * KT * np.cos(np.radians(30))
    gs = final_groundspeed(["H", "M"], rules, wind=SteadyWind(u, v), heading_deg=30.0)
    assert gs == pytest.approx([125 * KT, 115 * KT])
    calm = runway_separation(["H", "M"], rules, final_groundspeed(["H", "M"], rules))
    windy = runway_separation(["H", "M"], rules, gs)
    assert windy[0, 1] == pytest.approx(5 * NM / (115 * KT))
    assert windy[0, 1] > calm[0, 1]


def test_wake_categories_from_openap():
    assert wake_category("A388") == "J"
    assert wake_category("B744") == "H"
    assert wake_category("A320") == "M"
    assert wake_category("A320", "recat_eu") == "D"
    assert wake_category("E190", "recat_eu") == "E"
    assert wake_category("B744", "recat_eu") == "B"


def test_unknown_category_names_its_index():
    with pytest.raises(SchedulingError) as err:
        runway_separation(["H", "Q"], SeparationRules(), [70.0, 70.0])
    assert err.value.loc == ("aircraft", 1, "wake_category")
