"""The jobs queue shared by replicas (app/job_queue.py, issue 16), on SQLite and PostgreSQL:
concurrent claimers take every job exactly once; a dead replica's job is retried, up to the
attempts allowed; a presumed-dead replica that comes back can no longer write about the job."""

from __future__ import annotations

import threading
import time
from collections.abc import Iterator
from datetime import timedelta
from pathlib import Path

import pytest
from sqlalchemy import Engine, select, update
from sqlalchemy.orm import Session, sessionmaker

from app import job_queue
from app.jobs import JobRunner, run_job
from app.store.db import make_engine, make_sessionmaker, upgrade
from app.store.models import Airport, Job, utcnow
from tests.app import jobs_fixture  # noqa: F401  (registers the test job kinds)


@pytest.fixture(params=["sqlite", "postgresql"])
def database_url(request: pytest.FixtureRequest, tmp_path: Path) -> Iterator[str]:
    if request.param == "sqlite":
        yield f"sqlite:///{tmp_path / 'aman.db'}"
    else:
        yield request.getfixturevalue("postgres_url")


@pytest.fixture
def engine(database_url: str) -> Iterator[Engine]:
    engine = make_engine(database_url)
    upgrade(engine)
    yield engine
    engine.dispose()


def _queue(factory: sessionmaker[Session], n: int, kind: str = "test_write") -> list[str]:
    with factory() as s:
        jobs = [Job(kind=kind, status="queued", params={"icao": f"T{k:03d}"}) for k in range(n)]
        s.add_all(jobs)
        s.commit()
        return [j.id for j in jobs]


