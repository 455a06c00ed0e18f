"""The live write path under load (issue 11, acceptance 1): PUT /v1/flights latency of one
writer and of 8 concurrent writers x 50 updates to one airport, on SQLite and PostgreSQL.

Each database gets a real server (``uvicorn app.main:app``, one worker, on 127.0.0.1) with the
demo bundle (ESGG, library ``demo-esgg``, ERA5 day; no demo traffic) and 48 arrivals PUT
first, one every 2 min from 08:30Z on the five entry fixes (A320/B738/E190/A321 in turn: a
saturated single runway, so an update moves the STAs behind it). Then:

- ``single``: one client, 50 PUTs in a row, each moving one flight's entry by a few seconds
  (the plans of the moved flights follow in the background, as in service);
- ``burst``: 8 threads x 50 PUTs, each thread to its own 6 callsigns in turn.

Figures (``name: value unit``): p50/p99/max latency [ms], responses >= 500 and other non-200s,
versions stored (a burst coalesces), the burst's wall time, the time until no plan is pending
any more, and the server process's CPU time per update (while the writers ran; ``..._with_plans``
until the plans followed): on a shared machine steadier than the latencies. PostgreSQL's own
CPU is not counted. ``--baseline`` also runs them on the service as of ``BASELINE_REF`` (before
issue 11; slow: every PUT re-flies plans inside the write lock). PostgreSQL:
``AMAN_TEST_POSTGRES_URL`` or the local default; a fresh schema, dropped afterwards.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import threading
import time
import uuid
from collections.abc import Iterator
from contextlib import AbstractContextManager, contextmanager
from datetime import UTC, datetime, timedelta
from pathlib import Path
from typing import Any

import httpx
from sqlalchemy import create_engine, text

from benchmarks._baseline import baseline_tree, uvicorn_server
from benchmarks.serving import BASELINE_REF

ROOT = Path(__file__).resolve().parents[1]
KEY = "bench-key"
HEADERS = {"Authorization": f"Bearer {KEY}"}
FIXES = ["ENTRY-SW", "ENTRY-NE", "ENTRY-S", "ENTRY-N", "ENTRY-W"]
TYPES = ["A320", "B738", "E190", "A321"]
T0 = datetime(2019, 4, 10, 8, 30, tzinfo=UTC)
N_FLIGHTS = 48
WRITERS, UPDATES, PER_WRITER = 8, 50, 6
PG_DEFAULT = "postgresql+psycopg://postgres@127.0.0.1:5432/test"


def flight(k: int, shift_s: int = 0) -> dict[str, Any]:
    """Arrival ``k``: one every 2 min from T0, its entry moved by ``shift_s``."""
    t = T0 + timedelta(seconds=120 * k + shift_s)
    return {
        "airport_icao": "ESGG",
        "aircraft_type": TYPES[k % len(TYPES)],
        "feeder_fix": FIXES[k % len(FIXES)],
        "eta_feeder": t.isoformat().replace("+00:00", "Z"),
    }


@contextmanager
def postgres_schema() -> Iterator[str]:
    """A fresh schema on the configured PostgreSQL (dropped at the end); yields its URL."""
    base = os.environ.get("AMAN_TEST_POSTGRES_URL") or PG_DEFAULT
    schema = f"aman_bench_{uuid.uuid4().hex[:10]}"
    admin = create_engine(base)
    with admin.begin() as conn:
        conn.execute(text(f'CREATE SCHEMA "{schema}"'))
    sep = "&" if "?" in base else "?"
    try:
        yield f"{base}{sep}options=-csearch_path%3D{schema}"
    finally:
        with admin.begin() as conn:
            conn.execute(text(f'DROP SCHEMA "{schema}" CASCADE'))
        admin.dispose()


def cpu_s(pid: int) -> float:
    """CPU time (user + system) of process ``pid`` so far [s] (Linux /proc)."""
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def served(root: Path, database_url: str, workdir: Path) -> AbstractContextManager[tuple[str, int]]:
    """uvicorn serving ``app.main:app`` from ``root`` on 127.0.0.1; yields its URL and pid
    (stopped by its pid at the end)."""
    env = {"AMAN_DATABASE_URL": database_url, "AMAN_LOG_LEVEL": "warning"}
    return uvicorn_server(
        "app.main:app", root, workdir, KEY, env=env, ready="/readyz", timeout=300.0
    )


def version(c: httpx.Client) -> int:
    return int(c.get("/v1/airports/ESGG/schedule").json()["version"])


def settle(c: httpx.Client, timeout_s: float = 300.0) -> float:
    """Seconds until no plan of the schedule is pending."""
    t0 = time.perf_counter()
    while time.perf_counter() - t0 < timeout_s:
        seq = c.get("/v1/airports/ESGG/schedule").json()["sequence"]
        if not any((e.get("plan_note") or "").startswith("pending:") for e in seq):
            break
        time.sleep(0.05)
    return time.perf_counter() - t0


def _pct(xs: list[float], q: float) -> float:
    return statistics.quantiles(xs, n=100, method="inclusive")[q - 1] if len(xs) > 1 else xs[0]


def report(prefix: str, ms: list[float], status: dict[int, int]) -> None:
    print(f"{prefix}_p50: {_pct(ms, 50):.1f} ms")
    print(f"{prefix}_p99: {_pct(ms, 99):.1f} ms")
    print(f"{prefix}_max: {max(ms):.1f} ms")
    print(f"{prefix}_5xx: {sum(n for s, n in status.items() if s >= 500)} responses")
    print(f"{prefix}_non_200: {sum(n for s, n in status.items() if s != 200)} responses")


def run(name: str, root: Path, database_url: str) -> None:
    """Setup, then the single writer and the burst against one server."""
    with (
        tempfile.TemporaryDirectory(prefix="aman-live-writes-") as tmp,
        served(root, database_url, Path(tmp)) as (url, pid),
        httpx.Client(base_url=url, headers=HEADERS, timeout=120) as c,
    ):
        for k in range(N_FLIGHTS):
            c.put(f"/v1/flights/WP{k:03d}", json=flight(k)).raise_for_status()
        settle(c)
        # one writer
        ms: list[float] = []
        status: dict[int, int] = {}
        v0 = version(c)
        cpu0 = cpu_s(pid)
        for i in range(UPDATES):
            k = (i * 7) % N_FLIGHTS
            t = time.perf_counter()
            r = c.put(f"/v1/flights/WP{k:03d}", json=flight(k, 10 * (i % 2) - 5))
            ms.append((time.perf_counter() - t) * 1e3)
            status[r.status_code] = status.get(r.status_code, 0) + 1
        cpu = cpu_s(pid) - cpu0
        report(f"{name}_single", ms, status)
        print(f"{name}_single_versions: {version(c) - v0}")
        print(f"{name}_single_plans_settled_after: {settle(c):.2f} s")
        print(f"{name}_single_server_cpu: {cpu / UPDATES * 1e3:.1f} ms per update")
        print(f"{name}_single_server_cpu_with_plans: {(cpu_s(pid) - cpu0) / UPDATES * 1e3:.1f} ms")
        # 8 writers
        ms, status = [], {}
        lock = threading.Lock()

        def writer(w: int) -> None:
            with httpx.Client(base_url=url, headers=HEADERS, timeout=120) as wc:
                for i in range(UPDATES):
                    k = (w * PER_WRITER + i % PER_WRITER) % N_FLIGHTS
                    body = flight(k, 7 * ((i * 13 + w) % 9) - 28)
                    t = time.perf_counter()
                    try:
                        code = wc.put(f"/v1/flights/WP{k:03d}", json=body).status_code
                    except httpx.HTTPError:
                        code = 599  # no answer at all
                    with lock:
                        ms.append((time.perf_counter() - t) * 1e3)
                        status[code] = status.get(code, 0) + 1

        v0 = version(c)
        cpu0 = cpu_s(pid)
        threads = [threading.Thread(target=writer, args=(w,)) for w in range(WRITERS)]
        t0 = time.perf_counter()
        for th in threads:
            th.start()
        for th in threads:
            th.join()
        wall = time.perf_counter() - t0
        cpu = cpu_s(pid) - cpu0
        report(f"{name}_8x50", ms, status)
        print(f"{name}_8x50_versions: {version(c) - v0} for {WRITERS * UPDATES} updates")
        print(f"{name}_8x50_wall: {wall:.2f} s")
        print(f"{name}_8x50_plans_settled_after: {settle(c):.2f} s")
        print(f"{name}_8x50_server_cpu: {cpu / (WRITERS * UPDATES) * 1e3:.1f} ms per update")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--baseline", action="store_true", help=f"also run {BASELINE_REF}")
    ap.add_argument("--no-postgres", action="store_true", help="SQLite only")
    args = ap.parse_args(sys.argv[1:])
    print(f"load_average_before: {os.getloadavg()[0]:.2f}")
    trees = [("", ROOT)]
    with tempfile.TemporaryDirectory(prefix="aman-baseline-") as base_dir:
        if args.baseline:
            tree = baseline_tree(BASELINE_REF, Path(base_dir) / "tree")
            if tree is not None:
                trees.append(("baseline_", tree))
        for tag, root in trees:
            with tempfile.TemporaryDirectory(prefix="aman-sqlite-") as d:
                run(f"{tag}sqlite", root, f"sqlite:///{Path(d) / 'aman.db'}")
            if not args.no_postgres:
                with postgres_schema() as url:
                    run(f"{tag}postgresql", root, url)
    print(f"load_average_after: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
