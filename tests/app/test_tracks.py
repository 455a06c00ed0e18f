"""POST/GET/DELETE /v1/tracks through the HTTP API, on the real ESGG and EIDW files
(tests/data/PROVENANCE.md) and on small files written here in the contract's columns."""

from __future__ import annotations

import csv
import gzip
import io
import json
from typing import Any

import pandas as pd
import pytest
from fastapi.testclient import TestClient
from sqlalchemy import func, select

from app.store.models import Blob, TrackSet
from tests.conftest import DATA

ESGG = DATA / "tracks" / "ESGG_190410_actual_trajectories_with_IDs.csv"
EIDW = DATA / "tracks" / "EIDW_PM_WEST_dataset_week2.csv.gz"
HEADER = "icao24,callsign,timestamp,latitude,longitude,altitude,groundspeed,track\n"


def problem(r: Any, status: int) -> dict[str, Any]:
    assert r.status_code == status, r.text
    assert r.headers["content-type"].startswith("application/problem+json"), r.headers
    body: dict[str, Any] = r.json()
    assert body["status"] == status and body["title"] and body["detail"]
    return body


def upload(
    client: TestClient,
    headers: dict[str, str],
    data: bytes,
    name: str = "tracks.csv",
    preset: str | None = None,
) -> Any:
    form = {"preset": preset} if preset else {}
    return client.post(
        "/v1/tracks", files={"file": (name, data, "text/csv")}, data=form, headers=headers
    )


def stored_counts(client: TestClient) -> tuple[int, int]:
    with client.app.state.aman.sessions() as s:  # type: ignore[attr-defined]
        return (
            s.scalar(select(func.count()).select_from(TrackSet)) or 0,
            s.scalar(select(func.count()).select_from(Blob)) or 0,
        )


def small_csv() -> str:
    # Two flights; one exact duplicate row and one impossible altitude (99,999 ft).
    rows = [
        "4ca1b2,SAS123,2019-04-10T08:00:00Z,57.90,12.60,12000,300,200",
        "4ca1b2,SAS123,2019-04-10T08:00:05Z,57.89,12.59,11900,299,200",
        "4ca1b2,SAS123,2019-04-10T08:00:05Z,57.89,12.59,11900,299,200",
        "4ca1b2,SAS123,2019-04-10T08:00:10Z,57.88,12.58,99999,298,200",
        "4ca1b2,SAS123,2019-04-10T08:00:15Z,57.87,12.57,11700,297,200",
        "3c6444,DLH7AB,2019-04-10T09:00:00Z,57.30,11.90,9000,280,40",
        "3c6444,DLH7AB,2019-04-10T09:00:05Z,57.31,11.91,8900,279,40",
    ]
    return HEADER + "\n".join(rows) + "\n"


def test_upload_esgg_with_preset(client: TestClient, planner_headers: dict[str, str]) -> None:
    data = ESGG.read_bytes()
    r = upload(client, planner_headers, data, ESGG.name, "esgg")
    assert r.status_code == 201, r.text
    body = r.json()
    # Expected values read from the file itself: column 2 is the POSIX timestamp, column 3
    # the flight id (PROVENANCE.md: 90 arrivals; the file has no duplicate rows).
    with ESGG.open(newline="") as f:
        rows = list(csv.reader(f))
    times = [int(row[1]) for row in rows]
    assert body["n_points"] == len(rows) == body["report"]["n_rows"]
    assert body["n_flights"] == len({row[2] for row in rows}) == 90
    start = pd.Timestamp(min(times), unit="s", tz="UTC").isoformat().replace("+00:00", "Z")
    end = pd.Timestamp(max(times), unit="s", tz="UTC").isoformat().replace("+00:00", "Z")
    assert (body["start"], body["end"]) == (start, end)
    assert body["report"]["n_duplicates_dropped"] == 0
    assert body["report"]["n_impossible_dropped"] == 0
    assert body["preset"] == "esgg" and body["filename"] == ESGG.name
    assert client.get(f"/v1/tracks/{body['id']}").json() == body
    assert [t["id"] for t in client.get("/v1/tracks").json()["items"]] == [body["id"]]


def test_reupload_is_idempotent_per_preset(
    client: TestClient, planner_headers: dict[str, str]
) -> None:
    data = small_csv().encode()
    first = upload(client, planner_headers, data)
    again = upload(client, planner_headers, data, name="renamed.csv")
    assert first.status_code == again.status_code == 201
    assert again.json()["id"] == first.json()["id"]
    assert stored_counts(client) == (1, 1)
    # The same bytes read with another preset are another track set (here: refused, since
    # the ESGG layout does not fit this file).
    r = upload(client, planner_headers, data, preset="esgg")
    assert r.status_code == 422
    assert stored_counts(client) == (1, 1)


def test_report_counts_duplicates_and_impossible_points(
    client: TestClient, planner_headers: dict[str, str]
) -> None:
    r = upload(client, planner_headers, small_csv().encode())
    assert r.status_code == 201, r.text
    body = r.json()
    assert body["report"] == {"n_rows": 7, "n_duplicates_dropped": 1, "n_impossible_dropped": 1}
    assert body["n_points"] == 5 and body["n_flights"] == 2
    assert body["start"] == "2019-04-10T08:00:00Z" and body["end"] == "2019-04-10T09:00:05Z"


def _frame() -> pd.DataFrame:
    return pd.read_csv(io.StringIO(small_csv()))


