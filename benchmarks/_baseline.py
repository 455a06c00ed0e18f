"""Shared benchmark scaffolding: the project as of an earlier commit (to measure it side by
side with today's tree in one run: ``serving``, ``live_writes``, ``simulation``) and a uvicorn
server in a child process on 127.0.0.1."""

from __future__ import annotations

import json
import os
import shutil
import socket
import subprocess
import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import httpx

ROOT = Path(__file__).resolve().parents[1]


def baseline_tree(ref: str, dest: Path) -> Path | None:
    """The project as of ``ref`` (``git archive``), or None without git or that commit."""
    if shutil.which("git") is None:
        return None
    try:
        archive = subprocess.run(
            ["git", "-C", str(ROOT), "archive", "--format=tar", ref], capture_output=True,
            check=True,
        ).stdout  # fmt: skip
    except subprocess.CalledProcessError:
        return None
    dest.mkdir(parents=True)
    subprocess.run(["tar", "-x", "-C", str(dest)], input=archive, check=True)
    return dest


def free_port() -> int:
    """A free TCP port on 127.0.0.1."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@contextmanager
def uvicorn_server(
    app: str,
    root: Path,
    workdir: Path,
    key: str,
    *,
    env: dict[str, str] | None = None,
    ready: str = "/healthz",
    timeout: float = 180.0,
    options: str = "",
) -> Iterator[tuple[str, int]]:
    """uvicorn serving ``app`` (import string) from ``root`` on 127.0.0.1, one worker, the demo
    loaded and ``key`` a planner key; yields its URL and pid once ``ready`` answers 200, and
    stops it by its pid at the end. ``env`` adds ``AMAN_*`` settings, ``options`` more
    ``uvicorn.run`` keyword arguments (``", proxy_headers=True"``)."""
    port = free_port()
    child = {k: v for k, v in os.environ.items() if not k.startswith("AMAN_")}
    child.update(
        {
            "PYTHONPATH": str(root),
            "AMAN_DATA_DIR": str(workdir),
            "AMAN_API_KEYS": json.dumps({key: "planner"}),
            "AMAN_LOAD_DEMO": "true",
            "AMAN_DEMO_TRAFFIC": "false",
            **(env or {}),
        }
    )
    code = (
        f"import uvicorn; uvicorn.run({app!r}, host='127.0.0.1', port={port}, workers=1, "
        f"log_level='warning', access_log=False{options})"
    )
    log = (workdir / "server.log").open("wb")
    proc = subprocess.Popen([sys.executable, "-c", code], cwd=workdir, env=child, stdout=log,
                            stderr=subprocess.STDOUT)  # fmt: skip
    url = f"http://127.0.0.1:{port}"
    try:
        deadline = time.monotonic() + timeout
        while True:
            if proc.poll() is not None:
                raise RuntimeError(f"{app} exited: {(workdir / 'server.log').read_text()[-2000:]}")
            try:
                if httpx.get(f"{url}{ready}", timeout=2).status_code == 200:
                    break
            except httpx.HTTPError:
                pass
            if time.monotonic() > deadline:
                raise RuntimeError(f"{app} did not start")
            time.sleep(0.2)
        yield url, proc.pid
    finally:
        proc.terminate()
        try:
            proc.wait(timeout=30)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
        log.close()
