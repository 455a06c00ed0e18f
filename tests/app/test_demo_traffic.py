"""The demo opens on the real ESGG morning: its traffic fed through surveillance."""

from __future__ import annotations

from pathlib import Path

from fastapi.testclient import TestClient

from app.demo import DEMO_DIR
from app.main import create_app
from app.services.demo_traffic import DEMO_MOMENT, HISTORY_S, PERIOD_S, demo_batches
from app.services.encoding import iso
from planner.units import to_posix
from tests.conftest import make_settings

END = to_posix(iso(DEMO_MOMENT))


def test_batches_are_the_radar_picture_before_the_moment() -> None:
    batches = demo_batches(DEMO_DIR, END, HISTORY_S, PERIOD_S)
    assert len(batches) == int(HISTORY_S / PERIOD_S)
    last_seen: dict[str, float] = {}
    for body in batches:
        for r in body.reports:
            t = to_posix(r.time)
            assert END - HISTORY_S < t <= END
            assert t > last_seen.get(r.callsign, -1.0)  # each flight's reports in time order
            last_seen[r.callsign] = t
            assert r.groundspeed_kt is not None and 100 < r.groundspeed_kt < 600
    # the file's flight ids without their date prefix, as a feed would report them
    assert {"BLX9015", "KLM1153", "SAS71L"} <= set(last_seen)


def test_the_demo_schedule_is_the_real_sequence_at_the_moment(tmp_path: Path) -> None:
    settings = make_settings(tmp_path, load_demo=True, demo_traffic=True)
    with TestClient(create_app(settings)) as c:
        s = c.get("/v1/airports/ESGG/schedule").json()
        assert iso(s["generated_at"].replace("Z", "+00:00")) == iso(DEMO_MOMENT)
        seq = {e["callsign"]: e for e in s["sequence"]}
        real = {cs for cs, e in seq.items() if e["eta_window"]["source"] == "surveillance"}
        assert {"BLX9015", "KLM1153", "SAS71L"} <= real
        # the ones in contact for a while are frozen; the hand flights of 08:00Z are not
        assert any(seq[cs]["frozen"] for cs in real)
        assert not any(seq[cs]["frozen"] for cs in seq if cs.startswith("DEMO"))
        pos = {p["callsign"]: p for p in c.get("/v1/airports/ESGG/positions").json()["items"]}
        assert pos["KLM1153"]["source"] == "surveillance"
        assert pos["KLM1153"]["altitude_ft"] is not None
