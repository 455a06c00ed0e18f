"""Two replicas on one PostgreSQL (issue 16, acceptance 4): two real ``aman serve`` processes
on one schema, as a load balancer would see them.

(a) A path-library job submitted through replica A, A SIGKILLed while the job runs there: B
    finds A's process gone, queues the job again (a library build is safe to retry: nothing of
    the cut-off attempt was committed) and completes it.
(b) Flight updates from threads against both replicas at once: every one acknowledged, the
    versions consecutive, each version made by one replica (one batch under the airport's
    advisory lock), no acknowledged write lost.
(c) Read-after-write across replicas: a flight, an airport's schedule and a replaced path
    library written through one replica are what the other answers next, although it had
    read (and cached) the previous state.

No demo (its load at start-up is seconds that other tests already cover): ESGG is configured
through A with its runway and entry fixes, the flights' windows come from their records, and
the job learns from the real ESGG tracks of 2019-04-10 uploaded through A.
"""

from __future__ import annotations

import collections
import copy
import signal
import socket
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from datetime import timedelta
from pathlib import Path
from typing import Any

import httpx
import pytest
from sqlalchemy import create_engine, func, select

from app.schemas.radar import PathLibraryIn
from app.store.models import PathLibraryRow
from tests.app.processes import cmdline, tree, wait_gone
from tests.app.schedules import AIRPORT, FIXES, T0, TYPES, settled_schedule
from tests.app.server import Server, job_row
from tests.conftest import DATA

# real servers in processes of their own: among the first tests handed out (tests/conftest.py)
pytestmark = pytest.mark.slow

PLANNER = {"Authorization": "Bearer planner-key"}
ADMIN = {"Authorization": "Bearer admin-key"}
# A lease short enough for a test; on one host a dead owner is noticed by its pid at once.
ENV = {"AMAN_JOB_WORKERS": "1", "AMAN_JOB_STALE_S": "8"}
ESGG_TRACKS = DATA / "tracks" / "ESGG_190410_actual_trajectories_with_IDs.csv"
# A real build from the day's 90 arrivals, ~10 s on this machine: long enough to be cut.
BUILD = {
    "airport_icao": "ESGG",
    "resample_points": 200,
    "dtw_window_fraction": 1.0,
}


@contextmanager
def _replicas(url: str, data_dir: Path, n: int = 2) -> Iterator[list[Server]]:
    """``n`` replicas, started together (one migrates, under the start-up lock)."""
    servers = [Server(url, _dir(data_dir / f"r{k}"), env=ENV) for k in range(n)]
    errors: list[BaseException] = []

    def start(server: Server) -> None:
        try:
            server.start()
        except BaseException as exc:
            errors.append(exc)

    threads = [threading.Thread(target=start, args=(s,)) for s in servers]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    try:
        if errors:
            raise errors[0]
        yield servers
    finally:
        for server in servers:
            server.kill()


def _dir(path: Path) -> Path:
    path.mkdir(parents=True, exist_ok=True)
    return path


def _job(server: Server, job_id: str) -> dict[str, Any]:
    r = httpx.get(f"{server.url}/v1/jobs/{job_id}", timeout=10)
    assert r.status_code == 200, r.text
    body: dict[str, Any] = r.json()
    return body


def _libraries(url: str) -> int:
    engine = create_engine(url)
    try:
        with engine.connect() as conn:
            return int(conn.execute(select(func.count()).select_from(PathLibraryRow)).scalar_one())
    finally:
        engine.dispose()


def _job_worker(server: Server, timeout: float = 60.0) -> int:
    """The pid of the server's job worker process, once it has one."""
    assert server.proc is not None
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        workers = [
            pid
            for pid, _ in tree(server.proc.pid)
            if pid != server.proc.pid and "multiprocessing.spawn" in cmdline(pid)
        ]
        if workers:
            return workers[0]
        time.sleep(0.05)
    raise AssertionError("the job never got a worker process")


