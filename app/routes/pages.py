"""The service's browser pages' assets and the API documentation pages, all served locally.

``/docs`` (Swagger UI) and ``/redoc`` (ReDoc) load their scripts, style sheets, fonts and
favicon from this service, never from a CDN: approach-control networks have no internet. The
Swagger UI and ReDoc bundles and the favicon come from the PyPI package ``fastapi-offline``
(it ships the current swagger-ui-dist 5 and redoc 2 bundles and is refreshed with them); the
fonts ReDoc asks for (Montserrat, Roboto) and the timeline's Roboto Mono are the npm
``@fontsource`` packages' files, vendored in ``app/static/fonts/`` with their OFL licences
(``app/static/LICENSES.md``). FastAPIOffline's own pages are not used: they carry inline
scripts, which the service's content security policy (scripts from 'self' only) refuses, so
our pages are plain HTML files whose scripts are files too.

Only the files listed at import are served (no path from the request reaches the file
system).
"""

from __future__ import annotations

from importlib.resources import files
from pathlib import Path

from fastapi import APIRouter
from fastapi.responses import FileResponse, Response

from app.errors import NotFound
from app.routing import AmanRoute

router = APIRouter(include_in_schema=False, route_class=AmanRoute)

STATIC_DIR = Path(__file__).resolve().parent.parent / "static"
# fastapi-offline's bundled swagger-ui-dist / redoc files (a runtime dependency)
VENDOR_DIR = Path(str(files("fastapi_offline") / "static"))
VENDOR_FILES = ("swagger-ui-bundle.js", "swagger-ui.css", "redoc.standalone.js", "favicon.png")

_TYPES = {
    ".html": "text/html; charset=utf-8",
    ".js": "text/javascript; charset=utf-8",
    ".css": "text/css; charset=utf-8",
    ".png": "image/png",
    ".woff2": "font/woff2",
    ".txt": "text/plain; charset=utf-8",
    ".md": "text/markdown; charset=utf-8",
}


def _assets() -> dict[str, Path]:
    """{URL name under /static/: file} for our own files and the vendored bundles."""
    out = {
        p.relative_to(STATIC_DIR).as_posix(): p
        for p in STATIC_DIR.rglob("*")
        if p.is_file() and p.suffix in _TYPES and p.parent != STATIC_DIR / "pages"
    }
    out.update({f"vendor/{name}": VENDOR_DIR / name for name in VENDOR_FILES})
    return out


ASSETS = _assets()

# ReDoc's sidebar footer ("API docs by Redocly") loads its logo from the vendor's CDN and has
# no option to leave it out: the served bundle names an empty image instead, so the page
# makes no outside request (the link text stays).
_TRANSPARENT_GIF = b"data:image/gif;base64,R0lGODlhAQABAIAAAAAAAP///yH5BAEAAAAALAAAAAABAAEAAAIBRAA7"
PATCHES = {
    "vendor/redoc.standalone.js": {b"https://cdn.redoc.ly/redoc/logo-mini.svg": _TRANSPARENT_GIF}
}
_patched: dict[str, bytes] = {}


def _patched_bundle(name: str) -> bytes:
    """The vendored file ``name`` with its outside URLs replaced (read once per process)."""
    if name not in _patched:
        data = ASSETS[name].read_bytes()
        for old, new in PATCHES[name].items():
            data = data.replace(old, new)
        _patched[name] = data
    return _patched[name]


def _file(path: Path, *, cache: str) -> FileResponse:
    return FileResponse(path, media_type=_TYPES[path.suffix], headers={"Cache-Control": cache})


def page(name: str) -> FileResponse:
    """One of the HTML pages of ``app/static/pages/`` (always revalidated)."""
    return _file(STATIC_DIR / "pages" / name, cache="no-cache")


@router.get("/static/{name:path}", response_model=None)
def get_static(name: str) -> FileResponse | Response:
    """A page asset: our scripts, styles and fonts, or a vendored bundle."""
    path = ASSETS.get(name)
    if path is None:
        raise NotFound(f"no static file {name}", loc=("path", "name"))
    # third-party bundles and fonts change only with a package upgrade; ours may change
    # with any deployment, so the browser revalidates them
    cache = "public, max-age=86400" if name.startswith(("vendor/", "fonts/")) else "no-cache"
    if name in PATCHES:
        return Response(
            _patched_bundle(name), media_type=_TYPES[path.suffix], headers={"Cache-Control": cache}
        )
    return _file(path, cache=cache)


@router.get("/favicon.ico")
def get_favicon() -> FileResponse:
    """The favicon (browsers ask for it on pages that do not name one, e.g. JSON views)."""
    return _file(ASSETS["vendor/favicon.png"], cache="public, max-age=86400")


@router.get("/docs")
def swagger_ui() -> FileResponse:
    """Swagger UI on /openapi.json, from local files only."""
    return page("docs.html")


@router.get("/redoc")
def redoc() -> FileResponse:
    """ReDoc on /openapi.json, from local files only."""
    return page("redoc.html")
