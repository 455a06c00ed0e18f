"""Many arrivals built from the real ones, for the clustering-at-scale tests and benchmark.

The base is the 90 real ESGG arrivals of 2019-04-10 (tests/data/tracks/, provenance in
tests/data/PROVENANCE.md; all land on runway 03), read with the ``esgg`` preset, selected and
resampled to L points by the library's own pipeline (:func:`real_arrivals`). Each copy
(:func:`perturbed_copies`) is one base arrival, drawn uniformly, with:

- a time shift: a whole number of days in 0..364 plus U(-1 h, +1 h);
- a speed scale s ~ U(0.95, 1.05): ground speeds times s, times since the track's first point
  divided by s;
- a lateral offset perpendicular to the track, N(0, 400 m) at the entry tapering linearly to 0
  at the last point (the flows converge on the final), plus smooth noise (a random walk of
  20 m steps, mean removed);
- altitude noise: a random walk of 5 m steps;
- the path length recomputed from the perturbed positions.

The copies keep their base's flow, so an exact clustering of the copies has a known answer up
to the real day's own ambiguities.
"""

from __future__ import annotations

from dataclasses import replace
from functools import cache
from pathlib import Path

import numpy as np

from radar_analysis.build import BuildParams
from radar_analysis.io import read_tracks
from radar_analysis.landing import select_arrivals
from radar_analysis.prepare import PreparedTracks, arc_length, prepare_tracks
from radar_analysis.presets import PRESETS
from radar_analysis.segment import airport_position, segment_flights

DATA = Path(__file__).parents[1] / "data" / "tracks"
SOURCE = DATA / "ESGG_190410_actual_trajectories_with_IDs.csv"
DAY = 86_400.0
LATERAL = 400.0  # [m] at the entry
WALK = 20.0  # [m] per resampled point


@cache
def real_arrivals(n_points: int = 100) -> PreparedTracks:
    """The real ESGG arrivals of 2019-04-10, prepared as a library build prepares them."""
    p = BuildParams()
    table = read_tracks(SOURCE, PRESETS["esgg"])
    airport = airport_position("ESGG")
    segments = segment_flights(table, p.max_gap, p.min_points)
    end = "final" if table.track_end == "final" else "runway"
    landing = replace(p.landing, track_end=end)  # as build_path_library does
    sel = select_arrivals(segments, airport, p.radius, landing, p.min_points)
    return prepare_tracks(list(sel.arrivals), airport, n_points)


def perturbed_copies(base: PreparedTracks, n: int, seed: int) -> tuple[PreparedTracks, np.ndarray]:
    """``n`` perturbed copies of ``base`` (module doc) and the base index of each."""
    rng = np.random.default_rng(seed)
    src = rng.integers(0, len(base), size=n)
    f = base.features[src].copy()
    length = f.shape[1]
    # Unit normals of the track direction at every point (central differences).
    d = np.gradient(f[:, :, :2], axis=1)
    norm = np.maximum(np.hypot(d[..., 0], d[..., 1]), 1e-9)
    nx, ny = d[..., 1] / norm, -d[..., 0] / norm
    taper = np.linspace(1.0, 0.0, length)[None, :]
    walk = np.cumsum(rng.normal(scale=WALK, size=(n, length)), axis=1)
    walk -= walk.mean(axis=1, keepdims=True)
    lateral = rng.normal(scale=LATERAL, size=(n, 1)) * taper + walk * taper
    f[:, :, 0] += lateral * nx
    f[:, :, 1] += lateral * ny
    f[:, :, 2] += np.cumsum(rng.normal(scale=5.0, size=(n, length)), axis=1)
    scale = rng.uniform(0.95, 1.05, size=(n, 1))
    t = base.time[src]
    shift = rng.integers(0, 365, size=(n, 1)) * DAY + rng.uniform(-3600.0, 3600.0, size=(n, 1))
    time = t[:, :1] + (t - t[:, :1]) / scale + shift
    lengths = np.array([arc_length(f[i, :, 0], f[i, :, 1])[-1] for i in range(n)])
    ids = tuple(f"{base.ids[s]}#{k}" for k, s in enumerate(src))
    out = PreparedTracks(
        ids=ids,
        projection=base.projection,
        features=f,
        groundspeed=base.groundspeed[src] * scale,
        time=time,
        length=lengths,
    )
    return out, src
