"""Time windows and the speed-level iteration (Erzberger, "Speed Profile Computation").

Between two time-controlled waypoints one parameter λ ∈ [0, 1] sets every leg's airspeed level
to ``vmin + λ (vmax - vmin)`` of its range; λ = 1 gives the interval's minimum time, λ = 0 its
maximum. λ is iterated (Illinois regula falsi, bracketed, T(λ) decreasing) until the
interval's time meets the assigned one within the tolerance. An assigned time outside the
window is reported with the window and flown at the nearer bound — never silently clipped.

Tmin rule: we implement the paper's stated rules (speed changes end at the end of the turn
closing the leg, wherever they must start; ``SpeedChangeRule.ANYWHERE``). On the worked
example this gives Tmin ≈ 262/305 s against the printed 252/295 s; the optional
``SpeedChangeRule.WITHIN_LEG`` ("a change may not start before the leg it leaves") gives
≈ 249/292 s. Tmax (≈ 323.5/376.4 s) is the same under both.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from planner.synthesis.model import Waypoint
from planner.synthesis.speed import Flight, Kin, fly_interval


@dataclass(frozen=True, slots=True)
class Profile:
    """The path's kinematic context for flying intervals (see :func:`fly_interval`)."""

    kins: tuple[Kin, ...]
    leg_seg_end: tuple[int, ...]
    leg_end_s: tuple[float, ...]
    waypoints: tuple[Waypoint, ...]
    accel: float
    within_leg: bool

    def fly(self, lo: int, hi: int, lam: float, v_in: float, t_in: float, record: bool) -> Flight:
        """Fly legs ``lo``..``hi`` at speed level ``lam`` [-] from airspeed ``v_in`` [m/s] at
        ``t_in`` [s]."""
        wps = self.waypoints
        levels = [
            wps[k - 1].speed_min + lam * (wps[k - 1].speed_max - wps[k - 1].speed_min)
            for k in range(lo, hi + 1)
        ]
        v_final = None
        if hi == len(wps) - 1:
            last = wps[-1]
            v_final = last.speed_min + lam * (last.speed_max - last.speed_min)
        return fly_interval(
            self.kins,
            self.leg_seg_end,
            self.leg_end_s,
            lo,
            hi,
            levels,
            v_final,
            v_in,
            t_in,
            self.accel,
            self.within_leg,
            record,
        )


def intervals(waypoints: Sequence[Waypoint]) -> list[tuple[int, int, float | None]]:
    """Leg intervals (first leg, last leg, assigned time [s] at its end or None)."""
    out: list[tuple[int, int, float | None]] = []
    lo = 1
    for i in range(1, len(waypoints)):
        if waypoints[i].time is not None:
            out.append((lo, i, waypoints[i].time))
            lo = i + 1
    if lo <= len(waypoints) - 1:
        out.append((lo, len(waypoints) - 1, None))
    return out


def solve_level(
    prof: Profile,
    lo: int,
    hi: int,
    target: float,
    v_in: float,
    t_in: float,
    tol: float,
    f1: float,
    f0: float,
) -> float:
    """Speed level λ [-] meeting ``target`` [s] at the end of leg ``hi`` within ``tol`` [s],
    given the times ``f1`` = T(1) and ``f0`` = T(0) [s] bracketing it."""
    a, b = 1.0, 0.0
    fa, fb = f1 - target, f0 - target
    side = 0
    lam = 0.5
    for _ in range(100):
        lam = (a * fb - b * fa) / (fb - fa) if fb != fa else 0.5 * (a + b)
        f = prof.fly(lo, hi, lam, v_in, t_in, False).t - target
        if abs(f) <= 0.5 * tol:
            break
        if f * fa > 0.0:
            a, fa = lam, f
            if side == 1:
                fb *= 0.5
            side = 1
        else:
            b, fb = lam, f
            if side == -1:
                fa *= 0.5
            side = -1
    return lam
