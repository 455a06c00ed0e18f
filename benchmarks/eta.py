"""Time-to-go evaluation (issue 12, acceptances 3 and 4): the learnt quantile model against the
flow-median predictor and today's conditioned nominal, per horizon, on ESGG (development) and
EIDW (held out: reported, never tuned to).

Protocol: :mod:`radar_analysis.evaluate` (flights grouped in 5 folds of consecutive landing
times; each fold predicted by a library learnt from the others; horizons 100/60/40/20 NM from
the landing threshold where the tracks reach; errors = predicted - actual time to the track's
end [s]). Data sets (tests/data/tracks, PROVENANCE.md):

- ``ESGG-day``: the 90 arrivals of 2019-04-10 (cut on final, ~11 NM out), without and with the
  day's ERA5 wind (tests/data/weather/esgg_weather_190410.nc) for the headwind feature;
- ``ESGG-osn``: the 36 OpenSky arrivals of two runway-03 route clusters over 23 days of April
  2019, to the runway;
- ``EIDW``: the 22 point-merge arrivals of a July 2022 week that land without a go-around
  (held out).

Then learning curves at 40 and 20 NM (learnt, nominal and flow median, training on a quarter,
half, three quarters and all of each training set, three random draws per share pooled) rather
than a tuned number, and the acceptance-4 targets at 40 NM
(median |error| <= 0.7x and rms <= 0.8x the flow median's, 80 % coverage in 72..88 %).
``--quick`` runs ESGG-day and EIDW with 3 folds, no wind, no curves.
"""

from __future__ import annotations

import argparse
import sys
import time
from dataclasses import replace
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parents[1]))

import pandas as pd

from planner.wind import WindProvider
from radar_analysis.build import BuildParams
from radar_analysis.evaluate import HORIZONS_NM, Dataset, arrivals, evaluate, table
from radar_analysis.io import TrackTable, read_tracks
from radar_analysis.presets import PRESETS

ROOT = Path(__file__).parents[1]
DATA = ROOT / "tests" / "data" / "tracks"
WEATHER = ROOT / "tests" / "data" / "weather" / "esgg_weather_190410.nc"
PARAMS = BuildParams(snap_to_fixes=False)


def _osn() -> TrackTable:
    a = read_tracks(
        DATA / "osn_ESGG_states_TMA_rwy03_2019_04_cluster5_no_outliers.csv.gz", PRESETS["osn"]
    )
    b = read_tracks(DATA / "osn_ESGG_states_TMA_rwy03_2019_04_cluster4.csv.gz", PRESETS["osn"])
    return replace(a, frame=pd.concat([a.frame, b.frame], ignore_index=True))


def _print_table(name: str, preds: list, horizons: tuple[float, ...]) -> dict[float, dict]:  # type: ignore[type-arg]
    print(f"\n## {name}")
    print(
        "| horizon | predictor | n | median abs [s] | rms [s] | bias [s] | P90 abs [s] | "
        "80% coverage |"
    )
    print("|---|---|---|---|---|---|---|---|")
    out = {}
    for h in horizons:
        t = table(preds, h)
        out[h] = t
        for k, s in t.items():
            if s.n == 0:
                continue
            cov = f"{100 * s.coverage:.0f} %" if s.coverage == s.coverage else "-"
            print(
                f"| {h:.0f} NM | {k} | {s.n} | {s.median_abs:.1f} | {s.rms:.1f} | {s.bias:+.1f} | "
                f"{s.p90_abs:.1f} | {cov} |"
            )
        if t["flow_median"].n == 0:
            print(f"| {h:.0f} NM | - | 0 | (no track reaches it) | | | | |")
    return out


def _targets(name: str, t40: dict) -> None:  # type: ignore[type-arg]
    fm, le = t40["flow_median"], t40["learnt"]
    if fm.n == 0:
        print(f"eta_{name}_targets_40nm: no flight reaches 40 NM")
        return
    r_med = le.median_abs / fm.median_abs
    r_rms = le.rms / fm.rms
    ok_med, ok_rms = r_med <= 0.7, r_rms <= 0.8
    ok_cov = 0.72 <= le.coverage <= 0.88
    print(
        f"eta_{name}_40nm_median_abs_ratio: {r_med:.2f} (target <= 0.70: "
        f"{'met' if ok_med else 'NOT met'})"
    )
    print(
        f"eta_{name}_40nm_rms_ratio: {r_rms:.2f} (target <= 0.80: {'met' if ok_rms else 'NOT met'})"
    )
    print(
        f"eta_{name}_40nm_coverage: {100 * le.coverage:.0f} % (target 72..88 %: "
        f"{'met' if ok_cov else 'NOT met'})"
    )


