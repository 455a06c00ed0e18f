"""The track store through the HTTP API and the CLI, on the real EIDW week
(tests/data/tracks/EIDW_PM_WEST_dataset_week2.csv.gz, 2022-07-08..14, PROVENANCE.md): upload
into the airport's days, list the days, learn a library from a day range (the same library as
from the same tracks uploaded as a track set), and every refusal a problem+json naming the field.
"""

from __future__ import annotations

import gzip
from pathlib import Path
from typing import Any

from fastapi.testclient import TestClient

from app.cli import main as aman
from app.settings import Settings
from tests.app.test_path_libraries import problem, wait_job
from tests.conftest import DATA

EIDW = DATA / "tracks" / "EIDW_PM_WEST_dataset_week2.csv.gz"
PLANNER = {"Authorization": "Bearer planner-key"}
VIEWER = {"Authorization": "Bearer viewer-key"}


def _upload(client: TestClient, data: bytes, name: str = EIDW.name, **kw: Any) -> Any:
    return client.post(
        "/v1/track-store/EIDW",
        files={"file": (name, data, "application/gzip")},
        data={"preset": "eidw"},
        headers=kw.get("headers", PLANNER),
    )


def test_upload_stores_the_week_by_day_and_lists_the_days(
    client: TestClient, settings: Settings
) -> None:
    r = _upload(client, EIDW.read_bytes())
    assert r.status_code == 201, r.text
    body = r.json()
    assert [d["day"] for d in body["days"]] == [f"2022-07-{d:02d}" for d in range(8, 15)]
    assert body["n_rows"] == sum(d["n_rows"] for d in body["days"]) == 43689
    for d in body["days"]:
        assert d["n_arrivals"] + sum(d["excluded_by_reason"].values()) == d["n_flights"]
        assert d["sources"] == [EIDW.name]
        assert d["start"].endswith("Z") and d["max_gap_s"] == 300.0
    # the files are where the settings say, one per day
    root = settings.effective_track_store_dir / "EIDW"
    assert sorted(p.name for p in root.glob("day=*")) == [
        f"day=2022-07-{d:02d}" for d in range(8, 15)
    ]
    days = client.get("/v1/track-store/EIDW/days").json()["items"]
    assert [d["day"] for d in days] == [d["day"] for d in body["days"]]
    some = client.get(
        "/v1/track-store/EIDW/days", params={"from_day": "2022-07-10", "to_day": "2022-07-11"}
    ).json()["items"]
    assert [d["day"] for d in some] == ["2022-07-10", "2022-07-11"]
    assert client.get("/v1/track-store/ESGG/days").json() == {"items": []}
    assert not (root.parent / "ESGG").exists()  # a read creates no store
    # the same file again: nothing stored twice, every point a duplicate
    again = _upload(client, EIDW.read_bytes()).json()
    assert sum(d["n_points"] for d in again["days"]) == 43689
    assert sum(d["n_duplicates_dropped"] for d in again["days"]) == 43689


def test_refusals_name_the_field_and_store_nothing(client: TestClient) -> None:
    assert _upload(client, EIDW.read_bytes(), headers=VIEWER).status_code == 403
    assert problem(_upload(client, b"\x00\x01binary" * 100), 415)["errors"][0]["loc"] == [
        "body",
        "file",
    ]
    corrupt = gzip.compress(b"220708EIN104 0 notatime 53.7 -7.5 4305 4269 191 1 1\n" * 3)
    body = problem(_upload(client, corrupt), 422)
    assert body["errors"][0]["loc"][:3] == ["body", "file", "timestamp"]
    assert "parse" in problem(_upload(client, b"x;" * 1_000_000), 422)["detail"]  # one 2 MB line
    r = client.post(
        "/v1/track-store/XXXX",
        files={"file": ("t.csv", b"a,b\n1,2\n", "text/csv")},
        headers=PLANNER,
    )
    assert problem(r, 422)["errors"][0]["loc"] == ["path", "airport_icao"]
    assert client.get("/v1/track-store/EIDW/days").json() == {"items": []}
    r = client.get(
        "/v1/track-store/EIDW/days", params={"from_day": "2022-07-10", "to_day": "2022-07-01"}
    )
    assert problem(r, 422)["errors"][0]["loc"] == ["query", "to_day"]
    r = client.get("/v1/track-store/EIDW/days", params={"from_day": "2022-13-01"})
    assert problem(r, 422)["errors"][0]["loc"] == ["query", "from_day"]


