"""Time to go of a flight on a path, conditioned on its state (Ma §4.3 and eqs. 3, 5).

The path's nominal profile (:func:`radar_analysis.extract.speed_profile`) gives the median time
to go ``T_nom(d)`` from distance to go ``d``. A flight is rarely the median flight: one that is
faster than the flow at its position stays faster for a while, then converges on the speeds
every arrival is given near the end (the speed limits and the final-approach speed). With the
flight's speed ratio ``rho`` (its recent ground speed over the flow's at the same place; Ma's
SAP of eq. 5 is ``1 - 1/rho``) and its altitude above the path's median ``dh`` [m]:

    T = sum over the remaining legs of  dT_nom / (1 + (rho - 1) * exp(-s / lambda))  +  c * dh

where ``s`` is the distance flown from the flight's position to the leg (Ma eq. 3's sum of leg
time over ground speed, each leg's nominal speed scaled by a deviation that decays over
``lambda`` [m]). ``lambda`` and ``c`` [s/m] are learnt from the library's own member tracks
(:func:`fit_time_model`): at points along each member, what the model predicts against the
member's real time to the path's end.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from planner.atmosphere import tas_to_cas
from planner.paths import ApproachPath, SpeedProfile
from planner.units import NM
from radar_analysis.along_path import project_distance_to_go, time_at_end
from radar_analysis.prepare import LocalProjection, PreparedTracks

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class TimeToGoModel:
    """How a flight's state conditions its time to go (module doc).

    ``speed_decay`` [m]: distance over which a speed deviation decays (0: speed ignored);
    ``altitude_time`` [s/m]: time added per metre above the path's median altitude;
    ``speed_window`` [s]: the track's last stretch the speed ratio is measured over;
    ``ratio_limits``: the speed ratio is clipped to them (a radar glitch is not a 2x speed).
    The default (no fit) assumes deviations decay over 20 NM, the depth of the terminal area in
    which arrivals are brought to the common speeds, and no altitude effect.
    """

    speed_decay: float = 20.0 * NM
    altitude_time: float = 0.0
    speed_window: float = 60.0
    ratio_limits: tuple[float, float] = (0.7, 1.4)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict (SI; the library's ``clustering["time_model"]``)."""
        return asdict(self)

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> TimeToGoModel:
        """From :meth:`to_dict`'s layout (unknown keys ignored)."""
        lo, hi = d.get("ratio_limits", (0.7, 1.4))
        return cls(
            speed_decay=float(d.get("speed_decay", cls.speed_decay)),
            altitude_time=float(d.get("altitude_time", cls.altitude_time)),
            speed_window=float(d.get("speed_window", cls.speed_window)),
            ratio_limits=(float(lo), float(hi)),
        )


def nominal_time(profile: SpeedProfile, distance_to_go: FloatArray) -> FloatArray:
    """Nominal time to go [s] at ``distance_to_go`` [m]; beyond the path's entry, the extra
    distance is flown at the entry's nominal ground speed (the flight has yet to reach it)."""
    d = np.asarray(distance_to_go, dtype=np.float64)
    top = float(profile.distance_to_go[0])
    inside = np.interp(np.minimum(d, top), profile.distance_to_go[::-1], profile.time_to_go[::-1])
    extra = np.maximum(d - top, 0.0) / max(float(profile.groundspeed[0]), 1.0)
    return np.asarray(inside + extra, dtype=np.float64)


def nominal_groundspeed(profile: SpeedProfile, distance_to_go: FloatArray) -> FloatArray:
    """Nominal ground speed [m/s] at ``distance_to_go`` [m] (entry value beyond the entry)."""
    return np.asarray(
        np.interp(distance_to_go, profile.distance_to_go[::-1], profile.groundspeed[::-1]),
        dtype=np.float64,
    )


def path_altitude(path: ApproachPath, distance_to_go: FloatArray) -> FloatArray:
    """The path's median altitude [m] at ``distance_to_go`` [m] (waypoint medians, linear)."""
    dtg = np.array([w.distance_to_go for w in path.waypoints])
    alt = np.array([w.altitude.median for w in path.waypoints])
    return np.asarray(np.interp(distance_to_go, dtg[::-1], alt[::-1]), dtype=np.float64)