CURVE_SHARES: tuple[float, ...] = (0.25, 0.5, 0.75, 1.0)
CURVE_SEEDS: tuple[int, ...] = (0, 1, 2)


def _curve(name: str, data: Dataset, k: int, wind: WindProvider | None, full: list) -> None:  # type: ignore[type-arg]
    """Learning curves: each fold's training set cut to a random share (three draws per share
    below 1, their predictions pooled), the same test flights predicted."""
    n = len(data.prepared)
    by_share = {}
    for share in CURVE_SHARES:
        if share < 1.0:
            preds = [
                p
                for seed in CURVE_SEEDS
                for p in evaluate(
                    data, PARAMS, (40.0, 20.0), k=k, wind=wind, train_share=share, seed=seed
                )
            ]
        else:
            preds = full
        by_share[share] = preds
    for h in (40.0, 20.0):
        print(f"\n### learning curve at {h:.0f} NM, {name} (median abs / rms [s])")
        print(
            "| training share | n train flights | n test | learnt | nominal | flow median | "
            "learnt 80% coverage |"
        )
        print("|---|---|---|---|---|---|---|")
        for share, preds in by_share.items():
            t = table(preds, h)
            fm, nom, le = t["flow_median"], t["nominal"], t["learnt"]
            draws = len(CURVE_SEEDS) if share < 1.0 else 1
            print(
                f"| {share:.2f} | ~{round(share * n * (k - 1) / k)} | {le.n // draws} x {draws} | "
                f"{le.median_abs:.1f} / {le.rms:.1f} | {nom.median_abs:.1f} / {nom.rms:.1f} | "
                f"{fm.median_abs:.1f} / {fm.rms:.1f} | {100 * le.coverage:.0f} % |"
            )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="ESGG-day and EIDW, 3 folds, no curves")
    ap.add_argument(
        "--only",
        choices=("ESGG-day", "ESGG-day+wind", "ESGG-osn", "EIDW"),
        help="run one data set only (its table and targets; with ESGG-day or EIDW its curves)",
    )
    args = ap.parse_args()
    k = 3 if args.quick else 5
    t0 = time.perf_counter()
    sets: list[tuple[str, TrackTable, str, bool]] = [
        (
            "ESGG-day",
            read_tracks(DATA / "ESGG_190410_actual_trajectories_with_IDs.csv", PRESETS["esgg"]),
            "ESGG",
            False,
        ),
    ]
    if not args.quick:
        sets.append(("ESGG-day+wind", sets[0][1], "ESGG", True))
        sets.append(("ESGG-osn", _osn(), "ESGG", False))
    sets.append(
        (
            "EIDW",
            read_tracks(DATA / "EIDW_PM_WEST_dataset_week2.csv.gz", PRESETS["eidw"]),
            "EIDW",
            False,
        )
    )
    if args.only:
        sets = [s for s in sets if s[0] == args.only]
    wind_field: WindProvider | None = None
    for name, tab, icao, with_wind in sets:
        data = arrivals(tab, icao, PARAMS)
        wind = None
        if with_wind:
            if wind_field is None:
                from weather.load import load

                wind_field = load(str(WEATHER))
            wind = wind_field
        preds = evaluate(data, PARAMS, HORIZONS_NM, k=k, wind=wind)
        print(f"\neta_{name}_n_arrivals: {len(data.prepared)}")
        res = _print_table(
            f"{name} ({k} time-ordered folds{', ERA5 headwind' if with_wind else ''})",
            preds,
            HORIZONS_NM,
        )
        _targets(name, res[40.0])
        if not args.quick and name in ("ESGG-day", "EIDW"):
            _curve(name, data, k, wind, preds)
    print(f"\neta_wall: {time.perf_counter() - t0:.1f} s (shared 2-core machine)")


if __name__ == "__main__":
    main()