def test_two_replicas_on_one_postgresql(postgres_url: str, tmp_path: Path) -> None:
    """(c), (b), then (a), on one pair of replicas (each start costs seconds)."""
    with _replicas(postgres_url, tmp_path) as (a, b):
        with (
            httpx.Client(base_url=a.url, timeout=60) as ca,
            httpx.Client(base_url=b.url, timeout=60) as cb,
        ):
            r = ca.put("/v1/airports/ESGG", json=AIRPORT, headers=ADMIN)
            assert r.status_code == 200, r.text
            r = ca.post(
                "/v1/tracks",
                files={"file": (ESGG_TRACKS.name, ESGG_TRACKS.read_bytes(), "text/csv")},
                data={"preset": "esgg"},
                headers=PLANNER,
            )
            assert r.status_code == 201, r.text
            track_set_id = r.json()["id"]
            _read_after_write(ca, cb)
        _concurrent_writes([a.url, b.url])
        _killed_mid_job(postgres_url, a, b, {"track_set_id": track_set_id, **BUILD})


def _killed_mid_job(url: str, a: Server, b: Server, build: dict[str, Any]) -> None:
    """(a) The job submitted through A; the replica that claimed it (A: woken at once by its
    own submit, where B polls once a second; B in the rare race, then roles swap) is
    SIGKILLed while its worker runs; the other retries and completes it."""
    libraries = _libraries(url)
    r = httpx.post(f"{a.url}/v1/path-libraries", json=build, headers=PLANNER, timeout=30)
    assert r.status_code == 202, r.text
    job_id = r.json()["job_id"]
    deadline = time.monotonic() + 30.0
    while (job := job_row(url, job_id)).status == "queued":
        assert time.monotonic() < deadline, "nobody claimed the job"
        time.sleep(0.05)
    runner, other = (a, b) if job.owner == _owner(a) else (b, a)
    assert (job.status, job.owner, job.attempts) == ("running", _owner(runner), 1)
    _job_worker(runner)
    time.sleep(3.0)  # the worker imports, reads the 90 tracks and runs DTW: mid-job
    assert runner.proc is not None
    procs = tree(runner.proc.pid)
    runner.proc.send_signal(signal.SIGKILL)
    runner.proc.wait(timeout=30)
    assert wait_gone(procs, 10.0) == set()  # its worker went with it
    job = job_row(url, job_id)
    # not finished: still the runner's, or already queued again or taken by the other
    assert job.status in ("running", "queued") and job.result is None, "finished before the kill"
    assert (job.owner, job.attempts) in {(_owner(runner), 1), (None, 1), (_owner(other), 2)}
    assert _libraries(url) == libraries  # nothing of the cut-off attempt committed

    deadline = time.monotonic() + 120.0
    while (body := _job(other, job_id))["status"] not in ("succeeded", "failed"):
        assert time.monotonic() < deadline, body
        time.sleep(0.2)
    assert body["status"] == "succeeded", body
    assert (body["attempts"], body["error"]) == (2, None)
    assert job_row(url, job_id).owner == _owner(other)
    library_id = body["result"]["path_library_id"]
    r = httpx.get(f"{other.url}/v1/path-libraries/{library_id}", timeout=10)
    assert r.status_code == 200 and r.json()["paths"], r.text
    assert _libraries(url) == libraries + 1  # one library, not two


def _owner(server: Server) -> str:
    """The owner a replica's process records on its jobs (``host:pid``)."""
    assert server.proc is not None
    return f"{socket.gethostname()}:{server.proc.pid}"


def _flight(k: int, shift_s: int) -> dict[str, Any]:
    """Flight ``k``: one every 2 min from T0 on the demo's entry fixes, moved by ``shift_s``."""
    t = T0 + timedelta(seconds=120 * k + shift_s)
    return {
        "airport_icao": "ESGG",
        "aircraft_type": TYPES[k % len(TYPES)],
        "feeder_fix": FIXES[k % len(FIXES)],
        "eta_feeder": t.isoformat().replace("+00:00", "Z"),
    }


def _z(t: str) -> str:
    return t.replace("+00:00", "Z")


