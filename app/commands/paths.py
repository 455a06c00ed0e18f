"""``aman paths build FILE --airport ICAO [--preset esgg|eidw] [--out lib.json]``."""

from __future__ import annotations

import argparse
import json
import sys

from tqdm import tqdm

from planner.units import NM
from radar_analysis.build import BuildParams, build_path_library
from radar_analysis.errors import RadarAnalysisError
from radar_analysis.io import read_tracks
from radar_analysis.library_io import library_to_dict
from radar_analysis.presets import PRESETS


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the ``paths`` subcommand."""
    p = sub.add_parser("paths", help="learn approach paths from radar tracks")
    psub = p.add_subparsers(dest="paths_command", required=True)
    b = psub.add_parser("build", help="cluster a track file into a path library (SI JSON)")
    b.add_argument("file", help="track file: CSV, Parquet or JSON, optionally gzipped")
    b.add_argument("--airport", required=True, help="ICAO code, e.g. ESGG")
    b.add_argument("--preset", choices=sorted(PRESETS), help="column layout of a known file")
    b.add_argument("--radius-nm", type=float, default=60.0, help="crop radius [NM]")
    b.add_argument("--n-clusters", type=int, default=None, help="else chosen automatically")
    b.add_argument("--out", help="write the library JSON here (default: standard output)")
    b.set_defaults(func=_run)


def _run(args: argparse.Namespace) -> int:
    try:
        table = read_tracks(args.file, PRESETS[args.preset] if args.preset else None)
        with tqdm(total=100, desc="DTW pairs", unit="%", file=sys.stderr) as bar:

            def progress(fraction: float) -> None:
                bar.update(round(100 * fraction) - bar.n)

            res = build_path_library(
                table,
                args.airport,
                BuildParams(radius=args.radius_nm * NM, n_clusters=args.n_clusters),
                progress=progress,
            )
    except (RadarAnalysisError, OSError) as exc:
        print(f"aman paths build: {exc}", file=sys.stderr)
        return 1
    text = json.dumps(library_to_dict(res.library), indent=1) + "\n"
    if args.out:
        with open(args.out, "w", encoding="utf-8") as f:
            f.write(text)
    else:
        sys.stdout.write(text)
    for p in res.library.paths:
        print(
            f"{p.id}: {p.n_tracks} tracks, {p.distance / NM:.1f} NM, {p.nominal_time:.0f} s",
            file=sys.stderr,
        )
    return 0
