"""The replay report: one self-contained HTML file (tables + matplotlib figures as base64 PNG)
and a JSON of the same figures."""

from __future__ import annotations

import base64
import html
import io
import json
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")  # no display: figures are rendered to PNG bytes only

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

from planner.units import NM, from_posix
from replay import disk_probe

STAT_ROWS = (
    ("n", "n", "{:.0f}"),
    ("median_abs", "median |e| [s]", "{:.0f}"),
    ("rms", "rms [s]", "{:.0f}"),
    ("bias", "bias [s]", "{:+.0f}"),
    ("p90_abs", "P90 |e| [s]", "{:.0f}"),
    ("coverage", "80 % interval coverage", "{:.0%}"),
)


def _png(fig: Figure) -> str:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=90, bbox_inches="tight")
    plt.close(fig)
    return base64.b64encode(buf.getvalue()).decode()


def _fmt(v: Any, f: str) -> str:
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "–"
    return f.format(v)


def eta_table_rows(eta: Mapping[str, Any], labels: Sequence[str]) -> list[list[str]]:
    """Rows ``[statistic, AMAN @h1, flow median @h1, ...]`` of the ETA error table."""
    rows = [
        [
            "flights seen at the horizon",
            *[str(eta[h].get("n_seen", 0)) for h in labels for _ in (0, 1)],
        ]
    ]
    for key, name, f in STAT_ROWS:
        row = [name]
        for h in labels:
            row += [_fmt(eta[h]["aman"].get(key), f), _fmt(eta[h]["flow_median"].get(key), f)]
        rows.append(row)
    return rows


def _table(header: Sequence[str], rows: Sequence[Sequence[Any]]) -> str:
    head = "".join(f"<th>{html.escape(str(h))}</th>" for h in header)
    body = "".join(
        "<tr>" + "".join(f"<td>{html.escape(str(c))}</td>" for c in r) + "</tr>" for r in rows
    )
    return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def fig_eta_error(eta: Mapping[str, Any]) -> Figure:
    """ETA error against horizon: median and P10-P90 band, AMAN and flow median."""
    fig, axes = plt.subplots(1, 2, figsize=(11, 3.8), sharey=True)
    groups = (
        ("distance to go [NM]", [h for h in eta if h.endswith("NM")]),
        ("time to landing [min]", [h for h in eta if h.endswith("min")]),
    )
    for ax, (xlabel, labels) in zip(axes, groups, strict=True):
        for key, name, colour in (
            ("aman_errors_s", "AMAN", "tab:blue"),
            ("flow_median_errors_s", "flow median", "tab:orange"),
        ):
            xs, med, lo, hi = [], [], [], []
            for h in labels:
                e = np.asarray(eta[h].get(key, []), dtype=float)
                if e.size == 0:
                    continue
                xs.append(float(h.split()[0]))
                p10, p50, p90 = np.percentile(e, [10, 50, 90])
                med.append(p50)
                lo.append(p10)
                hi.append(p90)
            if xs:
                ax.plot(xs, med, "o-", color=colour, label=f"{name} median")
                ax.fill_between(xs, lo, hi, color=colour, alpha=0.2, label=f"{name} P10–P90")
        ax.axhline(0, color="k", lw=0.6)
        ax.set_xlabel(xlabel)
        ax.invert_xaxis()
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("ETA − actual threshold time [s]")
    axes[0].legend(fontsize=8)
    fig.suptitle("ETA error against horizon")
    return fig


def fig_sta_changes(changes: Sequence[Mapping[str, Any]], freeze_horizon: float | None) -> Figure:
    """Every STA change: its size against the time before landing it happened at."""
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(11, 3.6))
    ttl = np.array([c["time_to_landing_s"] for c in changes], dtype=float) / 60
    d = np.array([c["delta_s"] for c in changes], dtype=float)
    after = np.array([c["after_freeze"] for c in changes], dtype=bool)
    ax.scatter(ttl[~after], d[~after], s=10, label="before freeze")
    if after.any():
        ax.scatter(ttl[after], d[after], s=30, color="red", marker="x", label="after freeze")
    if freeze_horizon:
        ax.axvline(freeze_horizon / 60, color="grey", ls="--", label="freeze horizon")
    ax.set_xlabel("time before actual landing [min]")
    ax.set_ylabel("STA change [s]")
    ax.invert_xaxis()
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    if d.size:
        ax2.hist(d, bins=40)
    ax2.set_xlabel("STA change [s]")
    ax2.set_ylabel("changes")
    fig.suptitle(f"STA changes ({d.size})")
    return fig


