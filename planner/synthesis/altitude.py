"""Altitude profile: constant flight-path angle between end-of-turn points (Erzberger eq. 29)."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence

from planner.synthesis.model import Diagnostic, Segment, SynthesisParams, Waypoint


def altitude_profile(
    segments: Sequence[Segment],
    leg_end_s: Sequence[float],
    waypoints: Sequence[Waypoint],
    params: SynthesisParams,
) -> tuple[tuple[Segment, ...], tuple[Diagnostic, ...]]:
    """Segments with their start altitude and leg flight-path angle γ_k = atan((h_k -
    h_{k-1}) / s_k) [rad] (eq. 29), s_k [m] the horizontal path length from the end of the turn
    at waypoint k-1 to the end of the turn at k; diagnostics for angles outside
    [``params.fpa_min``, ``params.fpa_max``]."""
    diags: list[Diagnostic] = []
    fpa = [0.0] * len(waypoints)
    for k in range(1, len(waypoints)):
        s = leg_end_s[k] - leg_end_s[k - 1]
        dh = waypoints[k].altitude - waypoints[k - 1].altitude
        if s <= 0.0:
            if dh != 0.0:
                diags.append(
                    Diagnostic(
                        "fpa_out_of_range",
                        f"waypoints {k - 1} and {k} coincide but their altitudes differ",
                        (k - 1, k),
                    )
                )
            continue
        fpa[k] = math.atan2(dh, s)
        if not params.fpa_min - 1e-12 <= fpa[k] <= params.fpa_max + 1e-12:
            diags.append(
                Diagnostic(
                    "fpa_out_of_range",
                    f"the flight-path angle from waypoint {k - 1} to {k} is "
                    f"{math.degrees(fpa[k]):.2f}°, outside [{math.degrees(params.fpa_min):.1f}°, "
                    f"{math.degrees(params.fpa_max):.1f}°]",
                    (k - 1, k),
                )
            )
    out = []
    for sg in segments:
        k = sg.leg
        h0 = waypoints[k - 1].altitude + (sg.s0 - leg_end_s[k - 1]) * math.tan(fpa[k])
        out.append(dataclasses.replace(sg, h0=h0, fpa=fpa[k]))
    return tuple(out), tuple(diags)
