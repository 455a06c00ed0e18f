"""The jobs queue in the database, shared by every replica (issue 16).

A job is a row of ``jobs``. Submitted, it is ``queued`` with no owner; a worker of any replica
(any process of ``aman serve`` on the same database) **claims** it with one statement:

* PostgreSQL: ``UPDATE jobs SET status='running', owner=…, attempts=attempts+1 WHERE id =
  (SELECT id FROM jobs WHERE status='queued' ORDER BY created_at LIMIT 1 FOR UPDATE SKIP
  LOCKED)``: claimers running at once each lock a different row, none waits for another;
* SQLite (one replica, possibly ``--workers N`` processes on the file): the same ``UPDATE``
  without the locking clause, atomic under SQLite's single write lock.

The owner (``host:pid`` of the replica process) keeps a **lease** on its running jobs: it
renews ``heartbeat_at`` every quarter of the lease (:func:`renew`), whatever the job reports
(progress renews it too). A running job is **dead** when its owner process is gone (same host,
pid no longer alive: noticed at once) or its lease expired (``heartbeat_at`` older than the
lease: a replica on another host that died or lost the database). Every replica sweeps for dead
jobs (:func:`recover_dead`) at start-up and then every quarter of the lease.

A dead job is **retried**: queued again for any replica, up to ``max_attempts`` attempts, then
failed with the reason (the client may submit it again). Retrying is safe because a job's output
is committed in the same transaction as its ``succeeded`` status, so an attempt cut off left
nothing behind, and a library build is a pure function of its inputs: a second attempt gives
the same library. The cap stops a job that itself brings its replica down (out of memory) from
taking down every replica in turn. A job kind with effects outside its transaction registers
with ``retry=False`` (app.jobs.register_job_kind) and is failed at once instead.

Every write about a claimed job is fenced by ``(owner, attempts)``: a replica that was
presumed dead (paused, partitioned) and comes back finds its attempt no longer current, and its
late output, progress or failure is discarded (:func:`renew` tells it to stop the worker).
"""

from __future__ import annotations

import logging
import os
import socket
from collections.abc import Callable, Collection
from dataclasses import dataclass
from datetime import timedelta
from typing import Any

from sqlalchemy import exists, func, select, update
from sqlalchemy.orm import Session, sessionmaker

from app.store.models import Job, utcnow

log = logging.getLogger("aman.jobs")


@dataclass(frozen=True)
class Claim:
    """A job this process claimed: the attempt that fences every write about it."""

    job_id: str
    kind: str
    owner: str
    attempt: int


def owner_id() -> str:
    """This process, as recorded on the jobs it runs: ``host:pid``."""
    return f"{socket.gethostname()}:{os.getpid()}"


def lease_clock(session: Session) -> Any:
    """The time a lease is stamped with: the database's clock on PostgreSQL (replicas on
    several hosts compare their stamps, so one clock for all; a skew between hosts would
    otherwise shorten or stretch the lease), this host's on SQLite (one host)."""
    if session.get_bind().dialect.name == "postgresql":
        return func.now()
    return utcnow()


def _clock_now(session: Session) -> Any:
    """Now by :func:`lease_clock`'s clock, as a value."""
    if session.get_bind().dialect.name == "postgresql":
        return session.execute(select(func.now())).scalar_one()
    return utcnow()


def mine(claim: Claim) -> Any:
    """The condition that the job is still running as ``claim`` (the fence)."""
    return (
        (Job.id == claim.job_id)
        & (Job.status == "running")
        & (Job.owner == claim.owner)
        & (Job.attempts == claim.attempt)
    )


def claim_next(
    factory: sessionmaker[Session], owner: str, kinds: Collection[str] | None = None
) -> Claim | None:
    """Claim the oldest queued job for ``owner`` (see the module doc), of ``kinds`` only if
    given (those this version of the service can run: during a rolling upgrade an older
    replica leaves a newer kind to the newer ones); None: none queued."""
    with factory() as s:
        conn = s.connection()
        queued = Job.status == "queued"
        if kinds is not None:
            queued = queued & Job.kind.in_(sorted(kinds))
        # a read first: an idle poll must not take SQLite's write lock (the live writes')
        if not conn.execute(select(exists().where(queued))).scalar():
            return None
        s.rollback()
        # an alias: a subquery on the UPDATE's own table would be correlated to it
        t = Job.__table__.alias("next_job")
        pick = select(t.c.id).where(t.c.status == "queued")
        if kinds is not None:
            pick = pick.where(t.c.kind.in_(sorted(kinds)))
        pick = pick.order_by(t.c.created_at, t.c.id).limit(1)
        if conn.dialect.name == "postgresql":
            pick = pick.with_for_update(skip_locked=True)
        now = lease_clock(s)
        row = (
            s.connection()
            .execute(
                update(Job)
                .where(Job.id == pick.scalar_subquery(), Job.status == "queued")
                .values(
                    status="running",
                    owner=owner,
                    attempts=Job.attempts + 1,
                    progress=0.0,
                    started_at=now,
                    heartbeat_at=now,
                )
                .returning(Job.id, Job.kind, Job.attempts)
            )
            .first()
        )
        s.commit()
    if row is None:  # taken by another worker between the read and the claim
        return None
    return Claim(job_id=row[0], kind=row[1], owner=owner, attempt=int(row[2]))


