"""Replay of real days through the AMAN over HTTP (issue 13): the ESGG day of 2019-04-10 (90
arrivals, ERA5 winds) and the EIDW week of 2022-07-08..14 (24 point-merge arrivals, held out:
reported, never tuned; no forecast of that week is shipped, so calm air).

Each replay starts its own server (``aman serve`` on 127.0.0.1 and a free port; SQLite unless
``--database-url``), learns its path libraries by two-fold time-blocked cross-fitting through
the API, streams every 5 s of replay time at ``--speed`` (60x by default) and writes
``replay-report.html`` + ``.json`` under ``--out-dir``. Prints ``name: value unit`` lines: ETA
error at 40 NM and 20 min (AMAN and flow median side by side), STA stability, the two
invariants, sequence and delay agreement, and the compute time per batch against the budget
(``period / speed``). The airport's freeze horizon is 10 min (``--freeze-horizon-s``): these
tracks begin only 10-20 min before landing, and the default 20 min would freeze every flight
when it is first seen, leaving nothing to re-plan. The machine is shared: batch times are
wall times under that load.

    .venv/bin/python -m benchmarks replay                       # both data sets
    .venv/bin/python benchmarks/replay.py --only esgg --speed 60
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
if not __package__:  # run as a script: this file's folder would shadow the replay package
    sys.path[0] = str(ROOT)

from planner.units import NM  # noqa: E402
from replay.driver import ReplayOptions  # noqa: E402
from replay.pipeline import replay_and_report  # noqa: E402

DATA = ROOT / "tests" / "data"
SETS: dict[str, dict[str, Any]] = {
    "esgg": {
        "tracks": DATA / "tracks" / "ESGG_190410_actual_trajectories_with_IDs.csv",
        "airport": "ESGG",
        "weather": (DATA / "weather" / "esgg_weather_190410.nc",),
        "tma_radius": 30 * NM,  # the tracks start 30-80 NM out
    },
    "eidw": {
        "tracks": DATA / "tracks" / "EIDW_PM_WEST_dataset_week2.csv.gz",
        "airport": "EIDW",
        "weather": (),
        "tma_radius": 40 * NM,  # the tracks start about 50 NM out
    },
}


def _f(v: Any, scale: float = 1.0) -> str:
    return "nan" if v is None else f"{v * scale:.1f}"


def _print(name: str, r: dict[str, Any]) -> None:
    for h in ("40 NM", "20 NM", "20 min", "10 min"):
        e = r["eta"][h]
        for who in ("aman", "flow_median"):
            s = e[who]
            print(f"{name}.eta_{h.replace(' ', '')}.{who}.n: {s['n']} flights")
            for k in ("median_abs", "rms", "bias", "p90_abs"):
                print(f"{name}.eta_{h.replace(' ', '')}.{who}.{k}: {_f(s[k])} s")
            if who == "aman":
                print(
                    f"{name}.eta_{h.replace(' ', '')}.aman.coverage80: {_f(s['coverage'], 100)} %"
                )
    st = r["sta_stability"]
    print(f"{name}.sta_changes: {st['n_changes']} changes")
    print(f"{name}.sta_change_median_abs: {_f(st['median_abs_change_s'])} s")
    inv = r["invariants"]
    print(f"{name}.sta_changes_after_freeze: {inv['changes_after_freeze']} (invariant: 0)")
    print(f"{name}.separation_violations: {inv['separation_violations']} (invariant: 0)")
    q = r["sequence"]
    print(f"{name}.sequence_kendall_tau: {q['tau']:.3f} over {q['n']} flights")
    print(f"{name}.sequence_swapped_pairs: {q['swaps']} pairs")
    d = r["delay"]
    print(f"{name}.delay_asked_mean: {_f(d['mean_asked'])} s")
    print(f"{name}.extra_tma_time_mean: {_f(d['mean_extra'])} s")
    print(f"{name}.delay_vs_extra_spearman: {_f(d['spearman_rho'])}")
    c = r["compute"]
    b = c["batch"]
    print(f"{name}.batches: {b['n']} batches, {c['reports']} reports")
    print(f"{name}.batch_p50: {_f(b['p50'], 1000)} ms")
    print(f"{name}.batch_p99: {_f(b['p99'], 1000)} ms")
    print(f"{name}.batch_budget: {_f(c['budget_s'], 1000)} ms")
    print(f"{name}.batch_p99_over_budget: {b['p99'] / c['budget_s']:.2f} ratio")
    print(f"{name}.late_batches: {b['late']} of {b['n']}")
    for cause, n in c.get("late_causes", {}).items():
        print(f"{name}.late_cause.{cause}: {n} batches")
    if d := c.get("disk_probe"):
        print(
            f"{name}.disk_probe: {d['n']} syncs, p50 {_f(d['p50_ms'])} p99 {_f(d['p99_ms'])} "
            f"max {_f(d['max_ms'])} ms, {d['stalls']} stalls, {d['over_budget']} over budget"
        )
        print(f"{name}.late_with_disk_stall: {c['late_with_disk_stall']} batches")
    for ph, t in c.get("phases", {}).items():
        extra = f" (cpu p50 {_f(t['cpu_p50_ms'])}" if "cpu_p50_ms" in t else ""
        if "rq_p99_ms" in t:
            extra += f", run-queue p99 {_f(t['rq_p99_ms'])}, blocked p99 {_f(t['blocked_p99_ms'])}"
        extra += ")" if extra else ""
        print(
            f"{name}.phase.{ph}: p50 {_f(t['p50_ms'])} p99 {_f(t['p99_ms'])} "
            f"max {_f(t['max_ms'])} ms{extra}"
        )
    print(f"{name}.server_rss_max: {_f(c['rss_mb_max'])} MB")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--only", choices=sorted(SETS), action="append")
    ap.add_argument("--speed", type=float, default=60.0)
    ap.add_argument("--database-url")
    ap.add_argument("--out-dir", type=Path, default=ROOT / "var" / "replay-bench")
    ap.add_argument("--kill-server-at", help="ISO-8601 replay time to SIGKILL the server")
    ap.add_argument("--port", type=int, help="of the server started (default: a free one)")
    ap.add_argument("--from", dest="start", help="first scan, ISO-8601 UTC (default: the day's)")
    ap.add_argument("--to", dest="end", help="last scan, ISO-8601 UTC (default: the day's)")
    ap.add_argument(
        "--freeze-horizon-s",
        type=float,
        default=600.0,
        help="the airport's freeze horizon (the service default is 1200 s; these tracks start "
        "only 10-20 min before landing, so 20 min would freeze every flight at first sight)",
    )
    args = ap.parse_args()
    for name in args.only or sorted(SETS):
        cfg = SETS[name]
        out = args.out_dir / name / "replay-report.html"
        from app.commands.replay import _instant

        kill = _instant(args.kill_server_at) if args.kill_server_at else None
        opts = ReplayOptions(
            tracks=cfg["tracks"],
            airport=cfg["airport"],
            speed=args.speed,
            weather=cfg["weather"],
            tma_radius=cfg["tma_radius"],
            database_url=args.database_url,
            data_dir=args.out_dir / name / "server",
            kill_server_at=kill,
            port=args.port,
            start=_instant(args.start) if args.start else None,
            end=_instant(args.end) if args.end else None,
            freeze_horizon=args.freeze_horizon_s,
        )
        t0 = time.perf_counter()
        r = replay_and_report(opts, out, log=lambda m: print(f"# {m}", file=sys.stderr))
        print(f"{name}.wall: {time.perf_counter() - t0:.0f} s")
        print(f"{name}.report: {out}")
        _print(name, r)


if __name__ == "__main__":
    main()
