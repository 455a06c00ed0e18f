"""The demo bundle: small real files (see PROVENANCE.md here) loaded into an empty database.

A route module that wants demo data defines ``load_demo(session, demo_dir)``; it is called in
``ROUTER_MODULES`` order (weather before path libraries before the airport schedule) within one
transaction, when ``AMAN_LOAD_DEMO`` is true and the database holds no user data yet.
"""

from __future__ import annotations

import importlib
import logging
from collections.abc import Callable
from pathlib import Path

from sqlalchemy import func, select
from sqlalchemy.orm import Session, sessionmaker

from app.store.models import Airport, Flight, GribFile, PathLibraryRow, TrackSet

log = logging.getLogger("aman.demo")
DEMO_DIR = Path(__file__).resolve().parent
DemoLoader = Callable[[Session, Path], None]


def database_is_empty(session: Session) -> bool:
    """True when no user-visible data is stored yet."""
    for model in (GribFile, TrackSet, PathLibraryRow, Airport, Flight):
        if session.scalar(select(func.count()).select_from(model)):
            return False
    return True


def loaders(module_names: list[str]) -> list[tuple[str, DemoLoader]]:
    """The ``load_demo`` functions of the given route modules, in order."""
    out = []
    for name in module_names:
        mod = importlib.import_module(f"app.routes.{name}")
        fn = getattr(mod, "load_demo", None)
        if fn is not None:
            out.append((name, fn))
    return out


def load(factory: sessionmaker[Session], module_names: list[str]) -> list[str]:
    """Load the demo bundle into an empty database; returns the parts loaded."""
    with factory() as session:
        if not database_is_empty(session):
            log.info("demo: database not empty, nothing loaded")
            return []
        done = []
        for name, fn in loaders(module_names):
            fn(session, DEMO_DIR)
            session.flush()
            done.append(name)
        session.commit()
    log.info("demo: loaded %s", ", ".join(done) or "nothing")
    return done
