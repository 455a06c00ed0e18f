"""Serving throughput under load (issue 11, acceptance 4), side by side in one run.

A load generator from the registries — Debian's ``wrk`` (``apt-get install wrk``) — drives
real uvicorn servers on 127.0.0.1, one at a time, each with the same uvicorn settings (one
worker, httptools/uvloop as installed, ``log_level=warning``, no uvicorn access log — the app's
own request log stays at its default level):

- ``GET /healthz`` of this app against a bare FastAPI app (one ``async def`` route answering
  ``{"status": "ok"}``): target ratio >= 0.8 and p99 <= 50 ms at 32 connections;
- ``POST /v1/plans`` (16 flights like the /docs example, on the demo data: ESGG library,
  ERA5 day, entries a minute apart, sent in turn) against the baseline — the service as of
  commit :data:`BASELINE_REF`, extracted with ``git archive`` into a temporary folder and
  served the same way: target ratio >= 5;
- ``POST /v1/weather/wind`` with 100 points in the demo forecast (16 different point sets in
  turn) against the same baseline: target ratio >= 10.

Rotating bodies keep the comparison about computing answers: no answer can come from a cache
of identical requests (there is none; the caches are of paths and forecasts).

Each server gets a fresh SQLite database with the demo bundle (without the demo traffic), a
few warm-up requests (checked for 200), then ``wrk --latency`` for ``--duration`` seconds per
endpoint and server, split into ``--rounds`` rounds that alternate the servers (the median
round is reported). Without git or with ``--no-baseline`` the baseline figures are the ones
documented in issue 11 (43 and 112 req/s at 32 connections on this kind of machine). Prints
``name: value unit`` lines and the load average before and after: the machine is shared, so
figures vary from run to run.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import random
import re
import shutil
import subprocess
import tempfile
from contextlib import AbstractContextManager, ExitStack
from dataclasses import dataclass, replace
from pathlib import Path

import httpx

from benchmarks._baseline import baseline_tree, uvicorn_server

ROOT = Path(__file__).resolve().parents[1]
BASELINE_REF = "ad9b69a"  # main before issue 11
DOCUMENTED_BASELINE_RPS = {"plans": 43.0, "wind": 112.0}  # issue 11, 32 connections
KEY = "bench-key"
HEADERS = {"Authorization": f"Bearer {KEY}", "Content-Type": "application/json"}
PLAN = {
    "callsign": "SAS123",
    "aircraft_type": "A320",
    "path_library_id": "demo-esgg",
    "entry_time": "2019-04-10T13:00:00Z",
    "sta": "2019-04-10T13:17:00Z",
    "grib_id": "demo-esgg-era5",
    "tolerance_s": 1.0,
}
BARE_APP = """
from fastapi import FastAPI

app = FastAPI()


@app.get("/healthz")
async def healthz() -> dict[str, str]:
    return {"status": "ok"}
