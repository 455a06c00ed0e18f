"""Erzberger & Pecsvaradi (1972) 4-D trajectory synthesis: path, altitude, speed, times."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence

from planner.errors import PlannerError
from planner.synthesis.altitude import altitude_profile
from planner.synthesis.commands import command_table
from planner.synthesis.frames import RunwayFrame
from planner.synthesis.geometry import TWO_PI, build_path, min_turn_radius, position
from planner.synthesis.model import (
    ACCEL_MAX,
    ACCEL_MIN,
    Diagnostic,
    Piece,
    Segment,
    SpeedChangeRule,
    SynthesisParams,
    SynthesisResult,
    TimeWindow,
    TurnInfo,
    Waypoint,
    WaypointKind,
)
from planner.synthesis.speed import Kin, kinematics
from planner.synthesis.timing import Profile, intervals, solve_level
from planner.synthesis.winds import frame_winds
from planner.units import G0
from planner.wind import CALM, WindProvider


def _validate(wps: Sequence[Waypoint], params: SynthesisParams, v0: float) -> None:
    if len(wps) < 2:
        raise PlannerError("at least two waypoints are needed", loc=("waypoints",))
    if wps[0].kind is not WaypointKind.INITIAL:
        raise PlannerError("waypoint 0 must be the initial position", loc=("waypoints", 0, "kind"))
    if not ACCEL_MIN <= params.accel <= ACCEL_MAX:  # also refuses NaN
        raise PlannerError(
            f"the acceleration limit {params.accel:g} m/s² is outside "
            f"{ACCEL_MIN:g}..{ACCEL_MAX:g} m/s²",
            loc=("accel",),
        )
    if not (v0 > 0.0 and math.isfinite(v0)):
        raise PlannerError("the initial airspeed must be positive", loc=("initial_airspeed",))
    last_t = 0.0
    for i, w in enumerate(wps):
        for name in ("x", "y", "altitude", "speed_max"):
            if not math.isfinite(getattr(w, name)):
                raise PlannerError(
                    f"waypoint {i}: {name} is not finite", loc=("waypoints", i, name)
                )
        if i > 0 and w.kind is WaypointKind.INITIAL:
            raise PlannerError("only waypoint 0 may be initial", loc=("waypoints", i, "kind"))
        if not 0.0 < w.speed_min <= w.speed_max:
            raise PlannerError(
                f"waypoint {i}: need 0 < speed_min <= speed_max", loc=("waypoints", i, "speed_min")
            )
        if w.turn_radius is not None and not (0.0 < w.turn_radius < math.inf):
            raise PlannerError(
                f"waypoint {i}: the turn radius must be positive",
                loc=("waypoints", i, "turn_radius"),
            )
        if w.time is not None:
            if not math.isfinite(w.time):
                raise PlannerError(
                    f"waypoint {i}: the time is not finite", loc=("waypoints", i, "time")
                )
            if i == 0:
                raise PlannerError("waypoint 0 is at time 0", loc=("waypoints", 0, "time"))
            if w.time <= last_t:
                raise PlannerError(
                    f"waypoint {i}: assigned times must increase", loc=("waypoints", i, "time")
                )
            last_t = w.time


def _radii(wps: Sequence[Waypoint], params: SynthesisParams, w_max: float) -> tuple[float, ...]:
    """Turn radius per waypoint: given, else eq. 1 with the leg's maximum airspeed plus the
    strongest wind met at any waypoint; waypoint 0 defaults to waypoint 1's radius."""
    out: list[float] = []
    for i, w in enumerate(wps):
        if w.turn_radius is not None:
            out.append(w.turn_radius)
        elif params.max_bank is not None:
            vmax = max(w.speed_max, wps[i - 1].speed_max if i > 0 else 0.0)
            out.append(min_turn_radius(vmax + w_max, params.max_bank))
        elif i == 0:
            out.append(-1.0)
        else:
            raise PlannerError(
                f"waypoint {i}: give a turn radius or a maximum bank angle",
                loc=("waypoints", i, "turn_radius"),
            )
    if out[0] < 0.0:
        out[0] = out[1]
    return tuple(out)


