"""Job status."""

from __future__ import annotations

from datetime import datetime
from typing import Any, Literal

from fastapi import APIRouter
from pydantic import BaseModel, Field

from app.auth import ReaderDep
from app.deps import SessionDep
from app.errors import responses
from app.routing import AmanRoute
from app.schemas.ids import IdPath
from app.store.models import Job
from app.store.repo import get_or_404

router = APIRouter(prefix="/v1/jobs", tags=["jobs"], route_class=AmanRoute)


class JobOut(BaseModel):
    """A job's state."""

    id: str
    kind: str
    status: Literal["queued", "running", "succeeded", "failed"]
    progress: float = Field(ge=0, le=1, description="Fraction done [0..1]")
    result: dict[str, Any] | None = Field(
        default=None, description="What the job made, e.g. {'path_library_id': ...}"
    )
    error: str | None = Field(
        default=None,
        description="Why it failed; while queued again, why its previous attempt was cut off",
    )
    attempts: int = Field(
        default=0,
        ge=0,
        description="Attempts started: a job whose replica died is run again by another "
        "(AMAN_JOB_MAX_ATTEMPTS at most)",
    )
    created_at: datetime
    started_at: datetime | None = None
    finished_at: datetime | None = None


def job_out(job: Job) -> JobOut:
    """Serialise a job row."""
    return JobOut(
        id=job.id,
        kind=job.kind,
        status=job.status,
        progress=job.progress,
        result=job.result,
        error=job.error,
        attempts=job.attempts,
        created_at=job.created_at,
        started_at=job.started_at,
        finished_at=job.finished_at,
    )


@router.get(
    "/{job_id}", operation_id="get_job", summary="A job's status", responses=responses(401, 404)
)
def get_job(job_id: IdPath, session: SessionDep, _: ReaderDep) -> JobOut:
    """Status, progress and result (or error) of a job."""
    job = get_or_404(session, Job, job_id, what="job", loc=("path", "job_id"))
    return job_out(job)
