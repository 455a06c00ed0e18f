"""Path libraries through the HTTP API on the real ESGG tracks (tests/data/PROVENANCE.md):
upload → learning job → GET → GeoJSON → match; PUT (hand-made and round trip), DELETE, the
per-process cache, the demo rows and ``aman paths build --db``. Every error is problem+json."""

from __future__ import annotations

import copy
import csv
import time
from collections.abc import Iterator
from datetime import UTC, datetime
from pathlib import Path
from typing import Any, cast

import numpy as np
import pytest
from fastapi.testclient import TestClient
from pydantic import BaseModel
from pyproj import Geod

from app.cli import main as aman
from app.main import create_app
from app.schemas.radar import MatchIn, PathLibraryBuildIn, PathLibraryIn
from app.settings import get_settings
from app.store.models import Airport, PathLibraryRow
from tests.conftest import DATA, make_settings

ESGG = DATA / "tracks" / "ESGG_190410_actual_trajectories_with_IDs.csv"
EIDW = DATA / "tracks" / "EIDW_PM_WEST_dataset_week2.csv.gz"
PLANNER = {"Authorization": "Bearer planner-key"}
VIEWER = {"Authorization": "Bearer viewer-key"}
GEOD = Geod(ellps="WGS84")
NM_M = 1852.0  # NM -> m (definition)
FT_M = 0.3048  # ft -> m (definition)


def problem(r: Any, status: int) -> dict[str, Any]:
    assert r.status_code == status, r.text
    assert r.headers["content-type"].startswith("application/problem+json"), r.headers
    body: dict[str, Any] = r.json()
    assert body["status"] == status and body["detail"]
    return body


def example(model: type[BaseModel]) -> dict[str, Any]:
    """A deep copy of the model's first /docs example."""
    extra = cast(dict[str, Any], model.model_config.get("json_schema_extra"))
    return copy.deepcopy(cast(dict[str, Any], extra["examples"][0]))


def wait_job(client: TestClient, job_id: str, timeout: float = 60.0) -> dict[str, Any]:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        body: dict[str, Any] = client.get(f"/v1/jobs/{job_id}").json()
        if body["status"] in ("succeeded", "failed"):
            return body
        time.sleep(0.05)
    raise AssertionError(f"job {job_id} did not finish")


def upload_esgg(client: TestClient) -> str:
    r = client.post(
        "/v1/tracks",
        files={"file": (ESGG.name, ESGG.read_bytes(), "text/csv")},
        data={"preset": "esgg"},
        headers=PLANNER,
    )
    assert r.status_code == 201, r.text
    return str(r.json()["id"])


class Built:
    """One app with the ESGG tracks uploaded and one library learnt from them."""

    def __init__(self, client: TestClient, track_set_id: str, job: dict[str, Any]) -> None:
        self.client = client
        self.track_set_id = track_set_id
        self.job = job
        self.library_id = str(job["result"]["path_library_id"])
        self.library: dict[str, Any] = client.get(f"/v1/path-libraries/{self.library_id}").json()


@pytest.fixture(scope="module")
def built(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Built]:
    settings = make_settings(tmp_path_factory.mktemp("pathlib"))
    with TestClient(create_app(settings)) as client:
        ts = upload_esgg(client)
        # Number of flows chosen automatically (the default), as /docs would run it.
        r = client.post(
            "/v1/path-libraries", json={"track_set_id": ts, "airport_icao": "ESGG"}, headers=PLANNER
        )
        assert r.status_code == 202, r.text
        job = wait_job(client, r.json()["job_id"])
        assert job["status"] == "succeeded", job
        yield Built(client, ts, job)


def esgg_flights() -> dict[str, dict[str, np.ndarray]]:
    """The file's flights straight from the CSV (columns per PROVENANCE.md)."""
    cols: dict[str, dict[str, list[float]]] = {}
    with ESGG.open(newline="") as f:
        for row in csv.reader(f):
            c = cols.setdefault(row[2], {"time": [], "alt_ft": [], "lat": [], "lon": []})
            c["time"].append(float(row[1]))
            c["alt_ft"].append(float(row[7]))
            c["lat"].append(float(row[9]))
            c["lon"].append(float(row[10]))
    out = {}
    for fid, c in cols.items():
        order = np.argsort(c["time"], kind="stable")
        out[fid] = {k: np.asarray(v)[order] for k, v in c.items()}
    return out


