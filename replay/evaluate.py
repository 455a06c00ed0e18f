"""From a replay's recording to its figures (a JSON-ready dict), with :mod:`replay.metrics`.

Which answer is scored at a horizon: the schedule read after the first scan at which the
flight was inside the horizon (distance flown to the threshold, or time to its actual
threshold time), having been seen outside it before; the flow-median predictor is fed the
points reported up to that same scan.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
import pandas as pd

from planner.scheduling.separation import SeparationRules, runway_separation, wake_category
from planner.units import KT, NM
from replay import disk_probe
from replay.feed import ReplayFlight
from replay.metrics import (
    DISTANCE_HORIZONS,
    TIME_HORIZONS,
    batch_timing,
    delay_comparison,
    error_stats,
    first_inside,
    hourly_counts,
    late_causes,
    order_agreement,
    phase_timing,
    separation_violations,
    sta_changes,
)
from replay.recording import Recording
from replay.truth import distance_to_go, extra_tma_time, tma_transit

GATE_GS_DEFAULT = 180.0 * KT  # the service's default gate ground speed off a library path


def horizon_label(h: float, kind: str) -> str:
    """``40 NM`` / ``20 min``."""
    return f"{h / NM:.0f} NM" if kind == "distance" else f"{h / 60:.0f} min"


def _flight_scans(rec: Recording, f: ReplayFlight) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The flight's scan times, truth distance to go and time to go at them."""
    rep = rec.reported.get(f.id, [])
    if not rep:
        z = np.zeros(0)
        return z, z, z
    t = np.array([r[0] for r in rep], dtype=np.float64)
    p = np.array([r[1] for r in rep], dtype=np.intp)
    landing = rec.landings[f.id]
    dtg = distance_to_go(f, landing, rec.runways[landing.runway])[p]
    return t, dtg, landing.time - t


def horizon_scans(rec: Recording) -> dict[str, list[float]]:
    """Per flight, the scan times at which it is scored (one per horizon it was seen at)."""
    out: dict[str, list[float]] = {}
    for f in rec.flights:
        t, dtg, ttg = _flight_scans(rec, f)
        for hs, v in ((DISTANCE_HORIZONS, dtg), (TIME_HORIZONS, ttg)):
            for h in hs:
                i = first_inside(v, h)
                if i is not None:
                    out.setdefault(f.id, []).append(float(t[i]))
    return out


def _answers(rec: Recording) -> pd.DataFrame:
    cols = [
        "window",
        "window_path_id",
        "t",
        "callsign",
        "runway",
        "eta",
        "lo",
        "hi",
        "sta",
        "sta_gate",
        "frozen",
        "delay",
        "path_id",
        "version",
    ]
    return pd.DataFrame(rec.answers, columns=cols)


def _flight_answers(ans: pd.DataFrame, f: ReplayFlight, landed: float) -> pd.DataFrame:
    sel = (
        (ans["callsign"] == f.callsign) & (ans["t"] >= f.time[0] - 1) & (ans["t"] <= landed + 1800)
    )
    out: pd.DataFrame = ans[sel].sort_values("t", kind="stable")
    return out


def _at(fa: pd.DataFrame, t: float) -> pd.Series | None:
    """The flight's latest answer read at or before scan ``t``."""
    a = fa[fa["t"] <= t + 1e-6]
    return None if a.empty else a.iloc[-1]


def _eta_tables(
    rec: Recording, ans: pd.DataFrame
) -> tuple[dict[str, Any], dict[str, dict[str, Any]]]:
    """ETA error statistics per horizon (AMAN and flow median) and per-flight errors."""
    flow = pd.DataFrame(rec.flow_median, columns=["flight_id", "t", "eta", "path_id"])
    errors: dict[str, dict[str, list[float]]] = {}
    per_flight: dict[str, dict[str, Any]] = {}
    for f in rec.flights:
        landing = rec.landings[f.id]
        fa = _flight_answers(ans, f, landing.time)
        t, dtg, ttg = _flight_scans(rec, f)
        row: dict[str, Any] = {}
        for kind, hs, v in (("distance", DISTANCE_HORIZONS, dtg), ("time", TIME_HORIZONS, ttg)):
            for h in hs:
                i = first_inside(v, h)
                if i is None:
                    continue
                label = horizon_label(h, kind)
                e = errors.setdefault(
                    label, {k: [] for k in ("aman", "lo", "hi", "flow", "missing")}
                )
                a = _at(fa, float(t[i]))
                fm = flow[(flow["flight_id"] == f.id) & (np.abs(flow["t"] - t[i]) < 1e-6)]
                if a is None or not math.isfinite(float(a["eta"])):
                    e["missing"].append(1.0)
                    continue
                err = float(a["eta"]) - landing.time
                e["aman"].append(err)
                e["lo"].append(float(a["lo"]) - landing.time)
                e["hi"].append(float(a["hi"]) - landing.time)
                fe = float(fm["eta"].iloc[0]) - landing.time if len(fm) else float("nan")
                e["flow"].append(fe)
                row[label] = {"aman_s": err, "flow_median_s": _nan_none(fe)}
        per_flight[f.id] = row
    table: dict[str, Any] = {}
    for kind, hs in (("distance", DISTANCE_HORIZONS), ("time", TIME_HORIZONS)):
        for h in hs:
            label = horizon_label(h, kind)
            if label not in errors:
                table[label] = {
                    "n_seen": 0,
                    "aman": error_stats(np.zeros(0)).to_dict(),
                    "flow_median": error_stats(np.zeros(0)).to_dict(),
                }
                continue
            e = errors[label]
            aman = error_stats(np.array(e["aman"]), np.array(e["lo"]), np.array(e["hi"]))
            flow_s = error_stats(np.array(e["flow"]))
            table[label] = {
                "n_seen": len(e["aman"]) + len(e["missing"]),
                "n_missing": len(e["missing"]),
                "aman": aman.to_dict(),
                "flow_median": flow_s.to_dict(),
                "aman_errors_s": e["aman"],
                "flow_median_errors_s": [x for x in e["flow"] if math.isfinite(x)],
            }
    return table, per_flight


