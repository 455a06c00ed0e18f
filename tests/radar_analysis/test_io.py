"""Track ingestion: formats, validation errors and drop counts."""

from __future__ import annotations

import gzip
import io
from pathlib import Path

import pandas as pd
import pytest

from planner.units import FT, KT
from radar_analysis.errors import MissingColumnsError, TimestampParseError
from radar_analysis.io import read_tracks

DATA = Path(__file__).parents[1] / "data" / "tracks"


def _frame() -> pd.DataFrame:
    return pd.DataFrame(
        {
            "icao24": ["4b1805"] * 4,
            "callsign": ["SWR115J"] * 4,
            "timestamp": ["2019-04-10T08:00:00Z", "2019-04-10T08:00:05Z"] * 2,
            "latitude": [57.5, 57.51, 57.5, 57.51],
            "longitude": [12.0, 12.01, 12.0, 12.01],
            "altitude": [10000.0, 9900.0, 10000.0, 9900.0],
            "groundspeed": [250.0, 249.0, 250.0, 249.0],
            "track": [30.0] * 4,
        }
    )


@pytest.mark.parametrize("kind", ["csv", "csv.gz", "parquet", "records", "lines"])
def test_formats_read_the_same(kind: str) -> None:
    df = _frame()
    buf = io.BytesIO()
    if kind.startswith("csv"):
        df.to_csv(buf, index=False)
    elif kind == "parquet":
        df.to_parquet(buf)
    else:
        df.to_json(buf, orient="records", lines=kind == "lines")
    data = buf.getvalue()
    if kind.endswith(".gz"):
        data = gzip.compress(data)
    t = read_tracks(data)
    # Four rows, two of them exact duplicates of (flight, timestamp): both counted and dropped.
    assert t.report.n_rows == 4
    assert t.report.n_duplicates_dropped == 2
    assert t.report.n_points == 2 and t.report.n_flights == 1
    assert t.frame["altitude"].iloc[0] == pytest.approx(10000 * FT)
    assert t.frame["groundspeed"].iloc[0] == pytest.approx(250 * KT)
    assert t.report.start == pd.Timestamp("2019-04-10T08:00:00Z").timestamp()


def test_missing_columns_listed() -> None:
    data = _frame().drop(columns=["latitude", "callsign"]).to_csv(index=False).encode()
    with pytest.raises(MissingColumnsError) as err:
        read_tracks(data)
    assert err.value.extra["missing_columns"] == ["callsign", "latitude"]


def test_bad_timestamp_names_first_row() -> None:
    df = _frame()
    df.loc[2, "timestamp"] = "yesterday"
    df.loc[3, "timestamp"] = "never"
    with pytest.raises(TimestampParseError) as err:
        read_tracks(df.to_csv(index=False).encode())
    assert err.value.extra["row"] == 2


def test_impossible_points_dropped() -> None:
    df = _frame()
    df.loc[1, "latitude"] = 123.0
    df.loc[3, "altitude"] = 95000.0
    t = read_tracks(df.to_csv(index=False).encode())
    assert t.report.n_impossible_dropped == 2


def test_esgg_preset_maps_flight_id() -> None:
    from radar_analysis.presets import PRESETS

    t = read_tracks(DATA / "ESGG_190410_actual_trajectories_with_IDs.csv", PRESETS["esgg"])
    # PROVENANCE.md: 90 arrivals, first id in the file 190410AFL2180.
    assert t.report.n_flights == 90
    assert "190410AFL2180" in set(t.frame["flight_id"])
    assert t.frame["groundspeed"].isna().all()  # derived later, in segmentation