def synthesize(
    waypoints: Sequence[Waypoint],
    *,
    initial_heading: float,
    final_heading: float,
    initial_airspeed: float,
    params: SynthesisParams,
    wind: WindProvider = CALM,
    frame: RunwayFrame | None = None,
    reference_time: float = 0.0,
) -> SynthesisResult:
    """Synthesise a 4-D trajectory through ``waypoints`` (Erzberger & Pecsvaradi 1972).

    ``initial_heading`` [rad] at waypoint 0, ``final_heading`` [rad] at the last waypoint (the
    runway heading: 0 in the runway frame), ``initial_airspeed`` [m/s] at waypoint 0 (time 0),
    ``params`` the limits, ``wind`` any ``WindProvider`` (``SteadyWind``, ``WindProfile`` or a
    wind field; taken per segment, see ``planner.synthesis.winds``), ``frame`` the runway frame
    (needed to query a wind field; without it +x is true north), ``reference_time`` [POSIX s]
    the time at which the wind field is read.

    Infeasibility is a result: ``feasible`` False with diagnostics naming waypoints. Malformed
    input (no radius, unordered times, ...) raises :class:`planner.errors.PlannerError`.
    """
    wps = tuple(waypoints)
    _validate(wps, params, initial_airspeed)
    wx = [w.x for w in wps]
    wy = [w.y for w in wps]
    try:
        wp_winds = frame_winds(wind, frame, wx, wy, [w.altitude for w in wps], reference_time)
    except TypeError as exc:
        raise PlannerError(str(exc), loc=("wind",)) from exc
    w_max = max(math.hypot(a, b) for a, b in wp_winds)
    radii = _radii(wps, params, w_max)
    path = build_path(wps, radii, initial_heading, final_heading)
    if path.diagnostics:
        return SynthesisResult(False, path.diagnostics)
    segs, diags = altitude_profile(path.segments, path.leg_end_s, wps, params)
    # Per-segment steady wind at the mid-point and mean altitude (module winds).
    mids = []
    for sg in segs:
        x, y, _ = position(sg, 0.5 * sg.length)
        mids.append((x, y, sg.h0 + 0.5 * sg.length * math.tan(sg.fpa)))
    seg_winds = frame_winds(
        wind,
        frame,
        [m[0] for m in mids],
        [m[1] for m in mids],
        [m[2] for m in mids],
        reference_time,
    )
    segs = tuple(
        dataclasses.replace(sg, wind_x=w[0], wind_y=w[1])
        for sg, w in zip(segs, seg_winds, strict=True)
    )
    kins = kinematics(segs)
    # Eqs. 38-41 need the airspeed above the wind speed (C2 real; positive ground speed on
    # straights), as eq. 32 assumes: every airspeed the profile may fly on a segment (its
    # leg's and the next range, the initial airspeed on the first leg) must exceed its wind.
    for sg, k in zip(segs, kins, strict=True):
        vmin = min(wps[sg.leg - 1].speed_min, wps[sg.leg].speed_min)
        if sg.leg == 1:
            vmin = min(vmin, initial_airspeed)
        if vmin <= k.w * 1.0001:
            bad = Diagnostic(
                "wind_exceeds_airspeed",
                f"the wind on the leg to waypoint {sg.leg} is not below the lowest airspeed "
                "to be flown there",
                (sg.leg - 1, sg.leg),
            )
            return SynthesisResult(False, (*diags, bad), segs, leg_end_s=path.leg_end_s)
    leg_seg_end = [0] * len(wps)
    for j, sg in enumerate(segs):
        leg_seg_end[sg.leg] = j + 1
    for leg in range(1, len(wps)):
        leg_seg_end[leg] = max(leg_seg_end[leg], leg_seg_end[leg - 1])
    prof = Profile(
        kins,
        tuple(leg_seg_end),
        path.leg_end_s,
        wps,
        params.accel,
        params.speed_change_rule is SpeedChangeRule.WITHIN_LEG,
    )
    try:
        pieces, windows, tdiags = _time_control(prof, wps, initial_airspeed, params)
    except (ValueError, ZeroDivisionError, OverflowError):
        # Degenerate kinematics the checks above do not foresee (e.g. a speed change that
        # would stop the aircraft): a result, not a crash.
        bad = Diagnostic(
            "speed_profile_failed",
            "no speed profile can be computed for these speed ranges, wind and acceleration",
            (0, len(wps) - 1),
        )
        return SynthesisResult(False, (*diags, bad), segs, leg_end_s=path.leg_end_s)
    all_diags = (*diags, *tdiags)
    turns = _turns(segs, kins, pieces, params, path.turns)
    for tr in turns:
        if params.max_bank is not None and tr.max_bank > params.max_bank + 1e-9:
            all_diags = (
                *all_diags,
                Diagnostic(
                    "bank_exceeds_limit",
                    f"the turn at waypoint {tr.waypoint_index} needs "
                    f"{math.degrees(tr.max_bank):.1f}° of bank, more than the "
                    f"{math.degrees(params.max_bank):.1f}° limit",
                    (tr.waypoint_index,),
                ),
            )
    return SynthesisResult(
        feasible=not all_diags,
        diagnostics=all_diags,
        segments=segs,
        pieces=pieces,
        commands=command_table(segs, kins, pieces),
        time_windows=windows,
        turns=turns,
        leg_end_s=path.leg_end_s,
    )


