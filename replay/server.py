"""A service process the replay starts itself: ``aman serve`` on 127.0.0.1 and a free port.

Kept apart from the driver so a test can SIGKILL the server mid-day and start it again on the
same database (the replay then resumes from the stored state).
"""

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

#: The key the replay gives itself (admin: it configures the airport) on a server it starts.
REPLAY_KEY = "replay-admin"


def free_port() -> int:
    """A TCP port on 127.0.0.1 that nothing listens on now."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


class LocalServer:
    """``aman serve`` in a child process on ``database_url`` (SQLite file or PostgreSQL).

    ``start()`` waits until ``/readyz`` answers; ``kill()`` sends SIGKILL (no shutdown
    hooks: what is not committed is lost, as in a crash); ``start()`` again reuses the
    database and the port.
    """

    def __init__(
        self, database_url: str, data_dir: Path, log: Path | None = None, port: int | None = None
    ) -> None:
        self.database_url = database_url
        self.data_dir = data_dir
        self.port = port or free_port()
        self.url = f"http://127.0.0.1:{self.port}"
        self.log = log or data_dir / "server.log"
        self.proc: subprocess.Popen[bytes] | None = None

    def start(self, timeout: float = 120.0) -> None:
        """Start the server and wait until it is ready (RuntimeError after ``timeout`` [s])."""
        self.data_dir.mkdir(parents=True, exist_ok=True)
        env = {
            **os.environ,
            "AMAN_DATABASE_URL": self.database_url,
            "AMAN_DATA_DIR": str(self.data_dir),
            "AMAN_API_KEYS": json.dumps({REPLAY_KEY: "admin"}),
            "AMAN_LOAD_DEMO": "false",
            "AMAN_LOG_LEVEL": "WARNING",
            # jobs in a thread: a SIGKILL then leaves no orphaned worker process behind
            "AMAN_JOB_WORKERS": "0",
        }
        cmd = [sys.executable, "-m", "app.cli", "serve", "--no-demo", "--host", "127.0.0.1"]
        cmd += ["--port", str(self.port), "--log-level", "warning"]
        with self.log.open("ab") as out:
            self.proc = subprocess.Popen(cmd, env=env, stdout=out, stderr=subprocess.STDOUT)
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if self.proc.poll() is not None:
                raise RuntimeError(f"the server exited with {self.proc.returncode}; see {self.log}")
            try:
                if httpx.get(f"{self.url}/readyz", timeout=2.0).status_code == 200:
                    return
            except httpx.TransportError:
                pass
            time.sleep(0.2)
        self.stop()
        raise RuntimeError(f"the server was not ready within {timeout:.0f} s; see {self.log}")

    @property
    def pid(self) -> int | None:
        """The server process id, while it runs."""
        return self.proc.pid if self.proc is not None and self.proc.poll() is None else None

    def rss_bytes(self) -> int | None:
        """Resident memory of the server process [bytes] (Linux /proc), None if unknown."""
        pid = self.pid
        if pid is None:
            return None
        try:
            for line in Path(f"/proc/{pid}/status").read_text().splitlines():
                if line.startswith("VmRSS:"):
                    return int(line.split()[1]) * 1024
        except OSError:
            return None
        return None

    def kill(self) -> None:
        """SIGKILL the server and reap it."""
        if self.proc is not None and self.proc.poll() is None:
            os.kill(self.proc.pid, signal.SIGKILL)
            self.proc.wait(timeout=30)

    def stop(self) -> None:
        """Terminate the server (SIGTERM, then SIGKILL after 15 s)."""
        if self.proc is not None and self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(timeout=15)
            except subprocess.TimeoutExpired:
                self.kill()
