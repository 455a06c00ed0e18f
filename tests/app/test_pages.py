"""/docs and /redoc work offline, and no page of the service references an outside URL.

The browser tests run the pages in headless Chromium with every request off 127.0.0.1
refused (as on an approach-control network); the scan reads every page the service serves and
every asset they load and fails on any http(s) URL that is not this service's.
"""

from __future__ import annotations

import re
from html.parser import HTMLParser
from typing import Any
from urllib.parse import urljoin, urlsplit

import httpx
import pytest
from fastapi.testclient import TestClient
from playwright.sync_api import Browser

from app.routes.pages import ASSETS, VENDOR_FILES
from tests.app.browser import open_page, screenshot
from tests.app.server import Server

# real servers in processes of their own: among the first tests handed out (tests/conftest.py)
pytestmark = pytest.mark.slow

PAGES = ["/docs", "/redoc", "/timeline/ESGG"]
URL = re.compile(r"""https?://[^\s"'`)<>\\]+""", re.IGNORECASE)
# XML namespace names are identifiers, never fetched (createElementNS, xmlns)
NAMESPACES = {"http://www.w3.org/2000/svg", "http://www.w3.org/1999/xlink"}


class _Refs(HTMLParser):
    """The src/href of every element of a page."""

    def __init__(self) -> None:
        super().__init__()
        self.refs: list[str] = []

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        self.refs += [v for k, v in attrs if k in ("src", "href", "spec-url") and v]


def _outside(text: str) -> list[str]:
    return [u for u in URL.findall(text) if u not in NAMESPACES]


def test_no_page_references_an_outside_url(client: TestClient) -> None:
    seen: set[str] = set()
    for page in PAGES:
        r = client.get(page)
        assert r.status_code == 200, page
        assert _outside(r.text) == [], page
        parser = _Refs()
        parser.feed(r.text)
        assert parser.refs, page
        for ref in parser.refs:
            url = urljoin(f"http://testserver{page}", ref)
            assert urlsplit(url).hostname == "testserver", (page, ref)
            path = urlsplit(url).path
            asset = client.get(path)
            assert asset.status_code == 200, (page, ref)
            seen.add(path)
            # our own scripts and styles must not name an outside URL; the vendored bundles
            # carry URLs in licence comments and help texts, but never load one (the browser
            # tests below refuse and record every request that leaves the machine)
            if not path.startswith("/static/vendor/") and not path.endswith((".png", ".woff2")):
                assert _outside(asset.text) == [], path
    assert {"/static/timeline.js", "/static/docs.js", "/static/fonts.css"} <= seen
    # every font named by fonts.css is served
    css = client.get("/static/fonts.css").text
    fonts = re.findall(r'url\("([^"]+)"\)', css)
    assert len(fonts) == 7
    for f in fonts:
        r = client.get(f"/static/{f}")
        assert r.status_code == 200 and r.headers["content-type"] == "font/woff2", f


def test_static_serves_listed_files_only(client: TestClient) -> None:
    for name in VENDOR_FILES:
        assert client.get(f"/static/vendor/{name}").status_code == 200
    assert client.get("/favicon.ico").headers["content-type"] == "image/png"
    for bad in ("../main.py", "..%2F..%2Fapp%2Fmain.py", "pages/timeline.html", "nope.js"):
        r = client.get(f"/static/{bad}")
        assert r.status_code == 404, bad
    assert "pages/docs.html" not in ASSETS
    # the served ReDoc bundle no longer names the vendor's CDN logo
    redoc = client.get("/static/vendor/redoc.standalone.js").text
    assert "cdn.redoc.ly" not in redoc and "Redocly" in redoc


# ------------------------------------------------------------------ in the browser


def _operations(url: str) -> list[tuple[str, str, dict[str, Any]]]:
    spec = httpx.get(f"{url}/openapi.json", timeout=30).json()
    return [
        (method, path, op)
        for path, item in spec["paths"].items()
        for method, op in item.items()
        if method in ("get", "put", "post", "delete", "patch")
    ]


def test_swagger_ui_renders_offline_and_try_it_out_works_with_a_key(
    browser: Browser, live_server: Server
) -> None:
    w = open_page(browser)
    page = w.page
    page.goto(f"{live_server.url}/docs")
    ops = _operations(live_server.url)
    page.wait_for_selector(".opblock")
    assert page.locator(".opblock").count() == len(ops)
    assert page.locator(".information-container .title").inner_text().startswith("AMAN")

    # POST /v1/schedule/solve needs a key: without one it is a 401, with one a 200
    op = page.locator("#operations-scheduling-solve_schedule")
    op.locator(".opblock-summary").click()
    op.locator("button.try-out__btn").click()
    op.locator("button.execute").click()
    status = op.locator(".live-responses-table tbody .response-col_status").first
    status.wait_for()
    assert status.inner_text().strip() == "401"

    page.locator(".auth-wrapper button.authorize").click()
    dialog = page.locator(".dialog-ux .modal-ux")
    dialog.locator("input").first.fill("planner-key")
    dialog.locator("button.authorize").click()
    dialog.locator("button.btn-done").click()
    op.locator("button.execute").click()
    cell = "#operations-scheduling-solve_schedule .live-responses-table tbody .response-col_status"
    page.wait_for_function(
        f"""() => {{ const s = document.querySelector('{cell}');
              return s && s.textContent.trim() === '200'; }}""",
        timeout=90_000,
    )
    body = op.locator(".live-responses-table tbody .response-col_description").first.inner_text()
    assert '"landings"' in body
    page.locator(cell).first.scroll_into_view_if_needed()
    screenshot(page, "docs-try-it-out")
    # the 401 of the first try is the page's only console error
    assert [m for m in w.console_errors if "401" not in m] == []
    assert w.page_errors == [] and w.outside_requests == []
    page.context.close()


def test_redoc_renders_offline(browser: Browser, live_server: Server) -> None:
    w = open_page(browser)
    page = w.page
    page.goto(f"{live_server.url}/redoc")
    page.wait_for_selector("h2:has-text('Solve a static landing problem')", timeout=60_000)
    ops = _operations(live_server.url)
    for _, _, op in ops[:5]:
        assert page.locator(f"h2:has-text({op['summary']!r})").count() >= 1, op["summary"]
    # ReDoc's own fonts are the local copies
    fonts = page.evaluate(
        "() => document.fonts.check('16px Montserrat') && document.fonts.check('14px Roboto')"
    )
    assert fonts
    screenshot(page, "redoc")
    assert w.problems() == []
    page.context.close()


@pytest.mark.parametrize("path", ["/docs", "/redoc"])
def test_docs_pages_name_their_favicon(client: TestClient, path: str) -> None:
    r = client.get(path)
    assert 'rel="icon"' in r.text and "static/vendor/favicon.png" in r.text
