"""The learnt time-to-go model: gradient-boosted quantile regression of the residual of the
conditioned nominal (scikit-learn ``HistGradientBoostingRegressor``, quantile loss, P10/P50/P90).

Training samples are taken at build time from the library's own member tracks: along every
member, at each ``step`` (2 NM) of distance to go along its path from the radius in, the features
of :data:`FEATURES` and the target, the member's real time to the path's end. The model learns
``actual - conditioned nominal`` (:mod:`radar_analysis.time_to_go`), so that with few arrivals
it corrects the physics-based nominal rather than replacing it. Traffic load is the number of
other arrivals of the track set whose track ends at the same runway within 20 / 40 min of the
sample's time among those already in contact then (inside the radius: in service, the live
schedule's other flights due there; counting arrivals not yet in contact taught the model loads
it never sees live, ESGG development airport: +10 s bias at 40 NM). The headwind is the
mean component of a covering forecast against the path's direction over the remaining path,
sampled where and when the nominal profile puts the flight (NaN without a forecast; the
boosted trees route missing values to the side learnt in training).

The 80 % interval is calibrated out of sample (conformalised quantile regression, Romano,
Patterson & Candès 2019, "Conformalized quantile regression", NeurIPS): the training flights are
split into consecutive groups by time; each group is predicted by models fitted on the others,
and the score of every held-out sample, ``max(P10 - y, y - P90)`` relative to its conditioned
nominal, is collected. Every flight weighs the same (its samples share one weight, as they are
strongly correlated) and the score's 80 % quantile ``q`` widens (or, when negative, narrows)
the interval of the final model by ``q x`` the nominal time to go on both sides. In-sample
quantile trees are far too sure of themselves on a few dozen flights (ESGG, development
airport: 61 % coverage at 40 NM without this step).

Stored in the library as JSON (``clustering["eta_model"]``, versioned, with its training
report). The fitted trees are exported node by node and evaluated here (:class:`TreeEnsemble`)
rather than pickled: a library document can come from a user's PUT, and unpickling one would
run its code; a test checks the evaluation equals scikit-learn's ``predict``.
"""

from __future__ import annotations

import base64
from collections import OrderedDict
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Any

import numba
import numpy as np
from numpy.typing import NDArray
from pyproj import Geod

from planner.paths import ApproachPath, PathLibrary
from planner.units import NM
from planner.wind import WindProvider
from radar_analysis.along_path import project_distance_to_go, time_at_end
from radar_analysis.prepare import LocalProjection, PreparedTracks
from radar_analysis.time_to_go import (
    TimeToGoModel,
    conditioned_time,
    nominal_time,
    path_altitude,
    speed_ratio,
)

if TYPE_CHECKING:
    from radar_analysis.match import MatchCandidate
    from radar_analysis.predict import TimeToGo, TrackPoints, TrafficLoad

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]
_GEOD = Geod(ellps="WGS84")

FORMAT = "aman-eta-model"
VERSION = 2
COMPATIBLE_VERSIONS = (1, 2)  # v1: no calibration (``interval_scale`` 0)
FEATURES: tuple[str, ...] = (
    "distance_to_go_m",
    "nominal_time_to_go_s",
    "path_index",
    "groundspeed_m_s",
    "speed_ratio",
    "altitude_excess_m",
    "vertical_rate_m_s",
    "headwind_m_s",
    "hour_of_day_utc",
    "load_20min",
    "load_40min",
)
QUANTILES: tuple[float, ...] = (0.1, 0.5, 0.9)


@dataclass(frozen=True)
class EtaParams:
    """Training settings: ``step`` [m] between samples along a member; the boosted trees'
    ``max_iter``, ``learning_rate``, ``max_leaf_nodes``, ``min_samples_leaf``,
    ``l2_regularization``; ``random_state`` for reproducibility.

    ``min_samples_leaf`` is large (500, about two dozen flights' samples at 2 NM steps): the
    samples of one flight are strongly correlated, and a leaf that holds only one or two flights
    learns those flights, which made the 80 % interval far too narrow out of sample (ESGG,
    development airport: 42 % coverage at 40 NM with 100, 61 % with 250, before calibration).
    With ~70 training flights this leaves the trees one or two splits (``max_leaf_nodes`` 4 is
    then not reached): on ESGG's 5 time-ordered folds the median |error| at 20 / 40 NM went from
    14.8 / 26.9 s (250 samples, 8 leaves) to 13.9 / 23.7 s, the rms from 27.3 / 37.4 to
    26.7 / 36.8 s; more leaves, iterations or a weaker l2 fitted the training day's noise.

    ``calibration_folds`` consecutive groups of flights for the interval's calibration (module
    doc; fewer than 2, or fewer than two flights per group, skips it) and ``coverage``, the
    interval's target share. The conditioned nominal's own interval (a library without a learnt
    model) is calibrated on the same groups, each predicted by a library learnt without it, up
    to ``cross_fit_max_flights`` arrivals (:func:`radar_analysis.build.cross_fitted_ratios`;
    above, the paths' statistics hardly depend on any one group and the in-sample residuals
    stand)."""

    step: float = 2.0 * NM
    max_iter: int = 100
    learning_rate: float = 0.05
    max_leaf_nodes: int = 4
    min_samples_leaf: int = 500
    l2_regularization: float = 1.0
    random_state: int = 0
    calibration_folds: int = 3
    coverage: float = 0.8
    cross_fit_max_flights: int = 400


