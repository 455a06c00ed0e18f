"""Content-addressed blob storage in the database (so every replica sees the same bytes)."""

from __future__ import annotations

import hashlib

from sqlalchemy import select
from sqlalchemy.orm import Session

from app.store.models import Blob


def sha256_of(data: bytes) -> str:
    """Hex sha256 of ``data``."""
    return hashlib.sha256(data).hexdigest()


def put_blob(session: Session, data: bytes) -> str:
    """Store ``data`` once and return its sha256 (idempotent; the caller commits)."""
    digest = sha256_of(data)
    if session.get(Blob, digest) is None:
        session.add(Blob(sha256=digest, size=len(data), data=data))
        session.flush()
    return digest


def get_blob(session: Session, digest: str) -> bytes | None:
    """The bytes stored under ``digest``, or ``None``."""
    row = session.scalar(select(Blob.data).where(Blob.sha256 == digest))
    return bytes(row) if row is not None else None


def delete_blob_if_unused(session: Session, digest: str) -> None:
    """Drop a blob that no row references any more (the caller commits)."""
    from app.store.models import GribFile, TrackSet

    used = session.scalar(select(GribFile.id).where(GribFile.sha256 == digest).limit(1))
    used = used or session.scalar(select(TrackSet.id).where(TrackSet.sha256 == digest).limit(1))
    if used is None:
        blob = session.get(Blob, digest)
        if blob is not None:
            session.delete(blob)
