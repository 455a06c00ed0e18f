"""Run the real service in a separate process (``aman serve``) for durability tests."""

from __future__ import annotations

import json
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import httpx
from sqlalchemy import create_engine

from app.store.db import make_sessionmaker
from app.store.models import Job
from tests.conftest import KEYS


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


class Server:
    """``aman serve`` on a free port against ``database_url``."""

    def __init__(
        self,
        database_url: str,
        data_dir: Path,
        *,
        demo: bool = False,
        workers: int = 1,
        env: dict[str, str] | None = None,
        log_level: str = "warning",
    ) -> None:
        self.database_url = database_url
        self.data_dir = data_dir
        self.demo = demo
        self.workers = workers
        self.env = env or {}
        self.log_level = log_level
        self.port = free_port()
        self.proc: subprocess.Popen[bytes] | None = None

    @property
    def url(self) -> str:
        return f"http://127.0.0.1:{self.port}"

    def start(self, timeout: float = 120.0) -> None:
        env = dict(os.environ)
        env.update(
            {
                "AMAN_DATABASE_URL": self.database_url,
                "AMAN_DATA_DIR": str(self.data_dir),
                "AMAN_API_KEYS": json.dumps({k: v.value for k, v in KEYS.items()}),
                "AMAN_LOAD_DEMO": "true" if self.demo else "false",
                "AMAN_JOB_WORKERS": "0",
                "AMAN_LOG_LEVEL": self.log_level.upper(),
            }
        )
        env.update(self.env)
        exe = str(Path(sys.executable).parent / "aman")
        cmd = [exe, "serve", "--port", str(self.port), "--log-level", self.log_level]
        cmd += ["--workers", str(self.workers)]
        if not self.demo:
            cmd.append("--no-demo")
        # stderr to a file, not a pipe: a chatty server must never block on a full pipe.
        self.log_path = self.data_dir / f"server-{self.port}.log"
        with self.log_path.open("wb") as log:
            self.proc = subprocess.Popen(cmd, env=env, stdout=subprocess.DEVNULL, stderr=log)
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if self.proc.poll() is not None:
                err = self.log_path.read_text(errors="replace")
                raise RuntimeError(f"server exited: {err[-2000:]}")
            try:
                if httpx.get(f"{self.url}/readyz", timeout=1).status_code == 200:
                    return
            except httpx.HTTPError:
                pass
            time.sleep(0.1)
        self.kill()
        raise RuntimeError("server did not become ready: " + self.log_path.read_text()[-2000:])

    def stop(self) -> None:
        if self.proc and self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            self.proc.wait(timeout=30)

    def kill(self) -> None:
        if self.proc and self.proc.poll() is None:
            self.proc.send_signal(signal.SIGKILL)
            self.proc.wait(timeout=30)


def job_row(url: str, job_id: str) -> Job:
    """The ``jobs`` row ``job_id`` as the database at ``url`` holds it now (a server's own
    connection is in another process)."""
    engine = create_engine(url)
    try:
        with make_sessionmaker(engine)() as s:
            job = s.get(Job, job_id)
            assert job is not None
            return job
    finally:
        engine.dispose()
