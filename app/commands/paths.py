"""``aman paths build FILE --airport ICAO [--preset esgg|eidw] [--out lib.json] [--db [--id ID]]``.

With ``--db`` the library is stored in the service's database (``AMAN_DATABASE_URL``, else the
SQLite file under ``AMAN_DATA_DIR``) under ``--id`` if given (replacing a library with that
id) or a new id, which is printed on standard output; pending migrations are applied first.
"""

from __future__ import annotations

import argparse
import json
import re
import sys

from sqlalchemy.exc import SQLAlchemyError
from tqdm import tqdm

from planner.paths import PathLibrary
from planner.units import NM
from radar_analysis.build import BuildParams, build_path_library
from radar_analysis.errors import RadarAnalysisError
from radar_analysis.io import read_tracks
from radar_analysis.library_io import library_to_dict
from radar_analysis.presets import PRESETS

_ID = re.compile(r"^[A-Za-z0-9._-]{1,64}$")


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
    b.add_argument(
        "--db",
        action="store_true",
        help="store the library in the service database (AMAN_DATABASE_URL, else AMAN_DATA_DIR"
        "/aman.db) and print its id; the JSON then goes to standard output only with --out -",
    )
    b.add_argument("--id", help="with --db: the library id (replaces a library with that id)")
    b.set_defaults(func=_run)


def _store(library: PathLibrary, library_id: str | None) -> str:
    """Write ``library`` into the service database (settings from the environment)."""
    from app.services.path_library_store import save_library
    from app.settings import get_settings
    from app.store.db import make_engine, make_sessionmaker, upgrade

    engine = make_engine(get_settings().effective_database_url)
    try:
        upgrade(engine)
        with make_sessionmaker(engine)() as session:
            row, _ = save_library(session, library, library_id=library_id)
            session.commit()
            return row.id
    finally:
        engine.dispose()


def _run(args: argparse.Namespace) -> int:
    if args.id is not None and (not args.db or not _ID.match(args.id)):
        print(
            "aman paths build: --id needs --db and 1-64 letters, digits, '.', '_' or '-'",
            file=sys.stderr,
        )
        return 2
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
    if args.out and args.out != "-":
        with open(args.out, "w", encoding="utf-8") as f:
            f.write(text)
    elif args.out == "-" or not args.db:
        sys.stdout.write(text)
    if args.db:
        try:
            print(_store(res.library, args.id))
        except SQLAlchemyError as exc:
            print(f"aman paths build: cannot store the library: {exc}", file=sys.stderr)
            return 1
    for p in res.library.paths:
        print(
            f"{p.id}: {p.n_tracks} tracks, {p.distance / NM:.1f} NM, {p.nominal_time:.0f} s",
            file=sys.stderr,
        )
    return 0