@numba.njit(cache=True, nogil=True)
def _walk_trees(  # pragma: no cover - jit
    feature: IntArray,
    threshold: FloatArray,
    missing_left: NDArray[np.bool_],
    left: IntArray,
    right: IntArray,
    is_leaf: NDArray[np.bool_],
    value: FloatArray,
    x: FloatArray,
) -> FloatArray:
    """Sum over the trees of the leaf each row of ``x`` reaches (TreeEnsemble's rule).

    scikit-learn's own predictor needs the fitted estimator (not stored); numpy steps over all
    trees at once cost ~0.7 ms per call, and a live feed predicts three quantiles per flight.
    """
    n_trees, width = feature.shape
    out = np.zeros(x.shape[0])
    for r in range(x.shape[0]):
        acc = 0.0
        for t in range(n_trees):
            node = 0
            for _ in range(width):  # a stored tree is never deeper than its nodes
                if is_leaf[t, node]:
                    break
                v = x[r, feature[t, node]]
                go_left = missing_left[t, node] if np.isnan(v) else v <= threshold[t, node]
                node = left[t, node] if go_left else right[t, node]
            acc += value[t, node]
        out[r] = acc
    return out


@dataclass(frozen=True)
class TreeEnsemble:
    """Boosted regression trees as flat arrays (T trees, N nodes, padded): ``feature`` index,
    ``threshold``, ``missing_left`` and ``left``/``right`` child of each split node, ``is_leaf``,
    leaf ``value``; prediction = ``baseline`` + the sum of the leaves reached."""

    baseline: float
    feature: IntArray
    threshold: FloatArray
    missing_left: NDArray[np.bool_]
    left: IntArray
    right: IntArray
    is_leaf: NDArray[np.bool_]
    value: FloatArray

    def __post_init__(self) -> None:
        # one dtype per array whatever the document stored (int16 features, int32 children):
        # one compiled tree walk, and no conversion per prediction
        for name, dtype in (
            ("feature", np.intp),
            ("threshold", np.float64),
            ("missing_left", np.bool_),
            ("left", np.intp),
            ("right", np.intp),
            ("is_leaf", np.bool_),
            ("value", np.float64),
        ):
            object.__setattr__(self, name, np.ascontiguousarray(getattr(self, name), dtype=dtype))

    def predict(self, x: FloatArray) -> FloatArray:
        """Raw predictions for rows of ``x`` (n, n_features): scikit-learn's rule, a NaN goes
        to the side the split learnt, else ``x <= threshold`` goes left."""
        x = np.ascontiguousarray(np.atleast_2d(np.asarray(x, dtype=np.float64)))
        if self.feature.shape[0] == 0:
            return np.full(x.shape[0], self.baseline)
        if x.shape[1] <= int(self.feature.max()):
            raise ValueError(f"{x.shape[1]} features, the trees split on more")
        out = _walk_trees(
            self.feature,
            self.threshold,
            self.missing_left,
            self.left,
            self.right,
            self.is_leaf,
            self.value,
            x,
        )
        return np.asarray(self.baseline + out, dtype=np.float64)

    def predict_reference(self, x: FloatArray) -> FloatArray:
        """:meth:`predict` as numpy steps over all trees at once, one tree level per step (the
        reference of the tests)."""
        x = np.atleast_2d(np.asarray(x, dtype=np.float64))
        n_trees = self.feature.shape[0]
        if n_trees == 0:
            return np.full(x.shape[0], self.baseline)
        node = np.zeros((n_trees, x.shape[0]), dtype=np.intp)
        t = np.arange(n_trees)[:, None]
        rows = np.arange(x.shape[0])[None, :]
        for _ in range(self.feature.shape[1]):
            leaf = self.is_leaf[t, node]
            if leaf.all():
                break
            v = x[rows, self.feature[t, node]]
            go_left = np.where(
                np.isnan(v), self.missing_left[t, node], v <= self.threshold[t, node]
            )
            nxt = np.where(go_left, self.left[t, node], self.right[t, node])
            node = np.where(leaf, node, nxt)
        return np.asarray(self.baseline + self.value[t, node].sum(axis=0), dtype=np.float64)

    @classmethod
    def from_sklearn(cls, est: Any) -> TreeEnsemble:
        """From a fitted ``HistGradientBoostingRegressor`` (numerical features only)."""
        trees = [it[0].nodes for it in est._predictors]
        width = max((len(n) for n in trees), default=1)

        def pad(name: str, dtype: Any, fill: Any) -> Any:
            out = np.full((len(trees), width), fill, dtype=dtype)
            for i, n in enumerate(trees):
                out[i, : len(n)] = n[name]
            return out

        return cls(
            baseline=float(np.ravel(est._baseline_prediction)[0]),
            feature=pad("feature_idx", np.intp, 0),
            threshold=pad("num_threshold", np.float64, 0.0),
            missing_left=pad("missing_go_to_left", np.bool_, False),
            left=pad("left", np.intp, 0),
            right=pad("right", np.intp, 0),
            is_leaf=pad("is_leaf", np.bool_, True),
            value=pad("value", np.float64, 0.0),
        )

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready: the (T, N) arrays as base64 of little-endian bytes (:data:`_CODEC`), a
        few hundred kB less than number lists, exact."""
        return {
            "baseline": self.baseline,
            "shape": list(self.feature.shape),
            **{
                name: base64.b64encode(
                    np.ascontiguousarray(getattr(self, name), dtype=dt).tobytes()
                ).decode("ascii")
                for name, dt in _CODEC.items()
            },
        }

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> TreeEnsemble:
        """From :meth:`to_dict`; ``ValueError`` when an array has the wrong size or a child or
        feature index points outside."""
        n_trees, width = (int(v) for v in d["shape"])
        if n_trees < 0 or width < 1:
            raise ValueError(f"bad tree ensemble shape {d['shape']!r}")
        arrays: dict[str, Any] = {}
        for name, dt in _CODEC.items():
            raw = base64.b64decode(str(d[name]), validate=True)
            a = np.frombuffer(raw, dtype=dt)
            if a.size != n_trees * width:
                raise ValueError(f"tree array {name} has {a.size} entries, not {n_trees * width}")
            arrays[name] = a.reshape(n_trees, width)
        ens = cls(
            baseline=float(d["baseline"]),
            feature=arrays["feature"].astype(np.intp),
            threshold=arrays["threshold"].astype(np.float64),
            missing_left=arrays["missing_left"].astype(np.bool_),
            left=arrays["left"].astype(np.intp),
            right=arrays["right"].astype(np.intp),
            is_leaf=arrays["is_leaf"].astype(np.bool_),
            value=arrays["value"].astype(np.float64),
        )
        for a in (ens.left, ens.right):
            if a.size and (a.min() < 0 or a.max() >= width):
                raise ValueError("tree child index out of range")
        if ens.feature.size and (ens.feature.min() < 0 or ens.feature.max() >= len(FEATURES)):
            raise ValueError("tree feature index out of range")
        return ens


#: How each tree array is stored (numpy dtypes, little-endian).
_CODEC: dict[str, str] = {
    "feature": "<i2",
    "threshold": "<f8",
    "missing_left": "u1",
    "left": "<i4",
    "right": "<i4",
    "is_leaf": "u1",
    "value": "<f8",
}


@dataclass(frozen=True)
class EtaModel:
    """The learnt quantile model of a library: one :class:`TreeEnsemble` per quantile of
    :data:`QUANTILES` over :data:`FEATURES` (residual of the conditioned nominal, [s]);
    ``path_ids`` give the ``path_index`` feature; ``time_model`` the conditioned nominal it
    corrects; ``report`` the training report."""

    path_ids: tuple[str, ...]
    ensembles: tuple[TreeEnsemble, ...]
    time_model: TimeToGoModel
    report: Mapping[str, Any] = field(default_factory=dict)
    quantiles: tuple[float, ...] = QUANTILES
    features: tuple[str, ...] = FEATURES
    interval_scale: float = 0.0

    def predict(self, x: FloatArray, base: FloatArray) -> FloatArray:
        """P10/P50/P90 time to go [s] (n, 3): ``base`` (the conditioned nominal [s]) plus each
        quantile's residual, sorted per row (quantile crossing), the outer two moved apart by
        ``interval_scale`` x ``base`` (the calibration, module doc; never past the median) and
        never negative."""
        b = np.asarray(base, dtype=np.float64)
        out = _raw_quantiles(self.ensembles, x, b)
        if self.interval_scale != 0.0:
            w = self.interval_scale * np.maximum(b, 0.0)
            out[:, 0] = np.minimum(out[:, 0] - w, out[:, 1])
            out[:, 2] = np.maximum(out[:, 2] + w, out[:, 1])
        return np.asarray(np.maximum(out, 0.0), dtype=np.float64)

    def predict_one(
        self,
        library: PathLibrary,
        path: ApproachPath,
        cand: MatchCandidate,
        track: TrackPoints,
        traffic_load: TrafficLoad | None,
        wind: WindProvider | None,
    ) -> TimeToGo:
        """The time to go of a flight matched to ``path`` (``cand``), from its track so far."""
        return self.predict_many(library, [(path, cand)], track, traffic_load, wind)[0]

    def predict_many(
        self,
        library: PathLibrary,
        matched: Sequence[tuple[ApproachPath, MatchCandidate]],
        track: TrackPoints,
        traffic_load: TrafficLoad | None,
        wind: WindProvider | None,
    ) -> list[TimeToGo]:
        """The time to go of a flight on each of its candidate paths (``matched``: the path and
        its match), from its track so far: one feature row per candidate, one evaluation of the
        trees for all of them (the live feed predicts every flight every few seconds)."""
        from radar_analysis.predict import TimeToGo

        if not matched:
            return []
        t_now = float(track.time[-1])
        gs = _last_groundspeed(track)
        vr = _vertical_rate(track.time, track.altitude)
        hour = hour_of_day(t_now)
        rows = []
        for path, cand in matched:
            load = traffic_load.at(path.runway) if traffic_load is not None else (np.nan, np.nan)
            hw = (
                float(
                    headwind_along(
                        library, path, np.array([cand.distance_to_go]), np.array([t_now]), wind
                    )[0]
                )
                if wind is not None
                else np.nan
            )
            rows.append(
                [
                    cand.distance_to_go,
                    cand.time_to_go,
                    float(self.path_index(path.id)),
                    gs,
                    cand.speed_ratio,
                    cand.altitude_excess,
                    vr,
                    hw,
                    hour,
                    load[0],
                    load[1],
                ]
            )
        base = np.array([c.time_to_go for _, c in matched], dtype=np.float64)
        q = self.predict(np.array(rows, dtype=np.float64), base)
        return [TimeToGo(p10=float(r[0]), p50=float(r[1]), p90=float(r[2])) for r in q]

    def path_index(self, path_id: str) -> int:
        """The feature value of a path (-1 for one the model was not trained on)."""
        return self.path_ids.index(path_id) if path_id in self.path_ids else -1

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready (the library's ``clustering["eta_model"]``)."""
        return {
            "format": FORMAT,
            "version": VERSION,
            "features": list(self.features),
            "quantiles": list(self.quantiles),
            "path_ids": list(self.path_ids),
            "time_model": self.time_model.to_dict(),
            "ensembles": [e.to_dict() for e in self.ensembles],
            "interval_scale": self.interval_scale,
            "report": dict(self.report),
        }

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> EtaModel:
        """From :meth:`to_dict`; ``ValueError`` for another format, version or feature set."""
        if d.get("format") != FORMAT or int(d.get("version", -1)) not in COMPATIBLE_VERSIONS:
            raise ValueError(
                f"not an {FORMAT} v{VERSION} model: {d.get('format')!r} v{d.get('version')!r}"
            )
        if tuple(d.get("features", ())) != FEATURES:
            raise ValueError("the model's features differ from this version's")
        ens = tuple(TreeEnsemble.from_dict(e) for e in d["ensembles"])
        if len(ens) != len(QUANTILES):
            raise ValueError(f"expected {len(QUANTILES)} quantile ensembles, got {len(ens)}")
        return cls(
            path_ids=tuple(str(p) for p in d["path_ids"]),
            ensembles=ens,
            time_model=TimeToGoModel.from_dict(d.get("time_model") or {}),
            report=dict(d.get("report") or {}),
            interval_scale=_finite(d.get("interval_scale", 0.0), "interval_scale"),
        )


