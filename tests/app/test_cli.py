"""README command 1: ``aman serve`` on a fresh directory comes up on SQLite with the demo
bundle, documents every endpoint, and (no keys configured, loopback) accepts the demo key so a
newcomer can try the write and compute endpoints from /docs."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import httpx
import pytest

from app.cli import DEMO_KEY, build_parser
from app.main import create_app
from tests.app.server import free_port

# real servers in processes of their own: among the first tests handed out (tests/conftest.py)
pytestmark = pytest.mark.slow


def _serve(cwd: Path, extra_env: dict[str, str]) -> tuple[subprocess.Popen[bytes], str]:
    env = {k: v for k, v in os.environ.items() if not k.startswith("AMAN_")}
    env.update(extra_env)
    port = free_port()
    log = (cwd / "serve.log").open("wb")
    proc = subprocess.Popen(
        [str(Path(sys.executable).parent / "aman"), "serve", "--port", str(port)],
        cwd=cwd,
        env=env,
        stdout=log,
        stderr=subprocess.STDOUT,
    )
    log.close()
    url = f"http://127.0.0.1:{port}"
    deadline = time.monotonic() + 90
    while time.monotonic() < deadline:
        assert proc.poll() is None, (cwd / "serve.log").read_text()
        try:
            if httpx.get(f"{url}/readyz", timeout=1).status_code == 200:
                return proc, url
        except httpx.HTTPError:
            pass
        time.sleep(0.2)
    proc.kill()
    raise AssertionError("aman serve did not become ready")


def _stop(proc: subprocess.Popen[bytes]) -> None:
    proc.send_signal(signal.SIGTERM)
    proc.wait(timeout=30)


def test_fresh_serve_has_demo_docs_and_demo_key(tmp_path: Path) -> None:
    proc, url = _serve(tmp_path, {})
    try:
        assert (tmp_path / "var" / "aman.db").is_file()  # the embedded default: SQLite file
        served = httpx.get(f"{url}/openapi.json").json()
        assert served["paths"].keys() == create_app().openapi()["paths"].keys()
        assert httpx.get(f"{url}/docs").status_code == 200
        libs = httpx.get(f"{url}/v1/path-libraries").json()["items"]
        assert "demo-esgg" in {lib["id"] for lib in libs}
        body = {
            "points": [
                {
                    "lat_deg": 57.66,
                    "lon_deg": 12.29,
                    "altitude_ft": 10000,
                    "time": "2019-04-10T12:00:00Z",
                }
            ]
        }
        assert httpx.post(f"{url}/v1/weather/wind", json=body).status_code == 401
        ok = httpx.post(
            f"{url}/v1/weather/wind", json=body, headers={"Authorization": f"Bearer {DEMO_KEY}"}
        )
        assert ok.status_code == 200, ok.text
        assert "demo key" in (tmp_path / "serve.log").read_text()
    finally:
        _stop(proc)


def test_no_demo_key_when_keys_are_configured(tmp_path: Path) -> None:
    proc, url = _serve(tmp_path, {"AMAN_API_KEYS": '{"real-key": "planner"}'})
    try:
        r = httpx.delete(f"{url}/v1/flights/XX", headers={"Authorization": f"Bearer {DEMO_KEY}"})
        assert r.status_code == 401
        r = httpx.delete(f"{url}/v1/flights/XX", headers={"Authorization": "Bearer real-key"})
        assert r.status_code == 404
    finally:
        _stop(proc)


def test_every_area_has_its_subcommand() -> None:
    parser = build_parser()
    for argv in (["weather", "info", "x"], ["synthesize", "--example"], ["openapi", "-o", "-"]):
        assert parser.parse_args(argv).func is not None