def _nan_none(x: float) -> float | None:
    return x if math.isfinite(x) else None


def _stability(
    rec: Recording, ans: pd.DataFrame
) -> tuple[dict[str, Any], dict[str, dict[str, Any]]]:
    per: dict[str, dict[str, Any]] = {}
    sizes: list[float] = []
    after = 0
    changes_rows: list[dict[str, Any]] = []
    for f in rec.flights:
        landing = rec.landings[f.id]
        fa = _flight_answers(ans, f, landing.time)
        if fa.empty:
            per[f.id] = {"answers": 0}
            continue
        ch = sta_changes(fa["t"].to_numpy(), fa["sta"].to_numpy(), fa["frozen"].tolist())
        fz = fa[fa["frozen"]]
        commit = fz.iloc[0] if len(fz) else fa.iloc[-1]
        n_after = sum(c.after_freeze for c in ch)
        after += n_after
        sizes += [c.delta for c in ch]
        changes_rows += [
            {
                "flight_id": f.id,
                "t": c.t,
                "delta_s": c.delta,
                "time_to_landing_s": landing.time - c.t,
                "after_freeze": c.after_freeze,
            }
            for c in ch
        ]
        per[f.id] = {
            "answers": len(fa),
            "sta_changes": len(ch),
            "max_abs_change_s": max((abs(c.delta) for c in ch), default=0.0),
            "changes_after_freeze": n_after,
            "frozen": bool(len(fz)),
            "sta_s": float(commit["sta"]),
            "delay_asked_s": float(commit["delay"]),
            "runway_planned": commit["runway"],
        }
    a = np.abs(np.array(sizes)) if sizes else np.zeros(0)
    summary = {
        "n_changes": len(sizes),
        "changes_per_flight_mean": len(sizes) / max(len(rec.flights), 1),
        "median_abs_change_s": float(np.median(a)) if a.size else None,
        "p90_abs_change_s": float(np.percentile(a, 90)) if a.size else None,
        "max_abs_change_s": float(a.max()) if a.size else None,
        "changes_after_freeze": after,
        "changes": changes_rows,
    }
    return summary, per


def _gate_gs(rec: Recording, source: Any, path_id: Any, t: float) -> float:
    """The gate ground speed [m/s] the service spaces a flight's gate time with: its library
    path's gate speed for a planner window, the 180 kt default for the others (a window from
    surveillance or from the flight record)."""
    if source != "planner":
        return GATE_GS_DEFAULT
    lib = rec.libraries.get(int(t >= rec.folds.cut))
    paths = rec.library_paths.get(lib or "", {}).get("paths", [])
    p = next((p for p in paths if p["id"] == path_id), None)
    if p is None or not p.get("waypoints"):
        return GATE_GS_DEFAULT
    return float(p["waypoints"][-1]["groundspeed_kt"]["median"]) * KT