#: Decoded models by the identity of their stored document (kept alive here, so an id is
#: never reused while cached): a library is decoded once, not at every prediction.
_DECODED: OrderedDict[int, tuple[Mapping[str, Any], EtaModel]] = OrderedDict()
_DECODED_MAX = 32


def stored_model(library: PathLibrary) -> EtaModel | None:
    """The library's learnt model (``clustering["eta_model"]``), None when it has none;
    ``ValueError`` when the stored one is malformed. Cached per stored document (a library's
    documents are never changed in place)."""
    d = library.clustering.get("eta_model")
    if not isinstance(d, dict):
        return None
    hit = _DECODED.get(id(d))
    if hit is not None and hit[0] is d:
        _DECODED.move_to_end(id(d))
        return hit[1]
    try:
        model = EtaModel.from_dict(d)
    except (KeyError, TypeError) as exc:
        raise ValueError(f"malformed eta_model: {exc}") from exc
    _DECODED[id(d)] = (d, model)
    while len(_DECODED) > _DECODED_MAX:
        _DECODED.popitem(last=False)
    return model


def hour_of_day(t: float | FloatArray) -> Any:
    """UTC hour of the day [h, 0..24) of POSIX times [s]."""
    return (np.asarray(t, dtype=np.float64) % 86400.0) / 3600.0


