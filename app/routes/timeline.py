"""The timeline (ladder) page of an airport's live schedule and its read endpoint.

``/timeline/{icao}`` is a static page (app/static/pages/timeline.html + timeline.js, no build
step, no third-party script) that polls ``GET /v1/airports/{icao}/schedule`` and redraws when
its version changes; it also reads the airport, its flights, the path library's GeoJSON and
``GET /v1/airports/{icao}/positions``.
"""

from __future__ import annotations

import re

from fastapi import APIRouter
from fastapi.responses import FileResponse

from app.auth import ReaderDep
from app.deps import SessionDep, StateDep
from app.errors import NotFound, responses
from app.routes.pages import page
from app.routing import AmanRoute
from app.schemas.ids import IcaoPath
from app.schemas.timeline import PositionList
from app.services.positions import latest_positions

router = APIRouter(tags=["scheduling"], route_class=AmanRoute)

_ICAO = re.compile(r"^[A-Za-z0-9]{4}$")


@router.get(
    "/v1/airports/{icao}/positions",
    summary="The latest known position of each flight of an airport",
    responses=responses(404),
)
def get_positions(
    icao: IcaoPath, session: SessionDep, state: StateDep, _: ReaderDep
) -> PositionList:
    """Each flight's latest position report, else where its record puts it (its `position`,
    feeder fix or path entry at its entry time); `source` says which."""
    return PositionList(airport_icao=icao.upper(), items=latest_positions(session, state, icao))


@router.get("/timeline/{icao}", include_in_schema=False)
def timeline_page(icao: str) -> FileResponse:
    """The timeline page (the airport is read by the page itself, which says if it is unknown)."""
    if not _ICAO.match(icao):
        raise NotFound(f"no airport {icao}", loc=("path", "icao"))
    return page("timeline.html")
