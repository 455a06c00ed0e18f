"""``POST /v1/trajectories/synthesize`` on the paper's worked example (acceptance 1 and 3).

The request is app/demo/synthesis/erzberger_example.json: the corrected Table 1 of Erzberger &
Pecsvaradi (1972) with the ft/s speeds converted to kt; results are compared in ft and ft/s
against the printed Table 2 with the tolerances of ERZBERGER_EXAMPLE.md.
"""

from __future__ import annotations

import copy
import math

import pytest

from app.schemas.trajectories import EXAMPLE
from planner.synthesis import RunwayFrame
from planner.units import DEG, FT

FT_S_PER_KT = 1852.0 / 3600.0 / 0.3048  # kt -> ft/s

URL = "/v1/trajectories/synthesize"


def _post(client, headers, body):
    r = client.post(URL, json=body, headers=headers)
    assert r.status_code == 200, r.text
    return r.json()


def _near(rows, x, y):
    return min(rows, key=lambda c: math.hypot(c["x_ft"] - x, c["y_ft"] - y))


def test_worked_example_through_the_api(client, viewer_headers):
    out = _post(client, viewer_headers, EXAMPLE)
    assert out["feasible"] is True, out["diagnostics"]
    rows = out["commands"]
    # Path geometry: Table 2 rows 2, 3, 5, 6 within 2 ft, headings within 0.1°.
    for x, y, psi in [
        (3249.6, 0, 0),
        (6187.8, 1285.9, 47.3),
        (11091.6, 6594.7, 47.3),
        (15000, 0, -166.0),
    ]:
        c = _near(rows, x, y)
        assert math.hypot(c["x_ft"] - x, c["y_ft"] - y) < 2.0
        assert abs(c["heading_deg"] - psi) < 0.1
    # Flight-path angles of every leg (6.2, 3.6, -2.0, -7.5 printed) within 0.1°.
    fpas = {round(c["fpa_deg"], 1) for c in rows[:-1]}
    for g in (6.2, 3.6, -2.0, -7.5):
        assert any(abs(f - g) <= 0.1 for f in fpas), fpas
    # Waypoint altitudes at the ends of turns: WP2 (600 ft, row 3), WP3 (2000 ft, row 6),
    # WP6 (590 ft), touchdown 0 ft.
    assert _near(rows, 6187.8, 1285.9)["altitude_ft"] == pytest.approx(600.0, abs=1e-6)
    assert _near(rows, 15000, 0)["altitude_ft"] == pytest.approx(2000.0, abs=1e-6)
    assert _near(rows, -4500, 0)["altitude_ft"] == pytest.approx(590.0, abs=1e-6)
    assert rows[-1]["altitude_ft"] == pytest.approx(0.0, abs=1e-6)
    # Time control: WP6 at 300.0 ± 0.5 s, touchdown at 350.0 ± 0.5 s.
    wp6 = _near(rows, -4500, 0)
    assert wp6["t_s"] == pytest.approx(300.0, abs=0.5)
    assert rows[-1]["t_s"] == pytest.approx(350.0, abs=0.5)
    # Airspeed inside the waypoints' ranges and |dVa/dt| <= 1.5 ft/s² (commanded).
    for c in rows:
        assert abs(c["accel_kt_s"]) * FT_S_PER_KT <= 1.5 + 1e-6
        assert 110.0 - 1e-3 <= c["airspeed_kt"] * FT_S_PER_KT <= 304.0 + 1e-3
    # Va on the WP3 leg within 1 ft/s of 227.9-228.2 ft/s.
    for c in rows:
        if 64.0 <= c["t_s"] <= 150.0:
            assert 226.9 <= c["airspeed_kt"] * FT_S_PER_KT <= 229.2
    # Time windows: Tmax 324/376 ± 2 s; Tmin in [248, 264] and [291, 307].
    w6, w7 = out["time_windows"]
    assert (w6["waypoint_index"], w7["waypoint_index"]) == (5, 6)
    assert w6["t_max_s"] == pytest.approx(324.0, abs=2.0)
    assert w7["t_max_s"] == pytest.approx(376.0, abs=2.0)
    assert 248.0 <= w6["t_min_s"] <= 264.0
    assert 291.0 <= w7["t_min_s"] <= 307.0
    assert w6["t_assigned_s"] == 300.0 and w7["t_assigned_s"] == 350.0
    # Samples every 10 s, from 0 to the touchdown.
    assert out["samples"][0]["t_s"] == 0.0
    assert out["samples"][-1]["t_s"] == pytest.approx(350.0, abs=0.5)


