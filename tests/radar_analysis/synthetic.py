"""Synthetic arrival flows for clustering tests: noisy, speed-varied, time-warped tracks."""

from __future__ import annotations

import numpy as np

from planner.units import FT, KT, NM
from radar_analysis.prepare import LocalProjection
from radar_analysis.segment import Airport, Track

AIRPORT = Airport("ESGG", 57.64953, 12.26771, 506 * FT)


def routes(n_routes: int) -> list[np.ndarray]:
    """Polylines (x, y) [m] from entries spread around the compass to a common final point."""
    out = []
    for k in range(n_routes):
        bearing = np.radians(360.0 * k / n_routes + 20.0)
        entry = 45 * NM * np.array([np.sin(bearing), np.cos(bearing)])
        turn = 20 * NM * np.array([np.sin(bearing + 0.4), np.cos(bearing + 0.4)])
        final = np.array([-3.0 * NM, -10.0 * NM])
        out.append(np.array([entry, turn, final]))
    return out


def make_tracks(n_routes: int, per_route: int, seed: int) -> tuple[list[Track], np.ndarray]:
    """``per_route`` tracks around each route with lateral noise (~1 NM at the waypoints),
    ground-speed variation (±15%) and time warping (non-uniform along-path progress)."""
    rng = np.random.default_rng(seed)
    proj = LocalProjection(AIRPORT.lat, AIRPORT.lon)
    tracks: list[Track] = []
    labels = []
    for r, poly in enumerate(routes(n_routes)):
        for i in range(per_route):
            wp = poly + rng.normal(scale=0.7 * NM, size=poly.shape)
            wp[-1] = poly[-1] + rng.normal(scale=0.2 * NM, size=2)
            seg = np.hypot(*np.diff(wp, axis=0).T)
            s_wp = np.concatenate(([0.0], np.cumsum(seg)))
            n = int(rng.integers(150, 260))
            # Time warping: progress along the path is a random monotone function of time.
            warp = np.cumsum(rng.uniform(0.3, 1.7, n))
            s = (warp - warp[0]) / (warp[-1] - warp[0]) * s_wp[-1]
            x = np.interp(s, s_wp, wp[:, 0])
            y = np.interp(s, s_wp, wp[:, 1])
            alt = np.interp(s, [0.0, s_wp[-1]], [rng.uniform(9000, 12000) * FT, 3500 * FT])
            gs = rng.uniform(0.85, 1.15) * np.interp(s, [0, s_wp[-1]], [280 * KT, 170 * KT])
            dt = np.diff(s) / (0.5 * (gs[1:] + gs[:-1]))
            t = 1.5e9 + 3600.0 * (r * per_route + i) + np.concatenate(([0.0], np.cumsum(dt)))
            lat, lon = proj.to_latlon(x, y)
            tracks.append(Track(f"R{r}-{i}", t, lat, lon, alt, gs))
            labels.append(r)
    return tracks, np.array(labels)
