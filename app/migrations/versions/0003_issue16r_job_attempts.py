"""jobs taken by any replica: attempts per job; queued jobs belong to no one (issue 16)

Revision ID: 0003_issue16r
Revises: 0002_issue12s
Create Date: 2026-12-20
"""

from __future__ import annotations

import sqlalchemy as sa
from alembic import op

revision = "0003_issue16r"
down_revision = "0002_issue12s"
branch_labels = None
depends_on = None


def upgrade() -> None:
    op.add_column(
        "jobs", sa.Column("attempts", sa.Integer(), nullable=False, server_default="0")
    )
    # before: a queued job was its submitter's; now any replica's worker claims it
    op.execute("UPDATE jobs SET owner = NULL WHERE status = 'queued'")
    op.create_index("ix_jobs_status_created_at", "jobs", ["status", "created_at"])


def downgrade() -> None:
    op.drop_index("ix_jobs_status_created_at", table_name="jobs")
    op.drop_column("jobs", "attempts")