def _last_groundspeed(track: TrackPoints) -> float:
    if (
        track.groundspeed is not None
        and track.groundspeed.size
        and np.isfinite(track.groundspeed[-1])
    ):
        return float(track.groundspeed[-1])
    t = np.asarray(track.time, dtype=np.float64)
    j0 = int(np.searchsorted(t, t[-1] - 60.0, side="left"))
    j0 = min(j0, t.size - 2)
    # geodesic legs, not a plane centred on the flight: a PROJ transformer per flight costs
    # more (milliseconds) than the whole estimate
    lat = np.asarray(track.lat[j0:], dtype=np.float64)
    lon = np.asarray(track.lon[j0:], dtype=np.float64)
    legs = _GEOD.inv(lon[:-1], lat[:-1], lon[1:], lat[1:])[2]
    dt = float(t[-1] - t[j0])
    return float(np.sum(legs) / dt) if dt > 0 else float("nan")


def _vertical_rate(time: FloatArray, altitude: FloatArray, window: float = 60.0) -> float:
    """Mean vertical rate [m/s] over the track's last ``window`` [s] (NaN without times)."""
    t = np.asarray(time, dtype=np.float64)
    if t.size < 2 or t[-1] - t[0] <= 1.0:
        return float("nan")
    j0 = min(int(np.searchsorted(t, t[-1] - window, side="left")), t.size - 2)
    return float((altitude[-1] - altitude[j0]) / max(t[-1] - t[j0], 1.0))


