"""A small job framework for long work (path-library clustering, batch planning).

A job is a row in ``jobs`` (kind, status queued/running/succeeded/failed, progress 0..1,
result, error, attempts, timestamps), queued in the database and claimed by a worker of any
replica on it (app/job_queue.py: ``FOR UPDATE SKIP LOCKED`` on PostgreSQL, an atomic update on
SQLite). Jobs execute outside the request, each in a worker process of its own
(:class:`JobRunner`): the worker opens its own database connection, reports progress, and
commits the job's output together with the ``succeeded`` status in one transaction, so a
failed or cut-off job never leaves half-written output. The replica holds a lease on each job
it runs (renewed every quarter of ``AMAN_JOB_STALE_S``); a job whose replica died is queued
again for any replica, up to ``AMAN_JOB_MAX_ATTEMPTS`` attempts, then failed (see
app/job_queue.py for why retry). Worker processes die with their server however it ends; a
graceful stop hands the running jobs back to the queue, where any live replica (or the next
start) takes them.

Job kinds are registered with :func:`register_job_kind` by the module that owns them::

    def build_library(ctx: JobContext) -> dict[str, Any]:
        ...  # ctx.params, ctx.progress(0.5), ctx.session.add(...)
        return {"path_library_id": row.id}

    register_job_kind("path_library", build_library)
"""

from __future__ import annotations

import importlib
import logging
import multiprocessing
import multiprocessing.connection
import os
import signal
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from multiprocessing.process import BaseProcess
from typing import Any

from sqlalchemy import select, update
from sqlalchemy.orm import Session, sessionmaker

from app import job_queue
from app.job_queue import Claim, owner_id
from app.store.db import make_engine, make_sessionmaker
from app.store.models import Job, utcnow

log = logging.getLogger("aman.jobs")

JobFn = Callable[["JobContext"], dict[str, Any]]
_KINDS: dict[str, str] = {}
_NO_RETRY: set[str] = set()
POLL_S = 1.0  # how often an idle worker looks for a job another replica queued [s]

__all__ = ["JobContext", "JobRunner", "owner_id", "recover_interrupted", "register_job_kind"]


def register_job_kind(kind: str, fn: JobFn, *, retry: bool = True) -> None:
    """Register ``fn`` (a module-level function, importable in a worker) for ``kind``.

    ``retry``: a job whose replica died is run again (its output is only committed with its
    success, so this is safe unless ``fn`` has effects outside its session: then False).
    """
    _KINDS[kind] = f"{fn.__module__}:{fn.__qualname__}"
    if retry:
        _NO_RETRY.discard(kind)
    else:
        _NO_RETRY.add(kind)


def retryable(kind: str) -> bool:
    """Whether a job of ``kind`` cut off by its replica's death is run again."""
    return kind not in _NO_RETRY


def _resolve(path: str) -> JobFn:
    module, _, name = path.partition(":")
    obj: Any = importlib.import_module(module)
    for part in name.split("."):
        obj = getattr(obj, part)
    return obj  # type: ignore[no-any-return]


@dataclass
class JobContext:
    """What a job function gets: its parameters, a progress reporter and an open session.

    Whatever the function adds to ``session`` is committed with the job's ``succeeded``
    status, or rolled back if it raises.
    """

    job_id: str
    params: dict[str, Any]
    session: Session
    _factory: sessionmaker[Session]
    _claim: Claim | None = None
    _last: float = field(default=0.0)

    def progress(self, fraction: float, *, force: bool = False) -> None:
        """Report progress in [0, 1] (throttled to a few writes a second)."""
        now = time.monotonic()
        if not force and now - self._last < 0.5:
            return
        self._last = now
        where = job_queue.mine(self._claim) if self._claim is not None else Job.id == self.job_id
        with self._factory() as s:
            s.execute(
                update(Job)
                .where(where)
                .values(
                    progress=min(max(float(fraction), 0.0), 1.0),
                    heartbeat_at=job_queue.lease_clock(s),
                )
            )
            s.commit()


_engines: dict[str, sessionmaker[Session]] = {}


def _factory_for(url: str) -> sessionmaker[Session]:
    if url not in _engines:
        _engines[url] = make_sessionmaker(make_engine(url))
    return _engines[url]