def distance_nm(lat0: float, lon0: float, lat: np.ndarray, lon: np.ndarray) -> np.ndarray:
    n = lat.size
    _, _, d = GEOD.inv(np.full(n, lon0), np.full(n, lat0), lon, lat)
    return np.asarray(d) / NM_M


# ------------------------------------------------------------------------------------------
# The learnt library


def test_job_result_and_library_contract(built: Built) -> None:
    assert built.job["kind"] == "path_library" and built.job["progress"] == 1.0
    lib = built.library
    assert lib["id"] == built.library_id and lib["airport_icao"] == "ESGG"
    assert lib["source_job_id"] == built.job["id"]
    c = lib["clustering"]
    assert c["method"] == "dtw-ward" and c["n_clusters"] == len(lib["paths"]) >= 3
    assert -1.0 <= c["silhouette"] <= 1.0
    assert c["radius_nm"] == pytest.approx(60.0) and c["track_set_id"] == built.track_set_id
    # PROVENANCE.md: 90 arrivals; each is a member of one path or an outlier.
    members = [m for p in lib["paths"] for m in p["member_ids"]]
    assert len(members) == len(set(members))
    assert len(members) + c["n_outliers"] == 90
    for p in lib["paths"]:
        assert p["n_tracks"] == len(p["member_ids"])
        assert len(p["waypoints"]) >= 2 and p["nominal_time_s"] > 0
        assert p["waypoints"][0]["distance_to_go_nm"] == pytest.approx(p["distance_nm"])
        assert p["waypoints"][-1]["distance_to_go_nm"] == pytest.approx(0.0, abs=1e-9)
        for w in p["waypoints"]:
            for key in ("altitude_ft", "groundspeed_kt"):
                assert w[key]["min"] <= w[key]["median"] <= w[key]["max"]
        sp = p["speed_profile"]
        assert sp[0]["distance_to_go_nm"] == pytest.approx(p["distance_nm"])
        assert sp[0]["time_to_go_s"] == pytest.approx(p["nominal_time_s"])
        assert sp[-1]["distance_to_go_nm"] == 0.0 and sp[-1]["time_to_go_s"] == 0.0


def test_aviation_units_against_stored_si_document(built: Built) -> None:
    with built.client.app.state.aman.sessions() as s:  # type: ignore[attr-defined]
        doc = s.get(PathLibraryRow, built.library_id).document
    for si, out in zip(doc["paths"], built.library["paths"], strict=True):
        assert out["distance_nm"] == pytest.approx(si["distance"] / NM_M, rel=1e-12)
        w_si, w_out = si["waypoints"][0], out["waypoints"][0]
        assert w_out["altitude_ft"]["max"] == pytest.approx(w_si["altitude"]["max"] / FT_M)
        assert w_out["groundspeed_kt"]["median"] == pytest.approx(
            w_si["groundspeed"]["median"] * 3600.0 / NM_M
        )
        # ESGG flows fly 150-450 kt and descend through 2,000-40,000 ft inside 60 NM.
        assert 150 < w_out["groundspeed_kt"]["median"] < 450
        assert 2000 < w_out["altitude_ft"]["median"] < 40000


def test_list_and_filter(built: Built) -> None:
    items = built.client.get("/v1/path-libraries").json()["items"]
    mine = next(i for i in items if i["id"] == built.library_id)
    assert mine["n_paths"] == len(built.library["paths"])
    assert mine["path_ids"] == [p["id"] for p in built.library["paths"]]
    assert mine["method"] == "dtw-ward" and mine["source_job_id"] == built.job["id"]
    assert built.client.get("/v1/path-libraries?airport_icao=eidw").json() == {"items": []}
    esgg = built.client.get("/v1/path-libraries?airport_icao=ESGG").json()["items"]
    assert built.library_id in {i["id"] for i in esgg}


def test_geojson(built: Built) -> None:
    r = built.client.get(f"/v1/path-libraries/{built.library_id}/paths.geojson")
    assert r.status_code == 200
    assert r.headers["content-type"].startswith("application/geo+json")
    fc = r.json()
    assert fc["type"] == "FeatureCollection"
    assert len(fc["features"]) == len(built.library["paths"])
    for f, p in zip(fc["features"], built.library["paths"], strict=True):
        assert f["type"] == "Feature" and f["geometry"]["type"] == "LineString"
        assert f["geometry"]["coordinates"] == [
            [w["lon_deg"], w["lat_deg"]] for w in p["waypoints"]
        ]
        assert f["properties"]["path_id"] == p["id"]
        assert f["properties"]["distance_nm"] == pytest.approx(p["distance_nm"])
        assert f["properties"]["nominal_time_s"] == pytest.approx(p["nominal_time_s"])
    problem(built.client.get("/v1/path-libraries/nope/paths.geojson"), 404)