def _path_xy(
    library: PathLibrary, path: ApproachPath
) -> tuple[LocalProjection, FloatArray, FloatArray, FloatArray]:
    c = library.clustering
    proj = LocalProjection(
        float(c.get("airport_lat", path.lat[-1])), float(c.get("airport_lon", path.lon[-1]))
    )
    wx, wy = proj.to_xy(path.lat, path.lon)
    dtg = np.array([w.distance_to_go for w in path.waypoints])
    return proj, wx, wy, dtg


def headwind_along(
    library: PathLibrary,
    path: ApproachPath,
    distance_to_go: FloatArray,
    t_now: FloatArray,
    wind: WindProvider | None,
    n: int = 8,
) -> FloatArray:
    """Mean headwind [m/s] over the remaining path from each ``distance_to_go`` [m] at
    ``t_now`` [s]: the wind at ``n`` points along the path (at the path's median altitude, at the
    time the nominal profile reaches them) against the path's direction there. NaN without a
    forecast or outside it."""
    d = np.atleast_1d(np.asarray(distance_to_go, dtype=np.float64))
    if wind is None or path.speed_profile is None or d.size == 0:
        return np.full(d.size, np.nan)
    proj, wx, wy, wdtg = _path_xy(library, path)
    u = (np.arange(n) + 0.5) / n
    s = np.minimum(d[:, None] * (1.0 - u[None, :]), wdtg[0])  # (S, n) distance to go there
    xs = np.interp(s, wdtg[::-1], wx[::-1])
    ys = np.interp(s, wdtg[::-1], wy[::-1])
    # Direction of flight along the path: towards smaller distance to go.
    eps = 200.0
    dx = np.interp(s - eps, wdtg[::-1], wx[::-1]) - np.interp(s + eps, wdtg[::-1], wx[::-1])
    dy = np.interp(s - eps, wdtg[::-1], wy[::-1]) - np.interp(s + eps, wdtg[::-1], wy[::-1])
    norm = np.maximum(np.hypot(dx, dy), 1e-9)
    lat, lon = proj.to_latlon(xs.ravel(), ys.ravel())
    alt = path_altitude(path, s.ravel())
    prof = path.speed_profile
    when = (
        np.atleast_1d(t_now)[:, None]
        + nominal_time(prof, d)[:, None]
        - nominal_time(prof, s.ravel()).reshape(s.shape)
    )
    try:
        uu, vv = wind.wind(lat, lon, alt, when.ravel())
    except Exception:  # outside the forecast: unknown, as without one
        return np.full(d.size, np.nan)
    uu = np.asarray(uu).reshape(s.shape)
    vv = np.asarray(vv).reshape(s.shape)
    head = -(uu * dx + vv * dy) / norm
    return np.asarray(head.mean(axis=1), dtype=np.float64)


