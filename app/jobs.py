"""A small job framework for long work (path-library clustering, batch planning).

A job is a row in ``jobs`` (kind, status queued/running/succeeded/failed, progress 0..1,
result, error, timestamps). Jobs execute in a process pool, outside the request: the worker
process opens its own database connection, reports progress (which doubles as a heartbeat), and
commits the job's output together with the ``succeeded`` status in one transaction, so a failed
job never leaves half-written output. At start-up, jobs left queued/running by a process that is
gone (killed, restarted) are marked failed.

Job kinds are registered with :func:`register_job_kind` by the module that owns them::

    def build_library(ctx: JobContext) -> dict[str, Any]:
        ...  # ctx.params, ctx.progress(0.5), ctx.session.add(...)
        return {"path_library_id": row.id}

    register_job_kind("path_library", build_library)
"""

from __future__ import annotations

import functools
import importlib
import logging
import multiprocessing
import os
import socket
import threading
import time
from collections.abc import Callable
from concurrent.futures import Executor, Future, ProcessPoolExecutor, ThreadPoolExecutor
from dataclasses import dataclass, field
from datetime import timedelta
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
        job = s.get(Job, job_id)
        if job is None or job.status != "queued":
            return job.status if job else "missing"
        job.status, job.started_at, job.heartbeat_at, job.owner = (
            "running",
            utcnow(),
            utcnow(),
            owner,
        )
        params = dict(job.params or {})
        s.commit()
    session = factory()
    try:
        ctx = JobContext(job_id=job_id, params=params, session=session, _factory=factory)
        result = _resolve(fn_path)(ctx)
        job = session.get(Job, job_id)
        assert job is not None
        job.status, job.progress, job.result, job.finished_at = "succeeded", 1.0, result, utcnow()
        session.commit()
        return "succeeded"
    except Exception as exc:
        session.rollback()
        message = getattr(exc, "message", None) or str(exc) or type(exc).__name__
        log.warning("job %s failed: %s", job_id, message)
        with factory() as s:
            s.execute(
                update(Job)
                .where(Job.id == job_id)
                .values(status="failed", error=message, finished_at=utcnow())
            )
            s.commit()
        return "failed"
    finally:
        session.close()


class JobRunner:
    """Submits jobs to a process pool (``workers`` > 0) or a thread (``workers`` == 0)."""

    def __init__(self, database_url: str, factory: sessionmaker[Session], workers: int) -> None:
        self.database_url = database_url
        self.factory = factory
        self.owner = owner_id()
        self._executor: Executor
        if workers > 0:
            # spawn, not fork: the server process has threads (uvicorn, DB pools).
            ctx = multiprocessing.get_context("spawn")
            self._executor = ProcessPoolExecutor(max_workers=workers, mp_context=ctx)
        else:
            self._executor = ThreadPoolExecutor(max_workers=1)
        self._lock = threading.Lock()
        self.futures: dict[str, Future[str]] = {}

    def submit(self, kind: str, params: dict[str, Any]) -> str:
        """Create the job row (committed) and start it; returns the job id."""
        if kind not in _KINDS:
            raise KeyError(f"unknown job kind {kind!r}")
        with self.factory() as s:
            job = Job(kind=kind, status="queued", progress=0.0, params=params, owner=self.owner)
            s.add(job)
            s.commit()
            job_id = job.id
        fut = self._executor.submit(run_job, self.database_url, job_id, _KINDS[kind], self.owner)
        with self._lock:
            self.futures[job_id] = fut
        fut.add_done_callback(functools.partial(self._done, job_id))
        return job_id

    def _done(self, job_id: str, fut: Future[str]) -> None:
        with self._lock:
            self.futures.pop(job_id, None)
        if fut.cancelled():  # shut down before it started: say so rather than leave it queued
            exc: BaseException | None = RuntimeError("the service shut down before it started")
        else:
            exc = fut.exception()
        if exc is not None:  # the worker itself died (e.g. out of memory), or never ran
            with self.factory() as s:
                s.execute(
                    update(Job)
                    .where(Job.id == job_id, Job.status.in_(("queued", "running")))
                    .values(status="failed", error=f"worker died: {exc}", finished_at=utcnow())
                )
                s.commit()

    def shutdown(self) -> None:
        """Stop accepting jobs; running ones are left to finish or to be recovered."""
        self._executor.shutdown(wait=False, cancel_futures=True)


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