def _separation(
    rec: Recording, ans: pd.DataFrame, separation: str, gate_spacing: float
) -> dict[str, Any]:
    """Every issued version checked pairwise at the runway (wake minima at the category's
    approach speed, as the service schedules them) and at the gate (spacing over the
    follower's gate ground speed)."""
    rules = SeparationRules(separation)
    cat = wake_category(rec.setup.get("aircraft_type", "A320"), separation)
    runway_v: list[dict[str, Any]] = []
    gate_v: list[dict[str, Any]] = []
    n_versions = 0
    for t_key, g in ans.groupby("t", sort=True):
        t = float(t_key)  # type: ignore[arg-type]
        n_versions += 1
        ids = g["callsign"].tolist()
        n = len(ids)
        if n < 2:
            continue
        cats = [cat] * n
        gs = [rules.approach_speed(c) for c in cats]
        req = runway_separation(cats, rules, gs)
        for v in separation_violations(
            ids, g["sta"].to_numpy(), g["runway"].astype(str).tolist(), req
        ):
            runway_v.append({"t": float(t), **v.__dict__})
        ggs = np.array(
            [
                _gate_gs(rec, w, p, float(t))
                for w, p in zip(g["window"], g["window_path_id"], strict=True)
            ]
        )
        greq = np.broadcast_to(gate_spacing / ggs[None, :], (n, n))
        for v in separation_violations(
            ids, g["sta_gate"].to_numpy(), g["runway"].astype(str).tolist(), greq
        ):
            gate_v.append({"t": float(t), **v.__dict__})
    return {
        "versions_checked": n_versions,
        "runway_violations": len(runway_v),
        "gate_violations": len(gate_v),
        "examples": (runway_v + gate_v)[:20],
        "wake_category_assumed": cat,
    }