@dataclass(frozen=True)
class Samples:
    """Training samples: features ``x`` (n, len(FEATURES)), ``base`` the conditioned nominal
    [s], ``actual`` time to go [s], ``group`` the flight id of each row, ``time`` [POSIX s]."""

    x: FloatArray
    base: FloatArray
    actual: FloatArray
    group: NDArray[np.str_]
    time: FloatArray

    def __len__(self) -> int:
        """Number of samples."""
        return int(self.actual.size)

    def take(self, mask: NDArray[np.bool_]) -> Samples:
        """The rows where ``mask``."""
        return Samples(
            self.x[mask], self.base[mask], self.actual[mask], self.group[mask], self.time[mask]
        )


def landing_times(prepared: PreparedTracks) -> dict[str, float]:
    """Each arrival's time at its last point [POSIX s] (its arrival at the path's end)."""
    return {k: float(prepared.time[i, -1]) for i, k in enumerate(prepared.ids)}


def contact_times(prepared: PreparedTracks) -> dict[str, float]:
    """Each arrival's first point inside the library's radius [POSIX s]: from then on the live
    schedule knows it (surveillance creates inbound flights inside the radius)."""
    return {k: float(prepared.time[i, 0]) for i, k in enumerate(prepared.ids)}


def traffic_counts(
    t: FloatArray,
    runway: str | None,
    own: str,
    arrivals: Mapping[str, tuple[str | None, float]],
    contact: Mapping[str, float] | None = None,
) -> tuple[FloatArray, FloatArray]:
    """Other arrivals (``{id: (runway, landing time)}``) at ``runway`` landing within 20 / 40 min
    after each time ``t`` [s]; with ``contact`` (``{id: first time in contact}``), only those
    already in contact at ``t``, as the live schedule's flights are in service (an arrival
    still outside the radius is not in the schedule yet)."""
    keys = [k for k, v in arrivals.items() if k != own and v[0] == runway]
    lt = np.array([arrivals[k][1] for k in keys])
    if lt.size == 0:
        z = np.zeros(np.size(t))
        return z, z.copy()
    tt = np.atleast_1d(t)[:, None]
    dt = lt[None, :] - tt
    known = np.ones_like(dt, dtype=bool)
    if contact is not None:
        c0 = np.array([contact.get(k, -np.inf) for k in keys])
        known = c0[None, :] <= tt
    n20 = ((dt > 0) & (dt <= 1200.0) & known).sum(axis=1).astype(np.float64)
    n40 = ((dt > 0) & (dt <= 2400.0) & known).sum(axis=1).astype(np.float64)
    return n20, n40


