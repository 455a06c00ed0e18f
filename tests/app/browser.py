"""A real headless Chromium (Debian's ``chromium``, driven by Playwright) for the page tests.

Playwright's own browser download is never used: ``executable_path`` points at the system's
Chromium (``AMAN_CHROMIUM``, else ``chromium`` on PATH; ``.ci/run`` installs it). Every page
opened through :func:`open_page` records console errors, uncaught exceptions and any request
that leaves 127.0.0.1 (which is refused, as on an approach-control network without internet).
"""

from __future__ import annotations

import os
import shutil
from dataclasses import dataclass, field
from pathlib import Path
from urllib.parse import urlsplit

from playwright.sync_api import Browser, ConsoleMessage, Page, Route

ROOT = Path(__file__).resolve().parents[2]
# Screenshots and other test artifacts (gitignored); AMAN_ARTIFACTS_DIR moves them.
ARTIFACTS = Path(os.environ.get("AMAN_ARTIFACTS_DIR", ROOT / "artifacts"))

FULL_HD = {"width": 1920, "height": 1080}
LAPTOP = {"width": 1366, "height": 768}


def chromium_path() -> str:
    """The system Chromium; fails (not skips) when there is none."""
    given = os.environ.get("AMAN_CHROMIUM")
    found = given or shutil.which("chromium") or shutil.which("chromium-browser")
    if not found:
        raise RuntimeError(
            "no Chromium: install Debian's chromium (apt-get install -y chromium; .ci/run "
            "does it) or set AMAN_CHROMIUM to its executable"
        )
    return found


@dataclass
class Watched:
    """A page and what went wrong on it."""

    page: Page
    console_errors: list[str] = field(default_factory=list)
    page_errors: list[str] = field(default_factory=list)
    outside_requests: list[str] = field(default_factory=list)

    def problems(self) -> list[str]:
        return [
            *(f"console: {m}" for m in self.console_errors),
            *(f"exception: {m}" for m in self.page_errors),
            *(f"outside request: {u}" for u in self.outside_requests),
        ]


def open_page(browser: Browser, viewport: dict[str, int] | None = None) -> Watched:
    """A new page that refuses and records every request off 127.0.0.1."""
    context = browser.new_context(viewport=viewport or FULL_HD)  # type: ignore[arg-type]
    context.set_default_timeout(90_000)  # a loaded machine renders Swagger UI slowly
    page = context.new_page()
    watched = Watched(page)

    def on_console(msg: ConsoleMessage) -> None:
        if msg.type == "error":
            watched.console_errors.append(f"{msg.text} ({msg.location.get('url', '')})")

    def guard(route: Route) -> None:
        url = route.request.url
        parts = urlsplit(url)
        if parts.scheme in ("data", "blob") or parts.hostname == "127.0.0.1":
            route.continue_()
        else:
            watched.outside_requests.append(url)
            route.abort()

    page.on("console", on_console)
    page.on("pageerror", lambda exc: watched.page_errors.append(str(exc)))
    context.route("**/*", guard)
    return watched


def screenshot(page: Page, name: str) -> Path:
    """Write ``artifacts/screenshots/<name>.png`` and return its path."""
    out = ARTIFACTS / "screenshots" / f"{name}.png"
    out.parent.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(out))
    return out
