"""Track store ingestion: throughput and peak memory on months of daily files.

Data: the real EIDW week (tests/data/tracks/EIDW_PM_WEST_dataset_week2.csv.gz, 43,689 1-s
points of 24 arrivals, 2022-07-08..14) repeated ``--weeks`` times, copy k with every time moved
k weeks later and its flight ids suffixed by k (the tracks themselves unchanged), written as one
headerless space-separated file per UTC day, as an OpenSky-style daily dump. Then
``aman tracks ingest DIR --airport EIDW --preset eidw`` runs in a child process (so its peak RSS
is the ingestion's alone), once without and once with the per-day arrival classification, and
one date-range read of a month is timed. Prints ``name: value unit`` lines.
"""

from __future__ import annotations

import argparse
import gzip
import os
import re
import subprocess
import sys
import tempfile
import time
from datetime import date, timedelta
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
EIDW = ROOT / "tests" / "data" / "tracks" / "EIDW_PM_WEST_dataset_week2.csv.gz"
WEEK_S = 7 * 86_400


def _write_days(directory: Path, weeks: int) -> tuple[int, int]:
    """The repeated week as daily files; returns (rows, bytes)."""
    with gzip.open(EIDW, "rt", encoding="utf-8") as f:
        rows = [line.split(" ") for line in f]
    n = size = 0
    for k in range(weeks):
        by_day: dict[int, list[str]] = {}
        for r in rows:
            t = int(r[2]) + k * WEEK_S
            line = " ".join([f"{r[0]}W{k}", r[1], str(t), *r[3:]])
            by_day.setdefault(t // 86_400, []).append(line)
        for d, lines in by_day.items():
            day = date(1970, 1, 1) + timedelta(days=d)
            text = "".join(lines)
            (directory / f"EIDW_{day.isoformat()}.csv").write_text(text, encoding="utf-8")
            n += len(lines)
            size += len(text)
    return n, size


def _ingest(days: Path, store: Path, extra: list[str]) -> tuple[float, float, str]:
    """Run the CLI in a child; (wall s, peak RSS MB, its summary line)."""
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    cmd = [sys.executable, "-c", _CHILD, str(days), str(store), *extra]
    t0 = time.perf_counter()
    out = subprocess.run(cmd, env=env, capture_output=True, text=True, check=True)
    wall = time.perf_counter() - t0
    summary = out.stderr.strip().splitlines()[-1]
    peak = float(re.findall(r"child_peak_mb=([0-9.]+)", out.stdout)[0])
    return wall, peak, summary


# The child: the CLI in-process, then its own peak RSS (ru_maxrss [KiB] on Linux).
_CHILD = """
import resource, sys
from app.cli import main
code = main(["tracks", "ingest", sys.argv[1], "--airport", "EIDW", "--preset", "eidw",
             "--store-dir", sys.argv[2], *sys.argv[3:]])
print(f"child_peak_mb={resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024:.0f}")
sys.exit(code)
"""


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--weeks", type=int, default=26, help="copies of the real week")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory(prefix="aman-track-store-") as tmp:
        days = Path(tmp) / "days"
        days.mkdir()
        n_rows, n_bytes = _write_days(days, args.weeks)
        print(f"track_store.input_days: {len(list(days.iterdir()))} files")
        print(f"track_store.input_rows: {n_rows} rows")
        print(f"track_store.input_size: {n_bytes / 2**20:.1f} MB")
        for label, extra in (("plain", ["--no-classify"]), ("classified", [])):
            store = Path(tmp) / f"store-{label}"
            wall, peak, summary = _ingest(days, store, extra)
            print(f"# {summary}")
            print(f"track_store.ingest_{label}.wall: {wall:.2f} s (child, incl. start-up)")
            print(f"track_store.ingest_{label}.throughput: {n_rows / wall:,.0f} rows/s")
            print(f"track_store.ingest_{label}.peak_rss: {peak:.0f} MB")
        from radar_analysis.track_store import TrackStore

        store = TrackStore(Path(tmp) / "store-plain" / "EIDW")
        first = store.days()[0].day
        t0 = time.perf_counter()
        table = store.read(first, first + timedelta(days=29))
        dt = time.perf_counter() - t0
        print(f"track_store.read_30_days.wall: {dt:.2f} s ({table.report.n_points} points)")
        on_disk = sum(p.stat().st_size for p in store.root.rglob("*.parquet"))
        print(f"track_store.on_disk: {on_disk / 2**20:.1f} MB (zstd Parquet)")


if __name__ == "__main__":
    main()