def test_waypoints_too_close(client, viewer_headers):
    body = copy.deepcopy(EXAMPLE)
    body["waypoints"][4].update(x_ft=3700.0, y_ft=-2400.0)  # WP5 within 1000 ft of WP4
    out = _post(client, viewer_headers, body)
    assert out["feasible"] is False
    # The short WP4-WP5 leg cannot hold both turns: "waypoints 3 and 4 are too close".
    d = next(d for d in out["diagnostics"] if set(d["waypoint_indices"]) == {3, 4})
    assert "too close" in d["message"]
    assert out["commands"] == []


def test_turns_overlap(client, viewer_headers):
    body = copy.deepcopy(EXAMPLE)
    body["waypoints"][3].update(x_ft=14000.0, y_ft=-1000.0)
    out = _post(client, viewer_headers, body)
    assert out["feasible"] is False
    assert out["diagnostics"][0]["code"] == "turns_overlap"
    assert out["diagnostics"][0]["waypoint_indices"] == [2, 3]


def test_previous_waypoint_inside_turn_circle(client, viewer_headers):
    body = copy.deepcopy(EXAMPLE)
    body["waypoints"][4].update(x_ft=-4200.0, y_ft=1000.0)
    out = _post(client, viewer_headers, body)
    assert out["feasible"] is False
    assert out["diagnostics"][0]["code"] == "inside_turn_circle"
    assert out["diagnostics"][0]["waypoint_indices"] == [4, 5]


def test_unreachable_time_reported_with_window(client, viewer_headers):
    body = copy.deepcopy(EXAMPLE)
    body["waypoints"][5]["time_s"] = 400.0  # beyond Tmax ≈ 324 s
    body["waypoints"][6]["time_s"] = 450.0
    out = _post(client, viewer_headers, body)
    assert out["feasible"] is False
    d = next(d for d in out["diagnostics"] if d["code"] == "time_outside_window")
    assert d["waypoint_index"] == 5
    w6 = out["time_windows"][0]
    assert w6["t_assigned_s"] == 400.0
    assert w6["t_max_given_previous_s"] < 400.0
    assert w6["t_achieved_s"] == pytest.approx(w6["t_max_given_previous_s"], abs=1e-6)


def test_latlon_waypoints_with_runway(client, viewer_headers):
    # The same example placed on a runway (threshold 57.66 N 12.28 E, heading 210°):
    # waypoints given in lat/lon come back at the same runway-frame positions.
    xy = _post(client, viewer_headers, EXAMPLE)
    body = copy.deepcopy(EXAMPLE)
    body["runway"] = {"threshold_lat_deg": 57.66, "threshold_lon_deg": 12.28, "heading_deg": 210}
    placed = _post(client, viewer_headers, body)
    ll = copy.deepcopy(body)
    frame = RunwayFrame(57.66, 12.28, 210 * DEG)
    for w in ll["waypoints"]:
        lat, lon = frame.to_latlon(w.pop("x_ft") * FT, w.pop("y_ft") * FT)
        w["lat_deg"], w["lon_deg"] = float(lat), float(lon)
    # The wind is true: from 210° is a headwind on this runway, as from 0° was without one.
    ll["wind"]["direction_from_deg"] = 210.0
    out = _post(client, viewer_headers, ll)
    assert out["feasible"] is True
    for a, b in zip(out["commands"], xy["commands"], strict=True):
        assert math.hypot(a["x_ft"] - b["x_ft"], a["y_ft"] - b["y_ft"]) < 0.01
        assert a["t_s"] == pytest.approx(b["t_s"], abs=0.02)
        assert a["heading_true_deg"] == pytest.approx((b["heading_deg"] + 210.0) % 360.0, abs=1e-6)
    assert placed["commands"][0]["lat_deg"] is not None


