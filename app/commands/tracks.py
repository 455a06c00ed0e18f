"""``aman tracks ingest PATH... --airport ICAO [--preset P]`` and ``aman tracks days``.

``ingest`` streams files and directories of files (e.g. one per day, months of them) into the
airport's track store (``AMAN_TRACK_STORE_DIR``, else ``AMAN_DATA_DIR/tracks``; ``--store-dir``
overrides), printing each day's report, then the totals with the throughput and the peak
memory of the process. ``days`` prints the stored days with their reports.
"""

from __future__ import annotations

import argparse
import json
import resource
import sys
import time
from datetime import date
from pathlib import Path

from radar_analysis.errors import RadarAnalysisError
from radar_analysis.presets import PRESETS
from radar_analysis.segment import airport_position
from radar_analysis.store_ingest import IngestParams, ingest_paths
from radar_analysis.track_store import DayReport, TrackStore, report_dict


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the ``tracks`` subcommand."""
    p = sub.add_parser("tracks", help="the track store: months of tracks by UTC day")
    tsub = p.add_subparsers(dest="tracks_command", required=True)
    i = tsub.add_parser("ingest", help="stream files / directories into the airport's store")
    i.add_argument("paths", nargs="+", help="track files or directories of them")
    i.add_argument("--airport", required=True, help="ICAO code, e.g. ESGG")
    i.add_argument("--preset", choices=sorted(PRESETS), help="column layout of a known file")
    i.add_argument("--store-dir", help="store root (default: the service's)")
    i.add_argument("--max-gap-s", type=float, default=300.0, help="gap splitting a flight [s]")
    i.add_argument(
        "--block-mb", type=float, default=4.0, help="CSV text read per batch [MB] (memory bound)"
    )
    i.add_argument(
        "--no-classify",
        action="store_true",
        help="do not count each day's arrivals into the airport (faster)",
    )
    i.add_argument("--json", action="store_true", help="print the day reports as JSON lines")
    i.set_defaults(func=_ingest)
    d = tsub.add_parser("days", help="list the stored days and their reports")
    d.add_argument("--airport", required=True)
    d.add_argument("--store-dir")
    d.add_argument("--from-day", type=date.fromisoformat, help="first UTC day (ISO date)")
    d.add_argument("--to-day", type=date.fromisoformat, help="last UTC day (ISO date)")
    d.set_defaults(func=_days)


def _store(args: argparse.Namespace) -> TrackStore:
    if args.store_dir:
        root = Path(args.store_dir)
    else:
        from app.settings import get_settings

        root = get_settings().effective_track_store_dir
    return TrackStore(root / args.airport.upper())


def _line(r: DayReport) -> str:
    arr = "" if r.n_arrivals is None else f", {r.n_arrivals} arrivals"
    other = {k: v for k, v in r.excluded_by_reason.items() if v}
    why = f" (not kept: {', '.join(f'{k} {v}' for k, v in other.items())})" if other else ""
    return (
        f"{r.day.isoformat()}: {r.n_rows} rows, {r.n_points} points, {r.n_flights} flights"
        f"{arr}{why}; dropped {r.n_impossible_dropped} impossible, "
        f"{r.n_duplicates_dropped} duplicates"
    )


def _ingest(args: argparse.Namespace) -> int:
    try:
        airport = None if args.no_classify else airport_position(args.airport)
        store = _store(args)
        params = IngestParams(
            max_gap=args.max_gap_s, airport=airport, block_bytes=int(args.block_mb * 2**20)
        )

        def show(r: DayReport) -> None:
            if args.json:
                print(json.dumps(report_dict(r)))
            else:
                print(_line(r), file=sys.stderr)

        t0 = time.perf_counter()
        res = ingest_paths(
            store, args.paths, PRESETS[args.preset] if args.preset else None, params, on_day=show
        )
        elapsed = time.perf_counter() - t0
    except (RadarAnalysisError, OSError) as exc:
        print(f"aman tracks ingest: {exc}", file=sys.stderr)
        return 1
    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    print(
        f"{len(res.sources)} files, {res.n_rows} rows in {res.n_batches} batches, "
        f"{len(res.days)} days written to {store.root} in {elapsed:.2f} s "
        f"({res.n_rows / max(elapsed, 1e-9):,.0f} rows/s); peak memory {peak_mb:.0f} MB",
        file=sys.stderr,
    )
    return 0


def _days(args: argparse.Namespace) -> int:
    try:
        days = _store(args).days(args.from_day, args.to_day)
    except (RadarAnalysisError, OSError) as exc:
        print(f"aman tracks days: {exc}", file=sys.stderr)
        return 1
    for r in days:
        print(_line(r))
    return 0