# ------------------------------------------------------------------------------------------
# Matching


def _query(flight: dict[str, np.ndarray], keep: np.ndarray) -> dict[str, Any]:
    return {
        "points": [
            {
                "time": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime(flight["time"][i])),
                "lat_deg": float(flight["lat"][i]),
                "lon_deg": float(flight["lon"][i]),
                "altitude_ft": float(flight["alt_ft"][i]),
            }
            for i in np.flatnonzero(keep)
        ]
    }


def _posix(iso: str) -> float:
    return datetime.fromisoformat(iso.replace("Z", "+00:00")).timestamp()


MATCH_FIELDS = {
    "path_id",
    "distance_nm",
    "distance_to_go_nm",
    "nominal_time_to_go_s",
    "time_to_go_s",
    "speed_ratio",
    "altitude_excess_ft",
}


def test_match_real_arrival_up_to_40_nm(built: Built) -> None:
    lib = built.library
    lat0, lon0 = lib["clustering"]["airport_lat_deg"], lib["clustering"]["airport_lon_deg"]
    flights = esgg_flights()
    owner = {m: p["id"] for p in lib["paths"] for m in p["member_ids"]}
    # The first (by id) member flight that starts at least 55 NM out.
    fid = next(
        f
        for f in sorted(owner)
        if distance_nm(lat0, lon0, flights[f]["lat"][:1], flights[f]["lon"][:1])[0] >= 55
    )
    fl = flights[fid]
    d = distance_nm(lat0, lon0, fl["lat"], fl["lon"])
    keep = np.cumsum(d < 40) == 0  # the track up to its first point inside 40 NM
    r = built.client.post(
        f"/v1/path-libraries/{built.library_id}/match", json=_query(fl, keep), headers=VIEWER
    )
    assert r.status_code == 200, r.text
    m = r.json()
    assert m["path_id"] == owner[fid]
    assert m["candidates"][0]["path_id"] == m["path_id"]
    assert len(m["candidates"]) == len(lib["paths"])
    assert [c["distance_nm"] for c in m["candidates"]] == sorted(
        c["distance_nm"] for c in m["candidates"]
    )
    # Truth from the file: the rest of the flight after the last query point.
    last = int(np.flatnonzero(keep)[-1])
    actual_time = fl["time"][-1] - fl["time"][last]
    _, _, steps = GEOD.inv(
        fl["lon"][last:-1], fl["lat"][last:-1], fl["lon"][last + 1 :], fl["lat"][last + 1 :]
    )
    actual_dtg = float(np.sum(steps)) / NM_M
    # An in-sample flow member: nominal time and distance to go within 10% of its own.
    assert m["nominal_time_to_go_s"] == pytest.approx(actual_time, rel=0.10)
    assert m["distance_to_go_nm"] == pytest.approx(actual_dtg, rel=0.10)
    # The time to go conditioned on the flight's speed and altitude (the library's learnt time
    # model) within 60 s of the file's: the anchor is that a flow-median predictor is
    # off by about a minute, which the matcher must beat. In sample, over the 31 members that
    # begin beyond 45 NM (cut at 40 NM as here), the conditioned error has sigma 36 s and
    # median |error| 23 s (nominal alone: 43 s and 32 s); this flight (BLX9015 when written,
    # 752 s to go) is at -36 s conditioned, -62 s nominal.
    assert m["time_to_go_s"] == pytest.approx(actual_time, abs=60.0)
    # It came in slower than its flow (ratio < 1), so it is predicted later than the nominal.
    if m["speed_ratio"] < 0.98:
        assert m["time_to_go_s"] > m["nominal_time_to_go_s"]
    model = lib["clustering"]["time_model"]
    assert model["ratio_min"] <= m["speed_ratio"] <= model["ratio_max"]
    # The last point's altitude against the path's waypoint medians (flows descend through
    # 2,000-40,000 ft): a member is within the spread of its flow, not thousands of feet off.
    assert abs(m["altitude_excess_ft"]) < 5000
    # ETA at the path's end = last point's time + conditioned time to go.
    last_iso = _query(fl, keep)["points"][-1]["time"]
    assert m["eta_path_end"].endswith("Z")
    assert _posix(m["eta_path_end"]) == pytest.approx(_posix(last_iso) + m["time_to_go_s"])
    for c in m["candidates"]:
        assert set(c) >= MATCH_FIELDS
    assert {k: m["candidates"][0][k] for k in MATCH_FIELDS} == {k: m[k] for k in MATCH_FIELDS}