"""
_UNITS = {"us": 1e-3, "ms": 1.0, "s": 1e3, "m": 60e3}


def wind_body(n: int = 100, seed: int = 11) -> dict[str, object]:
    """``n`` random points inside the demo forecast (ESGG, ERA5, 2019-04-10) [JSON]."""
    rng = random.Random(seed)
    points = [
        {
            "lat_deg": round(rng.uniform(57.1, 58.9), 4),
            "lon_deg": round(rng.uniform(9.6, 13.9), 4),
            "altitude_ft": round(rng.uniform(1000, 38000)),
            "time": f"2019-04-10T{rng.randint(0, 22):02d}:{rng.randint(0, 59):02d}:00Z",
        }
        for _ in range(n)
    ]
    return {"grib_id": "demo-esgg-era5", "points": points}


@dataclass(frozen=True)
class Load:
    """What wrk measured: requests/s, latency percentiles [ms], failed requests; and the
    server's CPU time per request [ms] (``/proc``), which a shared machine's load changes far
    less than the rate."""

    rps: float
    p50_ms: float
    p99_ms: float
    errors: int
    requests: int = 0
    cpu_ms: float = float("nan")


def _ms(text: str) -> float:
    m = re.fullmatch(r"([\d.]+)(us|ms|s|m)", text.strip())
    if not m:
        raise ValueError(f"unreadable wrk latency {text!r}")
    return float(m.group(1)) * _UNITS[m.group(2)]


def plan_bodies(n: int = 16) -> list[dict[str, object]]:
    """``n`` different flights of the /docs example: entries a minute apart, STA 17 min on."""
    out = []
    for k in range(n):
        body = dict(PLAN)
        body["entry_time"] = f"2019-04-10T13:{k:02d}:00Z"
        body["sta"] = f"2019-04-10T13:{17 + k:02d}:00Z"
        out.append(body)
    return out


def wind_bodies(n: int = 16) -> list[dict[str, object]]:
    """``n`` different sets of 100 points."""
    return [wind_body(seed=11 + k) for k in range(n)]


def wrk(
    url: str,
    bodies: list[dict[str, object]] | None,
    *,
    connections: int,
    duration: float,
    threads: int,
) -> Load:
    """Run wrk against ``url``: POST the ``bodies`` as JSON in turn (so that no answer can be
    served from a cache of identical requests), else GET."""
    with tempfile.NamedTemporaryFile("w", suffix=".lua", delete=False) as f:
        for k, v in HEADERS.items():
            f.write(f'wrk.headers["{k}"] = "{v}"\n')
        if bodies is not None:
            docs = ", ".join(json.dumps(json.dumps(b)) for b in bodies)
            f.write(f"local bodies = {{{docs}}}\nlocal i = 0\n")
            f.write(
                "request = function()\n  i = i % #bodies + 1\n"
                '  return wrk.format("POST", nil, nil, bodies[i])\nend\n'
            )
        script = f.name
    try:
        cmd = ["wrk", f"-t{threads}", f"-c{connections}", f"-d{int(duration)}s", "--latency",
               "--timeout", "30s", "-s", script, url]  # fmt: skip
        run = subprocess.run(cmd, capture_output=True, text=True, check=False)
        out = run.stdout
        if run.returncode != 0 or "Requests/sec" not in out:
            raise RuntimeError(f"wrk failed: {' '.join(cmd)}\n{run.stderr}{out}")
    finally:
        os.unlink(script)
    rps = float(re.search(r"Requests/sec:\s*([\d.]+)", out).group(1))  # type: ignore[union-attr]
    p50 = _ms(re.search(r"^\s*50%\s+(\S+)", out, re.M).group(1))  # type: ignore[union-attr]
    p99 = _ms(re.search(r"^\s*99%\s+(\S+)", out, re.M).group(1))  # type: ignore[union-attr]
    errors = 0
    if m := re.search(r"Non-2xx or 3xx responses:\s*(\d+)", out):
        errors += int(m.group(1))
    if m := re.search(r"Socket errors: connect (\d+), read (\d+), write (\d+), timeout (\d+)", out):
        errors += sum(int(x) for x in m.groups())
    n = int(re.search(r"(\d+) requests in", out).group(1))  # type: ignore[union-attr]
    return Load(rps=rps, p50_ms=p50, p99_ms=p99, errors=errors, requests=n)


def _cpu_s(pid: int) -> float:
    """User + system CPU time of process ``pid`` [s] (Linux /proc; NaN elsewhere)."""
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except OSError:
        return float("nan")
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def measured(pid: int, url: str, bodies: list[dict[str, object]] | None, **opts: int) -> Load:
    """:func:`wrk` with the server's CPU time per request."""
    c0 = _cpu_s(pid)
    load = wrk(url, bodies, **opts)  # type: ignore[arg-type]
    cpu = (_cpu_s(pid) - c0) * 1000.0 / max(load.requests, 1)
    return replace(load, cpu_ms=cpu)


def served(app: str, root: Path, workdir: Path) -> AbstractContextManager[tuple[str, int]]:
    """uvicorn serving ``app`` (import string) from ``root`` on 127.0.0.1; yields its URL
    and pid. The same settings for every server; stopped by its pid at the end."""
    return uvicorn_server(app, root, workdir, KEY, options=", proxy_headers=True")


def _warm(url: str, path: str, bodies: list[dict[str, object]] | None) -> None:
    for body in bodies or [None, None, None]:
        if body is None:
            r = httpx.get(url + path, headers=HEADERS, timeout=60)
        else:
            r = httpx.post(url + path, json=body, headers=HEADERS, timeout=60)
        if r.status_code != 200:
            raise RuntimeError(f"{path}: {r.status_code} {r.text[:500]}")


def _loadavg() -> str:
    return " ".join(f"{x:.2f}" for x in os.getloadavg())


def _report(name: str, load: Load) -> None:
    print(f"serving.{name}.rps: {load.rps:.1f} req/s")
    print(f"serving.{name}.p50: {load.p50_ms:.2f} ms")
    print(f"serving.{name}.p99: {load.p99_ms:.2f} ms")
    print(f"serving.{name}.errors: {load.errors} requests")
    print(f"serving.{name}.cpu_per_request: {load.cpu_ms:.2f} ms")


