"""Streaming reads: a file read in bounded batches gives the same points as a whole-file read.

Real files of tests/data/tracks (PROVENANCE.md) in each layout: the ESGG day (headerless CSV),
the EIDW week (gzipped, space-separated), the OSN cluster-4 file (header plus an unnamed index
column); the EIDW week again as Parquet and as JSON lines (converted here from the CSV).
"""

from __future__ import annotations

import io
import json
from pathlib import Path

import pandas as pd
import pytest

from radar_analysis.errors import TimestampParseError
from radar_analysis.io import possible_points, read_tracks
from radar_analysis.presets import EIDW, ESGG, OSN, Preset
from radar_analysis.stream import iter_point_batches

DATA = Path(__file__).parents[1] / "data" / "tracks"


def _as_whole(frames: list[pd.DataFrame]) -> pd.DataFrame:
    fr = pd.concat(frames, ignore_index=True)
    fr = fr[possible_points(fr)].drop_duplicates(["flight_id", "time"])
    return fr.sort_values(["flight_id", "time"], kind="stable").reset_index(drop=True)


@pytest.mark.parametrize(
    ("name", "preset"),
    [
        ("ESGG_190410_actual_trajectories_with_IDs.csv", ESGG),
        ("EIDW_PM_WEST_dataset_week2.csv.gz", EIDW),
        ("osn_ESGG_states_TMA_rwy03_2019_04_cluster4.csv.gz", OSN),
    ],
)
def test_csv_in_small_blocks_equals_the_whole_file(name: str, preset: Preset) -> None:
    block = 16 << 10
    batches = list(iter_point_batches(DATA / name, preset, block_bytes=block))
    assert len(batches) > 3  # the reader iterates blocks, it does not read the file at once
    # a block of 16 KiB holds at most 16 KiB / (shortest line, > 20 bytes) rows
    assert max(len(b.frame) for b in batches) <= block // 20
    assert [b.first_row for b in batches] == list(
        pd.Series([0] + [len(b.frame) for b in batches[:-1]]).cumsum()
    )
    pd.testing.assert_frame_equal(
        _as_whole([b.frame for b in batches]), read_tracks(DATA / name, preset).frame
    )


def _eidw_contract_frame() -> pd.DataFrame:
    """The EIDW week in the contract's columns (ft, kt), as a client would send it."""
    t = read_tracks(DATA / "EIDW_PM_WEST_dataset_week2.csv.gz", EIDW).frame
    return pd.DataFrame(
        {
            "icao24": "",
            "callsign": t["callsign"],
            "timestamp": t["time"],
            "latitude": t["lat"],
            "longitude": t["lon"],
            "altitude": t["altitude"] / 0.3048,
            "groundspeed": t["groundspeed"] / (1852.0 / 3600.0),
        }
    )


def test_parquet_and_json_lines_stream_in_batches(tmp_path: Path) -> None:
    frame = _eidw_contract_frame()
    pq_path = tmp_path / "week.parquet"
    frame.to_parquet(pq_path, row_group_size=5_000)
    jl_path = tmp_path / "week.jsonl"
    jl_path.write_text(
        "".join(json.dumps(r) + "\n" for r in frame.to_dict(orient="records")), encoding="utf-8"
    )
    for path in (pq_path, jl_path):
        batches = list(iter_point_batches(path, batch_rows=3_000))
        assert len(batches) == -(-len(frame) // 3_000)
        assert max(len(b.frame) for b in batches) <= 3_000
        pd.testing.assert_frame_equal(
            _as_whole([b.frame for b in batches]), read_tracks(path).frame
        )


def test_a_bad_timestamp_names_its_row_in_the_file() -> None:
    lines = (DATA / "ESGG_190410_actual_trajectories_with_IDs.csv").read_bytes().splitlines()
    fields = lines[5000].split(b",")
    fields[1] = b"yesterday"
    lines[5000] = b",".join(fields)
    src = io.BytesIO(b"\n".join(lines) + b"\n")
    with pytest.raises(TimestampParseError) as err:
        list(iter_point_batches(src, ESGG, block_bytes=16 << 10))
    assert err.value.extra["row"] == 5000
    assert err.value.loc == ("timestamp", 5000)
