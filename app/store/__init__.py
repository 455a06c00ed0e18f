"""Persistence: SQLAlchemy 2.0 models, engine/session, content-addressed blobs, repositories."""