def training_samples(
    library: PathLibrary,
    prepared: PreparedTracks,
    runway_of: Mapping[str, str | None] | None = None,
    wind: WindProvider | None = None,
    step: float = 2.0 * NM,
    time_model: TimeToGoModel | None = None,
) -> Samples:
    """Samples at every ``step`` [m] of distance to go along each member's path (module doc).

    ``runway_of`` names each arrival's landing runway (default: its path's); traffic load counts
    every arrival of ``prepared`` (members or not)."""
    tm = time_model or TimeToGoModel.from_dict(library.clustering.get("time_model") or {})
    rw_of = dict(runway_of or {})
    path_of = {m: p for p in library.paths for m in p.member_ids}
    ends = landing_times(prepared)
    contact = contact_times(prepared)
    arrivals = {
        k: (rw_of.get(k, path_of[k].runway if k in path_of else None), t) for k, t in ends.items()
    }
    rows: list[FloatArray] = []
    base: list[FloatArray] = []
    actual: list[FloatArray] = []
    groups: list[str] = []
    times: list[FloatArray] = []
    pos = {k: i for i, k in enumerate(prepared.ids)}
    for p_index, path in enumerate(library.paths):
        prof = path.speed_profile
        idx = np.array([pos[m] for m in path.member_ids if m in pos], dtype=np.intp)
        if prof is None or idx.size == 0:
            continue
        proj = prepared.projection
        wx, wy = proj.to_xy(path.lat, path.lon)
        wdtg = np.array([w.distance_to_go for w in path.waypoints])
        f = prepared.features[idx]
        d_all = project_distance_to_go(f[:, :, 0], f[:, :, 1], wx, wy, wdtg)
        tm_all = prepared.time[idx]
        t_end = time_at_end(d_all, tm_all, prepared.groundspeed[idx])[:, 0]
        n_pts = f.shape[1]
        own = prepared.length[idx][:, None] * np.linspace(0.0, 1.0, n_pts)[None, :]
        for m in range(idx.size):
            d = d_all[m]
            marks = np.arange(step, d[0], step)[::-1]
            if marks.size == 0:
                continue
            cols = np.unique(np.clip(np.searchsorted(-d, -marks, side="left"), 1, n_pts - 2))
            dd = d[cols]
            t = tm_all[m]
            t_now = t[cols]
            t_from = np.maximum(t_now - tm.speed_window, t[0])
            flown = own[m, cols] - np.interp(t_from, t, own[m])
            alt = f[m, cols, 2]
            h_path = path_altitude(path, dd)
            rho = speed_ratio(prof, dd, flown, t_now - t_from, tm.ratio_limits, alt, h_path)
            dh = alt - h_path
            cond = conditioned_time(prof, dd, rho, dh, tm.speed_decay, tm.altitude_time)
            t_vr = np.maximum(t_now - 60.0, t[0])
            vr = (alt - np.interp(t_vr, t, f[m, :, 2])) / np.maximum(t_now - t_vr, 1.0)
            key = prepared.ids[idx[m]]
            n20, n40 = traffic_counts(t_now, arrivals[key][0], key, arrivals, contact)
            hw = headwind_along(library, path, dd, t_now, wind)
            x = np.column_stack(
                [
                    dd,
                    cond,
                    np.full(dd.size, float(p_index)),
                    prepared.groundspeed[idx[m], cols],
                    rho,
                    dh,
                    vr,
                    hw,
                    hour_of_day(t_now),
                    n20,
                    n40,
                ]
            )
            y = t_end[m] - t_now
            ok = np.isfinite(y) & (dd > 0.0)
            rows.append(x[ok])
            base.append(cond[ok])
            actual.append(y[ok])
            times.append(t_now[ok])
            groups.extend([key] * int(ok.sum()))
    if not rows:
        return Samples(
            np.empty((0, len(FEATURES))),
            np.empty(0),
            np.empty(0),
            np.array([], dtype=str),
            np.empty(0),
        )
    return Samples(
        np.vstack(rows),
        np.concatenate(base),
        np.concatenate(actual),
        np.array(groups, dtype=str),
        np.concatenate(times),
    )


def _fit_quantile(cls: Any, q: float, p: EtaParams, x: FloatArray, y: FloatArray) -> TreeEnsemble:
    est = cls(
        loss="quantile",
        quantile=q,
        max_iter=p.max_iter,
        learning_rate=p.learning_rate,
        max_leaf_nodes=p.max_leaf_nodes,
        min_samples_leaf=p.min_samples_leaf,
        l2_regularization=p.l2_regularization,
        early_stopping=False,
        random_state=p.random_state,
    ).fit(x, y)
    return TreeEnsemble.from_sklearn(est)


def _raw_quantiles(ensembles: tuple[TreeEnsemble, ...], x: FloatArray, base: FloatArray) -> Any:
    """``base`` plus each ensemble's residual, sorted per row (quantile crossing)."""
    r = np.column_stack([e.predict(x) for e in ensembles])
    return np.sort(base[:, None] + r, axis=1)


def _finite(v: Any, name: str) -> float:
    f = float(v)
    if not np.isfinite(f):
        raise ValueError(f"{name} must be finite")
    return f


def _fit_ensembles(p: EtaParams, x: FloatArray, resid: FloatArray) -> tuple[TreeEnsemble, ...]:
    from sklearn.ensemble import HistGradientBoostingRegressor
    from threadpoolctl import threadpool_limits

    # A feature never known in training (no forecast, no traffic) cannot be split on: a
    # constant stands in (scikit-learn's binning fails on an all-NaN column).
    never = np.asarray(np.isnan(x).all(axis=0), dtype=bool)
    x = np.where(never[None, :], 0.0, x)
    # One thread: on a few thousand rows OpenMP's start-up and a shared machine's contention
    # cost ten times the fit itself (measured: 0.5 s single-threaded vs 5.5 s on 2 busy cores).
    with threadpool_limits(1):
        return tuple(
            _fit_quantile(HistGradientBoostingRegressor, q, p, x, resid) for q in QUANTILES
        )


def weighted_quantile(values: FloatArray, weights: FloatArray, q: float) -> float:
    """The ``q`` quantile of ``values`` where each carries ``weights`` (the smallest value whose
    cumulative weight reaches ``q`` of the total). numpy's ``quantile(weights=...)`` needs
    numpy 2 and the inverted-CDF method; this is that rule, for numpy 1.26 too."""
    order = np.argsort(values, kind="stable")
    cw = np.cumsum(weights[order])
    k = int(np.searchsorted(cw, q * cw[-1], side="left"))
    return float(values[order][min(k, values.size - 1)])


