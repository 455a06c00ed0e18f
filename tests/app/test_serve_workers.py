"""``aman serve --workers 2`` (issue 11, acceptance 3): on a fresh SQLite file both workers
start and serve, the migrations, the demo load and the demo's live traffic run once (under the
start-up lock), and a supervisor killed outright takes its workers and their job workers with
it; a start that fails in the workers (the database unreachable) makes the service exit
non-zero. Real ``aman serve`` processes on a real SQLite file."""

from __future__ import annotations

import signal
import threading
import time
from pathlib import Path

import httpx
import pytest

from tests.app.processes import cmdline, tree, wait_gone
from tests.app.server import Server, free_port

# real servers in processes of their own: among the first tests handed out (tests/conftest.py)
pytestmark = pytest.mark.slow

PLANNER = {"Authorization": "Bearer planner-key"}


def _log(server: Server) -> str:
    return server.log_path.read_text(errors="replace")


def _wait_for(predicate: object, timeout: float, what: str) -> None:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if predicate():  # type: ignore[operator]
            return
        time.sleep(0.2)
    raise AssertionError(f"timed out waiting for {what}")


def test_two_workers_on_a_fresh_sqlite_file(tmp_path: Path) -> None:
    url = f"sqlite:///{tmp_path / 'aman.db'}"
    server = Server(
        url, tmp_path, demo=True, workers=2, env={"AMAN_JOB_WORKERS": "1"}, log_level="info"
    )
    server.start(timeout=240)
    try:
        assert server.proc is not None
        _wait_for(
            lambda: _log(server).count("Application startup complete.") == 2,
            120,
            "both workers to start",
        )
        log = _log(server)
        assert "Traceback" not in log and "already exists" not in log, log[-3000:]
        assert log.count("demo: loaded weather") == 1  # once, by whichever worker was first
        assert log.count("demo: database not empty, nothing loaded") == 1  # the other one
        assert log.count("surveillance batches of the ESGG day") == 1  # the demo traffic too
        workers = [
            pid
            for pid, _ in tree(server.proc.pid)
            if pid != server.proc.pid and "multiprocessing.spawn" in cmdline(pid)
        ]
        assert len(workers) == 2

        # both serve: 64 requests on 8 connections at once all answered
        codes: list[int] = []

        def hit() -> None:
            with httpx.Client(base_url=server.url, timeout=30) as c:
                codes.extend(c.get("/v1/path-libraries").status_code for _ in range(8))

        threads = [threading.Thread(target=hit) for _ in range(8)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        assert codes == [200] * 64
        assert httpx.get(f"{server.url}/readyz").json()["status"] == "ready"

        # a long job, then the supervisor killed outright: nothing of the service is left
        build = {"track_set_id": "demo-esgg-tracks", "airport_icao": "ESGG",
                 "resample_points": 1000, "dtw_window_fraction": 1.0}  # fmt: skip
        r = httpx.post(f"{server.url}/v1/path-libraries", json=build, headers=PLANNER, timeout=30)
        assert r.status_code == 202, r.text
        job_id = r.json()["job_id"]
        _wait_for(
            lambda: httpx.get(f"{server.url}/v1/jobs/{job_id}").json()["status"] == "running",
            60,
            "the job to run",
        )
        procs = tree(server.proc.pid)
        assert len(procs) >= 4  # supervisor, 2 workers, the job's worker (+ helpers)
        server.proc.send_signal(signal.SIGKILL)
        server.proc.wait(timeout=30)
    finally:
        server.kill()
    left = wait_gone(procs, 20.0)
    assert left == set(), [cmdline(pid) for pid, _ in left]
    # the workers stopped gracefully when their supervisor died: the job was handed back
    assert "handed back" in _log(server)


def test_a_worker_failing_at_start_makes_the_service_exit_non_zero(tmp_path: Path) -> None:
    # a real cause: the configured database does not answer (nothing listens on that port)
    url = f"postgresql+psycopg://postgres@127.0.0.1:{free_port()}/aman"
    server = Server(url, tmp_path, workers=2)
    with pytest.raises(RuntimeError, match="server exited"):
        server.start(timeout=120)
    assert server.proc is not None
    assert server.proc.returncode == 3  # uvicorn's STARTUP_FAILURE, no longer 0
    assert "Connection refused" in _log(server) or "connection failed" in _log(server)
