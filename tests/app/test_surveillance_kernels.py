"""The surveillance batch's fast paths against their references (issue 12 acceptance 5: a
200-flight batch in 200 ms): same answers, whatever the inputs."""

from __future__ import annotations

import math

from hypothesis import given
from hypothesis import strategies as st

from app.services.surveillance_prediction import TrafficTable, traffic_load

T0 = 1554883200.0
_RUNWAYS = st.sampled_from([None, "03", "21", "12"])
_ETAS = st.one_of(st.just(math.nan), st.floats(T0 - 600.0, T0 + 3600.0))
_FLIGHTS = st.dictionaries(
    st.sampled_from([f"F{k:02d}" for k in range(30)]), st.tuples(_RUNWAYS, _ETAS), max_size=30
)


@given(
    _FLIGHTS,
    st.lists(st.tuples(st.sampled_from([f"F{k:02d}" for k in range(34)]), _RUNWAYS, _ETAS)),
    st.floats(T0 - 300.0, T0 + 300.0),
)
def test_traffic_table_counts_as_the_loop(
    etas: dict[str, tuple[str | None, float]],
    changes: list[tuple[str, str | None, float]],
    at: float,
) -> None:
    # every flight's load before and after each prediction of the batch changes one ETA
    # (and a flight not known yet is added), boundaries and NaN ETAs included
    table = TrafficTable(etas)
    etas = dict(etas)
    for cs in [*etas, "NEW"]:
        assert table.load(cs, at).by_runway == traffic_load(etas, cs, at).by_runway
    for cs, runway, eta in changes:
        table.set(cs, runway, eta)
        etas[cs] = (runway, eta)
        for other in etas:
            assert table.load(other, at).by_runway == traffic_load(etas, other, at).by_runway
        edge = [e for _, e in etas.values() if not math.isnan(e)]
        for t in edge[:3]:  # a flight due exactly at the window's ends
            assert table.load(cs, t).by_runway == traffic_load(etas, cs, t).by_runway
            assert (
                table.load(cs, t - 1200.0).by_runway == traffic_load(etas, cs, t - 1200.0).by_runway
            )
