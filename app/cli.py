"""The ``aman`` command: ``aman serve``, ``aman openapi`` and the areas' subcommands.

Each module in ``app/commands/`` defines ``register(subparsers)`` that adds its subcommand(s);
a subcommand's parser sets ``func`` to a callable taking the parsed namespace and returning an
exit code.
"""

from __future__ import annotations

import argparse
import importlib
import json
import math
import os
import pkgutil
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import app.commands

if TYPE_CHECKING:
    import uvicorn

LOOPBACK = {"127.0.0.1", "localhost", "::1"}
DEMO_KEY = "demo"


def _serve(args: argparse.Namespace) -> int:
    import uvicorn
    from pydantic import ValidationError
    from uvicorn.config import STARTUP_FAILURE

    from app.settings import get_settings

    # The embedded default: demo data on an empty database unless the operator says otherwise.
    os.environ.setdefault("AMAN_LOAD_DEMO", "true" if not args.no_demo else "false")
    os.environ.setdefault("AMAN_DEMO_TRAFFIC", "true" if not args.no_demo else "false")
    if args.no_demo:
        os.environ["AMAN_LOAD_DEMO"] = "false"
    if "AMAN_API_KEYS" not in os.environ and args.host in LOOPBACK and not args.no_demo:
        # A newcomer's first start must let every endpoint be tried from /docs; on loopback
        # only, and never when the operator configured keys.
        os.environ["AMAN_API_KEYS"] = json.dumps({DEMO_KEY: "admin"})
        print(
            f"AMAN_API_KEYS is not set: the demo key '{DEMO_KEY}' (admin) is accepted on this "
            "loopback address. Press Authorize in /docs and enter it. Set AMAN_API_KEYS for "
            "any real deployment.",
            file=sys.stderr,
        )
    try:
        settings = get_settings()
    except ValidationError as exc:
        print(f"aman serve: invalid settings: {exc}", file=sys.stderr)
        return STARTUP_FAILURE
    config = uvicorn.Config(
        "app.main:app",
        host=args.host,
        port=args.port,
        workers=args.workers,
        log_level=args.log_level,
        access_log=False,  # our own JSON access log (app.middleware) replaces uvicorn's
        proxy_headers=True,
        # open requests get this long after SIGTERM; the lifespan then stops the job workers
        timeout_graceful_shutdown=math.ceil(settings.shutdown_timeout_s),
    )
    if config.workers <= 1:
        server = uvicorn.Server(config)
        server.run()
        # uvicorn.run() would sys.exit(3) here; the same exit status, returned
        return 0 if server.started else STARTUP_FAILURE
    return _serve_workers(config)


def _serve_workers(config: uvicorn.Config) -> int:
    """uvicorn's multi-process supervisor, with the exit status it does not give.

    The supervisor stops every worker when one fails at start (its exit status is
    ``STARTUP_FAILURE``: the app, the database or the socket is broken and a restart would fail
    the same way), but ``uvicorn.run`` then returns normally and the service would exit 0;
    here the service exits with that status. Migrations and the demo load run once, under the
    start-up lock of :mod:`app.startup`, whichever worker gets there first.
    """
    from uvicorn.config import STARTUP_FAILURE
    from uvicorn.supervisors import Multiprocess

    sock = config.bind_socket()
    supervisor = Multiprocess(config, sockets=[sock])
    try:
        supervisor.run()
    finally:
        sock.close()
    failed = [p.pid for p in supervisor.processes if p.exitcode == STARTUP_FAILURE]
    if failed:
        print(f"aman serve: worker(s) {failed} failed at start; see above", file=sys.stderr)
        return STARTUP_FAILURE
    return 0


def openapi_yaml() -> str:
    """The OpenAPI document the app serves, as YAML (the committed ``openapi.yaml``)."""
    import yaml

    from app.main import create_app

    return yaml.safe_dump(create_app().openapi(), sort_keys=False, allow_unicode=True)


def _openapi(args: argparse.Namespace) -> int:
    text = openapi_yaml()
    if args.output == "-":
        sys.stdout.write(text)
    else:
        Path(args.output).write_text(text, encoding="utf-8")
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every subcommand."""
    parser = argparse.ArgumentParser(prog="aman", description="Arrival Manager service and tools")
    sub = parser.add_subparsers(dest="command", required=True)

    serve = sub.add_parser("serve", help="run the HTTP service (uvicorn)")
    serve.add_argument("--host", default=os.environ.get("AMAN_HOST", "127.0.0.1"))
    serve.add_argument("--port", type=int, default=int(os.environ.get("AMAN_PORT", "8000")))
    serve.add_argument("--workers", type=int, default=int(os.environ.get("AMAN_WORKERS", "1")))
    serve.add_argument("--log-level", default="info")
    serve.add_argument("--no-demo", action="store_true", help="do not load the demo bundle")
    serve.set_defaults(func=_serve)

    oa = sub.add_parser("openapi", help="write the OpenAPI document as YAML")
    oa.add_argument("-o", "--output", default="openapi.yaml", help="file, or - for stdout")
    oa.set_defaults(func=_openapi)

    for info in sorted(pkgutil.iter_modules(app.commands.__path__), key=lambda m: m.name):
        mod = importlib.import_module(f"app.commands.{info.name}")
        mod.register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``aman`` console script."""
    args = build_parser().parse_args(argv)
    return int(args.func(args) or 0)


if __name__ == "__main__":
    raise SystemExit(main())