def run_job(database_url: str, claim: Claim, fn_path: str) -> str:
    """Execute one claimed job to completion (in a worker process); returns its final status."""
    factory = _factory_for(database_url)
    with factory() as s:
        params = s.scalar(select(Job.params).where(job_queue.mine(claim)))
    if params is None:  # no longer ours: taken by another replica meanwhile
        return "lost"
    session = factory()
    try:
        ctx = JobContext(
            job_id=claim.job_id,
            params=dict(params),
            session=session,
            _factory=factory,
            _claim=claim,
        )
        result = _resolve(fn_path)(ctx)
        # Only while the attempt is still current: a job that another replica meanwhile
        # declared dead (and retried) must not be overwritten by a late worker.
        done = session.execute(
            update(Job)
            .where(job_queue.mine(claim))
            .values(
                status="succeeded", progress=1.0, result=result, error=None, finished_at=utcnow()
            )
        )
        if job_queue._rowcount(done) != 1:
            session.rollback()
            log.warning("job %s: attempt %d no longer current, output discarded", *_ids(claim))
            return "lost"
        session.commit()
        return "succeeded"
    except Exception as exc:
        session.rollback()
        message = getattr(exc, "message", None) or str(exc) or type(exc).__name__
        log.warning("job %s failed: %s", claim.job_id, message)
        job_queue.fail(factory, claim, message)
        return "failed"
    finally:
        session.close()


def _ids(claim: Claim) -> tuple[str, int]:
    return claim.job_id, claim.attempt


class _Stopped(Exception):
    """The runner is stopping: the job goes back to the queue instead of running."""


class JobRunner:
    """Runs the database's queued jobs, at most ``workers`` at a time in this process, each in
    a spawned worker process of its own (``workers`` == 0: one at a time in a thread of this
    process, for tests and tools).

    Its ``workers`` dispatcher threads claim jobs from the shared queue (app/job_queue.py):
    at once when this process submits one, else every :data:`POLL_S`. A keeper thread renews
    the leases of the jobs running here and sweeps for dead jobs of any replica.

    A process per job, not a pool: a worker that dies (out of memory, killed) takes only its
    own job with it, and a stop can end exactly the jobs it has to. The worker processes die
    with this one however it ends: a graceful stop (:meth:`shutdown`, from the lifespan on
    SIGTERM) ends them within ``stop_grace_s`` and hands their jobs back to the queue; a hard
    death (SIGKILL, a crash) is noticed by every worker through its parent pipe
    (:func:`exit_with_parent`), which ends it at once - its uncommitted output is rolled back,
    and a live replica (or the next start) retries the job.
    """

    def __init__(
        self,
        database_url: str,
        factory: sessionmaker[Session],
        workers: int,
        *,
        stop_grace_s: float = 3.0,
        lease_s: float = 60.0,
        max_attempts: int = 3,
    ) -> None:
        self.database_url = database_url
        self.factory = factory
        self.owner = owner_id()
        self.in_process = workers <= 0
        self.stop_grace_s = stop_grace_s
        self.lease_s = lease_s
        self.max_attempts = max_attempts
        # spawn, not fork: the server process has threads (uvicorn, DB pools).
        self._mp = multiprocessing.get_context("spawn")
        self._wake = threading.Event()
        self._lock = threading.Lock()
        self._stopping = threading.Event()
        self.running: dict[str, Claim] = {}  # job id -> this process's claim on it
        self.processes: dict[str, BaseProcess] = {}  # job id -> its running worker process
        self._threads = [
            threading.Thread(target=self._dispatch, name=f"aman-jobs-{i}", daemon=True)
            for i in range(max(workers, 1))
        ]
        self._keeper = threading.Thread(target=self._keep, name="aman-jobs-lease", daemon=True)
        self._started = False

    def start(self) -> None:
        """Start claiming jobs (once the database is migrated)."""
        if self._started:
            return
        self._started = True
        for t in [*self._threads, self._keeper]:
            t.start()

    def submit(self, kind: str, params: dict[str, Any]) -> str:
        """Create the job row (committed, queued for any replica); returns the job id."""
        if kind not in _KINDS:
            raise KeyError(f"unknown job kind {kind!r}")
        with self.factory() as s:
            job = Job(kind=kind, status="queued", progress=0.0, params=params, attempts=0)
            s.add(job)
            s.commit()
            job_id = job.id
        self._wake.set()
        return job_id

    def recover(self) -> tuple[int, int]:
        """Retry or fail the dead jobs of any replica (app/job_queue.py): (retried, failed)."""
        retried, failed = job_queue.recover_dead(
            self.factory,
            self.lease_s,
            self.max_attempts,
            live_owner=self.owner if self._started else None,
            retryable=retryable,
        )
        if retried:
            self._wake.set()
        return retried, failed

    def _dispatch(self) -> None:
        while not self._stopping.is_set():
            try:
                claim = job_queue.claim_next(self.factory, self.owner, set(_KINDS))
            except Exception:  # the database is away: try again at the next poll
                log.exception("job queue: claim failed")
                claim = None
            if claim is None:
                self._wake.wait(POLL_S)
                self._wake.clear()
                continue
            with self._lock:
                self.running[claim.job_id] = claim
            try:
                if self._stopping.is_set():
                    raise _Stopped
                self._run(claim)
            except _Stopped:
                job_queue.hand_back(self.factory, claim)
            except Exception:  # never let one job end the dispatcher
                log.exception("job %s: dispatch failed", claim.job_id)
                job_queue.fail(self.factory, claim, "the service could not start the job's worker")
            finally:
                with self._lock:
                    self.running.pop(claim.job_id, None)

    def _keep(self) -> None:
        """Renew this process's leases and sweep for dead jobs, every quarter of the lease."""
        interval = max(self.lease_s / 4.0, 0.1)
        while not self._stopping.wait(interval):
            try:
                with self._lock:
                    claims = list(self.running.values())
                for lost in job_queue.renew(self.factory, claims) if claims else []:
                    self._lost(lost)
                self.recover()
            except Exception:  # the database is away: the next round tries again
                log.exception("job queue: lease renewal failed")

    def _lost(self, claim: Claim) -> None:
        """The job is no longer this process's (another replica took it over): stop it."""
        log.warning("job %s: attempt %d taken over by another replica, stopping it", *_ids(claim))
        with self._lock:
            proc = self.processes.get(claim.job_id)
        if proc is not None:
            proc.kill()  # its output could not be committed anyway (fenced)

    def _run(self, claim: Claim) -> None:
        fn_path = _KINDS.get(claim.kind)
        if fn_path is None:
            job_queue.fail(
                self.factory,
                claim,
                f"unknown job kind {claim.kind!r} in this version of the service",
            )
            return
        if self.in_process:
            run_job(self.database_url, claim, fn_path)
            return
        proc = self._mp.Process(
            target=worker_main,
            args=(self.database_url, claim, fn_path),
            name=f"aman-job-{claim.job_id}",
        )
        with self._lock:
            if self._stopping.is_set():
                raise _Stopped
            proc.start()
            self.processes[claim.job_id] = proc
        proc.join()
        with self._lock:
            self.processes.pop(claim.job_id, None)
        if self._stopping.is_set():
            raise _Stopped  # ended by shutdown(): whatever it had not committed goes back
        if proc.exitcode != 0:  # the worker itself died (e.g. out of memory), not the job
            job_queue.fail(self.factory, claim, f"worker died ({_describe_exit(proc.exitcode)})")

    def shutdown(self) -> None:
        """Stop: end the running workers (SIGTERM, then SIGKILL after ``stop_grace_s``) and
        hand their jobs back to the queue, for another replica or the next start."""
        self._stopping.set()
        self._wake.set()
        with self._lock:
            procs = list(self.processes.values())
        for p in procs:
            p.terminate()
        deadline = time.monotonic() + self.stop_grace_s
        for p in procs:
            p.join(max(deadline - time.monotonic(), 0.0))
            if p.exitcode is None:
                p.kill()
        if not self._started or self.in_process:
            return  # a job running in a thread cannot be stopped; its lease runs out
        deadline = time.monotonic() + self.stop_grace_s
        for t in self._threads:
            t.join(max(deadline - time.monotonic(), 0.0))
        # a dispatcher still busy (its worker slow to die, the database slow) must not be
        # left to hand its job back while the process exits: do it here (fenced, so the
        # dispatcher's own hand-back, if it comes, changes nothing)
        with self._lock:
            left = list(self.running.values())
        for claim in left:
            job_queue.hand_back(self.factory, claim)


