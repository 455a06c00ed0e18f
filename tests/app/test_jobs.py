"""Job framework: execution outside the request, atomic output, recovery after a restart."""

from __future__ import annotations

import socket
import time
from datetime import timedelta
from pathlib import Path

from fastapi.testclient import TestClient
from sqlalchemy import select

from app.main import create_app
from app.store.models import Airport, Job, utcnow
from tests.app import jobs_fixture  # noqa: F401  (registers the test job kinds)
from tests.conftest import make_settings


def _wait(client: TestClient, job_id: str, timeout: float = 60.0) -> dict[str, object]:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        body = client.get(f"/v1/jobs/{job_id}").json()
        if body["status"] in ("succeeded", "failed"):
            return body  # type: ignore[no-any-return]
        time.sleep(0.05)
    raise AssertionError(f"job {job_id} did not finish: {body}")


def test_job_succeeds_and_commits_output_with_status(tmp_path: Path) -> None:
    with TestClient(create_app(make_settings(tmp_path))) as client:
        state = client.app.state.aman  # type: ignore[attr-defined]
        job_id = state.jobs.submit("test_write", {"icao": "ESGG"})
        body = _wait(client, job_id)
        assert body["status"] == "succeeded", body
        assert body["progress"] == 1.0
        assert body["result"] == {"airport": "ESGG"}
        with state.sessions() as s:
            assert s.get(Airport, "ESGG").config == {"made_by": job_id}


def test_failed_job_leaves_no_partial_output(tmp_path: Path) -> None:
    with TestClient(create_app(make_settings(tmp_path))) as client:
        state = client.app.state.aman  # type: ignore[attr-defined]
        job_id = state.jobs.submit("test_fail", {"icao": "EIDW"})
        body = _wait(client, job_id)
        assert body["status"] == "failed"
        assert "deliberate failure" in str(body["error"])
        with state.sessions() as s:
            assert s.get(Airport, "EIDW") is None


def test_job_runs_in_a_worker_process(tmp_path: Path) -> None:
    settings = make_settings(tmp_path, job_workers=1)
    with TestClient(create_app(settings)) as client:
        state = client.app.state.aman  # type: ignore[attr-defined]
        job_id = state.jobs.submit("test_write", {"icao": "LSZH"})
        body = _wait(client, job_id, timeout=120)
        assert body["status"] == "succeeded", body
        with state.sessions() as s:
            job = s.get(Job, job_id)
            # the job records the replica process that claimed it (host:pid), and one attempt
            assert job is not None and job.owner == state.jobs.owner and job.attempts == 1


def test_start_up_retries_dead_jobs_fails_spent_ones_and_leaves_live_replicas(
    tmp_path: Path,
) -> None:
    """At start-up only dead jobs are touched (issue 16): one whose process on this host is
    gone is queued again and run; one whose lease ran out on its last attempt fails, saying
    so; one that a live replica elsewhere runs (fresh lease) is left to it."""
    settings = make_settings(tmp_path)
    with TestClient(create_app(settings)) as client:
        state = client.app.state.aman  # type: ignore[attr-defined]
        with state.sessions() as s:
            # A job a previous server process on this host was running when it was killed.
            s.add(
                Job(
                    id="cut-off",
                    kind="test_write",
                    params={"icao": "EKCH"},
                    status="running",
                    owner=f"{socket.gethostname()}:999999",
                    attempts=1,
                    started_at=utcnow(),
                    heartbeat_at=utcnow(),
                )
            )
            # One of a replica elsewhere that stopped renewing its lease, on its last attempt.
            s.add(
                Job(
                    id="spent",
                    kind="test_sleep",
                    status="running",
                    owner="elsewhere:1",
                    attempts=settings.job_max_attempts,
                    heartbeat_at=utcnow() - timedelta(hours=1),
                )
            )
            # One a live replica elsewhere is running.
            s.add(
                Job(
                    id="alive",
                    kind="test_sleep",
                    status="running",
                    owner="elsewhere:2",
                    attempts=1,
                    heartbeat_at=utcnow(),
                )
            )
            s.commit()
    with TestClient(create_app(settings)) as client:  # the restart
        body = _wait(client, "cut-off")
        assert (body["status"], body["attempts"], body["error"]) == ("succeeded", 2, None), body
        body = client.get("/v1/jobs/spent").json()
        assert body["status"] == "failed", body
        assert "interrupted" in body["error"] and "submit it again" in body["error"]
        body = client.get("/v1/jobs/alive").json()
        assert (body["status"], body["attempts"]) == ("running", 1), body


def test_a_kind_without_retry_fails_when_its_replica_dies(tmp_path: Path) -> None:
    settings = make_settings(tmp_path)
    with TestClient(create_app(settings)) as client:
        state = client.app.state.aman  # type: ignore[attr-defined]
        with state.sessions() as s:
            s.add(
                Job(
                    id="once",
                    kind="test_once",
                    status="running",
                    owner="elsewhere:3",
                    attempts=1,
                    heartbeat_at=utcnow() - timedelta(hours=1),
                )
            )
            s.commit()
        assert state.jobs.recover() == (0, 1)
        body = client.get("/v1/jobs/once").json()
        assert body["status"] == "failed" and "submit it again" in body["error"], body
        with state.sessions() as s:
            assert s.scalars(select(Job).where(Job.status == "running")).all() == []


def test_unknown_job_is_problem_404(client: TestClient) -> None:
    r = client.get("/v1/jobs/does-not-exist")
    assert r.status_code == 404
    assert r.headers["content-type"].startswith("application/problem+json")
    assert r.json()["errors"][0]["loc"] == ["path", "job_id"]
