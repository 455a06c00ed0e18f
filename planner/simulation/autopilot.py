"""Autopilot and autothrottle response (Erzberger & Pecsvaradi 1972, eqs. 47-48).

The paper models the combined autopilot + aircraft response to a bank command ``phi_c`` and
an airspeed command ``v_c`` by two second-order lags fitted to a 4-engine jet:

    tau_phi * phi'' = -phi' - k_phi * phi + k_phi * phi_c        (eq. 47)
    tau_v   * v''   = -v'   - k_v   * v   + k_v   * v_c          (eq. 48)

with k_phi = 0.375 1/s, k_v = 0.167 1/s, tau_phi = 1.04 s, tau_v = 4.17 s. The OCR prints
``+k phi - k phi_c``, which is unstable; the signs above are the only stable reading and give
the responses the text describes (unit static gain, damping 0.8 in roll and 0.6 in speed).

Each lag is linear with a command held over a step, so it is advanced exactly by its
zero-order-hold transition matrix (scipy's ``expm``, computed once per step size): a 1 s step
is then as accurate as the paper's 0.1 s control interval, which matters for the 1-s fast-time
runs. The hard limits (bank, roll rate, acceleration) are applied after each step.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from numpy.typing import NDArray
from scipy.linalg import expm

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class SecondOrderLag:
    """``tau * y'' = -y' - k * y + k * u`` (E72 eq. 47/48): ``k`` [1/s], ``tau`` [s]."""

    k: float
    tau: float

    def transition(self, dt: float) -> tuple[FloatArray, FloatArray]:
        """Zero-order-hold discretisation over ``dt`` [s]: ``[y, y'] <- A @ [y, y'] + B * u``."""
        return _zoh(self.k, self.tau, dt)

    def step(
        self, y: FloatArray, ydot: FloatArray, u: FloatArray, dt: float
    ) -> tuple[FloatArray, FloatArray]:
        """State ``y``, rate ``ydot`` after ``dt`` [s] with the command ``u`` held (exact)."""
        a, b = self.transition(dt)
        return (
            a[0, 0] * y + a[0, 1] * ydot + b[0] * u,
            a[1, 0] * y + a[1, 1] * ydot + b[1] * u,
        )


@lru_cache(maxsize=64)
def _zoh(k: float, tau: float, dt: float) -> tuple[FloatArray, FloatArray]:
    # continuous system x' = F x + G u with x = [y, y']
    f = np.array([[0.0, 1.0], [-k / tau, -1.0 / tau]])
    g = np.array([0.0, k / tau])
    m = np.zeros((3, 3))
    m[:2, :2] = f * dt
    m[:2, 2] = g * dt
    e = expm(m)
    return e[:2, :2].copy(), e[:2, 2].copy()


@dataclass(frozen=True)
class Autopilot:
    """The bank (eq. 47) and airspeed (eq. 48) responses; defaults are E72's fitted values."""

    roll: SecondOrderLag = SecondOrderLag(k=0.375, tau=1.04)
    speed: SecondOrderLag = SecondOrderLag(k=0.167, tau=4.17)


E72_AUTOPILOT = Autopilot()
