"""Wind along the route, from any :class:`~planner.wind.WindProvider` (GD §2, ``V_g``).

The energy-state programmes need the along-track (tail wind positive) and cross-track wind as
a function of altitude. We sample the provider along the route at a set of altitudes and
average per altitude over three sections: the climb (the first ``climb_share`` of the range),
the cruise and the descent (the last ``descent_share``), so a wind that changes along the
route still prices each phase with the wind it meets. The ground speed is GD's
``V_g = sqrt(V^2 - W_c^2) + W_a`` with ``W_a = W cos psi_W``, ``W_c = W sin psi_W``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from pyproj import Geod

from planner.wind import WindProvider

FloatArray = NDArray[np.float64]
_GEOD = Geod(ellps="WGS84")
SECTIONS = ("climb", "cruise", "descent")


@dataclass(frozen=True)
class RouteWind:
    """Along/cross wind [m/s] per section (climb, cruise, descent) at ``altitudes`` [m].

    ``along`` and ``cross`` have shape (3, len(altitudes)); between altitudes linear, outside
    them the end values.
    """

    altitudes: FloatArray
    along: FloatArray
    cross: FloatArray

    @classmethod
    def uniform(cls, along: float = 0.0, cross: float = 0.0) -> RouteWind:
        """A steady wind with the same components everywhere."""
        alts = np.array([0.0, 15000.0])
        return cls(alts, np.full((3, 2), float(along)), np.full((3, 2), float(cross)))

    def components(self, section: int, altitude: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """(along, cross) [m/s] in ``section`` (0 climb, 1 cruise, 2 descent) at ``altitude``."""
        h = np.asarray(altitude, dtype=np.float64)
        a = np.interp(h, self.altitudes, self.along[section])
        c = np.interp(h, self.altitudes, self.cross[section])
        return np.asarray(a), np.asarray(c)

    def groundspeed(self, section: int, tas: ArrayLike, altitude: ArrayLike) -> FloatArray:
        """GD's ``V_g = sqrt(V^2 - W_c^2) + W_a`` [m/s]; NaN where the wind leaves no progress."""
        v = np.asarray(tas, dtype=np.float64)
        a, c = self.components(section, altitude)
        s = v * v - c * c
        with np.errstate(invalid="ignore"):
            gs = np.sqrt(np.where(s > 0.0, s, np.nan)) + a
        return np.asarray(np.where(gs > 1.0, gs, np.nan))

    @property
    def mean_along(self) -> float:
        """The along-track wind [m/s] averaged over sections and altitudes (for reports)."""
        return float(np.mean(self.along))


def route_wind(
    provider: WindProvider,
    lats: Sequence[float],
    lons: Sequence[float],
    time: float,
    *,
    altitudes: ArrayLike | None = None,
    climb_share: float = 0.25,
    descent_share: float = 0.25,
    samples: int = 24,
) -> RouteWind:
    """The wind of ``provider`` along the route ``lats``/``lons`` [deg] at POSIX ``time`` [s].

    The route is sampled every ``1/samples`` of its length; at each point the wind is
    projected on the local track (the great circle's azimuth there) and averaged per altitude over
    the climb, cruise and descent sections.
    """
    alts = np.linspace(0.0, 13000.0, 14) if altitudes is None else np.asarray(altitudes, float)
    la, lo = np.asarray(lats, dtype=np.float64), np.asarray(lons, dtype=np.float64)
    az, _, dist = _GEOD.inv(lo[:-1], la[:-1], lo[1:], la[1:])
    cum = np.concatenate(([0.0], np.cumsum(dist)))
    total = float(cum[-1])
    s = (np.arange(samples) + 0.5) / samples * total
    leg = np.clip(np.searchsorted(cum, s, side="right") - 1, 0, len(dist) - 1)
    frac = (s - cum[leg]) / np.maximum(dist[leg], 1e-9)
    plon, plat, back = _GEOD.fwd(lo[leg], la[leg], np.asarray(az)[leg], frac * dist[leg])
    # the local track at each sample (a great circle's azimuth turns along the leg)
    track = np.radians(np.asarray(back) + 180.0)
    pl, ph = np.meshgrid(np.arange(samples), alts, indexing="ij")
    u, v = provider.wind(plat[pl], plon[pl], ph, np.full(ph.shape, float(time)))
    tx, ty = np.sin(track)[:, None], np.cos(track)[:, None]
    along = u * tx + v * ty
    cross = -u * ty + v * tx
    share = s / max(total, 1e-9)
    masks = (
        share < climb_share,
        (share >= climb_share) & (share <= 1 - descent_share),
        share > 1 - descent_share,
    )
    a_out = np.empty((3, alts.size))
    c_out = np.empty((3, alts.size))
    for k, m in enumerate(masks):
        mk = m if np.any(m) else np.ones_like(m)
        a_out[k] = along[mk].mean(axis=0)
        c_out[k] = np.abs(cross[mk]).mean(axis=0)
    return RouteWind(alts, a_out, c_out)


def route_length(lats: Sequence[float], lons: Sequence[float]) -> float:
    """Great-circle length [m] of the route through ``lats``/``lons`` [deg] (WGS-84)."""
    la, lo = np.asarray(lats, dtype=np.float64), np.asarray(lons, dtype=np.float64)
    _, _, dist = _GEOD.inv(lo[:-1], la[:-1], lo[1:], la[1:])
    return float(np.sum(dist))