def test_needs_a_key_and_validates(client, viewer_headers):
    assert client.post(URL, json=EXAMPLE).status_code == 401
    body = copy.deepcopy(EXAMPLE)
    body["waypoints"][1]["speed_min_kt"] = -5
    r = client.post(URL, json=body, headers=viewer_headers)
    assert r.status_code == 422
    assert r.headers["content-type"].startswith("application/problem+json")


def test_cli_prints_the_command_table(capsys):
    from app.cli import main

    code = main(["synthesize", "--example"])
    out = capsys.readouterr().out
    assert code == 0
    rows = [ln for ln in out.splitlines() if ln[:3].strip().isdigit()]
    assert len(rows) == 17  # as the paper's Table 2
    assert "Tmin/Tmax to waypoint 5" in out and "feasible" in out


@pytest.mark.parametrize(
    "change",
    [
        lambda b: b["waypoints"][1].update(kind="initial"),
        lambda b: b["waypoints"][6].update(time_s=250.0),  # before WP6's 300 s
        lambda b: b["waypoints"][3].pop("turn_radius_ft"),  # no radius and no max_bank_deg
        lambda b: b["waypoints"][2].update(lat_deg=57.0, lon_deg=12.0),  # both positions
    ],
)
def test_malformed_inputs_are_422(client, viewer_headers, change):
    body = copy.deepcopy(EXAMPLE)
    change(body)
    r = client.post(URL, json=body, headers=viewer_headers)
    assert r.status_code == 422, r.text
    assert r.json()["errors"]


def test_max_bank_derives_radii(client, viewer_headers):
    # Eq. 1: without radii the turns use R = (Va_max + |wind|)² / (g tan φ_max).
    body = copy.deepcopy(EXAMPLE)
    for w in body["waypoints"]:
        w.pop("turn_radius_ft")
    body["max_bank_deg"] = 45.0
    body["waypoints"][5].pop("time_s")
    body["waypoints"][6].pop("time_s")
    out = _post(client, viewer_headers, body)
    g_ft = 9.80665 / 0.3048
    r2 = (304.0 + 25.0) ** 2 / (g_ft * math.tan(math.radians(45.0)))  # WP2: max 304 ft/s
    turn2 = next(t for t in out["turns"] if t["waypoint_index"] == 1)
    assert turn2["radius_ft"] == pytest.approx(r2, rel=1e-3)
    # Every turn's bank then stays inside the limit (the radius is sized for the fastest case).
    assert all(t["max_bank_deg"] <= 45.0 + 1e-6 for t in out["turns"])


def test_tiny_acceleration_is_a_422(client, viewer_headers):
    # fuzz regression: accel_kt_s 5e-324 gave NaN in planner/synthesis/speed.py (a 500)
    body = copy.deepcopy(EXAMPLE)
    body["accel_kt_s"] = 5e-324
    r = client.post(URL, json=body, headers=viewer_headers)
    assert r.status_code == 422
    assert [e["loc"] for e in r.json()["errors"]] == [["accel_kt_s"]]


def test_library_errors_name_the_request_field():
    from app.schemas.trajectories import http_loc

    assert http_loc(("accel",)) == ("body", "accel_kt_s")
    assert http_loc(("waypoints", 3, "speed_min")) == ("body", "waypoints", 3, "speed_min_kt")