def _read_after_write(ca: httpx.Client, cb: httpx.Client) -> None:
    """(c) Each replica reads (and caches) the state, the other changes it, it answers the
    change."""
    for i in range(6):
        writer, reader = (ca, cb) if i % 2 == 0 else (cb, ca)
        reader.get("/v1/airports/ESGG/schedule").raise_for_status()  # warm its caches
        body = _flight(40 + i % 3, 11 * i)
        r = writer.put(f"/v1/flights/RAW{i % 3}", json=body, headers=PLANNER)
        assert r.status_code == 200, r.text
        version = int(r.headers["AMAN-Schedule-Version"])
        got = reader.get(f"/v1/flights/RAW{i % 3}").json()
        assert _z(got["eta_feeder"]) == body["eta_feeder"], (i, got)
        schedule = reader.get("/v1/airports/ESGG/schedule").json()
        assert schedule["version"] == version
        assert f"RAW{i % 3}" in {e["callsign"] for e in schedule["sequence"]}

    # a path library replaced through A is what B answers, though B had parsed the old one
    library = copy.deepcopy(PathLibraryIn.model_config["json_schema_extra"]["examples"][0])
    r = ca.put("/v1/path-libraries/raw-lib", json=library, headers=PLANNER)
    assert r.status_code == 201, r.text
    old = cb.get("/v1/path-libraries/raw-lib")
    assert old.status_code == 200, old.text
    altitude = library["paths"][0]["waypoints"][0]["altitude_ft"]
    altitude["max"] += 100
    r = ca.put("/v1/path-libraries/raw-lib", json=library, headers=PLANNER)
    assert r.status_code == 200, r.text
    new = cb.get("/v1/path-libraries/raw-lib").json()
    assert new["updated_at"] != old.json()["updated_at"]
    assert new["paths"][0]["waypoints"][0]["altitude_ft"]["max"] == altitude["max"]


def _concurrent_writes(urls: list[str], writers: int = 6, updates: int = 10) -> None:
    """(b) ``writers`` threads, half against each replica, each PUTting its own flights."""
    with httpx.Client(base_url=urls[0], timeout=60) as c:
        start = c.get("/v1/airports/ESGG/schedule").json()["version"]
    status: collections.Counter[int] = collections.Counter()
    made_by: dict[int, set[int]] = collections.defaultdict(set)  # version -> replicas
    last: dict[str, dict[str, Any]] = {}
    lock = threading.Lock()

    def writer(w: int) -> None:
        replica = w % len(urls)
        with httpx.Client(base_url=urls[replica], timeout=60) as c:
            for i in range(updates):
                k = w * 2 + i % 2
                callsign, body = f"RW{k:03d}", _flight(k, 7 * ((i * 13 + w) % 9) - 28)
                r = c.put(f"/v1/flights/{callsign}", json=body, headers=PLANNER)
                with lock:
                    status[r.status_code] += 1
                    if r.status_code == 200:
                        made_by[int(r.headers["AMAN-Schedule-Version"])].add(replica)
                        last[callsign] = body

    threads = [threading.Thread(target=writer, args=(w,)) for w in range(writers)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()

    assert status == {200: writers * updates}, status  # every write acknowledged
    with httpx.Client(base_url=urls[1], timeout=60) as c:
        schedule = settled_schedule(c, "ESGG")
    # consecutive: every version after the start came from an acknowledged change, and a
    # version is one replica's batch (the advisory lock serialised the two)
    assert set(made_by) == set(range(start + 1, schedule["version"] + 1))
    assert all(len(r) == 1 for r in made_by.values()), made_by
    assert {r for rs in made_by.values() for r in rs} == set(range(len(urls)))
    entries = {e["callsign"] for e in schedule["sequence"]}
    for url in urls:  # no acknowledged write lost, as either replica reads it
        with httpx.Client(base_url=url, timeout=60) as c:
            stored = {f["callsign"]: f for f in c.get("/v1/flights").json()["items"]}
        for callsign, body in last.items():
            assert _z(stored[callsign]["eta_feeder"]) == body["eta_feeder"], callsign
            assert callsign in entries