def test_learnt_time_model_in_aviation_units(built: Built) -> None:
    model = built.library["clustering"]["time_model"]
    with built.client.app.state.aman.sessions() as s:  # type: ignore[attr-defined]
        si = s.get(PathLibraryRow, built.library_id).document["clustering"]["time_model"]
    assert model["speed_decay_nm"] == pytest.approx(si["speed_decay"] / NM_M, rel=1e-12)
    assert model["altitude_time_s_per_ft"] == pytest.approx(si["altitude_time"] * FT_M, rel=1e-12)
    assert model["speed_window_s"] == si["speed_window"] in (30.0, 60.0, 120.0)
    assert [model["ratio_min"], model["ratio_max"]] == list(si["ratio_limits"])
    assert 0.0 <= model["speed_decay_nm"] <= 120.0  # fit_time_model's candidates


def test_match_uses_the_stored_time_model(built: Built) -> None:
    c = built.client
    drop = ("id", "created_at", "updated_at", "source_job_id")
    body = copy.deepcopy({k: v for k, v in built.library.items() if k not in drop})
    # Speed and altitude ignored: the conditioned time is the nominal one.
    body["clustering"]["time_model"] = {"speed_decay_nm": 0, "altitude_time_s_per_ft": 0}
    assert c.put("/v1/path-libraries/tm-off", json=body, headers=PLANNER).status_code == 201
    # A deviation that never decays: the whole remaining time scales with the speed ratio.
    body["clustering"]["time_model"] = {"speed_decay_nm": 1000, "altitude_time_s_per_ft": 0}
    assert c.put("/v1/path-libraries/tm-long", json=body, headers=PLANNER).status_code == 201
    q = example(MatchIn)  # TAY143K from 62 to 40 NM out, 35 s apart
    off = c.post("/v1/path-libraries/tm-off/match", json=q, headers=VIEWER).json()
    assert off["time_to_go_s"] == pytest.approx(off["nominal_time_to_go_s"], rel=1e-9)
    long = c.post("/v1/path-libraries/tm-long/match", json=q, headers=VIEWER).json()
    assert long["speed_ratio"] == off["speed_ratio"] != 1.0
    assert long["time_to_go_s"] == pytest.approx(
        long["nominal_time_to_go_s"] / long["speed_ratio"], rel=0.01
    )
    learnt = c.post(f"/v1/path-libraries/{built.library_id}/match", json=q, headers=VIEWER).json()
    assert learnt["nominal_time_to_go_s"] == pytest.approx(off["nominal_time_to_go_s"])
    # Refused on PUT: a negative decay, limits that exclude 1, unknown units.
    for bad in ({"speed_decay_nm": -1}, {"ratio_min": 1.2}, {"speed_window_s": 0}):
        body["clustering"]["time_model"] = bad
        r = c.put("/v1/path-libraries/tm-bad", json=body, headers=PLANNER)
        assert problem(r, 422)["errors"][0]["loc"][:2] == ["clustering", "time_model"]


def test_stored_time_model_outside_the_put_ranges_or_malformed(built: Built) -> None:
    c = built.client
    state = c.app.state.aman  # type: ignore[attr-defined]
    assert c.put("/v1/path-libraries/tm-raw", json=_example(), headers=PLANNER).status_code == 201
    q = example(MatchIn)

    def store(model: Any) -> None:
        with state.sessions() as s:
            row = s.get(PathLibraryRow, "tm-raw")
            row.document = {**row.document, "clustering": {"method": "manual", "time_model": model}}
            row.updated_at = datetime.now(UTC)  # a new version: the parsed cache is not reused
            s.commit()

    # A fit may land outside the ranges a PUT accepts: shown and applied as stored.
    store({"speed_decay": 5.0 * NM_M, "altitude_time": 5.0, "speed_window": 60.0})
    got = c.get("/v1/path-libraries/tm-raw").json()["clustering"]["time_model"]
    assert got["altitude_time_s_per_ft"] == pytest.approx(5.0 * FT_M)
    assert c.post("/v1/path-libraries/tm-raw/match", json=q, headers=VIEWER).status_code == 200
    # Not a model at all: GET leaves it out, match says what is wrong.
    store({"ratio_limits": "wide"})
    assert c.get("/v1/path-libraries/tm-raw").json()["clustering"]["time_model"] is None
    r = c.post("/v1/path-libraries/tm-raw/match", json=q, headers=VIEWER)
    assert "time model" in problem(r, 422)["detail"]