@pytest.mark.parametrize(
    ("name", "encode"),
    [
        ("tracks.csv.gz", lambda: gzip.compress(small_csv().encode(), mtime=0)),
        ("tracks.jsonl", lambda: _frame().to_json(orient="records", lines=True).encode()),
        ("tracks.json", lambda: json.dumps(_frame().to_dict(orient="records")).encode()),
        ("tracks.parquet", lambda: _frame().to_parquet()),
        ("tracks.parquet.gz", lambda: gzip.compress(_frame().to_parquet(), mtime=0)),
    ],
)
def test_other_formats_read_the_same(
    client: TestClient, planner_headers: dict[str, str], name: str, encode: Any
) -> None:
    r = upload(client, planner_headers, encode(), name)
    assert r.status_code == 201, r.text
    assert r.json()["report"] == {
        "n_rows": 7,
        "n_duplicates_dropped": 1,
        "n_impossible_dropped": 1,
    }


def test_eidw_gzip_with_preset(client: TestClient, planner_headers: dict[str, str]) -> None:
    r = upload(client, planner_headers, EIDW.read_bytes(), EIDW.name, "eidw")
    assert r.status_code == 201, r.text
    # PROVENANCE.md: 24 EIDW arrivals over 2022-07-08..14.
    assert r.json()["n_flights"] == 24
    assert r.json()["start"].startswith("2022-07-08")


def test_missing_columns_listed_and_nothing_stored(
    client: TestClient, planner_headers: dict[str, str]
) -> None:
    text = "icao24,timestamp,latitude,longitude\n4ca1b2,2019-04-10T08:00:00Z,57.9,12.6\n"
    body = problem(upload(client, planner_headers, text.encode()), 422)
    assert body["missing_columns"] == ["callsign", "altitude"]
    assert body["errors"][0]["loc"] == ["body", "file"]
    assert "callsign" in body["detail"] and "altitude" in body["detail"]
    assert stored_counts(client) == (0, 0)
    # The real ESGG file without its preset has none of the contract's columns.
    body = problem(upload(client, planner_headers, ESGG.read_bytes()), 422)
    assert "timestamp" in body["missing_columns"]


def test_unparsable_timestamp_names_first_bad_row(
    client: TestClient, planner_headers: dict[str, str]
) -> None:
    lines = small_csv().splitlines()
    lines[3] = lines[3].replace("2019-04-10T08:00:05Z", "yesterday at noon")  # data row 2
    lines[5] = lines[5].replace("2019-04-10T08:00:15Z", "not a time")  # data row 4
    body = problem(upload(client, planner_headers, ("\n".join(lines) + "\n").encode()), 422)
    assert body["row"] == 2 and body["value"] == "yesterday at noon"
    assert body["errors"][0]["loc"] == ["body", "file", "timestamp", 2]
    assert stored_counts(client) == (0, 0)


@pytest.mark.parametrize(
    ("data", "status", "words"),
    [
        pytest.param(b"", 422, "empty", id="empty"),
        pytest.param(b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR\x00\x00\x01", 415, "binary", id="png"),
        pytest.param(
            gzip.compress(b"\x00\x01\x02\xff" * 100, mtime=0), 415, "binary", id="gzip-binary"
        ),
        pytest.param(b"\x1f\x8b\x08\x00garbage, not deflate", 422, "gzip", id="corrupt-gzip"),
        pytest.param(b'{"icao24": "4ca1b2", "callsign": ', 422, "parse", id="broken-json"),
        pytest.param(b"hello,world\n1,2\n", 422, "missing required columns", id="other-csv"),
        pytest.param(HEADER.encode(), 422, "no valid track point", id="header-only"),
        # one 2 MB line: refused before the delimiter is sniffed (~70 us per byte, minutes)
        pytest.param(b"a" * 2_000_000, 422, "first line is longer", id="one-long-line"),
    ],
)
def test_refused_files_store_nothing(
    client: TestClient, planner_headers: dict[str, str], data: bytes, status: int, words: str
) -> None:
    body = problem(upload(client, planner_headers, data), status)
    assert words in body["detail"].lower(), body
    assert stored_counts(client) == (0, 0)


def test_bad_form_fields(client: TestClient, planner_headers: dict[str, str]) -> None:
    body = problem(upload(client, planner_headers, small_csv().encode(), preset="kjfk"), 422)
    assert body["errors"][0]["loc"][-1] == "preset"
    r = client.post("/v1/tracks", data={"preset": "esgg"}, headers=planner_headers)
    assert problem(r, 422)["errors"][0]["loc"][-1] == "file"


def test_auth_get_and_delete(
    client: TestClient, planner_headers: dict[str, str], viewer_headers: dict[str, str]
) -> None:
    problem(upload(client, {}, small_csv().encode()), 401)
    problem(upload(client, viewer_headers, small_csv().encode()), 403)
    problem(client.get("/v1/tracks/nope"), 404)
    tid = upload(client, planner_headers, small_csv().encode()).json()["id"]
    problem(client.delete(f"/v1/tracks/{tid}", headers=viewer_headers), 403)
    assert client.delete(f"/v1/tracks/{tid}", headers=planner_headers).status_code == 204
    assert stored_counts(client) == (0, 0)  # the bytes went with their only track set
    problem(client.get(f"/v1/tracks/{tid}"), 404)
    problem(client.delete(f"/v1/tracks/{tid}", headers=planner_headers), 404)