def speed_ratio(
    profile: SpeedProfile,
    distance_to_go: FloatArray,
    flown: FloatArray,
    elapsed: FloatArray,
    limits: tuple[float, float],
    altitude: FloatArray | None = None,
    path_altitude: FloatArray | None = None,
) -> FloatArray:
    """The flight's speed over the flow's (Ma eq. 5's ``GndSpd / GS_nom``) on its last stretch.

    ``flown`` [m] of track ending at ``distance_to_go`` [m] took ``elapsed`` [s]; the flow would
    have taken the integral of ``1 / groundspeed`` of the profile over the same stretch. The
    median ground speed is used, not the slope of the median time to go: that slope jumps from
    one member to another between grid points. With the flight's ``altitude`` [m] and the
    path's there (``path_altitude`` [m]), both ground speeds are taken as true airspeeds and the
    ratio is of calibrated airspeeds (ISA): a flight 5,000 ft below its flow is ~8% slower over
    the ground at the same indicated speed, and that part of its deficit goes once the flow has
    descended to it. 1 without history.
    """
    d = np.asarray(distance_to_go, dtype=np.float64)
    fl = np.asarray(flown, dtype=np.float64)
    u = np.linspace(0.0, 1.0, 9)
    s = d[..., None] + fl[..., None] * u
    pace = 1.0 / np.maximum(nominal_groundspeed(profile, s), 1.0)
    t_nom = fl * np.trapezoid(pace, u, axis=-1)
    el = np.asarray(elapsed, dtype=np.float64)
    ok = (el > 1.0) & (t_nom > 0.0)
    v_flight = fl / np.where(ok, el, 1.0)
    v_flow = fl / np.where(ok, t_nom, 1.0)
    if altitude is not None and path_altitude is not None:
        v_flight = tas_to_cas(v_flight, altitude)
        v_flow = tas_to_cas(v_flow, path_altitude)
    rho = np.where(ok, v_flight / np.maximum(v_flow, 1e-9), 1.0)
    return np.asarray(np.clip(rho, *limits), dtype=np.float64)


def _legs(
    profile: SpeedProfile, distance_to_go: FloatArray, n_legs: int
) -> tuple[FloatArray, FloatArray]:
    """Nominal time [s] of ``n_legs`` equal legs from each ``distance_to_go`` [m] to the end, and
    each leg's middle's distance [m] from the flight (S, n_legs)."""
    d = np.atleast_1d(np.asarray(distance_to_go, dtype=np.float64))
    u = np.linspace(0.0, 1.0, n_legs + 1)
    t_nom = nominal_time(profile, d[:, None] * (1.0 - u[None, :]))  # from the flight to the end
    s_mid = d[:, None] * 0.5 * (u[:-1] + u[1:])[None, :]
    return t_nom[:, :-1] - t_nom[:, 1:], s_mid


def _apply(
    legs: tuple[FloatArray, FloatArray],
    ratio: FloatArray,
    altitude_excess: FloatArray,
    speed_decay: float,
    altitude_time: float,
) -> FloatArray:
    """The module doc's sum over the legs of :func:`_legs`, at the given decay [m] and slope
    [s/m]."""
    leg, s_mid = legs
    if speed_decay > 0.0:
        rho = np.atleast_1d(np.asarray(ratio, dtype=np.float64))[:, None]
        leg = leg / (1.0 + (rho - 1.0) * np.exp(-s_mid / speed_decay))
    t = leg.sum(axis=1) + altitude_time * np.atleast_1d(np.asarray(altitude_excess))
    return np.asarray(np.maximum(t, 0.0), dtype=np.float64)


def conditioned_time(
    profile: SpeedProfile,
    distance_to_go: FloatArray,
    ratio: FloatArray,
    altitude_excess: FloatArray,
    speed_decay: float,
    altitude_time: float,
    n_legs: int = 64,
) -> FloatArray:
    """Time to go [s] from ``distance_to_go`` [m] at speed ``ratio`` and ``altitude_excess`` [m]
    (module doc's formula, with ``n_legs`` equal legs; vectorised over flights)."""
    legs = _legs(profile, distance_to_go, n_legs)
    return _apply(legs, ratio, altitude_excess, speed_decay, altitude_time)


