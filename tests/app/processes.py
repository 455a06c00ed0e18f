"""The processes a server leaves behind, read from ``/proc`` (Linux; psutil is not a
dependency): a process is known by its pid *and* its start time, so a recycled pid is not
mistaken for one of ours."""

from __future__ import annotations

import time
from pathlib import Path

Proc = tuple[int, int]  # (pid, start time in clock ticks since boot)


def _stat(pid: int) -> tuple[str, int, int] | None:
    """(state, ppid, start time) of ``pid``, or None when it is gone."""
    try:
        text = Path(f"/proc/{pid}/stat").read_text()
    except (FileNotFoundError, ProcessLookupError):
        return None
    # the command name (field 2) is in parentheses and may hold spaces: split after it
    fields = text[text.rindex(")") + 2 :].split()
    return fields[0], int(fields[1]), int(fields[19])


def tree(root: int) -> set[Proc]:
    """``root`` and every process descending from it, now."""
    children: dict[int, list[int]] = {}
    starts: dict[int, int] = {}
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        st = _stat(int(entry.name))
        if st is None:
            continue
        children.setdefault(st[1], []).append(int(entry.name))
        starts[int(entry.name)] = st[2]
    out: set[Proc] = set()
    todo = [root]
    while todo:
        pid = todo.pop()
        if pid in starts:
            out.add((pid, starts[pid]))
            todo.extend(children.get(pid, []))
    return out


def alive(procs: set[Proc]) -> set[Proc]:
    """Those of ``procs`` still running (a zombie has ended: only its exit status is left)."""
    out = set()
    for pid, start in procs:
        st = _stat(pid)
        if st is not None and st[2] == start and st[0] not in ("Z", "X"):
            out.add((pid, start))
    return out


def wait_gone(procs: set[Proc], timeout: float) -> set[Proc]:
    """Wait up to ``timeout`` [s] for ``procs`` to end; returns those still running."""
    deadline = time.monotonic() + timeout
    left = alive(procs)
    while left and time.monotonic() < deadline:
        time.sleep(0.1)
        left = alive(left)
    return left


def cmdline(pid: int) -> str:
    """The command line of ``pid`` (empty when gone)."""
    try:
        return Path(f"/proc/{pid}/cmdline").read_bytes().replace(b"\0", b" ").decode()
    except (FileNotFoundError, ProcessLookupError):
        return ""