def _build(client: TestClient, **body: Any) -> Any:
    return client.post(
        "/v1/path-libraries",
        json={"airport_icao": "EIDW", "learn_eta_model": False, **body},
        headers=PLANNER,
    )


def test_a_library_learnt_from_a_day_range_equals_one_from_the_same_tracks(
    client: TestClient,
) -> None:
    assert _upload(client, EIDW.read_bytes()).status_code == 201
    week = {"from_day": "2022-07-08", "to_day": "2022-07-14"}
    r = _build(client, track_store=week)
    assert r.status_code == 202, r.text
    job = wait_job(client, r.json()["job_id"], timeout=300)
    assert job["status"] == "succeeded", job
    from_store = client.get(f"/v1/path-libraries/{job['result']['path_library_id']}").json()
    assert from_store["clustering"]["track_store"] == {"airport_icao": "EIDW", **week}

    up = client.post(
        "/v1/tracks",
        files={"file": (EIDW.name, EIDW.read_bytes(), "application/gzip")},
        data={"preset": "eidw"},
        headers=PLANNER,
    )
    job2 = wait_job(client, _build(client, track_set_id=up.json()["id"]).json()["job_id"], 300)
    from_set = client.get(f"/v1/path-libraries/{job2['result']['path_library_id']}").json()
    assert from_store["clustering"]["n_arrivals"] == from_set["clustering"]["n_arrivals"] == 22
    assert [(p["n_tracks"], p["distance_nm"]) for p in from_store["paths"]] == [
        (p["n_tracks"], p["distance_nm"]) for p in from_set["paths"]
    ]

    # two days only: fewer arrivals, exactly those of the two days
    two = {"from_day": "2022-07-11", "to_day": "2022-07-12"}
    days = client.get("/v1/track-store/EIDW/days", params=two).json()["items"]
    job3 = wait_job(client, _build(client, track_store=two, n_clusters=1).json()["job_id"], 300)
    assert job3["status"] == "succeeded", job3
    lib3 = client.get(f"/v1/path-libraries/{job3['result']['path_library_id']}").json()
    assert lib3["clustering"]["n_arrivals"] == sum(d["n_arrivals"] for d in days) == 9


def test_build_request_errors_name_the_field(client: TestClient) -> None:
    assert _upload(client, EIDW.read_bytes()).status_code == 201
    both = _build(
        client, track_set_id="x", track_store={"from_day": "2022-07-08", "to_day": "2022-07-09"}
    )
    assert problem(both, 422)["errors"][0]["loc"] == ["body", "track_set_id"]
    assert problem(_build(client), 422)["errors"][0]["loc"] == ["body", "track_set_id"]
    empty = _build(client, track_store={"from_day": "2023-01-01", "to_day": "2023-01-31"})
    assert problem(empty, 422)["errors"][0]["loc"] == ["body", "track_store", "from_day"]
    backwards = _build(client, track_store={"from_day": "2022-07-09", "to_day": "2022-07-08"})
    # (request-validation errors name the field from the body's root, as elsewhere in the API)
    assert problem(backwards, 422)["errors"][0]["loc"] == ["track_store"]
    bad = _build(client, track_store={"from_day": "2022-07-32", "to_day": "2022-07-08"})
    assert problem(bad, 422)["errors"][0]["loc"] == ["track_store", "from_day"]


def test_cli_ingests_a_directory_of_daily_files(tmp_path: Path, capsys: Any) -> None:
    days = tmp_path / "days"
    days.mkdir()
    by_day: dict[str, list[str]] = {}
    with gzip.open(EIDW, "rt", encoding="utf-8") as src:
        for line in src:
            by_day.setdefault(line.split(" ")[8], []).append(line)  # beginDate yymmdd
    for d, lines in by_day.items():
        (days / f"EIDW_{d}.csv").write_text("".join(lines), encoding="utf-8")
    store = tmp_path / "store"
    argv = ["tracks", "ingest", str(days), "--airport", "EIDW", "--preset", "eidw"]
    assert aman([*argv, "--store-dir", str(store), "--block-mb", "0.05"]) == 0
    err = capsys.readouterr().err
    assert f"{len(by_day)} files, 43689 rows" in err and "rows/s" in err
    assert sorted(p.name for p in (store / "EIDW").glob("day=*")) == [
        f"day=2022-07-{d:02d}" for d in range(8, 15)
    ]
    assert aman(["tracks", "days", "--airport", "EIDW", "--store-dir", str(store)]) == 0
    out = capsys.readouterr().out.splitlines()
    assert len(out) == 7 and out[0].startswith("2022-07-08: 1877 rows")