def _member_samples(
    tracks: PreparedTracks,
    path: ApproachPath,
    projection: LocalProjection,
    model: TimeToGoModel,
    stride: int,
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray] | None:
    """(distance to go, speed ratio, altitude excess, actual time to go) at every ``stride``-th
    point of the path's members (those in ``tracks``), from 5% to 90% along each."""
    profile = path.speed_profile
    pos = {k: i for i, k in enumerate(tracks.ids)}
    idx = np.array([pos[m] for m in path.member_ids if m in pos], dtype=np.intp)
    if profile is None or idx.size == 0:
        return None
    wx, wy = projection.to_xy(path.lat, path.lon)
    wdtg = np.array([w.distance_to_go for w in path.waypoints])
    f = tracks.features[idx]
    n_pts = f.shape[1]
    proj = project_distance_to_go(f[:, :, 0], f[:, :, 1], wx, wy, wdtg)
    cols = np.arange(int(0.05 * n_pts), int(0.9 * n_pts), stride)
    cols = cols[cols > 0]
    d = proj[:, cols]
    time = tracks.time[idx]
    ttg = time_at_end(proj, time, tracks.groundspeed[idx]) - time[:, cols]
    # Speed over the last ``speed_window`` seconds of each member's own track before the point.
    own = tracks.length[idx][:, None] * np.linspace(0.0, 1.0, n_pts)[None, :]
    t_now = time[:, cols]
    t_from = np.maximum(t_now - model.speed_window, time[:, :1])
    s_from = np.stack([np.interp(t_from[m], time[m], own[m]) for m in range(idx.size)])
    flown = own[:, cols] - s_from
    h_path = path_altitude(path, d)
    rho = speed_ratio(profile, d, flown, t_now - t_from, model.ratio_limits, f[:, cols, 2], h_path)
    dh = f[:, cols, 2] - h_path
    ok = np.isfinite(ttg) & (d > 0.0)
    return d[ok], rho[ok], dh[ok], ttg[ok]


def fit_time_model(
    tracks: PreparedTracks,
    paths: Sequence[ApproachPath],
    base: TimeToGoModel | None = None,
    decays: Sequence[float] | None = None,
    windows: Sequence[float] | None = (30.0, 60.0, 120.0),
    stride: int = 5,
    clip: float = 120.0,
) -> TimeToGoModel:
    """Learn ``speed_decay`` and ``altitude_time`` from the paths' member tracks.

    At every ``stride``-th resampled point of every member, the member's state (speed ratio over
    the previous ``base.speed_window``, altitude above the path) and its real time to the path's
    end are collected; for each candidate decay, ``altitude_time`` is the least-squares slope of
    the remaining residual on the altitude excess, and the decay with the least mean squared
    residual wins (residuals clipped at ``clip`` [s] so that one holding pattern does not decide).
    ``decays`` [m] are the candidates (default 0-120 NM). Decay 0 (speed ignored) is one, so a
    flow whose speeds carry no information is predicted on its nominal profile. Without samples,
    ``base`` is returned.
    """
    model = base or TimeToGoModel()
    if decays is None:
        decays = [x * NM for x in (0.0, 5.0, 7.5, 10.0, 15.0, 20.0, 30.0, 40.0, 60.0, 80.0, 120.0)]
    best: tuple[float, float, float, float] | None = None
    for window in windows or (model.speed_window,):
        trial = replace(model, speed_window=window)
        samples = [
            (p, s)
            for p in paths
            if p.speed_profile is not None
            and (s := _member_samples(tracks, p, tracks.projection, trial, stride)) is not None
            and s[0].size > 0
        ]
        if not samples:
            return model
        # The nominal legs do not depend on the decay: once per path and window.
        legs = [_legs(p.speed_profile, s[0], 64) for p, s in samples if p.speed_profile]
        h = np.concatenate([s[2] for _, s in samples])
        for lam in decays:
            r = np.concatenate(
                [
                    actual - _apply(lg, rho, dh, lam, 0.0)
                    for lg, (_, (_, rho, dh, actual)) in zip(legs, samples, strict=True)
                ]
            )
            rc = np.clip(r, -clip, clip)
            c = float((rc * h).sum() / max(float((h * h).sum()), 1e-9))
            loss = float(np.mean(np.clip(r - c * h, -clip, clip) ** 2))
            if best is None or loss < best[0]:
                best = (loss, lam, c, window)
    assert best is not None
    return TimeToGoModel(
        speed_decay=best[1],
        altitude_time=best[2],
        speed_window=best[3],
        ratio_limits=model.ratio_limits,
    )