def _describe_exit(code: int | None) -> str:
    if code is not None and code < 0:
        name = signal.Signals(-code).name
        hint = ", e.g. out of memory" if -code == signal.SIGKILL else ""
        return f"killed by {name}{hint}"
    return f"exit status {code}"


def exit_with_parent(on_parent_death: Callable[[], None]) -> bool:
    """Call ``on_parent_death`` (in a daemon thread) as soon as the parent process dies.

    For a process started by ``multiprocessing`` (spawn): its parent holds the write end of a
    pipe whose read end is this process's parent sentinel; the end of file on it means the
    parent is gone, however it died (SIGKILL included), with no polling. Returns False (and
    watches nothing) in a process that multiprocessing did not start.
    """
    parent = multiprocessing.parent_process()
    if parent is None or parent.sentinel is None:
        return False
    sentinel = parent.sentinel

    def watch() -> None:
        multiprocessing.connection.wait([sentinel])
        on_parent_death()

    threading.Thread(target=watch, name="aman-parent-watch", daemon=True).start()
    return True


def worker_main(database_url: str, claim: Claim, fn_path: str) -> None:
    """Entry point of a job's worker process."""
    # Ctrl-C reaches the whole process group; the server decides what happens to its jobs.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    # An orphan must not go on computing: when the server dies, exit at once; the database
    # rolls back what was not committed and a live replica retries the job.
    exit_with_parent(lambda: os._exit(70))
    run_job(database_url, claim, fn_path)


def recover_interrupted(
    factory: sessionmaker[Session], stale_after_s: float, max_attempts: int = 3
) -> tuple[int, int]:
    """At start-up: retry or fail the jobs whose replica is gone (app/job_queue.py; a job of
    this very pid is a previous incarnation's); returns (retried, failed)."""
    return job_queue.recover_dead(factory, stale_after_s, max_attempts, retryable=retryable)
