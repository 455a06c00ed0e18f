"""Erzberger & Pecsvaradi (1972) 4-D control law in the moving target-referenced frame.

Errors (eqs. 45-46): the reference aircraft flies the reference trajectory; its position is the
origin and its ground track the +x axis of a frame moving with it (y to the right). ``x``,
``y`` [m] are the aircraft's position in that frame (x > 0: ahead of the schedule), ``psi``
[rad] its air heading minus the reference air heading, ``v_a`` [m/s] its airspeed minus the
reference airspeed ``V_r``; ``psi_dot_r`` [rad/s] is the reference heading rate (> 0 turning
right). Linearised:

    x' = v_a + psi_dot_r * y,     y' = V_r * psi - psi_dot_r * x                      (eq. 45)
    psi' = g / V_r * sec^2(Phi_r) * phi - psi_dot_r / V_r * v_a                          (eq. 46)

Control law (eqs. 49-50). The OCR of eq. 49 reads ``phi_c = -k_phy y - k_phpsi V_r psi_dot_r x``
(two terms run together); it is rebuilt from the five gains and their printed units, each term
having to come out in rad (bank) or ft/s (speed):

- ``k_phy`` 0.0002 rad/ft multiplies ``y`` [ft];
- ``k_phpsi`` 0.004 rad/(rad ft/s) needs a speed times an angle: ``V_r * psi``;
- ``k_phx`` 0.0001 rad/ft (s/rad) needs a distance times a rate: ``psi_dot_r * x``;
- ``k_vx`` 0.04 (ft/s)/ft multiplies ``x``;  ``k_vy`` 0.15 (ft/s)/ft (s/rad) multiplies
  ``psi_dot_r * y`` - which is eq. 50 as printed.

so  ``phi_c = -k_phy y - k_phpsi V_r psi + k_phx psi_dot_r x``  and
``v_c = -k_vx x - k_vy psi_dot_r y``. The signs of the three first-order terms follow from
negative feedback (right of track: bank left; ahead: slow down). The signs of the two coupling
terms were settled by the root locus the paper refers to (eqs. 45-48 closed with these gains,
V_r = 135 ft/s, psi_dot_r = 0..6 deg/s; :func:`closed_loop_matrix`, checked in
tests/planner/simulation/test_guidance.py): with ``-k_vy`` as printed the least-damped root
keeps a damping of 0.27 at 6 deg/s, with ``+k_vy`` it falls to 0.10 - so eq. 50 stands as
printed. The ``k_phx`` sign barely moves the roots (0.28 vs 0.27 at 6 deg/s); we take ``+``,
the sign that anticipates the cross-track drift ``y' = -psi_dot_r x`` an along-track error causes
in a turn (ahead in a right turn drifts left, so bank right), and whose roots decay slightly
faster (-0.050 vs -0.048 1/s).

All gains are held in SI here (the ft in their units cancel or become m: 0.0002 rad/ft =
6.56e-4 rad/m); ``x`` is "the time error times V_r", so nulling ``x`` holds the schedule
(time control). Bank and speed commands are perturbations added to the reference controls.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from planner.simulation.autopilot import E72_AUTOPILOT, Autopilot
from planner.units import FT, G0

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class Gains:
    """The five E72 gains in SI: ``k_phi_y`` [rad/m], ``k_phi_psi`` [rad/(rad m/s)],
    ``k_phi_x`` [rad/m (s/rad)], ``k_v_x`` [1/s], ``k_v_y`` [s/rad]."""

    k_phi_y: float = 0.0002 / FT
    k_phi_psi: float = 0.004 / FT
    k_phi_x: float = 0.0001 / FT
    k_v_x: float = 0.04
    k_v_y: float = 0.15


E72_GAINS = Gains()


def control_law(
    gains: Gains,
    x: FloatArray,
    y: FloatArray,
    psi: FloatArray,
    v_r: FloatArray,
    psi_dot_r: FloatArray,
) -> tuple[FloatArray, FloatArray]:
    """Perturbation bank [rad] and airspeed [m/s] commands (E72 eqs. 49-50, reconstructed)."""
    phi_c = -gains.k_phi_y * y - gains.k_phi_psi * v_r * psi + gains.k_phi_x * psi_dot_r * x
    v_c = -gains.k_v_x * x - gains.k_v_y * psi_dot_r * y
    return phi_c, v_c


def closed_loop_matrix(
    v_r: float,
    psi_dot_r: float,
    gains: Gains = E72_GAINS,
    autopilot: Autopilot = E72_AUTOPILOT,
    coupling_signs: tuple[float, float] = (1.0, 1.0),
) -> FloatArray:
    """State matrix of eqs. 45-50 closed through eqs. 47-48, states
    ``[x, y, psi, phi, phi', v_a, v_a']``; ``coupling_signs`` multiply the ``k_phi_x`` and
    ``k_v_y`` terms (1, 1: the law as used). For the root-locus check of the reconstruction."""
    w, v = psi_dot_r, v_r
    bank_r = math.atan(v * w / G0)
    kr, tr = autopilot.roll.k, autopilot.roll.tau
    kv, tv = autopilot.speed.k, autopilot.speed.tau
    s1, s2 = coupling_signs
    a = np.zeros((7, 7))
    a[0, 1], a[0, 5] = w, 1.0
    a[1, 0], a[1, 2] = -w, v
    a[2, 3], a[2, 5] = G0 / v / math.cos(bank_r) ** 2, -w / v
    a[3, 4] = 1.0
    # phi'' = (-phi' - k phi + k phi_c) / tau with phi_c from eq. 49
    a[4, 3], a[4, 4] = -kr / tr, -1.0 / tr
    a[4, 0] = kr / tr * (s1 * gains.k_phi_x * w)
    a[4, 1] = kr / tr * (-gains.k_phi_y)
    a[4, 2] = kr / tr * (-gains.k_phi_psi * v)
    a[5, 6] = 1.0
    a[6, 5], a[6, 6] = -kv / tv, -1.0 / tv
    a[6, 0] = kv / tv * (-gains.k_v_x)
    a[6, 1] = kv / tv * (-s2 * gains.k_v_y * w)
    return a
