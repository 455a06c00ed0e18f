"""``aman replay TRACKS --airport ICAO [--speed 60] [--from T --to T] [--url URL] ...``.

Streams a day's tracks as surveillance batches into a running AMAN (``--url``, with
``--api-key`` or ``AMAN_API_KEY``) or into one it starts itself on 127.0.0.1 and a free port
(``--database-url`` PostgreSQL, else a SQLite file under ``--data-dir``), then writes
``replay-report.html`` and ``replay-report.json`` (``--out``). Exit status 1 when an invariant
failed (an STA moved after freeze, a separation violation, a flight lost or a frozen STA moved
across a server restart), 2 when the replay could not run.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from datetime import datetime
from pathlib import Path

from planner.units import NM, to_posix


def _instant(text: str) -> float:
    """ISO-8601 (``2019-04-10T07:00:00Z``; UTC when no offset) as POSIX s."""
    try:
        t = datetime.fromisoformat(text.replace("Z", "+00:00"))
    except ValueError as exc:
        raise argparse.ArgumentTypeError(f"not an ISO-8601 instant: {text!r}") from exc
    if t.tzinfo is None:
        from datetime import UTC

        t = t.replace(tzinfo=UTC)
    return to_posix(t)


def _positive(text: str) -> float:
    v = float(text)
    if not v > 0:
        raise argparse.ArgumentTypeError("must be positive")
    return v


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the ``replay`` subcommand."""
    p = sub.add_parser("replay", help="replay a day of radar tracks through the AMAN and report")
    p.add_argument("tracks", type=Path, help="track file (CSV, Parquet, JSON; gzipped or not)")
    p.add_argument("--airport", required=True, help="ICAO code, e.g. ESGG")
    p.add_argument(
        "--preset",
        choices=["opensky", "esgg", "eidw"],
        help="column layout (default: the airport's preset if there is one, else opensky)",
    )
    p.add_argument("--speed", type=_positive, default=60.0, help="replay speed (x real time)")
    p.add_argument("--from", dest="start", type=_instant, help="first scan (ISO-8601 UTC)")
    p.add_argument("--to", dest="end", type=_instant, help="last scan (ISO-8601 UTC)")
    p.add_argument("--period", type=_positive, default=5.0, help="scan period [s of replay time]")
    p.add_argument("--url", help="a running service (else one is started on 127.0.0.1)")
    p.add_argument("--api-key", default=os.environ.get("AMAN_API_KEY"), help="with --url")
    p.add_argument("--database-url", help="for the service started here (default SQLite)")
    p.add_argument("--data-dir", type=Path, default=Path("var/replay"), help="its working folder")
    p.add_argument(
        "--weather", type=Path, action="append", default=[], help="forecast file to load (repeat)"
    )
    p.add_argument("--aircraft-type", default="A320", help="type reported when the file has none")
    p.add_argument("--tma-radius-nm", type=_positive, default=30.0, help="TMA radius [NM]")
    p.add_argument("--library-radius-nm", type=_positive, default=60.0, help="crop radius [NM]")
    p.add_argument("--freeze-horizon-s", type=float, help="override the airport's freeze horizon")
    p.add_argument(
        "--kill-server-at",
        type=_instant,
        help="SIGKILL the started server at this replay time and resume on a new one",
    )
    p.add_argument("--out", type=Path, default=Path("replay-report.html"), help="report file")
    p.set_defaults(func=_run)


def _run(args: argparse.Namespace) -> int:
    from replay.driver import ReplayError, ReplayOptions
    from replay.pipeline import replay_and_report

    opts = ReplayOptions(
        tracks=args.tracks,
        airport=args.airport.upper(),
        preset=args.preset,
        speed=args.speed,
        start=args.start,
        end=args.end,
        period=args.period,
        url=args.url,
        api_key=args.api_key,
        database_url=args.database_url,
        data_dir=args.data_dir,
        weather=tuple(args.weather),
        aircraft_type=args.aircraft_type,
        library_radius=args.library_radius_nm * NM,
        tma_radius=args.tma_radius_nm * NM,
        freeze_horizon=args.freeze_horizon_s,
        kill_server_at=args.kill_server_at,
    )
    try:
        results = replay_and_report(opts, args.out, log=lambda m: print(m, file=sys.stderr))
    except (ReplayError, OSError, ValueError) as exc:
        print(f"aman replay: {exc}", file=sys.stderr)
        return 2
    print(json.dumps(results["invariants"]))
    print(f"report: {args.out} and {args.out.with_suffix('.json')}", file=sys.stderr)
    return 0 if results["invariants"]["hold"] else 1
