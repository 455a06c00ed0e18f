"""The project as of an earlier commit, for benchmarks that measure it side by side with today's
tree in one run (``serving``, ``live_writes``, ``simulation``)."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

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