def test_concurrent_claimers_take_every_job_exactly_once(engine: Engine) -> None:
    factory = make_sessionmaker(engine)
    ids = _queue(factory, 40)
    taken: list[tuple[str, str]] = []
    lock = threading.Lock()

    def claimer(w: int) -> None:
        while (c := job_queue.claim_next(factory, f"replica{w}:1")) is not None:
            with lock:
                taken.append((c.job_id, c.owner))

    threads = [threading.Thread(target=claimer, args=(w,)) for w in range(6)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert sorted(j for j, _ in taken) == sorted(ids)  # each once, none left
    with factory() as s:
        rows = s.execute(select(Job.id, Job.status, Job.owner, Job.attempts)).all()
    owners = dict(taken)
    assert all((st, ow, at) == ("running", owners[i], 1) for i, st, ow, at in rows), (
        rows
    )  # the row says who took it


def test_a_dead_replicas_job_is_retried_then_failed(engine: Engine) -> None:
    factory = make_sessionmaker(engine)
    (job_id,) = _queue(factory, 1)
    for attempt in (1, 2):
        claim = job_queue.claim_next(factory, f"far-away:{attempt}")
        assert claim is not None and claim.attempt == attempt
        # alive: its lease is fresh, no sweep touches it
        assert job_queue.recover_dead(factory, 30.0, 2) == (0, 0)
        with factory() as s:  # then its replica stops renewing the lease
            s.execute(update(Job).values(heartbeat_at=utcnow() - timedelta(seconds=31)))
            s.commit()
        assert job_queue.renew(factory, []) == []
        expected = (1, 0) if attempt == 1 else (0, 1)
        assert job_queue.recover_dead(factory, 30.0, 2) == expected
    with factory() as s:
        job = s.get(Job, job_id)
        assert job is not None and job.status == "failed"
        assert "attempt 2 of 2 interrupted" in (job.error or "")
        assert "submit it again" in (job.error or "")


def test_a_presumed_dead_replica_cannot_write_about_the_job(engine: Engine) -> None:
    """Replica A's lease ran out (paused, partitioned) and B took the job over; when A comes
    back its renewal says the job is lost, and its late output is discarded."""
    factory = make_sessionmaker(engine)
    (job_id,) = _queue(factory, 1)
    a = job_queue.claim_next(factory, "replica-a:1")
    assert a is not None
    with factory() as s:
        s.execute(update(Job).values(heartbeat_at=utcnow() - timedelta(hours=1)))
        s.commit()
    assert job_queue.recover_dead(factory, 30.0, 3) == (1, 0)
    b = job_queue.claim_next(factory, "replica-b:1")
    assert b is not None and (b.job_id, b.attempt) == (job_id, 2)
    assert job_queue.renew(factory, [a, b]) == [a]
    url = engine.url.render_as_string(hide_password=False)
    assert run_job(url, a, "tests.app.jobs_fixture:write_then_succeed") == "lost"
    job_queue.fail(factory, a, "late failure of A")  # no effect either
    with factory() as s:
        job = s.get(Job, job_id)
        assert job is not None and (job.status, job.owner) == ("running", "replica-b:1")
        assert s.get(Airport, "T000") is None
    assert run_job(url, b, "tests.app.jobs_fixture:write_then_succeed") == "succeeded"
    with factory() as s:
        job = s.get(Job, job_id)
        assert job is not None and (job.status, job.attempts) == ("succeeded", 2)
        airport = s.get(Airport, "T000")
        assert airport is not None and airport.config == {"made_by": job_id}


def test_a_graceful_hand_back_does_not_count_as_an_attempt(engine: Engine) -> None:
    factory = make_sessionmaker(engine)
    (job_id,) = _queue(factory, 1)
    claim = job_queue.claim_next(factory, "replica-a:1")
    assert claim is not None
    job_queue.hand_back(factory, claim)
    with factory() as s:
        job = s.get(Job, job_id)
        assert job is not None
        assert (job.status, job.owner, job.attempts) == ("queued", None, 0)
    again = job_queue.claim_next(factory, "replica-b:1")
    assert again is not None and again.attempt == 1


def test_a_replica_claims_only_the_kinds_it_knows(engine: Engine) -> None:
    """During a rolling upgrade an older replica leaves a newer kind to the newer ones."""
    factory = make_sessionmaker(engine)
    (newer,) = _queue(factory, 1, kind="a_kind_of_the_next_version")
    (known,) = _queue(factory, 1)
    claim = job_queue.claim_next(factory, "old:1", {"test_write"})
    assert claim is not None and claim.job_id == known
    assert job_queue.claim_next(factory, "old:1", {"test_write"}) is None
    claim = job_queue.claim_next(factory, "new:1", {"test_write", "a_kind_of_the_next_version"})
    assert claim is not None and claim.job_id == newer


def test_a_runner_stops_the_worker_of_a_job_taken_over(engine: Engine) -> None:
    """A real JobRunner with a worker process: when its lease renewal finds the job taken
    over (its lease had run out: paused, cut off from the database), it kills the worker,
    and the job stays the new owner's."""
    factory = make_sessionmaker(engine)
    url = engine.url.render_as_string(hide_password=False)
    runner = JobRunner(url, factory, 1, lease_s=1.0)
    runner.start()
    try:
        job_id = runner.submit("test_sleep", {"seconds": 120})
        deadline = time.monotonic() + 60.0
        while not runner.processes.get(job_id):
            assert time.monotonic() < deadline, "the job never got a worker"
            time.sleep(0.05)
        proc = runner.processes[job_id]
        with factory() as s:  # another replica declared it dead and took it
            s.execute(update(Job).values(owner="replica-b:1", attempts=Job.attempts + 1))
            s.commit()
        # (the runner's dispatcher reaps the process: wait for it to say how it ended)
        deadline = time.monotonic() + 30.0
        while proc.exitcode is None:
            assert time.monotonic() < deadline, "the worker was not stopped"
            time.sleep(0.05)
        assert proc.exitcode < 0  # killed, not finished
        with factory() as s:
            job = s.get(Job, job_id)
            assert job is not None
            assert (job.status, job.owner, job.attempts) == ("running", "replica-b:1", 2)
    finally:
        runner.shutdown()
