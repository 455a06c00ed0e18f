"""live track points of surveillance-tracked flights (issue 12, service side)

Revision ID: 0002_issue12s
Revises: 0001
Create Date: 2026-12-17
"""

from __future__ import annotations

import sqlalchemy as sa
from alembic import op

revision = "0002_issue12s"
down_revision = "0001"
branch_labels = None
depends_on = None


def upgrade() -> None:
    op.create_table(
        "live_track_points",
        sa.Column("id", sa.Integer(), autoincrement=True, nullable=False),
        sa.Column("airport_icao", sa.String(length=4), nullable=False),
        sa.Column("callsign", sa.String(length=16), nullable=False),
        sa.Column("icao24", sa.String(length=6), nullable=True),
        sa.Column("time_s", sa.Float(), nullable=False),
        sa.Column("lat_deg", sa.Float(), nullable=False),
        sa.Column("lon_deg", sa.Float(), nullable=False),
        sa.Column("altitude_m", sa.Float(), nullable=False),
        sa.Column("groundspeed_m_s", sa.Float(), nullable=True),
        sa.Column("track_deg", sa.Float(), nullable=True),
        sa.Column("aircraft_type", sa.String(length=4), nullable=True),
        sa.PrimaryKeyConstraint("id"),
        sa.UniqueConstraint("airport_icao", "callsign", "time_s", name="uq_live_track_point"),
    )
    op.create_index(
        "ix_live_track_points_airport_time", "live_track_points", ["airport_icao", "time_s"]
    )
    op.create_index("ix_live_track_points_airport_id", "live_track_points", ["airport_icao", "id"])


def downgrade() -> None:
    op.drop_index("ix_live_track_points_airport_id", table_name="live_track_points")
    op.drop_index("ix_live_track_points_airport_time", table_name="live_track_points")
    op.drop_table("live_track_points")
