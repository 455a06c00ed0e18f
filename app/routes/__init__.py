"""Routers, one module per resource. ``ROUTERS`` is the order they appear in the docs."""

from __future__ import annotations

# Each module defines ``router: APIRouter`` (and may define ``load_demo``; see app/demo).
ROUTER_MODULES = [
    "health",
    "jobs",
    "weather",
    "tracks",
    "track_store",
    "path_libraries",
    "trajectories",
    "fuel",
    "plans",
    "descents",
    "schedule",
    "surveillance",
    "reroutes",
    "simulations",
    "timeline",
    "pages",
]
