"""``POST /v1/trajectories/min-fuel`` and the schedule entries' fuel-priced advisories."""

from __future__ import annotations

import pytest

URL = "/v1/trajectories/min-fuel"
BODY = {"aircraft_type": "A320", "mass_kg": 65000, "range_nm": 540}


def test_min_fuel_free_then_required_time(client, viewer_headers):
    r = client.post(URL, json=BODY, headers=viewer_headers)
    assert r.status_code == 200, r.text
    free = r.json()
    assert free["lambda_t_kg_s"] == 0.0
    assert free["range_nm"] == pytest.approx(540.0)
    assert free["profile"][-1]["distance_nm"] == pytest.approx(540.0)
    assert {p["phase"] for p in free["profile"]} == {"climb", "cruise", "descent"}
    w = free["window"]
    assert w["earliest_s"] < free["time_s"] < w["latest_s"]
    t = 0.5 * (w["earliest_s"] + free["time_s"])
    r = client.post(URL, json={**BODY, "required_time_s": t}, headers=viewer_headers)
    assert r.status_code == 200, r.text
    fast = r.json()
    assert fast["time_s"] == pytest.approx(t, abs=1.0)
    assert fast["lambda_t_kg_s"] > 0 and fast["fuel_kg"] > free["fuel_kg"]
    # the same flight priced by its lambda_t instead of its time
    lam = fast["lambda_t_kg_s"]
    r = client.post(URL, json={**BODY, "lambda_t_kg_s": lam}, headers=viewer_headers)
    assert r.json()["time_s"] == pytest.approx(t, abs=30.0)


def test_required_time_outside_the_window_is_422_with_the_window(client, viewer_headers):
    r = client.post(URL, json={**BODY, "required_time_s": 600}, headers=viewer_headers)
    assert r.status_code == 422, r.text
    p = r.json()
    assert p["window"]["earliest_s"] > 600
    assert p["window"]["latest_s"] > p["window"]["earliest_s"]
    assert "required_time_s" in str(p)


def test_route_and_wind(client, viewer_headers):
    route = [{"lat_deg": 50.0, "lon_deg": 5.0}, {"lat_deg": 50.0, "lon_deg": 17.5}]
    calm = client.post(URL, json={"aircraft_type": "B738", "route": route}, headers=viewer_headers)
    assert calm.status_code == 200, calm.text
    west = {"speed_kt": 40, "direction_from_deg": 270}  # a tail wind for this east-bound route
    tail = client.post(
        URL, json={"aircraft_type": "B738", "route": route, "wind": west}, headers=viewer_headers
    )
    assert tail.status_code == 200, tail.text
    assert tail.json()["fuel_kg"] < calm.json()["fuel_kg"]
    assert tail.json()["time_s"] < calm.json()["time_s"]


@pytest.mark.parametrize(
    "body",
    [
        {"aircraft_type": "A320"},  # neither range nor route
        {**BODY, "required_time_s": 4000, "lambda_t_kg_s": 0.1},
        {**BODY, "mass_kg": 900000},
        {**BODY, "aircraft_type": "ZZZZ"},
        {**BODY, "grib_id": "x"},  # a forecast needs a route and a time
    ],
)
def test_bad_requests_are_422(client, viewer_headers, body):
    r = client.post(URL, json=body, headers=viewer_headers)
    assert r.status_code == 422, r.text


def test_schedule_entries_carry_advisory_and_fuel(client, admin_headers, planner_headers):
    airport = {
        "runways": [
            {"id": "03", "threshold_lat_deg": 57.6366, "threshold_lon_deg": 12.2538,
             "heading_deg": 30.0}
        ],
        "feeder_fixes": [
            {"name": "F1", "lat_deg": 57.1, "lon_deg": 11.7, "distance_to_threshold_nm": 40.0}
        ],
    }  # fmt: skip
    assert client.put("/v1/airports/FUEL", json=airport, headers=admin_headers).status_code == 200
    for i, typ in enumerate(["A320", "B738", "A320", "A321"]):
        r = client.put(
            f"/v1/flights/FU{i}",
            headers=planner_headers,
            json={
                "airport_icao": "FUEL",
                "aircraft_type": typ,
                "feeder_fix": "F1",
                "eta_feeder": "2030-01-01T08:00:00Z",  # all at once: the later ones wait
            },
        )
        assert r.status_code == 200, r.text
    seq = client.get("/v1/airports/FUEL/schedule").json()["sequence"]
    delayed = [e for e in seq if e["delay_s"] > 1.0]
    assert delayed
    for e in seq:
        adv = e["advisory"]
        assert e["fuel_kg"] == pytest.approx(adv["fuel_kg"])
        assert sum(a["time_s"] for a in adv["actions"]) == pytest.approx(e["delay_s"], abs=1e-6)
        assert adv["fuel_kg"] <= adv["rule_fuel_kg"] + 1e-6
        assert adv["fuel_kg"] <= adv["all_holding_fuel_kg"] + 1e-6
        for a in adv["actions"]:
            assert a["time_s"] <= adv["windows_s"][a["action"]] + 1e-6
            assert "F1" in a["where"]


def test_fuel_curves_are_warmed_up_off_the_write_path(client):
    from app.services import fuel_advice
    from planner.fuel import absorption

    th, stop = client.app.state.aman.caches["fuel_warm_up"]
    assert th.daemon and th.name == "aman-fuel-curves"
    stop.set()  # the test's own warm-up below is enough
    th.join(timeout=120)
    fuel_advice.warm_up(["A320", "ZZZZ"])  # an unknown type is skipped, not an error
    before = absorption._core.cache_info().misses
    f = fuel_advice.advisory_fields("A320", 300.0, (0.0, 0.0, 300.0), max_path_stretch_s=90.0)
    assert f["fuel_kg"] is not None and f["advisory"]["windows_s"]["path_stretch"] == 90.0
    assert absorption._core.cache_info().misses == before  # priced, nothing built