def fig_time_distance(tracks: Sequence[Mapping[str, Any]]) -> Figure:
    """The time–distance diagram: distance to the threshold against time of day, per flight
    (dashed: the stretch extrapolated to the threshold), the AMAN's STA at freeze marked on
    the threshold line; one panel per day."""
    days = sorted({int(tr["day"]) for tr in tracks}) or [0]
    fig, axes = plt.subplots(len(days), 1, figsize=(12, 1.2 + 2.6 * len(days)), squeeze=False)
    for ax, day in zip(axes[:, 0], days, strict=True):
        for tr in (t for t in tracks if int(t["day"]) == day):
            h = np.asarray(tr["hours"])
            d = np.asarray(tr["dtg"]) / NM
            (line,) = ax.plot(h, d, lw=0.8)
            if tr.get("landed_hours") is not None and d[-1] > 0.05:
                ax.plot(
                    [h[-1], tr["landed_hours"]], [d[-1], 0], ls="--", lw=0.6, color=line.get_color()
                )
            if tr.get("sta_hours") is not None:
                ax.plot(tr["sta_hours"], 0, "k|", ms=10)
        ax.set_ylabel("to threshold [NM]")
        ax.set_ylim(bottom=-1)
        ax.grid(alpha=0.3)
        ax.set_title(f"day {day + 1}", fontsize=9, loc="left")
    axes[-1, 0].set_xlabel("time of day [h UTC]")
    fig.suptitle("time–distance diagram (tracks; dashed: extrapolated final; | = STA at freeze)")
    return fig


_CSS = """body{font-family:sans-serif;margin:2em;max-width:1200px}table{border-collapse:collapse;
margin:1em 0}td,th{border:1px solid #ccc;padding:3px 8px;text-align:right;font-size:13px}
th{background:#eee}h2{margin-top:1.6em}.ok{color:green}.bad{color:red;font-weight:bold}
img{max-width:100%}"""