def evaluate(rec: Recording, config: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """Every figure of the replay (JSON-ready). ``config``: the airport configuration used
    (separation scheme, gate spacing)."""
    cfg = dict(config or {})
    ans = _answers(rec)
    eta, eta_per_flight = _eta_tables(rec, ans)
    stab, stab_per_flight = _stability(rec, ans)
    sep = _separation(
        rec, ans, str(cfg.get("separation", "icao")), float(cfg.get("gate_spacing_nm", 5.0)) * NM
    )
    actual = {f.id: rec.landings[f.id].time for f in rec.flights}
    planned_ids = [fid for fid in actual if "sta_s" in stab_per_flight.get(fid, {})]
    order = order_agreement(
        np.array([stab_per_flight[i]["sta_s"] for i in planned_ids]),
        np.array([actual[i] for i in planned_ids]),
    )
    transits = [
        tr
        for f in rec.flights
        if (
            tr := tma_transit(
                f,
                rec.landings[f.id],
                rec.runways[rec.landings[f.id].runway],
                rec.setup.get("tma_radius", 30 * NM),
            )
        )
        is not None
    ]
    extra = extra_tma_time(transits)
    asked = {i: stab_per_flight[i]["delay_asked_s"] for i in planned_ids}
    delay = delay_comparison(asked, extra)
    b = pd.DataFrame(rec.batches)
    # A batch keeps up when the service answered it before the next one was due: its
    # request time within one scan period of replay time (a live feed sends the next batch
    # then, however long the replay's own schedule reads took).
    elapsed = b["elapsed"].to_numpy() if len(b) else np.zeros(0)
    timing = batch_timing(elapsed, elapsed, np.full(elapsed.size, rec.period / rec.speed))
    rss = b["rss"].dropna().to_numpy(dtype=float) if len(b) and "rss" in b else np.zeros(0)
    servers = [x.get("server") or {} for x in rec.batches]
    flights = []
    for f in rec.flights:
        ld = rec.landings[f.id]
        flights.append(
            {
                "flight_id": f.id,
                "callsign": f.callsign,
                "fold": "AB"[int(ld.time >= rec.folds.cut)],
                "runway": ld.runway,
                "first_seen": float(f.time[0]),
                "landed": ld.time,
                "extrapolated_nm": ld.extrapolated / NM,
                "extra_tma_s": extra.get(f.id),
                **stab_per_flight.get(f.id, {}),
                "eta_errors": eta_per_flight.get(f.id, {}),
            }
        )
    invariants = {
        "changes_after_freeze": stab["changes_after_freeze"],
        "separation_violations": sep["runway_violations"] + sep["gate_violations"],
        "resume_lost_flights": sum(len(r["lost"]) for r in rec.resume),
        "resume_frozen_moved": sum(len(r["frozen_moved"]) for r in rec.resume),
    }
    invariants["hold"] = all(v == 0 for v in invariants.values())
    ext = np.array([rec.landings[f.id].extrapolated for f in rec.flights]) / NM
    slower = _deceleration_shift(rec)
    return {
        "airport": rec.airport,
        "source": rec.source,
        "setup": rec.setup,
        "cross_fitting": {
            "cut": rec.folds.cut,
            "idle_gap": rec.folds.idle,
            "libraries": {"AB"[k]: v for k, v in rec.libraries.items()},
        },
        "n_flights": len(rec.flights),
        "n_batches": len(rec.batches),
        "speed": rec.speed,
        "period_s": rec.period,
        "freeze_horizon_s": cfg.get("freeze_horizon_s"),
        "threshold_time": {
            "extrapolated_flights": int(np.sum(ext > 0)),
            "extrapolated_nm_median": float(np.median(ext)) if ext.size else None,
            "extrapolated_nm_max": float(ext.max()) if ext.size else None,
            "method": "interpolated at the threshold where the track crosses it; else from the "
            "last point along the centreline at the median ground speed of the last 30 s",
            # how much later the extrapolated times would be if the aircraft slowed evenly to
            # a 140 kt final approach speed instead (the extrapolation's likely early bias)
            "decelerating_to_140kt_later_median_s": slower,
        },
        "eta": eta,
        "sta_stability": stab,
        "separation": sep,
        "sequence": order.__dict__,
        "delay": {k: v for k, v in delay.__dict__.items() if k != "per_flight"},
        "throughput": {
            "actual": _hours(
                hourly_counts(
                    np.array(list(actual.values())), [rec.landings[i].runway for i in actual]
                )
            ),
            "planned": _hours(
                hourly_counts(
                    np.array([stab_per_flight[i]["sta_s"] for i in planned_ids]),
                    [str(stab_per_flight[i]["runway_planned"]) for i in planned_ids],
                )
            ),
        },
        "compute": {
            "batch": timing.to_dict(),
            "budget_s": rec.period / rec.speed,
            "rss_mb_max": float(rss.max() / 2**20) if rss.size else None,
            "rss_mb_median": float(np.median(rss) / 2**20) if rss.size else None,
            "reports": int(b["n_reports"].sum()) if len(b) else 0,
            "schedule_read_p50_s": float(np.median(b["read_s"])) if len(b) else None,
            "driver_lag_max_s": float(b["lag"].max()) if len(b) else None,
            # where the service says each batch's time went (its Server-Timing, app/timing.py)
            "phases": phase_timing(servers),
            "late_causes": late_causes(elapsed, servers, rec.period / rec.speed),
            **_disk(rec, b, elapsed),
        },
        "resume": rec.resume,
        "invariants": invariants,
        "flights": flights,
    }


def _deceleration_shift(rec: Recording, final_speed: float = 140.0 * KT) -> float | None:
    """Median of how much later [s] each extrapolated threshold time would be with an even
    deceleration from the last ground speed to ``final_speed`` [m/s] over the extrapolated
    stretch (mean speed = the average of the two) than at the last ground speed."""
    from replay.truth import last_groundspeed

    shifts = []
    for f in rec.flights:
        ld = rec.landings[f.id]
        gs = last_groundspeed(f)
        if ld.extrapolated > 0 and gs > final_speed:
            shifts.append(ld.extrapolated / (0.5 * (gs + final_speed)) - ld.extrapolated / gs)
    return float(np.median(shifts)) if shifts else None


def _disk(rec: Recording, b: pd.DataFrame, elapsed: np.ndarray[Any, Any]) -> dict[str, Any]:
    """The disk probe's syncs while streaming, and the late batches during which one of them
    stalled (replay/disk_probe.py); nothing without a probe (a replay of a server it did not
    start, or a recording made before the probe)."""
    disk = getattr(rec, "disk", None) or {}
    if not disk or "sent" not in b:
        return {}
    budget = rec.period / rec.speed
    stalled = disk_probe.stalled_batches(disk, b["sent"].tolist(), elapsed.tolist(), budget)
    return {"disk_probe": disk_probe.summary(disk, budget), "late_with_disk_stall": len(stalled)}


def _hours(counts: dict[str, dict[int, int]]) -> dict[str, dict[str, int]]:
    from planner.units import from_posix

    return {
        g: {from_posix(float(h)).strftime("%Y-%m-%dT%H:00Z"): n for h, n in r.items()}
        for g, r in counts.items()
    }


def time_distance_tracks(rec: Recording, results: Mapping[str, Any]) -> list[dict[str, Any]]:
    """Per flight: its day (0 = the first), hours of that day, distance to go [m], its
    landing and its STA at freeze (hours of that day)."""
    if not rec.flights:
        return []
    day0 = math.floor(min(float(f.time[0]) for f in rec.flights) / 86400.0) * 86400.0
    sta = {f["flight_id"]: f.get("sta_s") for f in results.get("flights", [])}
    out = []
    for f in rec.flights:
        ld = rec.landings[f.id]
        dtg = distance_to_go(f, ld, rec.runways[ld.runway])
        s = sta.get(f.id)
        day = math.floor((float(f.time[0]) - day0) / 86400.0)
        ref = day0 + 86400.0 * day
        out.append(
            {
                "day": day,
                "hours": ((f.time - ref) / 3600.0).tolist(),
                "dtg": dtg.tolist(),
                "landed_hours": (ld.time - ref) / 3600.0,
                "sta_hours": None if s is None else (float(s) - ref) / 3600.0,
            }
        )
    return out