def _time_control(
    prof: Profile, wps: tuple[Waypoint, ...], v0: float, params: SynthesisParams
) -> tuple[tuple[Piece, ...], tuple[TimeWindow, ...], tuple[Diagnostic, ...]]:
    """Windows, speed levels and the recorded profile of every interval."""
    ivs = intervals(wps)
    # Unconditional windows: every interval at its fastest / slowest from the start.
    bounds: dict[int, list[float]] = {}
    for lam in (1.0, 0.0):
        t, v = 0.0, v0
        for lo, hi, target in ivs:
            fl = prof.fly(lo, hi, lam, v, t, False)
            t, v = fl.t, fl.v
            if target is not None:
                bounds.setdefault(hi, []).append(t)
    windows: list[TimeWindow] = []
    diags: list[Diagnostic] = []
    pieces: list[Piece] = []
    t, v = 0.0, v0
    lam = params.free_speed_level
    for idx, (lo, hi, target) in enumerate(ivs):
        if target is not None:
            f1 = prof.fly(lo, hi, 1.0, v, t, False).t
            f0 = prof.fly(lo, hi, 0.0, v, t, False).t
            if target < f1 - 0.5 * params.time_tolerance:
                lam = 1.0
            elif target > f0 + 0.5 * params.time_tolerance:
                lam = 0.0
            else:
                lam = solve_level(prof, lo, hi, target, v, t, params.time_tolerance, f1, f0)
        fl = prof.fly(lo, hi, lam, v, t, True)
        pieces.extend(Piece(*p) for p in fl.pieces if p[2] - p[1] > 1e-9)
        if target is not None:
            tmin, tmax = bounds[hi]
            windows.append(TimeWindow(hi, tmin, tmax, f1, f0, target, fl.t, lam))
            if not f1 - 0.5 * params.time_tolerance <= target <= f0 + 0.5 * params.time_tolerance:
                diags.append(
                    Diagnostic(
                        "time_outside_window",
                        f"the time {target:.1f} s assigned to waypoint {hi} is outside the "
                        f"achievable window [{f1:.1f}, {f0:.1f}] s; flown at the nearer bound "
                        f"(arrives at {fl.t:.1f} s)",
                        (hi,),
                    )
                )
        if fl.incomplete and idx == len(ivs) - 1:
            diags.append(
                Diagnostic(
                    "speed_change_incomplete",
                    f"the final speed change cannot be completed before waypoint {hi}",
                    (hi,),
                )
            )
        t, v = fl.t, fl.v
    return tuple(pieces), tuple(windows), tuple(diags)


def _turns(
    segs: Sequence[Segment],
    kins: Sequence[Kin],
    pieces: Sequence[Piece],
    params: SynthesisParams,
    path_turns: Sequence[tuple[int, float, float]],
) -> tuple[TurnInfo, ...]:
    """Largest bank angle φ = atan(Vg²/(g R)) [rad] needed in each turn.

    Per piece we bound Vg by the larger end airspeed plus Vw times the largest cos ψw over the
    piece's wind angles (exact at constant airspeed; a slight over-estimate while the speed
    changes, which is the safe side for the bank check) — closed form, so no sampling.
    """
    worst: dict[int, float] = {}
    for pc in pieces:
        k = kins[pc.segment]
        if not k.arc:
            continue
        pa = k.psiw0 + k.sign * pc.p0 / k.radius
        pb = k.psiw0 + k.sign * pc.p1 / k.radius
        lo, hi = min(pa, pb), max(pa, pb)
        # cos reaches 1 inside [lo, hi] if a multiple of 2π lies there.
        cmax = 1.0 if math.floor(hi / TWO_PI) * TWO_PI >= lo else max(math.cos(lo), math.cos(hi))
        v1 = pc.v0 + pc.accel * (1.0 + k.w * math.cos(pb) / pc.v0) * (pc.t1 - pc.t0)
        vg = max(pc.v0, v1) + k.w * cmax
        leg = segs[pc.segment].leg
        worst[leg] = max(worst.get(leg, 0.0), math.atan(vg * vg / (G0 * k.radius)))
    return tuple(
        TurnInfo(i, r, "right" if turn > 0 else "left", turn, worst.get(i, 0.0))
        for i, turn, r in path_turns
    )