def test_match_speed_from_times_else_ground_speed(built: Built) -> None:
    url = f"/v1/path-libraries/{built.library_id}/match"
    q = example(MatchIn)
    timed = built.client.post(url, json=q, headers=VIEWER).json()
    # Every point in the same second: no speed from the times; the last ground speed stands in.
    for p in q["points"]:
        p["time"] = q["points"][-1]["time"]
    by_gs = built.client.post(url, json=q, headers=VIEWER).json()
    assert by_gs["path_id"] == timed["path_id"]
    assert by_gs["speed_ratio"] != 1.0
    # Both estimates put the example flight (TAY143K, 362 kt over the ground at 22,000 ft) on
    # the same side of its flow (slower, ~0.9 on the demo library).
    assert (by_gs["speed_ratio"] - 1.0) * (timed["speed_ratio"] - 1.0) > 0
    for p in q["points"]:
        p.pop("groundspeed_kt")
    none = built.client.post(url, json=q, headers=VIEWER).json()
    assert none["speed_ratio"] == 1.0


def test_match_bad_input(built: Built) -> None:
    url = f"/v1/path-libraries/{built.library_id}/match"
    ex = example(MatchIn)
    problem(built.client.post(url, json=ex), 401)
    one = {"points": ex["points"][:1]}
    assert problem(built.client.post(url, json=one, headers=VIEWER), 422)["errors"][0]["loc"] == [
        "points"
    ]
    backwards = {"points": list(reversed(ex["points"]))}
    problem(built.client.post(url, json=backwards, headers=VIEWER), 422)
    naive = copy.deepcopy(ex)
    naive["points"][0]["time"] = "2019-04-10T19:29:55"
    body = problem(built.client.post(url, json=naive, headers=VIEWER), 422)
    assert body["errors"][0]["loc"][:3] == ["points", 0, "time"]
    high = copy.deepcopy(ex)
    high["points"][2]["altitude_ft"] = 90000
    problem(built.client.post(url, json=high, headers=VIEWER), 422)
    # An instant whose ETA would not be representable (or before POSIX time) is refused.
    for when in ("9999-12-31T23:59:00Z", "1969-12-31T23:59:00Z"):
        late = copy.deepcopy(ex)
        for p in late["points"]:
            p["time"] = when
        body = problem(built.client.post(url, json=late, headers=VIEWER), 422)
        assert body["errors"][0]["loc"][:3] == ["points", 0, "time"]
    problem(built.client.post("/v1/path-libraries/nope/match", json=ex, headers=VIEWER), 404)
    # A runway ESGG does not have is a 422 naming it; a real one without a path too.
    for rwy, said in (("09", "unknown runway '09'"), ("21", "no path for runway(s) 21")):
        body = problem(
            built.client.post(url, json={**ex, "runways_in_use": [rwy]}, headers=VIEWER), 422
        )
        assert said in body["detail"], body
        assert body["errors"][0]["loc"] == ["body", "runways_in_use"]


def test_match_conditioned_on_the_runway_in_use(built: Built) -> None:
    url = f"/v1/path-libraries/{built.library_id}/match"
    ex = example(MatchIn)
    r = built.client.post(url, json={**ex, "runways_in_use": ["03"]}, headers=VIEWER)
    assert r.status_code == 200, r.text
    m = r.json()
    assert m["runways_considered"] == ["03"] and m["runway"] == "03"
    assert {c["runway"] for c in m["candidates"]} == {"03"}
    assert sum(c["probability"] for c in m["candidates"]) == pytest.approx(1.0)
    probs = [c["probability"] for c in m["candidates"]]
    assert probs == sorted(probs, reverse=True) and m["probability"] == probs[0]
    assert m["time_to_go_p10_s"] <= m["time_to_go_p50_s"] <= m["time_to_go_p90_s"]
    assert m["method"] in ("learnt-quantiles", "conditioned-nominal")
    assert _posix(m["eta_p50"]) == pytest.approx(
        _posix(ex["points"][-1]["time"]) + m["time_to_go_p50_s"]
    )


