"""Track segmentation helpers: the ground speed derived from positions."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from pyproj import Geod

from radar_analysis.segment import derived_groundspeed

_GEOD = Geod(ellps="WGS84")


def _straight(speed: float, t_true: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    lon, lat, _ = _GEOD.fwd(
        np.full(t_true.size, 12.0),
        np.full(t_true.size, 57.5),
        np.full(t_true.size, 30.0),
        speed * (t_true - t_true[0]),
    )
    return np.asarray(lat), np.asarray(lon)


@settings(max_examples=40, deadline=None)
@given(
    speed=st.floats(60.0, 260.0),
    step=st.sampled_from([1.0, 4.0, 5.0]),
    n=st.integers(8, 60),
    last_fraction=st.floats(0.05, 0.95),
)
def test_speed_of_a_constant_speed_track_with_whole_second_times(
    speed: float, step: float, n: int, last_fraction: float
) -> None:
    """Times rounded to whole seconds (as surveillance gives them), the last sample at an
    arbitrary fraction of a step: every derived speed within 15 % (a point-to-point difference
    over the short last step was off by up to 50 %)."""
    t_true = np.concatenate((np.arange(n) * step, [(n - 1 + last_fraction) * step]))
    lat, lon = _straight(speed, t_true)
    t = np.round(t_true)
    keep = np.concatenate(([True], np.diff(t) > 0))
    gs = derived_groundspeed(t[keep], lat[keep], lon[keep])
    assert np.all(np.abs(gs / speed - 1.0) < 0.15)


def test_the_esgg_end_of_track_pattern() -> None:
    """5 s steps, then a last point 2 s later that is really 2.4 s on: about 207 kt, not 245."""
    v = 207.0 * 0.514444
    t_true = np.concatenate((np.arange(0.0, 60.0, 5.0), [57.4]))
    lat, lon = _straight(v, t_true)
    t = np.concatenate((t_true[:-1], [57.0]))
    gs = derived_groundspeed(t, lat, lon)
    assert abs(gs[-1] / v - 1.0) < 0.07
    assert np.allclose(gs[1:-2], v, rtol=1e-3)