def calibrate_interval(samples: Samples, p: EtaParams) -> tuple[float, dict[str, Any]] | None:
    """The interval's conformal widening ``q`` (module doc) and its report; None when there are
    too few flights for ``p.calibration_folds`` groups of at least two, or a fold too small to
    fit. Groups are consecutive in the flights' first sample time, so each is predicted by
    models of other periods, as the library will be."""
    k = p.calibration_folds
    if k < 2:
        return None
    flights, first = np.unique(samples.group, return_index=True)
    if flights.size < 2 * k:
        return None
    by_time = flights[np.argsort(samples.time[first], kind="stable")]
    fold_of = {f: i * k // by_time.size for i, f in enumerate(by_time)}
    fold = np.array([fold_of[g] for g in samples.group])
    scores = np.empty(len(samples))
    for j in range(k):
        held = fold == j
        train = samples.take(~held)
        # The same share of the data per leaf as the final model's (its leaves hold about a
        # dozen flights' samples; a fold has fewer), so that the folds' models are as sure of
        # themselves as the final one.
        leaf = max(1, round(p.min_samples_leaf * len(train) / len(samples)))
        if len(train) < 2 * leaf:
            return None
        ens = _fit_ensembles(replace(p, min_samples_leaf=leaf), train.x, train.actual - train.base)
        b = samples.base[held]
        q = _raw_quantiles(ens, samples.x[held], b)
        y = samples.actual[held]
        scores[held] = np.maximum(q[:, 0] - y, y - q[:, 2]) / np.maximum(b, 1.0)
    _, inverse, counts = np.unique(samples.group, return_inverse=True, return_counts=True)
    weights = 1.0 / counts[inverse]
    n_flights = flights.size
    # Finite-sample correction of split conformal prediction, counted in flights.
    level = min(1.0, p.coverage * (n_flights + 1) / n_flights)
    scale = weighted_quantile(scores, weights, level)
    uncalibrated = float(np.sum(weights * (scores <= 0.0)) / np.sum(weights))
    return scale, {
        "method": "conformalised quantile regression, time-ordered groups of flights",
        "folds": k,
        "target_coverage": p.coverage,
        "interval_scale": scale,
        "out_of_sample_coverage_uncalibrated": uncalibrated,
    }


def fit_eta_model(
    library: PathLibrary, samples: Samples, params: EtaParams | None = None
) -> EtaModel | None:
    """Fit the P10/P50/P90 residual models on ``samples`` (None when there are too few, fewer
    than 2 * ``min_samples_leaf``) and calibrate the interval out of sample
    (:func:`calibrate_interval`); the report gives the sample counts, settings, the
    calibration and the in-sample coverage and median |error|."""
    p = params or EtaParams()
    if len(samples) < 2 * p.min_samples_leaf:
        return None
    ens = _fit_ensembles(p, samples.x, samples.actual - samples.base)
    calibration = calibrate_interval(samples, p)
    scale = calibration[0] if calibration is not None else 0.0
    tm = TimeToGoModel.from_dict(library.clustering.get("time_model") or {})
    model = EtaModel(
        path_ids=tuple(pp.id for pp in library.paths),
        ensembles=ens,
        time_model=tm,
        interval_scale=scale,
    )
    pred = model.predict(samples.x, samples.base)
    inside = (samples.actual >= pred[:, 0]) & (samples.actual <= pred[:, 2])
    report = {
        "method": "HistGradientBoostingRegressor(loss='quantile'), residual of the nominal",
        "n_samples": len(samples),
        "n_flights": int(np.unique(samples.group).size),
        "step_m": p.step,
        "params": {
            "max_iter": p.max_iter,
            "learning_rate": p.learning_rate,
            "max_leaf_nodes": p.max_leaf_nodes,
            "min_samples_leaf": p.min_samples_leaf,
            "l2_regularization": p.l2_regularization,
        },
        "has_headwind": bool(np.isfinite(samples.x[:, FEATURES.index("headwind_m_s")]).any()),
        "calibration": calibration[1] if calibration is not None else None,
        "in_sample": {
            "coverage_80": float(inside.mean()),
            "median_abs_error_s": float(np.median(np.abs(pred[:, 1] - samples.actual))),
            "nominal_median_abs_error_s": float(np.median(np.abs(samples.base - samples.actual))),
        },
    }
    return replace(model, report=report)


def residual_quantiles(samples: Samples) -> tuple[float, float]:
    """10th and 90th percentiles of actual / conditioned nominal (the interval used when a
    library has no learnt model)."""
    ok = samples.base > 1.0
    r = samples.actual[ok] / samples.base[ok]
    if r.size == 0:
        return (0.9, 1.1)
    return (float(np.percentile(r, 10)), float(np.percentile(r, 90)))
