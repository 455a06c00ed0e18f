"""A small job framework for long work (path-library clustering, batch planning).

A job is a row in ``jobs`` (kind, status queued/running/succeeded/failed, progress 0..1,
result, error, timestamps). Jobs execute outside the request, each in a worker process of its
own (:class:`JobRunner`): the worker opens its own database connection, reports progress (which
doubles as a heartbeat), and commits the job's output together with the ``succeeded`` status in
one transaction, so a failed job never leaves half-written output. Worker processes die with
their server however it ends. A graceful stop hands the running and queued jobs back to the
queue (queued, no owner), and the next start runs them again; at start-up, jobs left
queued/running by a server that died (killed, crashed) are marked failed.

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
import queue
import signal
import socket
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from datetime import timedelta
from multiprocessing.process import BaseProcess
from typing import Any

from sqlalchemy import select, update
from sqlalchemy.orm import Session, sessionmaker

from app.store.db import make_engine, make_sessionmaker
from app.store.models import Job, utcnow

log = logging.getLogger("aman.jobs")

JobFn = Callable[["JobContext"], dict[str, Any]]
_KINDS: dict[str, str] = {}


def register_job_kind(kind: str, fn: JobFn) -> None:
    """Register ``fn`` (a module-level function, importable in a worker) for ``kind``."""
    _KINDS[kind] = f"{fn.__module__}:{fn.__qualname__}"


def _resolve(path: str) -> JobFn:
    module, _, name = path.partition(":")
    obj: Any = importlib.import_module(module)
    for part in name.split("."):
        obj = getattr(obj, part)
    return obj  # type: ignore[no-any-return]


def owner_id() -> str:
    """This process, as recorded on the jobs it runs: ``host:pid``."""
    return f"{socket.gethostname()}:{os.getpid()}"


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
    _last: float = field(default=0.0)

    def progress(self, fraction: float, *, force: bool = False) -> None:
        """Report progress in [0, 1] (throttled to a few writes a second)."""
        now = time.monotonic()
        if not force and now - self._last < 0.5:
            return
        self._last = now
        with self._factory() as s:
            s.execute(
                update(Job)
                .where(Job.id == self.job_id)
                .values(progress=min(max(float(fraction), 0.0), 1.0), heartbeat_at=utcnow())
            )
            s.commit()


_engines: dict[str, sessionmaker[Session]] = {}


def _factory_for(url: str) -> sessionmaker[Session]:
    if url not in _engines:
        _engines[url] = make_sessionmaker(make_engine(url))
    return _engines[url]


def run_job(database_url: str, job_id: str, fn_path: str, owner: str) -> str:
    """Execute one job to completion (in a worker process); returns its final status."""
    factory = _factory_for(database_url)
    with factory() as s:
        params = s.scalar(select(Job.params).where(Job.id == job_id))
        claimed = s.execute(
            update(Job)
            .where(Job.id == job_id, Job.status == "queued")
            .values(status="running", started_at=utcnow(), heartbeat_at=utcnow(), owner=owner)
        )
        s.commit()
    if _rowcount(claimed) != 1:  # gone, or taken by another process
        return "missing"
    params = dict(params or {})
    session = factory()
    try:
        ctx = JobContext(job_id=job_id, params=params, session=session, _factory=factory)
        result = _resolve(fn_path)(ctx)
        # Only while the job is still ours: a job that a restart meanwhile declared
        # interrupted must not be overwritten by a late worker (its output is rolled back).
        done = session.execute(
            update(Job)
            .where(Job.id == job_id, Job.status == "running", Job.owner == owner)
            .values(status="succeeded", progress=1.0, result=result, finished_at=utcnow())
        )
        if _rowcount(done) != 1:
            session.rollback()
            log.warning("job %s: no longer running as %s, output discarded", job_id, owner)
            return "lost"
        session.commit()
        return "succeeded"
    except Exception as exc:
        session.rollback()
        message = getattr(exc, "message", None) or str(exc) or type(exc).__name__
        log.warning("job %s failed: %s", job_id, message)
        with factory() as s:
            s.execute(
                update(Job)
                .where(Job.id == job_id, Job.status == "running", Job.owner == owner)
                .values(status="failed", error=message, finished_at=utcnow())
            )
            s.commit()
        return "failed"
    finally:
        session.close()


class _Stopped(Exception):
    """The runner is stopping: the job goes back to the queue instead of running."""


class JobRunner:
    """Runs jobs, at most ``workers`` at a time, each in a spawned worker process of its own
    (``workers`` == 0: one at a time in a thread of this process, for tests and tools).

    A process per job, not a pool: a worker that dies (out of memory, killed) takes only its
    own job with it, and a stop can end exactly the jobs it has to. The worker processes die
    with this one however it ends: a graceful stop (:meth:`shutdown`, from the lifespan on
    SIGTERM) ends them within ``stop_grace_s`` and hands their jobs back to the queue, to be
    run again by the next start (:meth:`resume`); a hard death (SIGKILL, a crash) is noticed by
    every worker through its parent pipe (:func:`exit_with_parent`), which ends it at once —
    its uncommitted output is rolled back, and the next start marks the job failed
    (:func:`recover_interrupted`).
    """

    def __init__(
        self,
        database_url: str,
        factory: sessionmaker[Session],
        workers: int,
        *,
        stop_grace_s: float = 3.0,
    ) -> None:
        self.database_url = database_url
        self.factory = factory
        self.owner = owner_id()
        self.in_process = workers <= 0
        self.stop_grace_s = stop_grace_s
        # spawn, not fork: the server process has threads (uvicorn, DB pools).
        self._mp = multiprocessing.get_context("spawn")
        self._queue: queue.Queue[str | None] = queue.Queue()
        self._lock = threading.Lock()
        self._stopping = threading.Event()
        self.processes: dict[str, BaseProcess] = {}  # job id -> its running worker process
        self._threads = [
            threading.Thread(target=self._dispatch, name=f"aman-jobs-{i}", daemon=True)
            for i in range(max(workers, 1))
        ]
        for t in self._threads:
            t.start()

    def submit(self, kind: str, params: dict[str, Any]) -> str:
        """Create the job row (committed) and queue it; returns the job id."""
        if kind not in _KINDS:
            raise KeyError(f"unknown job kind {kind!r}")
        with self.factory() as s:
            job = Job(kind=kind, status="queued", progress=0.0, params=params, owner=self.owner)
            s.add(job)
            s.commit()
            job_id = job.id
        self._queue.put(job_id)
        return job_id

    def resume(self) -> int:
        """Queue the jobs handed back by a stopped server (queued, no owner); returns how many.

        Each job is claimed with one conditional update, so of several processes starting
        together exactly one runs it.
        """
        with self.factory() as s:
            ids = s.scalars(
                select(Job.id)
                .where(Job.status == "queued", Job.owner.is_(None))
                .order_by(Job.created_at)
            ).all()
        n = 0
        for job_id in ids:
            with self.factory() as s:
                claimed = s.execute(
                    update(Job)
                    .where(Job.id == job_id, Job.status == "queued", Job.owner.is_(None))
                    .values(owner=self.owner)
                )
                s.commit()
            if _rowcount(claimed) == 1:
                self._queue.put(job_id)
                n += 1
        if n:
            log.info("resumed %d job(s) handed back by a stopped server", n)
        return n

    def _dispatch(self) -> None:
        while True:
            job_id = self._queue.get()
            if job_id is None:
                return
            try:
                if self._stopping.is_set():
                    raise _Stopped
                self._run(job_id)
            except _Stopped:
                self._hand_back(job_id)
            except Exception:  # never let one job end the dispatcher
                log.exception("job %s: dispatch failed", job_id)
                self._fail(job_id, "the service could not start the job's worker")

    def _run(self, job_id: str) -> None:
        with self.factory() as s:
            job = s.get(Job, job_id)
            if job is None:
                return
            fn_path = _KINDS.get(job.kind)
        if fn_path is None:
            self._fail(job_id, f"unknown job kind {job.kind!r} in this version of the service")
            return
        if self.in_process:
            run_job(self.database_url, job_id, fn_path, self.owner)
            return
        proc = self._mp.Process(
            target=worker_main,
            args=(self.database_url, job_id, fn_path, self.owner),
            name=f"aman-job-{job_id}",
        )
        with self._lock:
            if self._stopping.is_set():
                raise _Stopped
            proc.start()
            self.processes[job_id] = proc
        proc.join()
        with self._lock:
            self.processes.pop(job_id, None)
        if self._stopping.is_set():
            raise _Stopped  # ended by shutdown(): whatever it had not committed goes back
        if proc.exitcode != 0:  # the worker itself died (e.g. out of memory), not the job
            self._fail(job_id, f"worker died ({_describe_exit(proc.exitcode)})")

    def _fail(self, job_id: str, message: str) -> None:
        with self.factory() as s:
            s.execute(
                update(Job)
                .where(Job.id == job_id, Job.status.in_(("queued", "running")))
                .values(status="failed", error=message, finished_at=utcnow())
            )
            s.commit()

    def _hand_back(self, job_id: str) -> None:
        with self.factory() as s:
            s.execute(
                update(Job)
                .where(Job.id == job_id, Job.status.in_(("queued", "running")))
                .values(
                    status="queued", progress=0.0, owner=None, started_at=None, heartbeat_at=None
                )
            )
            s.commit()
        log.info("job %s handed back: it runs again when the service next starts", job_id)

    def shutdown(self) -> None:
        """Stop: end the running workers (SIGTERM, then SIGKILL after ``stop_grace_s``) and
        hand their jobs, and the queued ones, back to the queue for the next start."""
        self._stopping.set()
        with self._lock:
            procs = list(self.processes.values())
        for p in procs:
            p.terminate()
        deadline = time.monotonic() + self.stop_grace_s
        for p in procs:
            p.join(max(deadline - time.monotonic(), 0.0))
            if p.exitcode is None:
                p.kill()
        for _ in self._threads:
            self._queue.put(None)
        if self.in_process:
            return  # a job running in a thread cannot be stopped; the next start recovers it
        for t in self._threads:
            t.join(self.stop_grace_s)


def _rowcount(result: Any) -> int:
    return int(getattr(result, "rowcount", 0) or 0)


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


def worker_main(database_url: str, job_id: str, fn_path: str, owner: str) -> None:
    """Entry point of a job's worker process."""
    # Ctrl-C reaches the whole process group; the server decides what happens to its jobs.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    # An orphan must not go on computing: when the server dies, exit at once; the database
    # rolls back what was not committed and the next start marks the job failed.
    exit_with_parent(lambda: os._exit(70))
    run_job(database_url, job_id, fn_path, owner)


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def recover_interrupted(factory: sessionmaker[Session], stale_after_s: float) -> int:
    """Mark failed the jobs whose process is gone; returns how many.

    A job is dead when its owner ran on this host and that pid no longer exists, or when its
    heartbeat is older than ``stale_after_s`` (a replica elsewhere that died).
    """
    host = socket.gethostname()
    now = utcnow()
    n = 0
    with factory() as s:
        jobs = s.scalars(select(Job).where(Job.status.in_(("queued", "running")))).all()
        for job in jobs:
            if job.status == "queued" and job.owner is None:
                continue  # handed back by a graceful stop: JobRunner.resume runs it again
            o_host, _, o_pid = (job.owner or ":").rpartition(":")
            same_host_dead = (
                o_host == host
                and o_pid.isdigit()
                and (int(o_pid) == os.getpid() or not _pid_alive(int(o_pid)))
            )
            last = job.heartbeat_at or job.started_at or job.created_at
            stale = last is not None and now - last > timedelta(seconds=stale_after_s)
            if same_host_dead or stale:
                job.status = "failed"
                job.error = "interrupted: the service restarted before the job finished"
                job.finished_at = now
                n += 1
        s.commit()
    if n:
        log.warning("marked %d interrupted job(s) failed", n)
    return n