def _median(loads: list[Load]) -> Load:
    """The round with the median rate (its latencies come with it)."""
    return sorted(loads, key=lambda x: x.rps)[len(loads) // 2]


def main() -> None:
    """Measure and print the three side-by-side ratios of issue 11."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--duration", type=float, default=10.0, help="seconds per endpoint")
    ap.add_argument("--rounds", type=int, default=3, help="interleaved rounds per endpoint")
    ap.add_argument("--connections", type=int, default=32)
    ap.add_argument("--threads", type=int, default=2, help="wrk threads")
    ap.add_argument("--baseline-ref", default=BASELINE_REF)
    ap.add_argument("--no-baseline", action="store_true", help="use the documented figures")
    ap.add_argument(
        "--only", default="healthz,plans,wind", help="comma-separated endpoints to measure"
    )
    args = ap.parse_args()
    if shutil.which("wrk") is None:
        raise SystemExit("serving: needs wrk (Debian: apt-get install wrk)")
    per_round = max(1, math.ceil(args.duration / args.rounds))  # wrk takes whole seconds
    opts = {"connections": args.connections, "duration": per_round, "threads": args.threads}
    plans, winds = plan_bodies(), wind_bodies()
    print(f"serving.loadavg_before: {_loadavg()} (1, 5, 15 min)")
    print(f"serving.connections: {args.connections}")
    endpoints = {"healthz": ("/healthz", None), "plans": ("/v1/plans", plans),
                 "wind": ("/v1/weather/wind", winds)}  # fmt: skip
    only = set(args.only.split(","))
    endpoints = {k: v for k, v in endpoints.items() if k in only}
    rounds: dict[str, list[Load]] = {}
    with tempfile.TemporaryDirectory(prefix="aman-serving-") as tmp, ExitStack() as stack:
        tmp_path = Path(tmp)
        (tmp_path / "bare").mkdir()
        (tmp_path / "bare" / "bare_app.py").write_text(BARE_APP)
        (tmp_path / "app").mkdir()
        # every server up at once, idle but for its turn: the rounds below interleave them,
        # so that a change in the machine's load (it is shared) hits both sides alike
        urls = {
            "bare": stack.enter_context(
                served("bare_app:app", tmp_path / "bare", tmp_path / "bare")
            ),
            "app": stack.enter_context(served("app.main:app", ROOT, tmp_path / "app")),
        }
        needs_base = not args.no_baseline and bool(only & {"plans", "wind"})
        base = baseline_tree(args.baseline_ref, tmp_path / "src") if needs_base else None
        if base is not None:
            (tmp_path / "baseline").mkdir()
            urls["baseline"] = stack.enter_context(
                served("app.main:app", base, tmp_path / "baseline")
            )
        for name, (path, bodies) in endpoints.items():
            sides = ["bare", "app"] if name == "healthz" else ["app", "baseline"]
            sides = [x for x in sides if x in urls]
            for side in sides:
                _warm(urls[side][0], path, bodies)
            for _ in range(args.rounds):
                for side in sides:
                    url, pid = urls[side]
                    load = measured(pid, url + path, bodies, **opts)
                    rounds.setdefault(f"{side}.{name}", []).append(load)

    results = {name: _median(loads) for name, loads in rounds.items()}
    for name, load in results.items():
        _report(name, load)
    if base is None:
        print(f"serving.baseline: documented figures of issue 11 {DOCUMENTED_BASELINE_RPS}")
    else:
        print(f"serving.baseline: commit {args.baseline_ref}, measured in this run")
    print(f"serving.rounds: {args.rounds} interleaved per endpoint, median reported")

    def base_rps(name: str) -> float:
        load = results.get(f"baseline.{name}")
        return load.rps if load is not None else DOCUMENTED_BASELINE_RPS[name]

    def cpu_ratio(name: str, other: str) -> str:
        a, b = results.get(f"app.{name}"), results.get(f"{other}.{name}")
        if a is None or b is None:
            return "n/a"
        return f"{b.cpu_ms / a.cpu_ms:.2f} x"

    def ratio(name: str, other: str) -> str:
        a, b = results.get(f"app.{name}"), results.get(f"{other}.{name}")
        if a is None or (b is None and other != "baseline"):
            return "n/a"
        return f"{a.rps / (b.rps if b is not None else base_rps(name)):.2f} x"

    p99 = results["app.healthz"].p99_ms if "app.healthz" in results else float("nan")
    print(f"serving.healthz_vs_bare_fastapi: {ratio('healthz', 'bare')} (target >= 0.8)")
    print(f"serving.healthz_p99: {p99:.1f} ms (target <= 50)")
    print(f"serving.plans_vs_baseline: {ratio('plans', 'baseline')} (target >= 5)")
    print(f"serving.wind_100_points_vs_baseline: {ratio('wind', 'baseline')} (target >= 10)")
    # the same comparisons by CPU time per request (other side / this app: > 1 is cheaper)
    print(f"serving.healthz_cpu_bare_over_app: {cpu_ratio('healthz', 'bare')}")
    print(f"serving.plans_cpu_baseline_over_app: {cpu_ratio('plans', 'baseline')}")
    print(f"serving.wind_cpu_baseline_over_app: {cpu_ratio('wind', 'baseline')}")
    print(f"serving.loadavg_after: {_loadavg()} (1, 5, 15 min)")


if __name__ == "__main__":
    main()
