"""HTTP acceptance of the weather endpoints (issue 3): upload, list, delete, wind queries.

Real files from tests/data/weather (see tests/data/PROVENANCE.md); expected numbers come from
the library (tested against xarray in tests/weather) converted with planner.units, or from the
meteorological convention itself.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from fastapi.testclient import TestClient

import weather
from app.main import create_app
from planner.units import FT, KT
from tests.conftest import make_settings

DATA = Path(__file__).resolve().parents[1] / "data" / "weather"
NC = DATA / "esgg_weather_190410.nc"
POINT = {"lat_deg": 57.66, "lon_deg": 12.28, "altitude_ft": 10000, "time": "2019-04-10T08:30:00Z"}


def _upload(client: TestClient, headers: dict[str, str], path: Path, content: bytes | None = None):  # type: ignore[no-untyped-def]
    data = path.read_bytes() if content is None else content
    return client.post("/v1/weather/grib", files={"file": (path.name, data)}, headers=headers)


@pytest.fixture
def nc_id(client: TestClient, planner_headers: dict[str, str]) -> str:
    r = _upload(client, planner_headers, NC)
    assert r.status_code == 201, r.text
    return str(r.json()["id"])


def test_upload_returns_metadata_and_is_idempotent(
    client: TestClient, planner_headers: dict[str, str]
) -> None:
    r = _upload(client, planner_headers, DATA / "uv_on_different_levels.grib")
    assert r.status_code == 201
    body = r.json()
    assert body["variables"] == ["u", "v"]
    assert body["pressure_levels_hpa"] == [1000.0, 700.0, 500.0]
    assert body["valid_times"] == ["2017-10-18T18:00:00Z", "2017-10-19T00:00:00Z"]
    assert body["bbox"] == {
        "lat_min_deg": -90.0,
        "lat_max_deg": 90.0,
        "lon_min_deg": -180.0,
        "lon_max_deg": 180.0,
    }
    assert any("common levels" in n for n in body["notes"])
    again = _upload(client, planner_headers, DATA / "uv_on_different_levels.grib")
    assert again.status_code == 201 and again.json()["id"] == body["id"]
    listing = client.get("/v1/weather/grib").json()["items"]
    assert [i["id"] for i in listing] == [body["id"]]
    assert client.get(f"/v1/weather/grib/{body['id']}").json()["sha256"] == body["sha256"]


@pytest.mark.parametrize(
    ("name", "content", "status", "reason"),
    [
        ("image.png", b"\x89PNG\r\n\x1a\n" + bytes(3000), 415, "not_grib"),
        ("random.bin", np.random.default_rng(0).bytes(5000), 415, "not_grib"),
        ("empty.grib", b"", 422, None),
        ("truncated.grb", (DATA / "gfs.grb").read_bytes()[:200_000], 422, "truncated"),
        ("era5-levels-members.grib", None, 422, "missing_variable"),
        ("multi_param_on_multi_dims.grib", None, 422, "missing_variable"),
    ],
)
def test_refused_files_store_nothing_and_the_service_stays_up(
    client: TestClient,
    planner_headers: dict[str, str],
    name: str,
    content: bytes | None,
    status: int,
    reason: str | None,
) -> None:
    r = _upload(client, planner_headers, DATA / name, content)
    assert r.status_code == status, r.text
    assert r.headers["content-type"].startswith("application/problem+json")
    body = r.json()
    assert body["errors"][0]["loc"] == ["body", "file"]
    if reason is not None:
        assert body["reason"] == reason
    assert client.get("/v1/weather/grib").json()["items"] == []
    assert client.get("/healthz").status_code == 200


def test_wind_matches_the_library_in_knots_and_met_convention(
    client: TestClient, viewer_headers: dict[str, str], nc_id: str
) -> None:
    r = client.post(
        "/v1/weather/wind", json={"grib_id": nc_id, "points": [POINT]}, headers=viewer_headers
    )
    assert r.status_code == 200, r.text
    out = r.json()["points"][0]
    field = weather.load(NC)
    t = 1554885000.0  # 2019-04-10T08:30:00Z
    s = field.sample([57.66], [12.28], [10000 * FT], [t])
    assert out["u_kt"] == pytest.approx(s.u[0] / KT, abs=1e-9)
    assert out["v_kt"] == pytest.approx(s.v[0] / KT, abs=1e-9)
    assert out["temperature_k"] == pytest.approx(s.temperature[0], abs=1e-9)
    assert out["speed_kt"] == pytest.approx(np.hypot(out["u_kt"], out["v_kt"]), abs=1e-9)
    # meteorological convention: the direction the wind blows FROM, clockwise from north
    frm = np.degrees(np.arctan2(-out["u_kt"], -out["v_kt"])) % 360
    assert out["direction_from_deg"] == pytest.approx(frm, abs=1e-9)
    assert r.json()["vertical_coordinate"] == "pressure"


def test_a_westerly_comes_from_270(
    tmp_path: Path, client: TestClient, planner_headers: dict[str, str]
) -> None:
    from datetime import UTC, datetime

    from tests.weather.gribwriter import write_grib2

    path = tmp_path / "westerly.grib2"
    write_grib2(
        path,
        lats=np.arange(60.0, 49.5, -1.0),
        lons=np.arange(0.0, 10.01, 1.0),
        levels_hpa=[1000.0, 500.0],
        run=datetime(2024, 5, 1, tzinfo=UTC),
        steps_h=[0, 6],
        fields={"u": lambda la, lo, k, t: np.full_like(la, 10.0), "v": lambda la, lo, k, t: 0 * la},
    )
    grib_id = _upload(client, planner_headers, path).json()["id"]
    q = {"lat_deg": 55.0, "lon_deg": 5.0, "altitude_ft": 5000, "time": "2024-05-01T03:00:00Z"}
    out = client.post(
        "/v1/weather/wind", json={"grib_id": grib_id, "points": [q]}, headers=planner_headers
    ).json()
    p = out["points"][0]
    assert p["direction_from_deg"] == pytest.approx(270.0, abs=1e-9)
    assert p["speed_kt"] == pytest.approx(10.0 / KT, abs=1e-6)  # 10 m/s = 19.44 kt


@pytest.mark.parametrize(
    ("change", "field"),
    [
        ({"lat_deg": 50.0}, "lat_deg"),
        ({"lon_deg": 20.0}, "lon_deg"),
        ({"time": "2019-04-11T08:30:00Z"}, "time"),
        ({"altitude_ft": 140000}, "altitude_ft"),
    ],
)
def test_a_point_outside_is_a_422_naming_its_index(
    client: TestClient,
    viewer_headers: dict[str, str],
    nc_id: str,
    change: dict[str, object],
    field: str,
) -> None:
    points = [POINT, POINT, {**POINT, **change}]
    r = client.post(
        "/v1/weather/wind", json={"grib_id": nc_id, "points": points}, headers=viewer_headers
    )
    assert r.status_code == 422, r.text
    body = r.json()
    assert body["errors"][0]["loc"] == ["body", "points", 2, field]
    assert body["index"] == 2
    assert "point 2" in body["detail"]


def test_latest_file_covering_the_query_answers(
    client: TestClient, planner_headers: dict[str, str], nc_id: str
) -> None:
    gfs = _upload(client, planner_headers, DATA / "gfs.grb").json()["id"]
    r = client.post("/v1/weather/wind", json={"points": [POINT]}, headers=planner_headers)
    assert r.status_code == 200 and r.json()["grib_id"] == nc_id  # only the ERA5 file covers 2019
    q = {"lat_deg": 40.0, "lon_deg": -73.0, "altitude_ft": 30000, "time": "2011-10-11T01:00:00Z"}
    r = client.post("/v1/weather/wind", json={"points": [q]}, headers=planner_headers)
    assert r.status_code == 200 and r.json()["grib_id"] == gfs
    q["time"] = "2015-01-01T00:00:00Z"
    r = client.post("/v1/weather/wind", json={"points": [q]}, headers=planner_headers)
    assert r.status_code == 422 and r.json()["errors"][0]["loc"] == ["body", "grib_id"]


def test_delete(
    client: TestClient, planner_headers: dict[str, str], viewer_headers: dict[str, str], nc_id: str
) -> None:
    query = {"grib_id": nc_id, "points": [POINT]}
    assert client.post("/v1/weather/wind", json=query, headers=planner_headers).status_code == 200
    assert client.delete(f"/v1/weather/grib/{nc_id}", headers=viewer_headers).status_code == 403
    assert client.delete(f"/v1/weather/grib/{nc_id}").status_code == 401
    assert client.delete(f"/v1/weather/grib/{nc_id}", headers=planner_headers).status_code == 204
    assert client.get(f"/v1/weather/grib/{nc_id}").status_code == 404
    assert client.delete(f"/v1/weather/grib/{nc_id}", headers=planner_headers).status_code == 404
    # the query just before was answered from the cached lookup: the delete forgot it
    r = client.post("/v1/weather/wind", json=query, headers=planner_headers)
    assert r.status_code == 404


def test_upload_needs_a_planner_key(client: TestClient, viewer_headers: dict[str, str]) -> None:
    assert _upload(client, viewer_headers, NC).status_code == 403
    assert client.post("/v1/weather/wind", json={"points": [POINT]}).status_code == 401


def test_demo_forecast_is_loaded_and_queryable(tmp_path: Path) -> None:
    with TestClient(create_app(make_settings(tmp_path, load_demo=True))) as c:
        meta = c.get("/v1/weather/grib/demo-esgg-era5").json()
        assert meta["filename"] == "esgg_weather_190410.nc" and len(meta["valid_times"]) == 24
        r = c.post(
            "/v1/weather/wind",
            json={"grib_id": "demo-esgg-era5", "points": [POINT]},
            headers={"Authorization": "Bearer viewer-key"},
        )
        assert r.status_code == 200 and r.json()["points"][0]["temperature_k"] > 200


def test_repeated_queries_use_the_cache(
    client: TestClient, planner_headers: dict[str, str], nc_id: str
) -> None:
    from app.services.weather_store import field_cache

    state = client.app.state.aman  # type: ignore[attr-defined]
    cache = field_cache(state)
    sha = client.get(f"/v1/weather/grib/{nc_id}").json()["sha256"]
    first = cache.get(sha)
    assert first is not None  # decoded once, on upload
    client.post(
        "/v1/weather/wind", json={"grib_id": nc_id, "points": [POINT]}, headers=planner_headers
    )
    assert cache.get(sha) is first


def test_field_cache_evicts_least_recently_used_beyond_its_size() -> None:
    from app.services.weather_store import FieldCache

    a = weather.load(NC)
    b = weather.load(DATA / "uv_on_different_levels.grib")
    cache = FieldCache(max_bytes=a.nbytes + b.nbytes - 1)  # room for one of them only
    cache.put("a", a)
    cache.put("b", b)
    assert cache.get("a") is None and cache.get("b") is b
    big = FieldCache(max_bytes=a.nbytes + b.nbytes)
    big.put("a", a)
    big.put("b", b)
    assert big.get("a") is a  # touch a: b becomes the least recently used
    big.put("c", b)
    assert big.get("b") is None and big.get("a") is a


def test_cli_weather_info(capsys: pytest.CaptureFixture[str]) -> None:
    from app.cli import main

    assert main(["weather", "info", str(DATA / "uv_on_different_levels.grib")]) == 0
    out = capsys.readouterr().out
    assert "variables:  u, v" in out and "3 (1000, 700, 500 hPa)" in out
    assert "u and v on different levels: used common levels 1000, 700, 500 hPa" in out
    assert main(["weather", "info", str(DATA / "multi_param_on_multi_dims.grib")]) == 2
    assert "u without v" in capsys.readouterr().err