# ------------------------------------------------------------------------------------------
# Submission errors and a failing job


def test_submission_errors(built: Built) -> None:
    c = built.client
    body = {"track_set_id": built.track_set_id, "airport_icao": "ESGG"}
    problem(c.post("/v1/path-libraries", json=body), 401)
    problem(c.post("/v1/path-libraries", json=body, headers=VIEWER), 403)
    r = c.post("/v1/path-libraries", json={**body, "track_set_id": "nope"}, headers=PLANNER)
    assert problem(r, 404)["errors"][0]["loc"] == ["body", "track_set_id"]
    r = c.post("/v1/path-libraries", json={**body, "airport_icao": "ZZZZ"}, headers=PLANNER)
    assert problem(r, 422)["errors"][0]["loc"] == ["body", "airport_icao"]
    for bad in ({"n_clusters": 0}, {"radius_nm": -5}, {"dtw_window_fraction": 2}):
        r = c.post("/v1/path-libraries", json={**body, **bad}, headers=PLANNER)
        assert problem(r, 422)["errors"][0]["loc"] == [next(iter(bad))]


def test_no_arrival_fails_the_job_and_writes_nothing(built: Built) -> None:
    c = built.client
    before = c.get("/v1/path-libraries").json()["items"]
    # ESGG's tracks hold no arrival into Dublin.
    r = c.post(
        "/v1/path-libraries",
        json={"track_set_id": built.track_set_id, "airport_icao": "EIDW"},
        headers=PLANNER,
    )
    assert r.status_code == 202
    job = wait_job(c, r.json()["job_id"])
    assert job["status"] == "failed" and job["result"] is None
    assert "no arrival into EIDW" in job["error"]
    assert c.get("/v1/path-libraries").json()["items"] == before


# ------------------------------------------------------------------------------------------
# PUT, DELETE and the cache


def _example() -> dict[str, Any]:
    return example(PathLibraryIn)


def test_put_round_trip(built: Built) -> None:
    c = built.client
    body = {k: v for k, v in built.library.items() if k not in ("created_at", "updated_at")}
    body.pop("source_job_id")
    body["id"] = "copy-rt"
    r = c.put("/v1/path-libraries/copy-rt", json=body, headers=PLANNER)
    assert r.status_code == 201, r.text
    got = c.get("/v1/path-libraries/copy-rt").json()
    assert got["source_job_id"] is None
    assert got["clustering"] == built.library["clustering"]
    for a, b in zip(got["paths"], built.library["paths"], strict=True):
        assert a["id"] == b["id"] and a["member_ids"] == b["member_ids"]
        assert a["distance_nm"] == pytest.approx(b["distance_nm"], rel=1e-12)
        assert a["nominal_time_s"] == pytest.approx(b["nominal_time_s"], rel=1e-12)
        for wa, wb in zip(a["waypoints"], b["waypoints"], strict=True):
            assert wa["name"] == wb["name"]
            for key in ("altitude_ft", "groundspeed_kt"):
                assert wa[key] == pytest.approx(wb[key], rel=1e-12)
        assert len(a["speed_profile"]) == len(b["speed_profile"])
    # A second PUT replaces (200).
    assert c.put("/v1/path-libraries/copy-rt", json=body, headers=PLANNER).status_code == 200


def test_put_hand_made_derives_distance_and_time(built: Built) -> None:
    c = built.client
    ex = _example()
    r = c.put("/v1/path-libraries/hand-sw", json=ex, headers=PLANNER)
    assert r.status_code == 201, r.text
    p = r.json()["paths"][0]
    wps = ex["paths"][0]["waypoints"]
    lat = np.array([w["lat_deg"] for w in wps])
    lon = np.array([w["lon_deg"] for w in wps])
    _, _, legs = GEOD.inv(lon[:-1], lat[:-1], lon[1:], lat[1:])
    legs_nm = np.asarray(legs) / NM_M
    assert p["distance_nm"] == pytest.approx(legs_nm.sum(), rel=1e-9)
    assert [w["distance_to_go_nm"] for w in p["waypoints"]] == pytest.approx(
        [legs_nm.sum(), legs_nm[1], 0.0], abs=1e-9
    )
    speeds = [w["groundspeed_kt"]["median"] for w in wps]
    expected = sum(
        3600 * d / (0.5 * (a + b)) for d, a, b in zip(legs_nm, speeds, speeds[1:], strict=False)
    )
    assert p["nominal_time_s"] == pytest.approx(expected, rel=1e-9)
    assert p["speed_profile"] is None and r.json()["clustering"]["method"] == "manual"
    # A flight flying the hand-made path from its first waypoint to its second is on it
    # with the second leg to go.
    pts = {
        "points": [
            {"time": f"2019-04-10T12:0{i}:00Z", "lat_deg": la, "lon_deg": lo, "altitude_ft": alt}
            for i, (la, lo, alt) in enumerate(
                zip(
                    np.linspace(lat[0], lat[1], 5),
                    np.linspace(lon[0], lon[1], 5),
                    np.linspace(10049, 5777, 5),
                    strict=True,
                )
            )
        ]
    }
    m = c.post("/v1/path-libraries/hand-sw/match", json=pts, headers=VIEWER).json()
    assert m["path_id"] == "SW"
    assert m["distance_to_go_nm"] == pytest.approx(legs_nm[1], abs=0.5)