def write_report(
    results: Mapping[str, Any], tracks: Sequence[Mapping[str, Any]], html_path: Path
) -> Path:
    """Write ``html_path`` and its JSON (``.json`` beside it); returns the JSON path."""
    r = results
    eta = r["eta"]
    labels = list(eta)
    header = ["", *[f"{h} {w}" for h in labels for w in ("AMAN", "flow med.")]]
    inv = r["invariants"]
    figs = {
        "eta_error": _png(fig_eta_error(eta)),
        "sta_changes": _png(
            fig_sta_changes(r["sta_stability"]["changes"], r.get("freeze_horizon_s"))
        ),
        "time_distance": _png(fig_time_distance(tracks)),
    }
    seq, delay, comp = r["sequence"], r["delay"], r["compute"]
    flight_rows = [
        [
            f["callsign"],
            f["fold"],
            f["runway"],
            from_posix(f["landed"]).strftime("%H:%M:%S"),
            _fmt(f["extrapolated_nm"], "{:.1f}"),
            f.get("sta_changes", "–"),
            _fmt(f.get("max_abs_change_s"), "{:.0f}"),
            f.get("changes_after_freeze", "–"),
            _fmt(f.get("delay_asked_s"), "{:.0f}"),
            _fmt(f.get("extra_tma_s"), "{:.0f}"),
            _fmt((f["eta_errors"].get("40 NM") or {}).get("aman_s"), "{:+.0f}"),
            _fmt((f["eta_errors"].get("40 NM") or {}).get("flow_median_s"), "{:+.0f}"),
            _fmt((f["eta_errors"].get("20 min") or {}).get("aman_s"), "{:+.0f}"),
            _fmt((f["eta_errors"].get("20 min") or {}).get("flow_median_s"), "{:+.0f}"),
        ]
        for f in r["flights"]
    ]
    thr = r["throughput"]
    hours = sorted({h for g in (thr["actual"], thr["planned"]) for rw in g.values() for h in rw})
    rws = sorted(set(thr["actual"]) | set(thr["planned"]))
    thr_rows = [
        [
            h[11:16],
            *[
                f"{thr['actual'].get(w, {}).get(h, 0)} / {thr['planned'].get(w, {}).get(h, 0)}"
                for w in rws
            ],
        ]
        for h in hours
    ]

    def cls(v: int) -> str:
        return "ok" if v == 0 else "bad"

    parts = [
        f"<h1>AMAN replay: {html.escape(r['airport'])}, {html.escape(r['source'])}</h1>",
        f"<p>{r['n_flights']} flights, {r['n_batches']} surveillance batches every "
        f"{r['period_s']:.0f} s of replay time at {r['speed']:.0f}× "
        f"(budget {1000 * comp['budget_s']:.0f} ms per batch). Path libraries learnt by "
        f"two-fold time-blocked cross-fitting (cut at "
        f"{from_posix(r['cross_fitting']['cut']).strftime('%Y-%m-%d %H:%M')} UTC"
        f"{', an idle gap' if r['cross_fitting']['idle_gap'] else ''}): every flight is predicted "
        f"with the library learnt from the other fold. Threshold times: "
        f"{html.escape(r['threshold_time']['method'])}; "
        f"{r['threshold_time']['extrapolated_flights']} flights extrapolated (median "
        f"{_fmt(r['threshold_time']['extrapolated_nm_median'], '{:.1f}')} NM; slowing evenly "
        f"to 140 kt on that stretch instead would make them "
        f"{_fmt(r['threshold_time'].get('decelerating_to_140kt_later_median_s'), '{:.0f}')} s "
        f"later, median: the actual times, hence the biases, carry that uncertainty).</p>",
        "<h2>Invariants</h2>",
        f"<p>STA changes after freeze: <span class='{cls(inv['changes_after_freeze'])}'>"
        f"{inv['changes_after_freeze']}</span>; separation violations in issued STAs (runway + "
        f"gate, {r['separation']['versions_checked']} versions): <span class="
        f"'{cls(inv['separation_violations'])}'>{inv['separation_violations']}</span>; after a "
        f"server SIGKILL: flights lost {inv['resume_lost_flights']}, frozen STAs moved "
        f"{inv['resume_frozen_moved']} ({len(r['resume'])} restarts).</p>",
        "<h2>ETA error against the actual threshold time</h2>",
        "<p>error = predicted − actual [s]; AMAN: the schedule's runway ETA; flow median: the "
        "matched path's members' median time to go from the flight's distance (match "
        "<code>nominal_time_to_go_s</code>), fed the same positions.</p>",
        _table(header, eta_table_rows(eta, labels)),
        f"<img src='data:image/png;base64,{figs['eta_error']}' alt='ETA error against horizon'>",
        "<h2>STA stability</h2>",
        f"<p>{r['sta_stability']['n_changes']} STA changes "
        f"({r['sta_stability']['changes_per_flight_mean']:.1f} per flight; median |change| "
        f"{_fmt(r['sta_stability']['median_abs_change_s'], '{:.0f}')} s, P90 "
        f"{_fmt(r['sta_stability']['p90_abs_change_s'], '{:.0f}')} s).</p>",
        f"<img src='data:image/png;base64,{figs['sta_changes']}' alt='STA changes'>",
        "<h2>Sequence and delay</h2>",
        _table(
            [
                "flights",
                "Kendall tau",
                "p-value",
                "swapped pairs",
                "mean delay asked [s]",
                "mean extra TMA time [s]",
                "median asked − extra [s]",
                "Spearman rho",
            ],
            [
                [
                    seq["n"],
                    _fmt(seq["tau"], "{:.3f}"),
                    _fmt(seq["p_value"], "{:.1e}"),
                    seq["swaps"],
                    _fmt(delay["mean_asked"], "{:.0f}"),
                    _fmt(delay["mean_extra"], "{:.0f}"),
                    _fmt(delay["median_difference"], "{:+.0f}"),
                    _fmt(delay["spearman_rho"], "{:.2f}"),
                ]
            ],
        ),
        "<p>Planned order: each flight's STA when it froze (else its last). Extra TMA time: "
        "transit from the TMA radius to the threshold minus the 20th percentile of its entry "
        "sector's transits (EUROCONTROL ASMA style).</p>",
        "<h2>Throughput per runway and hour (actual / planned)</h2>",
        _table(["hour UTC", *rws], thr_rows),
        "<h2>Compute</h2>",
        _table(
            [
                "batches",
                "p50 [ms]",
                "p99 [ms]",
                "max [ms]",
                "late batches",
                "reports",
                "server RSS max [MB]",
            ],
            [
                [
                    comp["batch"]["n"],
                    _fmt(1000 * (comp["batch"]["p50"] or math.nan), "{:.0f}"),
                    _fmt(1000 * (comp["batch"]["p99"] or math.nan), "{:.0f}"),
                    _fmt(1000 * (comp["batch"]["max"] or math.nan), "{:.0f}"),
                    comp["batch"]["late"],
                    comp["reports"],
                    _fmt(comp["rss_mb_max"], "{:.0f}"),
                ]
            ],
        ),
        *_phases(comp),
        "<h2>Time–distance diagram</h2>",
        f"<img src='data:image/png;base64,{figs['time_distance']}' alt='time-distance diagram'>",
        "<h2>Flights</h2>",
        _table(
            [
                "callsign",
                "fold",
                "runway",
                "landed",
                "extrap. [NM]",
                "STA changes",
                "max |Δ| [s]",
                "after freeze",
                "delay asked [s]",
                "extra TMA [s]",
                "err 40 NM",
                "flow 40 NM",
                "err 20 min",
                "flow 20 min",
            ],
            flight_rows,
        ),
    ]
    title = f"AMAN replay {html.escape(r['airport'])}"
    page = (
        f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>{title}</title>"
        f"<style>{_CSS}</style></head><body>{''.join(parts)}</body></html>"
    )
    html_path.parent.mkdir(parents=True, exist_ok=True)
    html_path.write_text(page, encoding="utf-8")
    json_path = html_path.with_suffix(".json")
    json_path.write_text(json.dumps(_clean(r), indent=1), encoding="utf-8")
    return json_path


