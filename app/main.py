"""The ASGI application: ``app.main:app``, built by :func:`create_app`."""

from __future__ import annotations

import gc
import importlib
import logging
import os
import signal
from collections.abc import AsyncIterator
from contextlib import asynccontextmanager
from typing import Any

from fastapi import FastAPI
from fastapi.routing import APIRoute
from fastapi.telemetry import TelemetryConfig

from app import dispatch, errors, express, idle_gc, openapi_links, startup, timing
from app.deps import AppState
from app.jobs import JobRunner, exit_with_parent
from app.logqueue import start_queue_logging
from app.middleware import ServiceMiddleware
from app.routes import ROUTER_MODULES
from app.services import fuel_advice, pending_plans
from app.settings import Settings, get_settings
from app.store import checkpoint
from app.store.db import make_engine, make_sessionmaker

log = logging.getLogger("aman")

DESCRIPTION = """
Ground-based **Arrival Manager**: learns an airport's real approach paths from radar tracks,
reads GRIB wind forecasts, predicts and plans 4-D trajectories that meet scheduled times, and
assigns conflict-free gate and touchdown times.

Units are in every field name (`altitude_ft`, `cas_kt`, `distance_nm`, `*_s`); instants are
ISO-8601 UTC. Errors are RFC 9457 `application/problem+json`. Calls other than GET need
`Authorization: Bearer <key>` (roles `viewer` < `planner` < `admin`).
"""

TAGS = [
    {"name": "health", "description": "Liveness and readiness."},
    {"name": "jobs", "description": "Long-running work executed outside the request."},
    {"name": "weather", "description": "GRIB forecasts and 4-D wind/temperature queries."},
    {"name": "radar analysis", "description": "Tracks, learnt path libraries, flow matching."},
    {"name": "trajectories", "description": "Erzberger 4-D trajectory synthesis."},
    {"name": "planning", "description": "4-D plans meeting an STA; CAS–Mach–CAS descents."},
    {"name": "scheduling", "description": "Airports, flights, live schedule, solver."},
    {"name": "fly-around", "description": "Routes around no-go areas."},
]


def _operation_id(route: APIRoute) -> str:
    # Stable ids: the handler's name, which is unique across the app (checked in tests).
    return route.name


# FastAPI's native OpenTelemetry, every signal off (the setting ``telemetry`` turns them on)
TELEMETRY_OFF: TelemetryConfig = {"tracing": False, "metrics": False, "logs": False}


def _enable_native_telemetry(app: FastAPI) -> None:
    """Turn FastAPI's native telemetry on for every signal (``AMAN_TELEMETRY=true``).

    FastAPI takes its telemetry configuration when the application is built, and the
    application is built at import, before settings are read (they are read at start); it
    reads that configuration again on each request, so the setting updates it in place
    (FastAPI 0.168's ``_telemetry``; tests/app/test_health.py checks it still exists).
    """
    config = getattr(app, "_telemetry", None)
    if not isinstance(config, dict):
        log.warning('{"event": "telemetry", "detail": "this FastAPI has no native telemetry"}')
        return
    config.update(tracing=True, metrics=True, logs=True)


def _router_modules() -> list[str]:
    return list(ROUTER_MODULES)


def build_state(settings: Settings) -> AppState:
    """Engine, the database made ready (migrations, the demo; once across workers, see
    :mod:`app.startup`), interrupted-job recovery and the job runner."""
    settings.data_dir.mkdir(parents=True, exist_ok=True)
    url = settings.effective_database_url
    # the WAL is checkpointed by a thread of its own, not inside a request's commit
    engine = make_engine(url, autocheckpoint=False)
    sessions = make_sessionmaker(engine)
    runner = JobRunner(
        url,
        sessions,
        settings.job_workers,
        stop_grace_s=settings.job_stop_grace_s,
        lease_s=settings.job_stale_s,
        max_attempts=settings.job_max_attempts,
    )
    state = AppState(settings=settings, engine=engine, sessions=sessions, jobs=runner)
    checkpoint.start_checkpointer(engine, state.caches)
    try:
        startup.prepare_database(state, _router_modules())
        runner.recover()  # the jobs of replicas that died (this process's earlier self too)
        runner.start()
    except BaseException:
        runner.shutdown()
        checkpoint.stop_checkpointer(state.caches)
        engine.dispose()
        raise
    return state


def create_app(settings: Settings | None = None) -> FastAPI:
    """Build the application. Settings are read when the app starts, not at import."""

    @asynccontextmanager
    async def lifespan(app: FastAPI) -> AsyncIterator[None]:
        s = settings or get_settings()
        start_queue_logging(s.log_level)
        if s.telemetry:
            _enable_native_telemetry(app)
        startup.warm_up_kernels()  # before answering: never compiled on the event loop
        state = build_state(s)
        app.state.aman = state
        fuel_advice.start_warm_up(state)  # fuel curves off the write path
        # A worker under a supervisor (uvicorn --workers N) stops, gracefully, when its
        # supervisor dies: its jobs are handed back rather than left to an orphan.
        exit_with_parent(lambda: os.kill(os.getpid(), signal.SIGTERM))
        # What start-up built (modules, libraries, the demo's caches) lives as long as the
        # process: out of the collector's way, a full collection no longer walks ~350,000
        # objects (a 0.3 s pause of every request in a burst of schedule writes).
        gc.freeze()
        timing.install_gc_timer()  # the collector's pauses in each answer's Server-Timing
        collector = idle_gc.IdleCollector()  # full collections between requests, not in one
        collector.start()
        log.info(  # "replica": the owner its jobs record (host:pid)
            '{"event": "startup", "database": "%s", "replica": "%s"}',
            state.engine.dialect.name,
            state.jobs.owner,
        )
        try:
            yield
        finally:
            collector.stop()
            pending_plans.stop(state)
            fuel_advice.stop_warm_up(state)
            state.jobs.shutdown()
            checkpoint.stop_checkpointer(state.caches)
            state.engine.dispose()
            # what the stop logged (jobs handed back) is written now: the batching log
            # writer's atexit flush is not reached in a worker of `aman serve --workers N`
            # (seen: tests/app/test_serve_workers.py lost its last lines 1 run in 2)
            for handler in logging.getLogger().handlers:
                handler.flush()

    app = FastAPI(
        title="AMAN — Arrival Manager",
        version="0.1.0",
        description=DESCRIPTION,
        openapi_tags=TAGS,
        lifespan=lifespan,
        # /docs and /redoc are app/routes/pages.py's: local assets only, no inline script
        docs_url=None,
        redoc_url=None,
        generate_unique_id_function=_operation_id,
        telemetry=TelemetryConfig(**TELEMETRY_OFF),  # AMAN_TELEMETRY turns it on at start
        responses=errors.responses(500),
    )
    errors.install(app)
    openapi_links.install(app)
    modules: list[Any] = []
    for name in _router_modules():
        module: Any = importlib.import_module(f"app.routes.{name}")
        modules.append(module)
        if hasattr(module, "register"):  # routes of the application's own router (probes)
            module.register(app.router)
        else:
            app.include_router(module.router)

    def max_bytes() -> int:
        return int((settings or get_settings()).max_upload_mb * 1024 * 1024)

    app.add_middleware(ServiceMiddleware, max_bytes=max_bytes, express=express.lanes(modules))
    dispatch.install(app)  # hot operations found without walking every router
    return app


app = create_app()
