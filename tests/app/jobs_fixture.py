"""Job kinds used by the job-framework tests (module-level so a spawned worker can import them)."""

from __future__ import annotations

import time
from typing import Any

from app.jobs import JobContext, register_job_kind
from app.store.models import Airport


def write_then_succeed(ctx: JobContext) -> dict[str, Any]:
    ctx.progress(0.5, force=True)
    ctx.session.add(Airport(icao=ctx.params["icao"], config={"made_by": ctx.job_id}))
    return {"airport": ctx.params["icao"]}


def write_then_fail(ctx: JobContext) -> dict[str, Any]:
    ctx.session.add(Airport(icao=ctx.params["icao"], config={}))
    ctx.session.flush()
    raise RuntimeError("deliberate failure after a partial write")


def sleep_long(ctx: JobContext) -> dict[str, Any]:
    time.sleep(float(ctx.params.get("seconds", 60)))
    return {}


register_job_kind("test_write", write_then_succeed)
register_job_kind("test_fail", write_then_fail)
register_job_kind("test_sleep", sleep_long)
register_job_kind("test_once", sleep_long, retry=False)  # effects outside its session
