"""Command table, reference state between commands and samples (Erzberger, "4-D Trajectory
Synthesis: An Example").

The command table holds the state at each command time and the piecewise-constant controls
(airspeed rate, turn radius and direction, flight-path angle) held until the next one. The
reference state in between is computed analytically from the row's state and controls, as the
paper's "Reference States and Controls Generator": eq. 36 on straights, eqs. 38–40 in turns.
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Sequence
from dataclasses import dataclass

from planner.synthesis.geometry import position, wrap_pi
from planner.synthesis.model import Command, Piece, Segment
from planner.synthesis.speed import Kin, arc_airspeed, arc_wind_angle
from planner.units import G0


@dataclass(frozen=True, slots=True)
class State:
    """Reference state at time ``t`` [s]: ``x``, ``y`` [m], ``altitude`` [m], ``heading``
    [rad] (ground track), ``groundspeed``, ``airspeed`` [m/s], ``bank`` [rad] (>0 right) and
    ``distance`` [m] flown along the path."""

    t: float
    x: float
    y: float
    altitude: float
    heading: float
    groundspeed: float
    airspeed: float
    bank: float
    distance: float


def state_in_piece(seg: Segment, k: Kin, pc: Piece, t: float) -> State:
    """Reference state at time ``t`` [s] inside piece ``pc`` of segment ``seg``."""
    tau = max(0.0, min(t, pc.t1) - pc.t0)
    a = pc.accel
    if not k.arc:
        vg0 = pc.v0 + k.wal
        p = pc.p0 + vg0 * tau + 0.5 * a * tau * tau
        va = pc.v0 + a * tau
        vg = va + k.wal
        bank = 0.0
    else:
        psiw0 = k.psiw0 + k.sign * pc.p0 / k.radius
        psiw = arc_wind_angle(pc.v0, k.w, psiw0, k.sign, k.radius, a, tau)  # eq. 39
        p = pc.p0 + k.radius * abs(psiw - psiw0)
        va = arc_airspeed(pc.v0, k.w, psiw0, psiw, a, tau)  # eq. 38
        vg = va + k.w * math.cos(psiw)  # eq. 40
        bank = k.sign * math.atan(vg * vg / (G0 * k.radius))
    p = min(max(p, pc.p0), pc.p1)
    x, y, h = position(seg, p)
    alt = seg.h0 + p * math.tan(seg.fpa)
    return State(pc.t0 + tau, x, y, alt, wrap_pi(h), vg, va, bank, seg.s0 + p)


def command_table(
    segments: Sequence[Segment], kins: Sequence[Kin], pieces: Sequence[Piece]
) -> tuple[Command, ...]:
    """One row per piece (state at its start, its controls) plus a final row at the end."""
    rows: list[Command] = []
    for pc in pieces:
        seg, k = segments[pc.segment], kins[pc.segment]
        st = state_in_piece(seg, k, pc, pc.t0)
        rows.append(
            Command(
                t=pc.t0,
                x=st.x,
                y=st.y,
                altitude=st.altitude,
                heading=st.heading,
                groundspeed=st.groundspeed,
                airspeed=st.airspeed,
                accel=pc.accel,
                turn_radius=seg.radius if k.arc else None,
                turn=None if not k.arc else ("right" if k.sign > 0 else "left"),
                fpa=seg.fpa,
            )
        )
    if pieces:
        last = pieces[-1]
        st = state_in_piece(segments[last.segment], kins[last.segment], last, last.t1)
        rows.append(
            Command(
                t=last.t1,
                x=st.x,
                y=st.y,
                altitude=st.altitude,
                heading=st.heading,
                groundspeed=st.groundspeed,
                airspeed=st.airspeed,
                accel=0.0,
                turn_radius=None,
                turn=None,
                fpa=0.0,
            )
        )
    return tuple(rows)


def reference_state(
    segments: Sequence[Segment], kins: Sequence[Kin], pieces: Sequence[Piece], t: float
) -> State:
    """Reference state at any time ``t`` [s] (clamped to the trajectory's time span)."""
    starts = [pc.t0 for pc in pieces]
    i = max(0, min(bisect.bisect_right(starts, t) - 1, len(pieces) - 1))
    pc = pieces[i]
    return state_in_piece(segments[pc.segment], kins[pc.segment], pc, t)


def sample(
    segments: Sequence[Segment], kins: Sequence[Kin], pieces: Sequence[Piece], interval: float
) -> tuple[State, ...]:
    """Reference states every ``interval`` [s] from the start, plus the final state."""
    if not pieces:
        return ()
    t_end = pieces[-1].t1
    n = math.floor(t_end / interval + 1e-9)
    times = [i * interval for i in range(n + 1)]
    if t_end - times[-1] > 1e-9:
        times.append(t_end)
    return tuple(reference_state(segments, kins, pieces, t) for t in times)
