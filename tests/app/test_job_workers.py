"""Job workers die with their server however it stops (issue 11): SIGTERM, then SIGKILL after
a grace as ``docker stop`` does, leaves no process of the server behind and hands the running
job back; the next start runs it again; a server killed outright (SIGKILL) takes its job worker
with it too, and its job is then queued again for another attempt, not raced. A real
``aman serve`` with a job worker process, a real path-library build (DTW over every pair of 90
arrivals at 1000 points, minutes of work) on a real SQLite file."""

from __future__ import annotations

import signal
import subprocess
import time
from pathlib import Path
from typing import Any

import httpx
import pytest
from sqlalchemy import create_engine

from app.jobs import recover_interrupted
from app.store.db import make_sessionmaker
from tests.app.processes import cmdline, tree, wait_gone
from tests.app.server import Server, job_row
from tests.conftest import DATA

# real servers in processes of their own: among the first tests handed out (tests/conftest.py)
pytestmark = pytest.mark.slow

PLANNER = {"Authorization": "Bearer planner-key"}
ESGG = DATA / "tracks" / "ESGG_190410_actual_trajectories_with_IDs.csv"
# the largest build the API accepts on this track set: it runs for minutes
LONG_BUILD = {"airport_icao": "ESGG", "resample_points": 1000, "dtw_window_fraction": 1.0}
GRACE_S = 10.0  # docker stop's default


def _job(server: Server, job_id: str) -> dict[str, Any]:
    body: dict[str, Any] = httpx.get(f"{server.url}/v1/jobs/{job_id}", timeout=10).json()
    return body


def _wait_running_worker(server: Server, job_id: str, timeout: float = 60.0) -> int:
    """The pid of the job's worker process, once the job runs."""
    assert server.proc is not None
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if _job(server, job_id)["status"] == "running":
            workers = [
                pid
                for pid, _ in tree(server.proc.pid)
                if pid != server.proc.pid and "multiprocessing.spawn" in cmdline(pid)
            ]
            assert len(workers) == 1, workers
            return workers[0]
        time.sleep(0.1)
    raise AssertionError(f"job {job_id} never ran: {_job(server, job_id)}")


def _stop_like_docker(proc: subprocess.Popen[bytes]) -> str:
    """SIGTERM, then SIGKILL if still running after the grace; returns which one ended it."""
    proc.send_signal(signal.SIGTERM)
    try:
        proc.wait(timeout=GRACE_S)
        return "SIGTERM"
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait(timeout=30)
        return "SIGKILL"


def test_stopped_server_leaves_no_job_worker_and_hands_the_job_back(tmp_path: Path) -> None:
    url = f"sqlite:///{tmp_path / 'aman.db'}"
    env = {"AMAN_JOB_WORKERS": "1"}
    server = Server(url, tmp_path, env=env)
    server.start()
    try:
        r = httpx.post(
            f"{server.url}/v1/tracks",
            files={"file": (ESGG.name, ESGG.read_bytes(), "text/csv")},
            data={"preset": "esgg"},
            headers=PLANNER,
            timeout=60,
        )
        assert r.status_code == 201, r.text
        build = {"track_set_id": r.json()["id"], **LONG_BUILD}
        r = httpx.post(f"{server.url}/v1/path-libraries", json=build, headers=PLANNER, timeout=30)
        assert r.status_code == 202, r.text
        job_id = r.json()["job_id"]
        _wait_running_worker(server, job_id)
        assert server.proc is not None
        procs = tree(server.proc.pid)  # the server, its job worker, multiprocessing's helper
        assert len(procs) >= 2
        t0 = time.monotonic()
        ended_by = _stop_like_docker(server.proc)
        stopped_s = time.monotonic() - t0
    finally:
        server.kill()
    left = wait_gone(procs, 5.0)
    assert left == set(), [cmdline(pid) for pid, _ in left]
    assert ended_by == "SIGTERM", f"the server ignored SIGTERM for {GRACE_S} s"
    assert stopped_s < GRACE_S
    job = job_row(url, job_id)
    # handed back, the cut attempt not counted
    assert (job.status, job.owner, job.progress, job.attempts) == ("queued", None, 0.0, 0)

    # The next start runs the handed-back job again ...
    again = Server(url, tmp_path, env=env)
    again.start()
    try:
        worker = _wait_running_worker(again, job_id)
        assert again.proc is not None
        procs = tree(again.proc.pid)
        assert worker in {pid for pid, _ in procs}
        again.proc.send_signal(signal.SIGKILL)  # ... and this time the server dies outright
        again.proc.wait(timeout=30)
    finally:
        again.kill()
    left = wait_gone(procs, 5.0)
    assert left == set(), [cmdline(pid) for pid, _ in left]  # no orphan goes on computing
    job = job_row(url, job_id)
    assert job.status == "running" and job.result is None  # nothing of it committed
    # the start after that finds its owner gone and queues it again (a library build is safe
    # to retry: nothing of the cut-off attempt was committed), it does not race it
    engine = create_engine(url)
    try:
        assert recover_interrupted(make_sessionmaker(engine), stale_after_s=3600) == (1, 0)
    finally:
        engine.dispose()
    job = job_row(url, job_id)
    assert (job.status, job.owner, job.attempts) == ("queued", None, 1)
    assert "interrupted" in (job.error or "")