def _mutations() -> list[tuple[str, Any]]:
    def unordered(ex: dict[str, Any]) -> None:
        ex["paths"][0]["waypoints"][1]["altitude_ft"]["min"] = 9000  # above the median

    def one_waypoint(ex: dict[str, Any]) -> None:
        ex["paths"][0]["waypoints"] = ex["paths"][0]["waypoints"][:1]

    def duplicate(ex: dict[str, Any]) -> None:
        ex["paths"].append(copy.deepcopy(ex["paths"][0]))

    def no_paths(ex: dict[str, Any]) -> None:
        ex["paths"] = []

    def partial_dtg(ex: dict[str, Any]) -> None:
        ex["paths"][0]["waypoints"][0]["distance_to_go_nm"] = 25.0

    def increasing_dtg(ex: dict[str, Any]) -> None:
        for w, d in zip(ex["paths"][0]["waypoints"], (5.0, 9.0, 0.0), strict=True):
            w["distance_to_go_nm"] = d

    def bad_profile(ex: dict[str, Any]) -> None:
        ex["paths"][0]["speed_profile"] = [
            {"distance_to_go_nm": 0.0, "groundspeed_kt": 200, "time_to_go_s": 0},
            {"distance_to_go_nm": 10.0, "groundspeed_kt": 250, "time_to_go_s": 160},
        ]

    def bad_lat(ex: dict[str, Any]) -> None:
        ex["paths"][0]["waypoints"][0]["lat_deg"] = 95

    def bad_icao(ex: dict[str, Any]) -> None:
        ex["airport_icao"] = "ESG"

    return [
        (f.__name__, f)
        for f in (
            unordered,
            one_waypoint,
            duplicate,
            no_paths,
            partial_dtg,
            increasing_dtg,
            bad_profile,
            bad_lat,
            bad_icao,
        )
    ]


@pytest.mark.parametrize(("name", "mutate"), _mutations())
def test_put_validation(built: Built, name: str, mutate: Any) -> None:
    ex = _example()
    mutate(ex)
    body = problem(
        built.client.put(f"/v1/path-libraries/bad-{name}", json=ex, headers=PLANNER), 422
    )
    assert body["errors"], body
    problem(built.client.get(f"/v1/path-libraries/bad-{name}"), 404)


def test_put_refusals(built: Built) -> None:
    c = built.client
    ex = _example()
    problem(c.put("/v1/path-libraries/x1", json=ex), 401)
    problem(c.put("/v1/path-libraries/x1", json=ex, headers=VIEWER), 403)
    r = c.put("/v1/path-libraries/x1", json={**ex, "id": "other"}, headers=PLANNER)
    assert problem(r, 422)["errors"][0]["loc"] == ["body", "id"]
    r = c.put("/v1/path-libraries/x1", json={**ex, "airport_icao": "ZZZZ"}, headers=PLANNER)
    assert problem(r, 422)["errors"][0]["loc"] == ["body", "airport_icao"]
    problem(c.put("/v1/path-libraries/bad%20id", json=ex, headers=PLANNER), 422)
    problem(c.get("/v1/path-libraries/x1"), 404)


def test_delete(built: Built) -> None:
    c = built.client
    assert c.put("/v1/path-libraries/del-me", json=_example(), headers=PLANNER).status_code == 201
    problem(c.delete("/v1/path-libraries/del-me"), 401)
    problem(c.delete("/v1/path-libraries/del-me", headers=VIEWER), 403)
    assert c.delete("/v1/path-libraries/del-me", headers=PLANNER).status_code == 204
    problem(c.get("/v1/path-libraries/del-me"), 404)
    problem(c.delete("/v1/path-libraries/del-me", headers=PLANNER), 404)


