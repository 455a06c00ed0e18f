"""Truth and forecast winds for fast-time runs: a forecast plus an error of stated size.

A plan is made in one wind field (the forecast) and flown through another (the truth). The
truth may be a second field (a later analysis of the same day) or the forecast plus an error:

- :class:`UniformWindError`: a constant offset (E72's "5 kt constant wind error");
- :class:`CorrelatedWindError`: a homogeneous Gaussian random field with a stated RMS per
  component, horizontal/vertical correlation lengths and a time scale, drawn from a seed.

The random field is a sum of random Fourier modes (the spectral "random phase" method of
Kraichnan, 1970): ``e(p) = sigma * sqrt(2/M) * sum_m cos(k_m . p + phase_m)`` with ``k_m``
drawn from the Gaussian spectrum of the covariance ``sigma^2 exp(-|d|^2 / 2L^2)``. It can be
evaluated at any point at the cost of ``M`` cosines, so the simulation asks it along the
flown track and no grid is stored. Hand-written: scipy and numpy generate random numbers but
no spatial random field one can query at arbitrary points.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from planner.kinematics import radii_of_curvature
from planner.wind import WindProvider

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class UniformWindError:
    """``base`` plus a constant wind ``du`` (east), ``dv`` (north) [m/s]; same temperature."""

    base: WindProvider
    du: float
    dv: float

    def error(
        self, lat: ArrayLike, lon: ArrayLike, altitude: ArrayLike, time: ArrayLike
    ) -> tuple[FloatArray, FloatArray]:
        """The offset (east, north) [m/s] broadcast to the points."""
        shape = np.broadcast(*(np.asarray(a) for a in (lat, lon, altitude, time))).shape
        return np.full(shape, self.du), np.full(shape, self.dv)

    def wind(
        self, lat: ArrayLike, lon: ArrayLike, altitude: ArrayLike, time: ArrayLike
    ) -> tuple[FloatArray, FloatArray]:
        """Base wind plus the offset [m/s]."""
        u, v = self.base.wind(lat, lon, altitude, time)
        return np.asarray(u) + self.du, np.asarray(v) + self.dv

    def temperature(
        self, lat: ArrayLike, lon: ArrayLike, altitude: ArrayLike, time: ArrayLike
    ) -> FloatArray:
        """The base temperature [K]."""
        return self.base.temperature(lat, lon, altitude, time)


@dataclass(frozen=True)
class WindErrorSpec:
    """Size of a random wind error: ``sigma`` [m/s] RMS of each component, ``length`` [m]
    horizontal and ``height`` [m] vertical correlation lengths, ``time_scale`` [s] (None:
    steady), ``modes`` Fourier modes, ``seed``; ``lat0``, ``lon0`` [deg] the tangent point."""

    sigma: float
    length: float = 150e3
    height: float = 2000.0
    time_scale: float | None = 3 * 3600.0
    modes: int = 64
    seed: int = 0
    lat0: float = 0.0
    lon0: float = 0.0


@dataclass(frozen=True, eq=False)
class CorrelatedWindError:
    """``base`` plus a spatially correlated random wind error (module docstring)."""

    base: WindProvider
    spec: WindErrorSpec
    _k: FloatArray = field(init=False, repr=False)  # (2, 4, M) wavenumbers per component
    _phase: FloatArray = field(init=False, repr=False)  # (2, M)
    _k_both: FloatArray = field(init=False, repr=False)  # (4, 2M)
    _phase_both: FloatArray = field(init=False, repr=False)  # (2M,)
    _metric: tuple[float, float] = field(init=False, repr=False)  # R_M, R_T cos(lat0) [m]

    def __post_init__(self) -> None:
        s = self.spec
        if not (s.sigma >= 0.0 and s.length > 0.0 and s.height > 0.0 and s.modes >= 1):
            raise ValueError("wind error: sigma >= 0, length > 0, height > 0, modes >= 1")
        rng = np.random.default_rng(s.seed)
        scale = np.array([1 / s.length, 1 / s.length, 1 / s.height, 0.0])
        if s.time_scale is not None:
            scale[3] = 1.0 / s.time_scale
        k = rng.standard_normal((2, 4, s.modes)) * scale[None, :, None]
        object.__setattr__(self, "_k", k)
        object.__setattr__(self, "_phase", rng.uniform(0.0, 2 * math.pi, (2, s.modes)))
        # both components' modes side by side: one product and one cosine per query
        object.__setattr__(self, "_k_both", np.ascontiguousarray(np.concatenate(k, axis=1)))
        object.__setattr__(self, "_phase_both", self._phase.reshape(-1).copy())
        r_m, r_t = radii_of_curvature(np.asarray(s.lat0))
        metric = (float(r_m), float(r_t) * math.cos(math.radians(s.lat0)))
        object.__setattr__(self, "_metric", metric)

    def error(
        self, lat: ArrayLike, lon: ArrayLike, altitude: ArrayLike, time: ArrayLike
    ) -> tuple[FloatArray, FloatArray]:
        """The error components (east, north) [m/s] at the points."""
        s = self.spec
        la, lo, h, t = np.broadcast_arrays(
            *(np.asarray(a, dtype=np.float64) for a in (lat, lon, altitude, time))
        )
        r_m, r_t_cos = self._metric
        north = r_m * np.radians(la - s.lat0)
        east = r_t_cos * np.radians(lo - s.lon0)
        p = np.stack((east, north, h, t), axis=-1)  # (..., 4)
        arg = p @ self._k_both
        arg += self._phase_both
        np.cos(arg, out=arg)
        total = arg.reshape((*arg.shape[:-1], 2, s.modes)).sum(axis=-1)
        amp = s.sigma * math.sqrt(2.0 / s.modes)
        return amp * total[..., 0], amp * total[..., 1]

    def wind(
        self, lat: ArrayLike, lon: ArrayLike, altitude: ArrayLike, time: ArrayLike
    ) -> tuple[FloatArray, FloatArray]:
        """Base wind plus the random error [m/s]."""
        u, v = self.base.wind(lat, lon, altitude, time)
        du, dv = self.error(lat, lon, altitude, time)
        return np.asarray(u) + du, np.asarray(v) + dv

    def temperature(
        self, lat: ArrayLike, lon: ArrayLike, altitude: ArrayLike, time: ArrayLike
    ) -> FloatArray:
        """The base temperature [K]."""
        return self.base.temperature(lat, lon, altitude, time)