def _clean(v: Any) -> Any:
    """NaN/inf as null, numpy scalars as Python numbers (strict JSON)."""
    if isinstance(v, dict):
        return {str(k): _clean(x) for k, x in v.items()}
    if isinstance(v, list | tuple):
        return [_clean(x) for x in v]
    if isinstance(v, np.generic):
        v = v.item()
    if isinstance(v, float) and not math.isfinite(v):
        return None
    return v


def _phases(comp: Mapping[str, Any]) -> list[str]:
    """Where the batches' time went on the service (its Server-Timing) and why the late ones
    were late; nothing for a recording without them."""
    phases = comp.get("phases") or {}
    if not phases:
        return []
    rows = [
        [
            name,
            t["n"],
            _fmt(t["p50_ms"], "{:.1f}"),
            _fmt(t["p99_ms"], "{:.1f}"),
            _fmt(t["max_ms"], "{:.1f}"),
            _fmt(t.get("cpu_p50_ms"), "{:.1f}"),
            _fmt(t.get("rq_p99_ms"), "{:.1f}"),
            _fmt(t.get("blocked_p99_ms"), "{:.1f}"),
        ]
        for name, t in phases.items()
    ]
    causes = ", ".join(f"{k} {v}" for k, v in (comp.get("late_causes") or {}).items()) or "none"
    return [
        "<h3>Per batch on the service (Server-Timing)</h3>",
        _table(
            [
                "phase",
                "batches",
                "p50 [ms]",
                "p99 [ms]",
                "max [ms]",
                "CPU p50 [ms]",
                "run-queue p99 [ms]",
                "blocked p99 [ms]",
            ],
            rows,
        ),
        "<p>app: the request in the service; update: its write path, whose phases follow. "
        "Run-queue: runnable, waiting for a core (other processes); blocked: neither (the "
        "disk, a lock). Late batches by the part that alone made them late: "
        f"{html.escape(causes)}.</p>",
        *_disk(comp),
    ]


def _disk(comp: Mapping[str, Any]) -> list[str]:
    """The disk probe's line (replay/disk_probe.py), when the replay ran one."""
    d = comp.get("disk_probe")
    if not d or not d.get("n"):
        return []
    return [
        f"<p>The disk, timed apart from the service (a 4 KiB synced overwrite every "
        f"{1000 * disk_probe.INTERVAL_S:.0f} ms on the same filesystem): {d['n']} syncs, p50 "
        f"{_fmt(d['p50_ms'], '{:.1f}')} ms, p99 {_fmt(d['p99_ms'], '{:.1f}')} ms, max "
        f"{_fmt(d['max_ms'], '{:.1f}')} ms; {d['stalls']} stalled over "
        f"{1000 * disk_probe.STALL_S:.0f} ms, {d['over_budget']} over the batch budget on "
        f"their own. Late batches during a stall of the probe: "
        f"{comp.get('late_with_disk_stall', 0)}.</p>"
    ]