def test_delete_refused_while_an_airport_uses_it(built: Built) -> None:
    c = built.client
    assert c.put("/v1/path-libraries/in-use", json=_example(), headers=PLANNER).status_code == 201
    state = c.app.state.aman  # type: ignore[attr-defined]
    with state.sessions() as s:
        s.add(Airport(icao="ESGG", config={"path_library_id": "in-use"}))
        s.commit()
    try:
        body = problem(c.delete("/v1/path-libraries/in-use", headers=PLANNER), 409)
        assert body["airports"] == ["ESGG"]
        assert c.get("/v1/path-libraries/in-use").status_code == 200
    finally:
        with state.sessions() as s:
            s.delete(s.get(Airport, "ESGG"))
            s.commit()


def test_cache_follows_updates(built: Built) -> None:
    c = built.client
    state = c.app.state.aman  # type: ignore[attr-defined]
    ex = _example()
    assert c.put("/v1/path-libraries/cached", json=ex, headers=PLANNER).status_code == 201
    q = example(MatchIn)
    assert (
        c.post("/v1/path-libraries/cached/match", json=q, headers=VIEWER).json()["path_id"] == "SW"
    )
    keys = [k for k in state.caches if k.startswith("path_library:cached:")]
    assert len(keys) == 1
    lib = state.caches[keys[0]]
    c.post("/v1/path-libraries/cached/match", json=q, headers=VIEWER)
    assert state.caches[keys[0]] is lib  # parsed once, reused
    ex["paths"][0]["id"] = "SW2"
    assert c.put("/v1/path-libraries/cached", json=ex, headers=PLANNER).status_code == 200
    assert (
        c.post("/v1/path-libraries/cached/match", json=q, headers=VIEWER).json()["path_id"] == "SW2"
    )
    assert c.get("/v1/path-libraries/cached").json()["paths"][0]["id"] == "SW2"


# ------------------------------------------------------------------------------------------
# Demo rows and the CLI


def test_demo_rows_and_docs_examples(tmp_path: Path) -> None:
    with TestClient(create_app(make_settings(tmp_path, load_demo=True))) as c:
        lib = c.get("/v1/path-libraries/demo-esgg").json()
        assert lib["airport_icao"] == "ESGG" and len(lib["paths"]) == 5  # PROVENANCE.md
        assert lib["clustering"]["track_set_id"] == "demo-esgg-tracks"
        ts = c.get("/v1/tracks/demo-esgg-tracks").json()
        assert ts["n_flights"] == 90 and ts["preset"] == "esgg"
        q = example(MatchIn)
        r = c.post("/v1/path-libraries/demo-esgg/match", json=q, headers=VIEWER)
        assert r.status_code == 200, r.text
        ex = example(PathLibraryBuildIn)
        r = c.post("/v1/path-libraries", json=ex, headers=PLANNER)
        assert r.status_code == 202, r.text
        assert wait_job(c, r.json()["job_id"])["status"] == "succeeded"


def test_cli_build_into_database(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setenv("AMAN_DATA_DIR", str(tmp_path))
    monkeypatch.delenv("AMAN_DATABASE_URL", raising=False)
    get_settings.cache_clear()
    try:
        argv = ["paths", "build", str(EIDW), "--airport", "EIDW", "--preset", "eidw", "--db"]
        assert aman([*argv, "--id", "cli-eidw"]) == 0
    finally:
        get_settings.cache_clear()
    assert capsys.readouterr().out.strip() == "cli-eidw"
    with TestClient(create_app(make_settings(tmp_path))) as c:
        lib = c.get("/v1/path-libraries/cli-eidw").json()
        assert lib["airport_icao"] == "EIDW" and lib["source_job_id"] is None
        # PROVENANCE.md: 24 point-merge arrivals into EIDW, two of them go-arounds (flagged,
        # not learnt by default).
        assert sum(p["n_tracks"] for p in lib["paths"]) + lib["clustering"]["n_outliers"] == 22
        assert lib["clustering"]["excluded_by_reason"]["go_around"] == 2
        assert [(r["runway"], r["n_arrivals"]) for r in lib["runways"]] == [("28L", 22)]
        assert {p["runway"] for p in lib["paths"]} == {"28L"}
    assert aman([*argv[:-1], "--id", "x"]) == 2  # --id without --db