def renew(factory: sessionmaker[Session], claims: list[Claim]) -> list[Claim]:
    """Renew the lease of ``claims``; returns those no longer this process's (another replica
    declared them dead and took them, or they ended): their workers must stop."""
    lost = []
    with factory() as s:
        now = lease_clock(s)
        for c in claims:
            done = s.execute(update(Job).where(mine(c)).values(heartbeat_at=now))
            if _rowcount(done) != 1:
                lost.append(c)
        s.commit()
    return lost


def hand_back(factory: sessionmaker[Session], claim: Claim) -> bool:
    """Queue the job again after a graceful stop cut it short (not counted as an attempt);
    False: it was no longer this claim's (handed back already, or taken over)."""
    with factory() as s:
        done = s.execute(
            update(Job)
            .where(mine(claim))
            .values(
                status="queued",
                progress=0.0,
                owner=None,
                attempts=Job.attempts - 1,
                started_at=None,
                heartbeat_at=None,
            )
        )
        s.commit()
    if _rowcount(done) != 1:
        return False
    log.info("job %s handed back to the queue", claim.job_id)
    return True


def fail(factory: sessionmaker[Session], claim: Claim, message: str) -> None:
    """Mark the claimed job failed with ``message`` (only while the claim is current)."""
    with factory() as s:
        s.execute(
            update(Job)
            .where(mine(claim))
            .values(status="failed", error=message, finished_at=utcnow())
        )
        s.commit()


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def _gone(owner: str | None, live_owner: str | None, host: str) -> bool:
    """Whether ``owner`` (``host:pid``) ran on this host and that process no longer exists.

    ``live_owner`` is this process while its runner runs (its own jobs are alive); at
    start-up (None) a job recorded under this very pid is a previous incarnation's (a
    container's pid 1 restarted).
    """
    if owner is None or owner == live_owner:
        return False
    o_host, _, o_pid = owner.rpartition(":")
    if o_host != host or not o_pid.isdigit():
        return False
    return int(o_pid) == os.getpid() or not _pid_alive(int(o_pid))


def recover_dead(
    factory: sessionmaker[Session],
    lease_s: float,
    max_attempts: int,
    *,
    live_owner: str | None = None,
    retryable: Callable[[str], bool] = lambda kind: True,
) -> tuple[int, int]:
    """Retry or fail the dead running jobs (see the module doc); returns (retried, failed)."""
    host = socket.gethostname()
    retried = failed = 0
    with factory() as s:
        now = _clock_now(s)
        rows = s.execute(
            select(
                Job.id, Job.kind, Job.owner, Job.attempts, Job.heartbeat_at, Job.started_at
            ).where(Job.status == "running")
        ).all()
        for job_id, kind, owner, attempts, heartbeat, started in rows:
            if owner == live_owner:
                continue  # this process renews its own leases
            last = heartbeat or started
            if _gone(owner, live_owner, host):
                why = f"its process {owner} is gone"
            elif last is None or now - last > timedelta(seconds=lease_s):
                why = f"its replica {owner} renewed no lease for {lease_s:g} s"
            else:
                continue
            claim = Claim(job_id, kind, owner or "", int(attempts))
            note = f"attempt {attempts} of {max_attempts} interrupted: {why}"
            if retryable(kind) and attempts < max_attempts:
                values: dict[str, Any] = {
                    "status": "queued",
                    "owner": None,
                    "progress": 0.0,
                    "started_at": None,
                    "heartbeat_at": None,
                    "error": note + "; queued again",
                }
            else:
                values = {
                    "status": "failed",
                    "error": f"interrupted: {note}; submit it again",
                    "finished_at": now,
                }
            fence = mine(claim) if owner is not None else (Job.id == job_id) & Job.owner.is_(None)
            done = s.execute(update(Job).where(fence).values(**values))
            if _rowcount(done) == 1:  # else another replica swept it first
                if values["status"] == "queued":
                    retried += 1
                else:
                    failed += 1
                log.warning("job %s: %s", job_id, values["error"])
        s.commit()
    return retried, failed


def _rowcount(result: Any) -> int:
    return int(getattr(result, "rowcount", 0) or 0)
