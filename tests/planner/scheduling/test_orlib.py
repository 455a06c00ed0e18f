import numpy as np
import pytest

from planner.errors import SchedulingError
from planner.scheduling.orlib import parse_airland, read_airland


def test_airland1_header_and_first_plane(airland_dir):
    inst = read_airland(airland_dir / "airland1.txt")
    # values read by eye from the first lines of airland1.txt (tests/data/airland)
    assert inst.problem.n == 10
    assert inst.freeze_time == 10.0
    p = inst.problem
    assert (p.earliest[0], p.target[0], p.latest[0]) == (129.0, 155.0, 559.0)
    assert (p.cost_early[0], p.cost_late[0]) == (10.0, 10.0)
    assert p.separation[0, 1] == 3.0 and p.separation[1, 0] == 3.0
    assert p.separation[0, 0] == 0.0  # the file's 99999 diagonal is dropped
    assert inst.appearance[0] == 54.0


def test_every_instance_parses(airland_dir):
    sizes = {1: 10, 2: 15, 3: 20, 4: 20, 5: 20, 6: 30, 7: 44, 8: 50, 9: 100, 10: 150}
    for k, n in sizes.items():
        p = read_airland(airland_dir / f"airland{k}.txt").problem
        assert p.n == n
        assert np.all(p.earliest <= p.target) and np.all(p.target <= p.latest)


def test_wrong_token_count_is_refused():
    with pytest.raises(SchedulingError):
        parse_airland("2 10 1 2 3 4 5 6 99999 1")
