"""``app.schemas.plan_json``: the plan answer written directly is what ``PlanOut`` serialises
to, field for field, and the client-chosen trajectory sampling keeps the entry, gate and
threshold."""

from __future__ import annotations

import json
from datetime import UTC, datetime, timedelta
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import weather
from app.schemas.plan_json import FIELDS, iso_instants, plan_json, sample_indices
from app.schemas.plans import PlanIn, PlanOut, TrajectoryPointOut
from planner.performance import performance
from planner.plan import plan_flight
from radar_analysis.library_io import load_library

DATA = Path(__file__).resolve().parents[1] / "data"
LIB = load_library(DATA / "planner" / "esgg_path_library.json")
ERA5 = weather.load(DATA / "weather" / "esgg_weather_190410.nc")
ENTRY = datetime(2019, 4, 10, 13, 0, tzinfo=UTC)


def _plan(**kw: object) -> tuple[PlanIn, PlanOut, object]:
    doc = {"callsign": "SAS123", "aircraft_type": "A320", "path_library_id": "x",
           "entry_time": ENTRY, "sta": ENTRY + timedelta(minutes=17), **kw}  # fmt: skip
    body = PlanIn.model_validate(doc)
    plan = plan_flight(LIB, "A320", body.entry_time, ERA5, sta=body.sta)
    full = PlanOut.from_domain(body, plan, performance("A320"), "grib:era5")
    return body, full, plan


def test_the_written_answer_is_what_the_model_serialises_to() -> None:
    body, full, plan = _plan()
    out = PlanOut.from_domain(body, plan, performance("A320"), "grib:era5", with_trajectory=False)
    n = plan.trajectory.time.shape[0]
    got = json.loads(plan_json(out, plan.trajectory, np.arange(n)))
    want = json.loads(full.model_dump_json())
    assert got.keys() == want.keys()
    assert len(got["trajectory"]) == n > 100
    assert got == want  # every field, every sample (times as the same strings)


@settings(max_examples=200, deadline=None)
@given(st.floats(0.0, 4e9), st.integers(0, 999_999))
def test_instants_are_written_as_pydantic_writes_aware_datetimes(s: float, us: int) -> None:
    t = float(int(s)) + us / 1e6
    point = {"time": datetime.fromtimestamp(t, tz=UTC), **dict.fromkeys(FIELDS, 0.0)}
    want = json.loads(TrajectoryPointOut(**point).model_dump_json())["time"]  # type: ignore[arg-type]
    assert iso_instants(np.array([t]))[0] == want


def test_client_chosen_sampling_keeps_entry_gate_and_threshold() -> None:
    _, _, plan = _plan()
    t = plan.trajectory.time
    idx = sample_indices(t, 60.0, (plan.gate_index,))
    assert idx[0] == 0 and idx[-1] == t.size - 1 and plan.gate_index in idx
    assert np.all(np.diff(idx) > 0)
    assert len(idx) <= (t[-1] - t[0]) // 60 + 4  # about one a minute, not one a kilometre
    gaps = np.diff(t[idx])
    assert gaps.max() <= 60.0 + np.diff(t).max() + 1e-9
    assert sample_indices(t, None, ()).tolist() == list(range(t.size))


def test_non_finite_trajectories_are_refused() -> None:
    _, _, plan = _plan()
    plan.trajectory.tas[3] = np.nan
    with pytest.raises(ValueError, match="non-finite"):
        plan_json(PlanOut.model_construct(), plan.trajectory, np.arange(5))
